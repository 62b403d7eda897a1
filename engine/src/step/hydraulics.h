// UpdateHydraulics / UpdateHydraulicsImplicit: unsaturated flow between soil particles (docs/model.md §2,
// the paper's Eqs. 34–40), on the conserved water volume W_i of each particle, with evaporation under
// the residual limiter; two time schemes chosen by hydraulics.scheme ("explicit", the default, or
// "implicit"), both below.
//
// The per-particle state derives from W_i, the solids Vs_i and the shrinkage strain εsk_i:
//   V_i = V0_i (1 − εsk_i),  n_i = 1 − Vs_i/V_i,  θ_i = W_i/V_i,  S_i = θ_i/n_i,  w_i = W_i ρw/(Vs_i ρs).
// Flux between hydraulically connected soil particles i and j, positive into i (Eqs. 35b, 38, 39):
//   Q_ij = d_ij (θ_j − θ_i)/L_ij,  d_ij = 2 d_i d_j/(d_i + d_j),  d_i = 3 D(θ_i) V_i / Σ_c l_ic.
// A bond is hydraulically connected while intact, or after breaking while its opening
// (|x_j − x_i| − r_i − r_j − gap0) is at most the crack-opening gap (Model::evaporation.crack_open_gap):
// an opened crack carries no water. The contacts c of Eq. 39 are all the particle's bonds in contact in
// that sense, soil–boundary ones included (they touch but carry no water: the mould is impervious), and
// l_ic = (L + r_i − r_j)/2 is the distance from i's centre to the contact point.
//
// Explicit scheme (UpdateHydraulics): W_i ← W_i + Δt Σ_j Q_ij(θⁿ) − Δt Qevap_i, Qevap_i limited so
// that W_i ≥ θr V_i (the residual limiter; the prescribed − delivered volume is added to
// HydraulicState::shortfall). Water is conserved to round-off: Σ W_0 − Σ W = HydraulicState::evaporated.
//
// Time step of the explicit scheme (Eq. 40): Δt ≤ Fn · min_i min(Δz_i²/D(θ_i), V_i / Σ_j d_ij/L_ij),
// Δz_i = 2 r_i. The second term is Eq. 40's positivity limit written for W (C_w → 1); at Fn = 1 it is
// the exact stability limit of the explicit scheme, where the odd–even mode is undamped; Fn = 0.5 damps
// every mode and keeps the update monotone (no new extrema) however D varies. Applying Fn to both terms
// is stricter than Eq. 40.
//
// Implicit scheme (UpdateHydraulicsImplicit): linearly implicit backward Euler, the conductances
// c_ij = d_ij/L_ij lagged at θⁿ (PrepareHydraulicStep), any Δt (the driver takes max_step and lands on
// the sample and end marks; Eq. 40 no longer bounds it). With L the graph Laplacian of the c_ij over
// soil–soil pairs and E'_i the evaporation demand pre-limited so that Δt E'_i ≤ W_i − θr V_i, it solves
//   (diag(V) + Δt L) θⁿ⁺¹ = W − Δt E'
// by Jacobi-preconditioned conjugate gradients (matrix free over the CSR adjacency, warm-started from
// θⁿ) until max_i |r_i|/V_i ≤ 1e-10: the matrix is an M-matrix with A·1 = V, so that bounds
// max_i |θⁿ⁺¹_i − θ_exact,i| by 1e-10. Then, in flux form exactly like the explicit update,
//   W_i ← W_i − Δt E'_i + Δt Σ_j c_ij (θⁿ⁺¹_j − θⁿ⁺¹_i),
// pair fluxes antisymmetric bit for bit, so water is conserved to round-off whatever the solver left,
// and W_i/V_i equals θⁿ⁺¹_i to the tolerance. By the maximum principle θⁿ⁺¹ ≥ θr, so W ≥ θr V up to the
// tolerance (2e-10 in θ). First order in Δt, unconditionally stable and monotone (no oscillation) at
// any step. Its residual limiter acts on W^n (before the step's inflow), the explicit one after it, so
// at a particle that the flow feeds while it is at θr the implicit scheme records more shortfall.
//
// Determinism: the per-particle loops are OpenMP-parallel; each particle gathers its bonds' fluxes in
// a fixed order (the CSR adjacency) and every global sum is serial (the implicit scheme's dot products:
// per fixed block of 1024 particles, the blocks' sums added in block order), so results are
// bit-identical for any thread count.
#ifndef MUDCRACK_STEP_HYDRAULICS_H_
#define MUDCRACK_STEP_HYDRAULICS_H_

#include <cstdint>

#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

// Sizes the hydraulic and shrinkage state of a freshly built model and fills it for a saturated
// slurry at w0: W_i = w0 Gs Vs_i, εsk = 0, radius_at_update = the current soil radii, no surfaces.
// Requires s.particles.radius and .x to be set. Builds the bond adjacency.
void InitHydraulics(const Model& m, State& s);

// Rebuilds the soil particles' bond adjacency (CSR) when it does not match the model (e.g. after a
// checkpoint restore that left the work arrays empty). Cheap when it already matches.
void EnsureHydraulicWork(const Model& m, State& s);

// Current equivalent continuum volume V_i = V0_i (1 − εsk_i) [m³].
inline double ContinuumVolume(const Model& m, const State& s, int32_t i) {
  return m.volume0[i] * (1.0 - s.shrink.strain[i]);
}
// Gravimetric water content w_i = W_i ρw / (Vs_i ρs) = W_i / (Gs Vs_i) [-].
inline double WaterContent(const Model& m, const State& s, int32_t i) {
  return s.hydraulics.water[i] / (m.soil.specific_gravity * m.solid_volume[i]);
}
// Σ W_i [m³], summed in particle order. (The solids-weighted mean w is MeanWaterContent in
// step/crack_analysis.h.)
double TotalWater(const State& s);

// Opening of bond b beyond its bonded gap: |x_j − x_i| − r_i − r_j − gap0 [m] (gap0 = 0 when the
// mechanical state is absent, as in hydraulics-only scenes).
double BondOpening(const Model& m, const State& s, int32_t b);
// True when bond b is intact or, broken, has opened by at most the crack-opening gap.
bool BondInContact(const Model& m, const State& s, int32_t b);

// Computes θ_i, d_i and the pair conductances d_ij/L_ij from the current water, radii, positions and
// bonds, and returns the largest stable explicit step of Eq. 40 (see above) [s] (infinity when
// nothing can flow). UpdateHydraulics and UpdateHydraulicsImplicit use what this computed: call it
// first, every step (under the implicit scheme the returned limit does not apply).
double PrepareHydraulicStep(const Model& m, State& s);

// Advances the water by dt [s]: pair fluxes with the conductances of PrepareHydraulicStep, then the
// evaporation demand s.hydraulics.demand (from ComputeEvaporationDemand, step/surfaces.h) limited so
// that W ≥ θr V. Writes water, evap_rate (delivered), evaporated, shortfall, last_dt and counts the step.
void UpdateHydraulics(const Model& m, State& s, double dt);

// The implicit scheme (see above): advances the water by dt [s], any dt > 0, with the conductances
// and θⁿ of PrepareHydraulicStep and the demand s.hydraulics.demand. Writes what UpdateHydraulics
// writes, plus s.hydraulics.solver (scratch; .iterations and .residual of this step). When the
// conjugate gradients do not reach the tolerance within 10000 iterations (or break down on a
// non-finite state), returns Unstable naming the step, the iterations and the residual, and leaves
// the water, the totals and the counters untouched.
Status UpdateHydraulicsImplicit(const Model& m, State& s, double dt);

// The end of either scheme's step, with s.hydraulics.evap_rate holding the volume each particle lost to
// evaporation: the serial sums of the delivered and the wanted volume into evaporated and shortfall,
// evap_rate turned into a rate, last_dt, and the step counted.
void FinishHydraulicStep(const Model& m, State& s, double dt);

// True when the model asks for the implicit scheme (hydraulics.scheme "implicit").
inline bool ImplicitHydraulics(const Model& m) { return m.hydraulics.scheme == HydraulicScheme::kImplicit; }

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_HYDRAULICS_H_
