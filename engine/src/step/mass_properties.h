// Masses and moments of inertia: the physical ones (UpdateMassProperties, declared in mechanics.h) and
// the inertial ones a relaxation method's mass scaling gives (RefreshInertialMasses).
#ifndef MUDCRACK_STEP_MASS_PROPERTIES_H_
#define MUDCRACK_STEP_MASS_PROPERTIES_H_

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// Inertial masses and moments from physical ones, by MotionParams::mass_scaling: kNone keeps none (the
// physical ones serve); kRaiseToMedian ("density-scaling") raises each soil particle's mass (never
// lowers it) so that its own critical step √(m/k) reaches the median over soil particles: all then
// relax at the same rate; kMatchMedian ("fire-scaled") gives every soil particle with stiffness
// m_i = k_i t² (raised or lowered; t² the median m/k), the Jacobi preconditioner of the quasi-static
// problem. Gravity always uses the physical mass.
void RefreshInertialMasses(const Model& m, State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_MASS_PROPERTIES_H_
