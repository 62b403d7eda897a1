// Tests for engine/src/io/run_summary.cpp: the performance section of summary.json (the DEM stage's
// particle-steps/s, the bytes per particle the model and state hold, the threads' utilisation).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "io/memory_footprint.h"
#include "lattice_sample.h"
#include "mudcrack/outputs.h"
#include "step/crack_analysis.h"
#include "step/crack_history.h"
#include "util/cpu_time.h"

namespace mudcrack {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

class RunSummaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mudcrack_run_summary_test_" + std::to_string(::getpid()));
    testing::MakeLattice(20, 4, 3, 1e-3, 0.75e-3, &m_, &s_);
    m_.soil.shrinkage_limit = 0.13;
    m_.soil.water_density = 1000.0;
    m_.source.scene = "drying";
    m_.source.hydraulics.alpha_unit = "1/m";
    m_.threads = 1;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A run as the driver reports it, with `cpu_s` of CPU work between its start and its end; the summary.
  Json Run(double cpu_s) {
    RunOutputOptions o;
    o.from_case = false;
    o.hdf5 = false;
    o.png = false;
    std::unique_ptr<RunWriter> w;
    EXPECT_TRUE(RunWriter::Create(dir_.string(), &profile_, &w, o).ok());
    CrackAnalyzer analyzer;
    RecordCrackHistory(m_, s_, &analyzer);
    w->OnStart(m_, s_);
    const double c0 = ProcessCpuSeconds();
    volatile double sink = 0.0;
    while (ProcessCpuSeconds() - c0 < cpu_s) sink = sink + 1.0;
    Sample sample;
    analyzer.Analyze(m_, s_, &sample);
    w->OnSample(m_, s_, sample);
    RecordCrackHistory(m_, s_, &analyzer);
    w->OnFinish(m_, s_, Status::Ok());
    EXPECT_TRUE(w->status().ok()) << w->status().ToString();
    std::ifstream in(dir_ / kSummaryFile);
    std::stringstream ss;
    ss << in.rdbuf();
    return Json::parse(ss.str());
  }

  fs::path dir_;
  Model m_;
  State s_;
  StageProfile profile_;
};

TEST_F(RunSummaryTest, PerformanceReportsTheDemStagesThroughputBytesAndUtilisation) {
  // 40 DEM steps: 10 neighbour searches, 40 × (bond forces, contacts, integration); 6 s in all
  for (int k = 0; k < 10; ++k) profile_.Add(StageType::kBuildNeighborList, 0.1);
  for (int k = 0; k < 40; ++k) {
    profile_.Add(StageType::kComputeBondForces, 0.075);
    profile_.Add(StageType::kComputeContactForces, 0.025);
    profile_.Add(StageType::kIntegrateMotion, 0.025);
  }
  profile_.Add(StageType::kUpdateHydraulics, 100.0);  // not the DEM stage
  const Json p = Run(0.05)["performance"];
  ASSERT_TRUE(p.is_object());
  EXPECT_EQ(p["dem_steps"], 40);
  EXPECT_NEAR(p["dem_seconds"].get<double>(), 6.0, 1e-9);
  EXPECT_EQ(p["integrated_particles"], m_.n_soil);
  EXPECT_NEAR(p["dem_particle_steps_per_s"].get<double>(), m_.n_soil * 40 / 6.0, 1e-6);
  // the bytes the model and state hold, per particle: positive, finite, the account's
  const double per = p["held_bytes_per_particle"].get<double>();
  EXPECT_TRUE(std::isfinite(per));
  EXPECT_GT(per, 100.0);  // at least the particle arrays (9 of 8–24 bytes) and their bonds
  EXPECT_DOUBLE_EQ(per, MeasureMemoryFootprint(m_, s_).total() / m_.n_particles);
  EXPECT_DOUBLE_EQ(p["held_bytes"].get<double>(), per * m_.n_particles);
  double groups = 0.0;
  for (const auto& [name, bytes] : p["held_bytes_by_group"].items()) groups += bytes.get<double>();
  EXPECT_NEAR(groups, p["held_bytes"].get<double>(), 1e-6);
  // one thread busy for the run's CPU time: utilisation positive and at most one core's worth
  EXPECT_EQ(p["threads"], 1);
  EXPECT_GE(p["process_cpu_seconds"].get<double>(), 0.05);
  const double u = p["thread_utilisation"].get<double>();
  EXPECT_TRUE(std::isfinite(u));
  EXPECT_GT(u, 0.0);
  EXPECT_LE(u, 1.05);
}

TEST_F(RunSummaryTest, PerformanceHasNoThroughputWithoutDemSteps) {
  const Json p = Run(0.0)["performance"];
  EXPECT_EQ(p["dem_steps"], 0);
  EXPECT_TRUE(p["dem_particle_steps_per_s"].is_null());
  EXPECT_GT(p["held_bytes_per_particle"].get<double>(), 0.0);
}

}  // namespace
}  // namespace mudcrack
