// AnalyzeCracks: crack statistics of the current state (physics.md §8) that fill a time-series Sample.
#ifndef MUDCRACK_STEP_CRACK_ANALYSIS_H_
#define MUDCRACK_STEP_CRACK_ANALYSIS_H_

#include "mudcrack/model.h"
#include "mudcrack/observer.h"
#include "mudcrack/state.h"

namespace mudcrack {

// Fills the crack and water fields of *sample (w_mean, w_top, w_bottom, micro-crack counts, blocks,
// crack_intensity, tension_fraction, mean forces, curling, evaporated, shortfall). Leaves time,
// steps, wall time, progress and ETA to the caller.
void AnalyzeCracks(const Model& m, const State& s, Sample* sample);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_CRACK_ANALYSIS_H_
