// EnsureMechanicsWork: the bond adjacency of MechanicsWork (CSR of bond ends per particle) and what is
// derived from it, rebuilt when invalid or mis-sized.
#ifndef MUDCRACK_STEP_ADJACENCY_H_
#define MUDCRACK_STEP_ADJACENCY_H_

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// (Re)builds MechanicsWork's bond adjacency, the bonds' stiffness per particle and the inertial masses
// when MechanicsWork is invalid or mis-sized; forces a neighbour-list rebuild then.
void EnsureMechanicsWork(const Model& m, State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_ADJACENCY_H_
