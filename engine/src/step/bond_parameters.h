// The water- and radius-dependent pair parameters: contact areas, the bonds' cached stiffness,
// strength and softening (UpdateBondParameters, declared in mechanics.h), and the frictional contacts'
// stiffness, area and friction.
#ifndef MUDCRACK_STEP_BOND_PARAMETERS_H_
#define MUDCRACK_STEP_BOND_PARAMETERS_H_

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// Contact area A_c of a pair with current radii: π r_min² (3D) or 2 r_min × 1 m (2D) [m²].
double ContactArea(const Model& m, double ri, double rj);

// Refreshes each contact's k_n, A_c and μ from current radii and water content.
void UpdateContactParameters(const Model& m, State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_BOND_PARAMETERS_H_
