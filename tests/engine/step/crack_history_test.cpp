// Tests for engine/src/step/crack_history.cpp.
#include "step/crack_history.h"

#include <gtest/gtest.h>

#include <vector>

#include "../io/lattice_sample.h"

namespace mudcrack {
namespace {

using testing::BondsCrossingX;
using testing::BreakBond;
using testing::MakeLattice;

class CrackHistoryTest : public ::testing::Test {
 protected:
  static constexpr double kH = 1e-3;  // lattice spacing [m]
  void SetUp() override { MakeLattice(40, 6, 4, kH, 0.75 * kH, &m_, &s_); }
  // Breaks every soil–soil bond crossing x = x_cut, at time t.
  void Cut(double x_cut, double t) {
    for (int32_t b : BondsCrossingX(m_, x_cut)) BreakBond(m_, &s_, b, t, BreakMode::kTensile);
  }
  Model m_;
  State s_;
  CrackAnalyzer analyzer_;
};

TEST_F(CrackHistoryTest, FirstCallCountsTheInitialNetworkAndRecordsNoRise) {
  RecordCrackHistory(m_, s_, &analyzer_);
  const CrackHistory& h = s_.crack_history;
  EXPECT_TRUE(h.started);
  EXPECT_EQ(h.initial_blocks, 1);
  EXPECT_EQ(h.max_blocks, 1);
  EXPECT_EQ(h.network_particles, 40 * 6 * 2) << "the upper two of four layers";
  EXPECT_EQ(h.min_block_particles, 20);
  EXPECT_TRUE(h.rises.empty());
  EXPECT_EQ(h.FirstMacroCrack(), nullptr);
}

TEST_F(CrackHistoryTest, FirstMacroCrackIsTheBreakThatCompletedTheCutAndIsRecordedOnce) {
  RecordCrackHistory(m_, s_, &analyzer_);
  // a break that disconnects nothing, then the cut at x = 20 h, sampled once it is complete
  BreakBond(m_, &s_, 0, 10.0, BreakMode::kShear);
  Cut(20 * kH, 50.0);
  s_.time = 60.0;
  RecordCrackHistory(m_, s_, &analyzer_);
  const CrackHistory& h = s_.crack_history;
  ASSERT_EQ(h.rises.size(), 1u);
  const BlockRise* first = h.FirstMacroCrack();
  ASSERT_NE(first, nullptr);
  const BreakEvent& completing = s_.breaks.back();
  EXPECT_EQ(first->blocks, 2);
  EXPECT_EQ(first->break_index, static_cast<int64_t>(s_.breaks.size()) - 1);
  EXPECT_EQ(first->bond, completing.bond);
  EXPECT_EQ(first->time, 50.0) << "the break's time, not the sample's";
  EXPECT_EQ(first->w_mean, completing.w_mean);
  EXPECT_EQ(first->position, completing.position);
  EXPECT_EQ(h.max_blocks, 2);
  // later samples with no new split leave the history as it is
  const BlockRise before = *first;
  s_.time = 70.0;
  RecordCrackHistory(m_, s_, &analyzer_);
  RecordCrackHistory(m_, s_, &analyzer_);
  ASSERT_EQ(h.rises.size(), 1u);
  EXPECT_EQ(h.rises[0].break_index, before.break_index);
  EXPECT_EQ(h.rises[0].time, before.time);
}

TEST_F(CrackHistoryTest, EachFurtherSplitIsARiseOfItsOwnPinnedToItsBreak) {
  RecordCrackHistory(m_, s_, &analyzer_);
  Cut(10 * kH, 100.0);
  RecordCrackHistory(m_, s_, &analyzer_);
  const size_t first_done = s_.breaks.size();
  Cut(30 * kH, 200.0);
  const size_t second_done = s_.breaks.size();
  RecordCrackHistory(m_, s_, &analyzer_);
  const CrackHistory& h = s_.crack_history;
  ASSERT_EQ(h.rises.size(), 2u);
  EXPECT_EQ(h.rises[0].blocks, 2);
  EXPECT_EQ(h.rises[0].break_index, static_cast<int64_t>(first_done) - 1);
  EXPECT_EQ(h.rises[1].blocks, 3);
  EXPECT_EQ(h.rises[1].break_index, static_cast<int64_t>(second_done) - 1);
  EXPECT_EQ(h.rises[1].time, 200.0);
  EXPECT_EQ(h.max_blocks, 3);
}

TEST_F(CrackHistoryTest, TwoSplitsBetweenSamplesAreTwoRisesInTheirOrder) {
  RecordCrackHistory(m_, s_, &analyzer_);
  Cut(10 * kH, 100.0);
  const size_t first_done = s_.breaks.size();
  Cut(30 * kH, 200.0);
  RecordCrackHistory(m_, s_, &analyzer_);
  const CrackHistory& h = s_.crack_history;
  ASSERT_EQ(h.rises.size(), 2u);
  EXPECT_EQ(h.rises[0].break_index, static_cast<int64_t>(first_done) - 1);
  EXPECT_EQ(h.rises[0].time, 100.0);
  EXPECT_EQ(h.rises[1].break_index, static_cast<int64_t>(s_.breaks.size()) - 1);
}

TEST_F(CrackHistoryTest, SplitTheBreakListDoesNotExplainIsRecordedUnpinnedAtTheStatesTime) {
  RecordCrackHistory(m_, s_, &analyzer_);
  // the bond flags are cut through, but no break event was appended
  for (int32_t b : BondsCrossingX(m_, 20 * kH)) s_.bonds.broken[b] = 1;
  s_.time = 300.0;
  RecordCrackHistory(m_, s_, &analyzer_);
  const CrackHistory& h = s_.crack_history;
  ASSERT_EQ(h.rises.size(), 1u);
  EXPECT_EQ(h.rises[0].break_index, -1);
  EXPECT_EQ(h.rises[0].bond, -1);
  EXPECT_EQ(h.rises[0].time, 300.0);
  EXPECT_EQ(h.rises[0].w_mean, MeanWaterContent(m_, s_));
}

TEST_F(CrackHistoryTest, ResumedStateKeepsItsHistoryAndAFreshAnalyzerAddsOnlyNewRises) {
  RecordCrackHistory(m_, s_, &analyzer_);
  Cut(10 * kH, 100.0);
  RecordCrackHistory(m_, s_, &analyzer_);
  State resumed = s_;  // as restored from a checkpoint, followed by a new run's analyser
  CrackAnalyzer fresh;
  RecordCrackHistory(m_, resumed, &fresh);
  ASSERT_EQ(resumed.crack_history.rises.size(), 1u);
  Cut(30 * kH, 200.0);
  resumed.breaks = s_.breaks;
  resumed.bonds.broken = s_.bonds.broken;
  RecordCrackHistory(m_, resumed, &fresh);
  ASSERT_EQ(resumed.crack_history.rises.size(), 2u);
  EXPECT_EQ(resumed.crack_history.rises[0].break_index, s_.crack_history.rises[0].break_index);
  EXPECT_EQ(resumed.crack_history.rises[1].time, 200.0);
}

}  // namespace
}  // namespace mudcrack
