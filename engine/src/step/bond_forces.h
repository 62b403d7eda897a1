// ComputeBondForces: kinematics and the bond law for every intact bond, breakage events.
//
// Per chunk of bonds (in parallel, each bond writes only its own arrays): the model's bond law's batched
// kernel, ContactLaw::ComputeBonds, does the kinematics (step/bond_batch.h) and the law's update; the
// default goes bond by bond through Compute, the paper's law runs its elastic steps four bonds at a
// time in vector lanes (contact/cohesive_frictional_lanes.cpp). A bond whose damage reaches D_break is
// marked broken, its force is zero from this step on, an event is appended to s.breaks (in bond order,
// so deterministically) with the mode ClassifyBreakMode gives for the bond's mode_angle
// (crack_analysis.h), and its pair joins the contact list. The stage never names a law.
#ifndef MUDCRACK_STEP_BOND_FORCES_H_
#define MUDCRACK_STEP_BOND_FORCES_H_

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

void ComputeBondForces(const Model& m, State& s);

// Elastic energy stored in the intact bonds at the last force evaluation [J]:
// Σ ½ A (σ_n²/k_n,eff + τ²/k_s,eff), k_n,eff = ξ k_n in tension, k_n in compression, k_s,eff = ξ k_s.
double BondElasticEnergy(const Model& m, const State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_BOND_FORCES_H_
