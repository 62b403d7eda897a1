// BuildNeighborList: the frictional-contact candidate list (cell lists with a Verlet skin).
//
// Candidates are the pairs i < j with |x_j − x_i| < r_i + r_j + skin that are not joined by an intact
// bond and are not two boundary particles. The list is sorted by (i, j); each pair's tangential spring
// is carried over from the previous list. A rebuild is needed when some particle has moved more than
// skin/2 since the last build, a radius grew by more than skin/4, or the sizes changed (IntegrateMotion
// raises the flag); a broken bond's pair is merged into the list directly (AddBrokenBondContacts). Cost O(N): a uniform grid of cells of size 2 r_max + skin, so any
// radius ratio is handled (small particles only make cells more populated).
#ifndef MUDCRACK_STEP_NEIGHBOR_SEARCH_H_
#define MUDCRACK_STEP_NEIGHBOR_SEARCH_H_

#include <cstdint>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// The default Verlet skin: 0.1 × the mean soil radius [m].
double DefaultSkin(const Model& m, const State& s);

// True when the contact list must be rebuilt before the next force evaluation.
bool NeighborListStale(const Model& m, const State& s);

void BuildNeighborList(const Model& m, State& s);

// Called after each integration step with the largest distance any particle moved in it: accumulates
// a travel bound and, when it exceeds skin/2 (or every 64 steps, for radius growth), measures the real
// displacement and growth since the last build, raising s.mech.rebuild_contacts when needed.
void UpdateRebuildFlag(const Model& m, State& s, double step_max_move);

// Adds the pairs of the given (just broken) bonds to the contact list, merged in (i, j) order with zero
// tangential springs, and refreshes the adjacency: a broken pair becomes a frictional contact at once,
// without a full rebuild. O(n_contacts + n_particles).
void AddBrokenBondContacts(const Model& m, State& s, const std::vector<int32_t>& bonds);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_NEIGHBOR_SEARCH_H_
