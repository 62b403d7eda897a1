// RecordCrackHistory: block rises and the first macro-crack, recorded into State::crack_history
// (definitions in crack_history.h and crack_analysis.h).
#include "step/crack_history.h"

namespace mudcrack {

void RecordCrackHistory(const Model& m, State& s, CrackAnalyzer* analyzer) {
  CrackHistory& h = s.crack_history;
  if (!h.started) {
    h = CrackHistory();
    h.started = true;
    h.initial_blocks = analyzer->CountBlocksAfterBreaks(m, s.breaks, 0);
    h.max_blocks = h.initial_blocks;
    h.network_particles = analyzer->NetworkSize(m);
    h.min_block_particles = analyzer->MinBlockSize(m);
  }
  const int64_t now = analyzer->CountBlocks(m, s);
  while (now > h.max_blocks) {
    const int64_t target = h.max_blocks + 1;
    BlockRise rise;
    rise.blocks = target;
    rise.time = s.time;
    rise.w_mean = MeanWaterContent(m, s);
    const size_t k = analyzer->FirstBreakRaisingBlocks(m, s.breaks, static_cast<size_t>(h.search_from),
                                                       s.breaks.size(), target - 1);
    if (k > 0 && k <= s.breaks.size() && analyzer->CountBlocksAfterBreaks(m, s.breaks, k) >= target) {
      const BreakEvent& e = s.breaks[k - 1];
      rise.break_index = static_cast<int64_t>(k - 1);
      rise.bond = e.bond;
      rise.time = e.time;
      rise.w_mean = e.w_mean;
      rise.position = e.position;
      h.search_from = static_cast<int64_t>(k - 1);
    }
    h.rises.push_back(rise);
    h.max_blocks = target;
  }
}

}  // namespace mudcrack
