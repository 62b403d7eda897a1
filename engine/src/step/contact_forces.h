// ComputeContactForces: kinematics and the frictional law for every candidate contact pair.
//
// Same kinematics as the bonds (gap, normal, shear increment from the contact points' relative
// velocity, tangential spring rotated into the current plane); the law is the model's friction law.
// Pairs that do not touch get zero force (their spring resets). Each contact writes only its own
// entries, in parallel.
#ifndef MUDCRACK_STEP_CONTACT_FORCES_H_
#define MUDCRACK_STEP_CONTACT_FORCES_H_

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

void ComputeContactForces(const Model& m, State& s);

// Elastic energy in the touching contacts' springs at the last force evaluation [J].
double ContactElasticEnergy(const Model& m, const State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_CONTACT_FORCES_H_
