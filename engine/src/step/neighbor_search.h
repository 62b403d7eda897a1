// BuildNeighborList: the frictional-contact candidate list (cell lists with a Verlet skin).
//
// Candidates are the pairs i < j with |x_j − x_i| < r_i + r_j + skin that are not joined by an intact
// bond and are not two boundary particles. The list is sorted by (i, j); each pair's tangential spring
// is carried over from the previous list. A rebuild is needed when some particle has moved more than
// skin/2 since the last build, a radius grew by more than skin/4, a bond broke, or the sizes changed
// (IntegrateMotion raises the flag). Cost O(N): a uniform grid of cells of size 2 r_max + skin, so any
// radius ratio is handled (small particles only make cells more populated).
#ifndef MUDCRACK_STEP_NEIGHBOR_SEARCH_H_
#define MUDCRACK_STEP_NEIGHBOR_SEARCH_H_

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// The default Verlet skin: 0.1 × the mean soil radius [m].
double DefaultSkin(const Model& m, const State& s);

// True when the contact list must be rebuilt before the next force evaluation.
bool NeighborListStale(const Model& m, const State& s);

void BuildNeighborList(const Model& m, State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_NEIGHBOR_SEARCH_H_
