// Tests for engine/src/driver/drying_driver.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "demo_slice.h"
#include "driver/eta_estimate.h"
#include "driver/run_context.h"
#include "mudcrack/scene.h"
#include "mudcrack/simulation.h"
#include "scenes/scenes.h"
#include "step/crack_analysis.h"
#include "step/hydraulics.h"
#include "step/shrinkage.h"

namespace mudcrack {
namespace {

class Recorder : public Observer {
 public:
  void OnStart(const Model&, const State&) override { ++starts; }
  void OnSample(const Model&, const State&, const Sample& s) override { samples.push_back(s); }
  void OnBreak(const Model&, const State&, const BreakEvent& e) override { breaks.push_back(e); }
  void OnFinish(const Model&, const State&, const Status& st) override {
    ++finishes;
    status = st;
  }
  int starts = 0, finishes = 0;
  Status status;
  std::vector<Sample> samples;
  std::vector<BreakEvent> breaks;
};

class DryingDriverTest : public ::testing::Test {
 protected:
  Status Build(const CaseSpec& c) { return (c.scene == "column" ? BuildColumnScene : BuildDryingScene)(c, &m_, &s_); }
  Status Run(double until = std::numeric_limits<double>::infinity()) {
    ctx_.observers = {&rec_};
    ctx_.profile = &profile_;
    ctx_.until_time = until;
    return RunDrying(m_, s_, ctx_);
  }
  Model m_;
  State s_;
  RunContext ctx_;
  StageProfile profile_;
  Recorder rec_;
};

TEST_F(DryingDriverTest, WaterIsConservedOnADryingRunWithCracks) {
  ASSERT_TRUE(Build(DemoSliceCase(135.0)).ok());
  ASSERT_TRUE(Run().ok()) << rec_.status.ToString();
  ASSERT_GT(s_.counters.broken_soil_soil, 0);  // it did crack
  const double lost = s_.hydraulics.water_initial - TotalWater(s_);
  EXPECT_GT(s_.hydraulics.evaporated, 0.1 * s_.hydraulics.water_initial);
  EXPECT_LT(std::abs(lost - s_.hydraulics.evaporated) / s_.hydraulics.water_initial, 1e-10);
  for (int32_t i = 0; i < m_.n_soil; ++i) EXPECT_GE(s_.hydraulics.water[i], m_.hydraulics.theta_r * ContinuumVolume(m_, s_, i));
}

TEST_F(DryingDriverTest, DemoSliceDetachesFromTheMouldFirstThenSplitsIntoBlocks) {
  ASSERT_TRUE(Build(DemoSliceCase(135.0)).ok());
  ASSERT_TRUE(Run().ok());
  ASSERT_FALSE(s_.breaks.empty());
  EXPECT_EQ(s_.breaks.front().type, BondType::kSoilBoundary);
  const auto first_ss = std::find_if(s_.breaks.begin(), s_.breaks.end(),
                                     [](const BreakEvent& e) { return e.type == BondType::kSoilSoil; });
  ASSERT_NE(first_ss, s_.breaks.end());
  // blocks over the whole depth: the slice is ~4 discs deep, and the discs of its upper half (39 of 86)
  // form 7 separately bonded pieces before it dries, so the default macro-crack network (the upper
  // half, step/crack_analysis.h) has no piece of ≥ 20 discs here and counts 0 blocks
  CrackAnalysisOptions whole_depth;
  whole_depth.macro_depth_fraction = 1.0;
  CrackAnalyzer analyzer(whole_depth);
  EXPECT_GE(analyzer.CountBlocks(m_, s_), 2);
  std::printf("demo slice: first soil–boundary break at w = %.1f %%, first soil–soil at %.1f %%, %lld blocks at %.1f %%\n",
              100 * s_.breaks.front().w_mean, 100 * first_ss->w_mean, (long long)analyzer.CountBlocks(m_, s_),
              100 * rec_.samples.back().w_mean);
}

TEST_F(DryingDriverTest, BreaksAreStampedWithPhysicalTimeAndWaterContent) {
  ASSERT_TRUE(Build(DemoSliceCase(135.0)).ok());
  ASSERT_TRUE(Run().ok());
  ASSERT_EQ(rec_.breaks.size(), s_.breaks.size());
  double previous_time = 0.0;
  for (const BreakEvent& e : s_.breaks) {
    EXPECT_GE(e.time, previous_time);
    EXPECT_LE(e.time, s_.time);
    previous_time = e.time;
    EXPECT_GT(e.w, 0.5);
    EXPECT_LT(e.w, m_.soil.w0 + 1e-12);
    EXPECT_LT(e.w_mean, m_.soil.w0);
  }
}

TEST_F(DryingDriverTest, SamplesLandOnTheOutputTimesAndObserversHearStartAndFinishOnce) {
  CaseSpec c = ColumnPreset();
  c.stop.end_time_h = 2.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(rec_.starts, 1);
  EXPECT_EQ(rec_.finishes, 1);
  EXPECT_TRUE(rec_.status.ok());
  ASSERT_EQ(rec_.samples.size(), 9u);  // 0, 0.25, …, 2 h
  for (size_t k = 0; k < rec_.samples.size(); ++k) EXPECT_EQ(rec_.samples[k].time, k * 900.0);
  EXPECT_EQ(s_.time, 7200.0);
  EXPECT_DOUBLE_EQ(rec_.samples.back().progress, 1.0);
  // hydraulics only: no mechanical work at all
  EXPECT_EQ(s_.counters.mechanical_steps, 0);
  EXPECT_EQ(s_.counters.relaxations, 0);
  EXPECT_GT(profile_.calls[static_cast<int>(StageType::kUpdateHydraulics)], 0);
  EXPECT_EQ(profile_.calls[static_cast<int>(StageType::kComputeBondForces)], 0);
}

TEST_F(DryingDriverTest, NoRelaxationWhileNoRadiusChanges) {
  CaseSpec c = DemoSliceCase(135.0);
  c.evaporation.enabled = false;
  c.stop.end_time_h = 0.5;
  c.stop.end_w_pct = 0.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  EXPECT_GT(s_.counters.hydraulic_steps, 10);
  EXPECT_EQ(s_.counters.relaxations, 1);  // the initial settling only
  EXPECT_EQ(profile_.calls[static_cast<int>(StageType::kFindSurfaces)], 1);
}

TEST_F(DryingDriverTest, RelaxesOnlyWhenTheRadiusThresholdIsPassed) {
  CaseSpec c = DemoSliceCase(135.0);
  c.stop.end_w_pct = 150.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  // each relaxation followed a radius change above the threshold: ≈ max Δr/r / threshold of them
  const int64_t relax = s_.counters.relaxations - 1;
  EXPECT_GT(relax, 2);
  EXPECT_LT(relax, s_.counters.hydraulic_steps / 4);
  EXPECT_EQ(profile_.calls[static_cast<int>(StageType::kFindSurfaces)], relax + 1);
}

TEST_F(DryingDriverTest, ARampedUpdateTakesAtLeastTheRampsStepsAndEndsOnTheRadiiOfTheWater) {
  CaseSpec c = DemoSliceCase(145.0);
  c.coupling.radius_ramp_steps = 150;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok()) << rec_.status.ToString();
  const int64_t updates = s_.counters.relaxations - 1;  // the settling at t = 0 has no ramp
  ASSERT_GT(updates, 2);
  EXPECT_GE(s_.counters.mechanical_steps, updates * c.coupling.radius_ramp_steps);
  // after the run the radii are those ApplyShrinkage gives for the water, to the bit
  const std::vector<double> after = s_.particles.radius;
  ApplyShrinkage(m_, s_);
  for (int32_t i = 0; i < m_.n_soil; ++i) ASSERT_EQ(after[i], s_.particles.radius[i]) << i;
}

// Checks each break as it is reported, while the state still holds the last update's time and water.
class StampChecker : public Observer {
 public:
  void OnBreak(const Model& m, const State& s, const BreakEvent& e) override {
    const double t0 = s.shrink.time_at_update, t1 = s.time;
    double then = 0.0, vs = 0.0;
    for (int32_t i = 0; i < m.n_soil; ++i) {
      then += s.shrink.water_at_update[i];
      vs += m.solid_volume[i];
    }
    const double w0 = then / (m.soil.specific_gravity * vs), w1 = MeanWaterContent(m, s);
    EXPECT_GE(e.time, t0);
    EXPECT_LE(e.time, t1);
    ASSERT_GT(t1, t0);
    // the time and the mean w are the same fraction of the way from the last update to now
    EXPECT_NEAR((e.time - t0) / (t1 - t0), (w0 - e.w_mean) / (w0 - w1), 1e-9);
    if (e.time < t1) ++within;
    ++breaks;
  }
  int within = 0, breaks = 0;
};

TEST_F(DryingDriverTest, BreaksWithinARampAreStampedAtTheTimeAndWaterTheirRadiiStandFor) {
  for (const int64_t ramp : {int64_t{0}, int64_t{300}}) {
    CaseSpec c = DemoSliceCase(130.0);
    c.coupling.radius_threshold = 1.6e-2;
    c.coupling.radius_ramp_steps = ramp;
    Model m;
    State s;
    RunContext ctx;
    StampChecker check;
    ctx.observers = {&check};
    ASSERT_TRUE(BuildDryingScene(c, &m, &s).ok());
    ASSERT_TRUE(RunDrying(m, s, ctx).ok());
    ASSERT_GT(check.breaks, 5) << "ramp " << ramp;
    if (ramp == 0) {
      EXPECT_EQ(check.within, 0) << "without a ramp every break is stamped at its update";
    } else {
      EXPECT_GT(check.within, 0) << "with a ramp some breaks happen before its end";
    }
  }
}

// Soil–soil and soil–mould micro-cracks of the demo slice dried to w = 130 % with the given update
// threshold and ramp.
std::pair<int64_t, int64_t> SliceMicroCracks(double threshold, int64_t ramp_steps) {
  CaseSpec c = DemoSliceCase(130.0);
  c.coupling.radius_threshold = threshold;
  c.coupling.radius_ramp_steps = ramp_steps;
  Model m;
  State s;
  RunContext ctx;
  EXPECT_TRUE(BuildDryingScene(c, &m, &s).ok());
  EXPECT_TRUE(RunDrying(m, s, ctx).ok());
  return {s.counters.broken_soil_soil, s.counters.broken_soil_boundary};
}

TEST_F(DryingDriverTest, CoarseUpdatesWithARampCrackLikeFineUpdatesAndAtOnceFarMore) {
  // 16× coarser than the fine threshold: applied at once each increment is a step load whose dynamic
  // overshoot breaks soil–soil bonds that the fine, nearly quasi-static updates keep (measured 22
  // against 4, with 11 soil–mould against 34); moved over 300 DEM steps, 6 and 27
  const auto fine = SliceMicroCracks(1e-3, 0);
  const auto at_once = SliceMicroCracks(1.6e-2, 0);
  const auto ramped = SliceMicroCracks(1.6e-2, 300);
  ASSERT_GT(fine.first + fine.second, 10);
  const auto off = [&](std::pair<int64_t, int64_t> r) { return std::abs(r.first - fine.first); };
  EXPECT_GT(off(at_once), 10) << "at once: " << at_once.first << " soil-soil, fine: " << fine.first;
  EXPECT_LT(3 * off(ramped), off(at_once)) << "ramped: " << ramped.first << ", at once: " << at_once.first
                                           << ", fine: " << fine.first;
}

TEST_F(DryingDriverTest, RunUntilStopsAtAStepBoundaryAndContinuesAsIfNeverStopped) {
  CaseSpec c = DemoSliceCase(135.0);
  c.stop.end_w_pct = 145.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  const State straight = s_;

  rec_ = Recorder();
  ctx_ = RunContext();
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run(0.137 * 3600.0).ok());
  EXPECT_GE(s_.time, 0.137 * 3600.0);
  EXPECT_EQ(rec_.finishes, 0);
  ASSERT_TRUE(Run().ok());
  EXPECT_EQ(rec_.starts, 1);
  EXPECT_EQ(rec_.finishes, 1);
  EXPECT_EQ(s_.time, straight.time);
  EXPECT_EQ(s_.counters.mechanical_steps, straight.counters.mechanical_steps);
  ASSERT_EQ(s_.breaks.size(), straight.breaks.size());
  for (int32_t i = 0; i < m_.n_particles; ++i) ASSERT_EQ(s_.particles.x[i], straight.particles.x[i]) << i;
  for (int32_t i = 0; i < m_.n_soil; ++i) ASSERT_EQ(s_.hydraulics.water[i], straight.hydraulics.water[i]) << i;
}

TEST_F(DryingDriverTest, StopsAtTheEndWaterContentAndWhenCancelled) {
  CaseSpec c = ColumnPreset();
  c.stop.end_time_h = 100.0;
  c.stop.end_w_pct = 150.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  EXPECT_LE(MeanWaterContent(m_, s_), 1.5);
  EXPECT_GT(MeanWaterContent(m_, s_), 1.49);

  std::atomic<bool> cancel{true};
  rec_ = Recorder();
  ctx_ = RunContext();
  ctx_.cancel = &cancel;
  ASSERT_TRUE(Build(c).ok());
  EXPECT_EQ(Run().code(), Status::Code::kCancelled);
  EXPECT_EQ(rec_.finishes, 1);
  EXPECT_EQ(rec_.status.code(), Status::Code::kCancelled);
}

TEST_F(DryingDriverTest, TheEtaOfARunThatStopsOnAWaterContentFollowsItsOwnDryingRateToTheEnd) {
  // the column in a room that dries ever more slowly (0.4 mm/h to 5 h, 0.04 mm/h from 15 h), to w = 60 %
  CaseSpec c = ColumnPreset();
  c.evaporation.rate_mm_per_h = {{0.0, 5.0, 15.0}, {0.4, 0.4, 0.04}};
  c.stop.end_time_h = 400.0;  // a bound only
  c.stop.end_w_pct = 60.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok()) << rec_.status.ToString();
  ASSERT_EQ(StopCriterionReached(m_, s_), "end_w_pct");
  const std::vector<Sample>& x = rec_.samples;
  ASSERT_GT(x.size(), 100u);
  EXPECT_EQ(x.back().eta_seconds, 0.0);  // it ended there
  // Each sample's ETA is the estimator's on the run's own (time, mean w of the stop criterion, wall) ...
  double solids = 0.0;
  for (int32_t i = 0; i < m_.n_soil; ++i) solids += m_.solid_volume[i];
  auto w_of = [&](const Sample& k) { return (s_.hydraulics.water_initial - k.evaporated) / (m_.soil.specific_gravity * solids); };
  EtaEstimator replay(m_);
  for (const Sample& k : x) EXPECT_EQ(replay.Update(k.time, w_of(k), k.wall_seconds), k.eta_seconds) << k.time;
  // ... and, with the run's own work (its hydraulic steps, every one alike) as the clock, the ETA is
  // within 25 % of the work the run still did, from a tenth of the run to its end; the previous estimate
  // (the work so far × (1 − w's fraction) / w's fraction) was under half of it through the first half
  EtaEstimator by_steps(m_);
  const double total = static_cast<double>(x.back().hydraulic_steps);
  int checked = 0, far_too_low = 0;
  for (const Sample& k : x) {
    const double done = static_cast<double>(k.hydraulic_steps);
    const double eta = by_steps.Update(k.time, w_of(k), done);
    if (done < 0.1 * total || done > 0.95 * total) continue;
    ++checked;
    EXPECT_GT(eta, 0.75 * (total - done)) << "at t = " << k.time / 3600.0 << " h";
    EXPECT_LT(eta, 1.25 * (total - done)) << "at t = " << k.time / 3600.0 << " h";
    if (done < 0.5 * total && done * (1.0 - k.progress) / k.progress < 0.5 * (total - done)) ++far_too_low;
  }
  EXPECT_GT(checked, 50);
  EXPECT_GT(far_too_low, 0);
}

}  // namespace
}  // namespace mudcrack
