// Tests for engine/src/simulation.cpp.
#include "mudcrack/simulation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "driver/demo_slice.h"
#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

class SimulationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mudcrack_simulation_test_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  static void ExpectSameState(const State& a, const State& b) {
    ASSERT_EQ(a.time, b.time);
    ASSERT_EQ(a.counters.hydraulic_steps, b.counters.hydraulic_steps);
    ASSERT_EQ(a.counters.mechanical_steps, b.counters.mechanical_steps);
    ASSERT_EQ(a.breaks.size(), b.breaks.size());
    ASSERT_EQ(a.particles.x.size(), b.particles.x.size());
    for (size_t i = 0; i < a.particles.x.size(); ++i) {
      ASSERT_EQ(a.particles.x[i], b.particles.x[i]) << i;
      ASSERT_EQ(a.particles.v[i], b.particles.v[i]) << i;
      ASSERT_EQ(a.particles.radius[i], b.particles.radius[i]) << i;
    }
    for (size_t i = 0; i < a.hydraulics.water.size(); ++i) ASSERT_EQ(a.hydraulics.water[i], b.hydraulics.water[i]) << i;
    for (size_t k = 0; k < a.bonds.damage.size(); ++k) ASSERT_EQ(a.bonds.damage[k], b.bonds.damage[k]) << k;
    ASSERT_EQ(a.hydraulics.evaporated, b.hydraulics.evaporated);
  }
  std::filesystem::path dir_;
};

TEST_F(SimulationTest, InvalidCaseIsRefusedWithEveryProblemNamed) {
  CaseSpec c = DemoSliceCase(140.0);
  c.hydraulics.n = 0.5;
  c.soil.w0_pct = -1.0;
  std::unique_ptr<Simulation> sim;
  const Status st = Simulation::Create(c, &sim);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("hydraulics.n"), std::string::npos);
  EXPECT_NE(st.message().find("soil.w0_pct"), std::string::npos);
  EXPECT_EQ(sim, nullptr);
}

TEST_F(SimulationTest, ColumnPresetRunsHydraulicsOnlyToItsEndTime) {
  CaseSpec c;
  ASSERT_TRUE(GetPreset("column", &c).ok());
  c.stop.end_time_h = 1.0;
  std::unique_ptr<Simulation> sim;
  ASSERT_TRUE(Simulation::Create(c, &sim).ok());
  ASSERT_TRUE(sim->Run().ok());
  EXPECT_EQ(sim->state().time, 3600.0);
  EXPECT_EQ(sim->state().counters.mechanical_steps, 0);
  EXPECT_GT(sim->profile().seconds[static_cast<int>(StageType::kUpdateHydraulics)], 0.0);
  EXPECT_FALSE(sim->model().run_mechanics);
}

TEST_F(SimulationTest, CheckpointResumeEndsBitIdenticalToAStraightRun) {
  const CaseSpec c = DemoSliceCase(140.0);
  std::unique_ptr<Simulation> straight;
  ASSERT_TRUE(Simulation::Create(c, &straight).ok());
  ASSERT_TRUE(straight->Run().ok());
  ASSERT_GT(straight->state().counters.broken_soil_soil, 0);

  const std::string path = (dir_ / "run.ckpt.h5").string();
  std::unique_ptr<Simulation> first;
  ASSERT_TRUE(Simulation::Create(c, &first).ok());
  ASSERT_TRUE(first->RunUntil(0.1 * 3600.0).ok());
  ASSERT_LT(first->state().time, straight->state().time);
  ASSERT_TRUE(first->SaveCheckpoint(path).ok());
  first.reset();
  std::unique_ptr<Simulation> resumed;
  ASSERT_TRUE(Simulation::Resume(c, path, &resumed).ok());
  ASSERT_TRUE(resumed->Run().ok());
  ExpectSameState(straight->state(), resumed->state());
}

// The threads this process has now (/proc/self/task): OpenMP keeps a team's threads once it made them,
// so a count that grew across a run says the run had a team of more than one thread.
int ThreadsOfThisProcess() {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) n += e.is_directory() ? 1 : 0;
  return n;
}

TEST_F(SimulationTest, ResultsAreBitIdenticalForOneAndTwoThreads) {
  // the demo as a slice 480 mm long and 20 mm deep: about 4800 particles and 9000 bonds, above every
  // parallel loop's threshold (1024 mechanics items, 4096 particles for hydraulics), so two threads really
  // split the work; 0.03 h is past the first micro-cracks
  CaseSpec c;
  ASSERT_TRUE(GetPreset("demo", &c).ok());
  c.geometry.dimension = 2;
  c.geometry.length_mm = 480.0;
  c.geometry.height_mm = 20.0;
  c.stop.end_w_pct = 0.0;
  c.stop.end_time_h = 0.03;
  c.output.png = false;
  std::unique_ptr<Simulation> one, two;
  c.threads = 1;
  ASSERT_TRUE(Simulation::Create(c, &one).ok());
  ASSERT_GT(one->model().n_particles, 4096);
  ASSERT_TRUE(one->Run().ok());
  ASSERT_GT(one->state().counters.broken_soil_soil, 0);
  const int threads_before = ThreadsOfThisProcess();
  c.threads = 2;
  ASSERT_TRUE(Simulation::Create(c, &two).ok());
  ASSERT_TRUE(two->Run().ok());
  EXPECT_GT(ThreadsOfThisProcess(), threads_before) << "the two-thread run never made a second thread";
  ExpectSameState(one->state(), two->state());
}

TEST_F(SimulationTest, CancelBeforeRunStopsAtTheFirstStepBoundary) {
  std::unique_ptr<Simulation> sim;
  ASSERT_TRUE(Simulation::Create(DemoSliceCase(140.0), &sim).ok());
  sim->Cancel();
  EXPECT_EQ(sim->Run().code(), Status::Code::kCancelled);
  EXPECT_EQ(sim->state().counters.hydraulic_steps, 0);
}

TEST_F(SimulationTest, ResumeRefusesACheckpointOfAnotherModel) {
  std::unique_ptr<Simulation> sim;
  ASSERT_TRUE(Simulation::Create(DemoSliceCase(140.0), &sim).ok());
  const std::string path = (dir_ / "other.ckpt.h5").string();
  ASSERT_TRUE(sim->SaveCheckpoint(path).ok());
  CaseSpec other;
  ASSERT_TRUE(GetPreset("column", &other).ok());
  std::unique_ptr<Simulation> resumed;
  EXPECT_FALSE(Simulation::Resume(other, path, &resumed).ok());
}

}  // namespace
}  // namespace mudcrack
