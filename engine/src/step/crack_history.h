// RecordCrackHistory: the run's macro-crack history (State::crack_history) — every rise of the block
// count above its running maximum, each pinned to the bond break that completed it; the first rise is
// the first macro-crack.
//
// The drivers call it with the run's one CrackAnalyzer at the start of a run (OnStart), at every sample
// (before OnSample) and at the end (before OnFinish), so observers, the writer and the server read the
// same history from the State, and a checkpoint carries it into a resumed run.
//
// A rise is found by bisection over the breaks appended since the last rise
// (CrackAnalyzer::FirstBreakRaisingBlocks): the break k − 1 whose removal first makes the block network
// hold more blocks than the maximum so far; the rise takes that break's time, sample mean w and
// position. When the break list and the bond flags disagree (no break count reaches the target) the rise
// is not pinned: break_index −1, the state's time and mean w. O(n_bonds · log n_new_breaks) per rise and
// one O(n_bonds) block count per call (cached by the analyzer while no soil–soil bond broke).
#ifndef MUDCRACK_STEP_CRACK_HISTORY_H_
#define MUDCRACK_STEP_CRACK_HISTORY_H_

#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "step/crack_analysis.h"

namespace mudcrack {

// Starts s.crack_history on its first call (the initial network's blocks, with no bond broken) and
// appends every rise of the block count of s since the last call.
void RecordCrackHistory(const Model& m, State& s, CrackAnalyzer* analyzer);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_CRACK_HISTORY_H_
