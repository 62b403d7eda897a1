// Tests for engine/src/scenes/drying.cpp: the `demo` preset as shipped (slow: ~10–30 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>

#include "mudcrack/scene.h"
#include "mudcrack/simulation.h"
#include "free_shrink_run.h"
#include "step/crack_analysis.h"

namespace mudcrack {
namespace {

class BlockWatcher : public Observer {
 public:
  void OnSample(const Model&, const State& s, const Sample& x) override {
    if (x.blocks >= 2 && first_split_w < 0) {
      first_split_w = x.w_mean;
      first_split_wall = x.wall_seconds;
    }
    last = x;
  }
  double first_split_w = -1.0, first_split_wall = -1.0;
  Sample last;
};

class DryingSlowTest : public ::testing::Test {};

TEST_F(DryingSlowTest, DemoDetachesFromTheMouldThenCracksIntoBlocksWithinAMinute) {
  CaseSpec c;
  ASSERT_TRUE(GetPreset("demo", &c).ok());
  std::unique_ptr<Simulation> sim;
  ASSERT_TRUE(Simulation::Create(c, &sim).ok());
  BlockWatcher watch;
  sim->AddObserver(&watch);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  ASSERT_TRUE(sim->Run().ok());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const State& s = sim->state();
  ASSERT_FALSE(s.breaks.empty());
  EXPECT_EQ(s.breaks.front().type, BondType::kSoilBoundary);
  const auto first_ss = std::find_if(s.breaks.begin(), s.breaks.end(),
                                     [](const BreakEvent& e) { return e.type == BondType::kSoilSoil; });
  ASSERT_NE(first_ss, s.breaks.end());
  EXPECT_GE(watch.last.blocks, 2);
  std::printf("demo: %d soil particles; first soil–boundary break at w = %.1f %%, first soil–soil at %.1f %%, "
              "2 blocks at %.1f %% (%.1f s), %lld blocks at the end (w = %.1f %%), wall %.1f s, CPU %.1f s, %lld DEM steps\n",
              sim->model().n_soil, 100 * s.breaks.front().w_mean, 100 * first_ss->w_mean, 100 * watch.first_split_w,
              watch.first_split_wall, (long long)watch.last.blocks, 100 * watch.last.w_mean, wall, cpu,
              (long long)s.counters.mechanical_steps);
  // the preset runs on one thread: its CPU time is its wall time on an idle machine (a shared one
  // stretches the wall clock, not the work)
  EXPECT_LT(cpu, 60.0);
}

TEST_F(DryingSlowTest, FreeShrinkStrainFollowsAlphaTimesWaterLostAndDegradesWithCoarserMechanicalUpdates) {
  const FreeShrinkResult fine = RunFreeShrink(135.0, 1e-3);
  PrintFreeShrink(fine);
  EXPECT_NEAR(fine.bulk / fine.expected, 1.0, 0.02);
  EXPECT_NEAR(fine.whole / fine.expected, 1.0, 0.05);
  EXPECT_LE(fine.broken_ss, fine.ss_bonds / 100);
  // 4× larger radius increments: a quarter of the relaxations, but the rough base holds back more
  const FreeShrinkResult coarse = RunFreeShrink(135.0, 4e-3);
  PrintFreeShrink(coarse);
  EXPECT_LT(coarse.relaxations, fine.relaxations);
  EXPECT_GT(std::abs(coarse.bulk / coarse.expected - 1.0), std::abs(fine.bulk / fine.expected - 1.0));
}

}  // namespace
}  // namespace mudcrack
