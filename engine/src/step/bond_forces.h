// ComputeBondForces: kinematics and the bond law for every intact bond, breakage events.
//
// Per bond (in parallel, each bond writes only its own arrays): normal n = (x_j − x_i)/|x_j − x_i|, gap
// g, opening u_n = g − gap0; the shear increment from the relative velocity of the contact points
// (rotations included) over the step, projected on the contact plane; the stored shear vectors are
// rotated into the current plane (projected, length kept). Then the model's bond law. A bond whose
// damage reaches D_break is marked broken, its force is zero from this step on, an event is appended
// to s.breaks (in bond order, so deterministically) with the mode ClassifyBreakMode gives for the bond's
// mode_angle (crack_analysis.h), and its pair joins the contact list. With the paper's law the elastic
// steps run four bonds at a time in vector lanes (AVX2 where the CPU has it), the same to the bit as bond
// by bond; a lane whose trial may yield takes the law's return mapping on its own.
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
