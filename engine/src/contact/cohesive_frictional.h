// The paper's cohesive-frictional damage-plasticity bond (docs/model.md §4; Nguyen et al. 2017), with an
// implicit (backward-Euler) return mapping that leaves F ≤ tol·c² after every step.
//
// Stresses (tension +), ξ = 1 − D, k_s = k_n / k*:
//   σ_n = ξ k_n (u_n − u_n^p) in tension, k_n (u_n − u_n^p) in compression;  σ_s = ξ k_s (u_s − u_s^p)
// Yield and potential, τ = |σ_s|, c = σs0, t = σt0, T = tanφ, Ψ = tanψ:
//   F = τ² − (cξ − σ_n T)² + (cξ − tξT)²          G = τ² − (cξ − σ_n Ψ)² + (cξ − tξΨ)²
// Flow δu^p = δλ ∂G/∂σ: δu_n^p = 2δλ Ψ (cξ − σ_n Ψ),  δu_s^p = 2δλ σ_s.
// Damage D = 1 − exp(−κ), dκ = (|δu_n^p| + |δu_s^p|) / u0, accumulated incrementally so that D never
// decreases when u0(w) changes (κ = −ln(1 − D) is recovered from the stored D). At D ≥ D_break the bond
// breaks. The elastic part of the displacement is what is carried when k_n0(w) changes.
//
// Return mapping (all in one step, trial state at the start-of-step damage):
// * Tension (u_n − u_n^p > 0). With σ = ξ σ̄, F = ξ² F̄(σ̄) where F̄ = τ̄² − (c − σ̄_n T)² + (c − tT)² is a
//   FIXED surface in effective stress σ̄ = k (u − u^p), and ∂G/∂σ = ξ ∂Ḡ/∂σ̄: the tension branch is perfect
//   plasticity in σ̄ (multiplier δλ̄ = ξ δλ) followed by the damage update. Backward Euler gives
//     σ̄_n(δλ̄) = (σ̄_n^tr − 2 k_n δλ̄ Ψ c) / (1 − 2 k_n δλ̄ Ψ²),   τ̄(δλ̄) = τ̄^tr / (1 + 2 k_s δλ̄),
//   and F̄(δλ̄) = 0 is one monotone scalar equation (safeguarded Newton inside a bracket). F = 0 then holds
//   exactly whatever D becomes. For σ̄_n^tr ≥ c/Ψ (an elastic opening of more than c/(Ψ k_n) ≈ 10 u_e in
//   one step) the root lies past the pole δλ̄ = 1/(2 k_n Ψ²) of σ̄_n(δλ̄); that case is solved in the
//   end normal stress σ̄_n instead (bisection), so such a step softens the bond as the flow rule says
//   rather than breaking it. (For σ̄_n > c/T the (c − σ̄_n T)² term is replaced by 0, keeping F̄
//   monotone; this is the inadmissible region beyond the tension cut-off.)
// * Compression (σ_n ≤ 0): σ_n is not damaged, so ξ does not factor out. For a given end-of-step ξ,
//     σ_n = (σ_n^tr − 2 k_n δλ Ψ c ξ) / (1 − 2 k_n δλ Ψ²),   τ = ξ τ̄^tr / (1 + 2 ξ k_s δλ),
//   F(δλ; ξ) = 0 is monotone in δλ (inner safeguarded Newton), and the damage consistency
//   h(ξ) = ξ − ξ_n exp(−Δκ(δλ(ξ), ξ)) = 0 has h(0) < 0 ≤ h(ξ_n): an outer Illinois iteration brackets it.
//   The returned state takes the feasible side, so F ≤ tol·c².
// * If the tension return ends in compression, the step is redone on the compression branch, solved then
//   in the end normal stress σ_n ≤ 0 (with an opening trial the multiplier form has a pole and spurious
//   roots at σ_n > cξ/T, a tension above the damaged strength).
// Ψ is floored at 1e-6 (with Ψ = 0 the potential has no normal component and a bond cannot yield in
// pure tension).
//
// Failure mode (history field mode_angle): every plastic step puts its end-of-step stress, a point on the
// yield surface, at the angle θ = atan2(τ/c, σ_n/t) of the strength-normalised stress plane (θ = 0: the
// tip of the tension cap; θ = π/2: shear at σ_n = 0; θ > π/2: shear under compression, the frictional
// branch), and mode_angle is the mean of θ over the bond's damage history, each step weighted by its
// increment of κ = −ln(1 − D) up to D_break. It says where on the surface the bond lost its strength,
// whatever the split of the plastic displacement: with the small dilatancy Ψ the flow ∂G/∂σ is mostly
// tangential as soon as τ ≠ 0, even when the bond is failing on its tensile strength.
#ifndef MUDCRACK_CONTACT_COHESIVE_FRICTIONAL_H_
#define MUDCRACK_CONTACT_COHESIVE_FRICTIONAL_H_

#include "mudcrack/contact_law.h"

namespace mudcrack {

class CohesiveFrictionalLaw final : public ContactLaw {
 public:
  const char* name() const override { return "cohesive-frictional"; }
  bool bonded() const override { return true; }
  ContactForce Compute(const ContactInput& in, ContactHistory& h) const override;

  // The yield function F(σ_n, τ, D) for the given strengths and friction (tests, diagnostics).
  static double Yield(double sigma_n, double tau, double damage, double c, double t, double tan_phi);

  // θ = atan2(|τ|/c, σ_n/t) ∈ [0, π] of a stress point, strengths c (shear), t (tension) [rad].
  static double YieldAngle(double sigma_n, double tau, double c, double t);
  // Folds a plastic step's θ into the damage-weighted mean *mean for a damage change d_old → d_new, the
  // weight being the step's share of κ = −ln(1 − D) with D capped at d_break (a step that reaches D = 1
  // with d_break ≥ 1 takes all the weight). No change when the damage did not grow.
  static void FoldModeAngle(double theta, double d_old, double d_new, double d_break, double* mean);

  // The trial on a double or on the lanes of a GCC vector of doubles: both branches (tension e_n > 0,
  // compression) evaluated and picked lane by lane, the same operations either way. Sets *may_yield
  // (F > tol·c²; a bool or a lane mask) and *sigma_n, the elastic σ_n. Always inlined, so that the
  // vector lanes stay in the caller's registers and instruction set.
  template <class T, class Mask>
  __attribute__((always_inline)) static void ElasticTrialOf(const T& kn, const T& ks, const T& strength, double tan_phi,
                                                            double tol_rel, const T& damage, const T& en, const T& es2,
                                                            T* sigma_n, Mask* may_yield) {
    const T zero{};
    const T& c = strength;
    const T cut = c - c * tan_phi;
    const T tol = tol_rel * c * c;
    const T sbn = kn * en;
    const T taub2 = ks * ks * es2;
    const T m_raw = c - sbn * tan_phi;
    const T mm = m_raw > zero ? m_raw : zero;
    const T xi = 1.0 - damage;
    const T ca = c * xi - sbn * tan_phi, cb = xi * cut;
    const Mask tension = en > zero;
    *sigma_n = tension ? xi * sbn : sbn;
    *may_yield = tension ? (taub2 - mm * mm + cut * cut > tol) : (xi * xi * taub2 - ca * ca + cb * cb > tol);
  }

  // The elastic trial of a step, shared by Compute and the batched kernel's scalar and 4-lane paths
  // (ElasticTrialOf). Inputs: k_n, k_s [Pa/m], strength c = t [Pa], tanφ, the relative tolerance, D,
  // the elastic normal displacement e_n = u_n − u_n^p [m] and |u_s − u_s^p|² [m²]. True (and σ_n) when
  // the trial is admissible: F ≤ tol·c² (in tension the test is on the effective surface F̄, see above).
  static bool ElasticTrial(double kn, double ks, double strength, double tan_phi, double tol_rel, double damage,
                           double en, double es2, double* sigma_n) {
    bool may_yield;
    ElasticTrialOf(kn, ks, strength, tan_phi, tol_rel, damage, en, es2, sigma_n, &may_yield);
    return !may_yield;
  }
  // The batched kernel (cohesive_frictional_lanes.cpp): elastic steps four bonds at a time in vector
  // lanes, the rest and the lanes that may yield bond by bond, the same to the bit as bond by bond.
  int64_t ComputeBonds(const BondBatch& batch, int32_t k0, int32_t k1) const override;

  static const ContactLaw* Instance();
};

}  // namespace mudcrack

#endif  // MUDCRACK_CONTACT_COHESIVE_FRICTIONAL_H_
