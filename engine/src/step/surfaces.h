// FindSurfaces and ComputeEvaporationDemand: the evaporation boundary (docs/model.md §7, the paper's
// Eqs. 43–44), found from the geometry as it evolves.
//
// Top surface: a soil particle is on the top surface when a ray straight up (+z) from its centre meets
// no other soil particle, i.e. no soil particle j with z_j > z_i has its centre within r_j + ρ_i of the
// ray horizontally. The ray is thick, ρ_i = r_i / 2: a line of zero width threads through the pores of a
// random packing and would expose buried particles. Candidates come from a 2D column grid (x–y; x only in 2D scenes) of cell ≈ the
// smallest current soil radius, so the search is O(N).
// Crack surface: a soil particle not on the top surface with at least one broken bond (soil–soil, or
// soil–boundary: detachment from the mould counts) that has opened by more than the crack-opening gap
// (Model::evaporation.crack_open_gap; see BondInContact in step/hydraulics.h).
//
// Fluxes: with A_i = π r_i² (3D; 2 r_i × 1 m in 2D), A_ss = Σ_top A_i, A_cs = Σ_crack A_i and the
// prescribed rate E(t) per unit initial area A_ss0,
//   E_ss = E A_ss0 / (A_ss + f A_cs),  E_cs = f E_ss,  Qevap_i = q_i A_i   (f = crack_flux_factor)
// so the total demand is E(t) A_ss0 whatever the cracks do. E is averaged over the step exactly
// (∫E dt / Δt from the piecewise-linear table), so the prescribed volume does not depend on the steps.
#ifndef MUDCRACK_STEP_SURFACES_H_
#define MUDCRACK_STEP_SURFACES_H_

#include <cstdint>

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// Evaporating cross-section A_i of soil particle i [m²] (π r², or 2 r × 1 m in 2D).
double EvaporativeArea(const Model& m, const State& s, int32_t i);

// Classifies every soil particle into s.hydraulics.surface: 0 interior, 1 top surface, 2 crack surface.
void FindSurfaces(const Model& m, State& s);

// Fills s.hydraulics.demand (prescribed Qevap_i, m³/s) for the step [t0, t0 + dt] from the current
// surfaces and radii. With no exposed surface at all, the whole prescribed volume goes to the shortfall.
void ComputeEvaporationDemand(const Model& m, State& s, double t0, double dt);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_SURFACES_H_
