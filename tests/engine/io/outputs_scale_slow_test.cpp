// Tests for engine/src/io/ and engine/src/step/crack_analysis.cpp at paper scale (~1e5 particles):
// the per-sample crack analysis, a snapshot, a crack map and a checkpoint, timed (printed) and bounded.
// Labelled slow (excluded from CI): run with ctest -L slow or the executable itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "io/checkpoint.h"
#include "io/crack_map.h"
#include "io/result_file.h"
#include "lattice_sample.h"
#include "step/crack_analysis.h"

namespace mudcrack {
namespace {

double Seconds(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class OutputsScaleTest : public ::testing::Test {
 protected:
  static constexpr double kH = 1.14e-3;  // spacing of 0.57 mm radius grains
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mudcrack_outputs_scale_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    // 220 × 22 × 11 soil grains ≈ a 251 × 25 × 12.4 mm strip: 53 240 soil + 4 840 base particles
    testing::MakeLattice(220, 22, 11, kH, 0.75 * kH, &m_, &s_);
    m_.soil.shrinkage_limit = 0.13;
    for (int32_t b : testing::BondsCrossingX(m_, 110 * kH)) testing::BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
    testing::ShiftBeyondX(m_, &s_, 110 * kH, 3.0 * kH);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  Model m_;
  State s_;
};

TEST_F(OutputsScaleTest, CrackAnalysisPerSampleIsMilliseconds) {
  CrackAnalyzer a;
  Sample sample;
  auto t0 = std::chrono::steady_clock::now();
  a.Analyze(m_, s_, &sample);
  const double cold = Seconds(t0);
  // a sample with no new break (the usual case): the union-find is skipped
  t0 = std::chrono::steady_clock::now();
  const int reps = 20;
  for (int k = 0; k < reps; ++k) a.Analyze(m_, s_, &sample);
  const double warm = Seconds(t0) / reps;
  // a sample after a new soil–soil break: full union-find
  double with_break = 0;
  for (int k = 0; k < 5; ++k) {
    testing::BreakBond(m_, &s_, 7 + 3 * k, 2.0, BreakMode::kShear);
    t0 = std::chrono::steady_clock::now();
    a.Analyze(m_, s_, &sample);
    with_break += Seconds(t0) / 5;
  }
  t0 = std::chrono::steady_clock::now();
  AnalyzeCracks(m_, s_, &sample);
  const double free_fn = Seconds(t0);
  const TopView& v = a.RasterizeTopView(m_, s_);
  std::printf("particles %d, bonds %d, top-view cells %d x %d\n", m_.n_particles, m_.n_bonds0(), v.nx, v.ny);
  std::printf("Analyze: first %.2f ms, no new break %.2f ms, after a break %.2f ms, AnalyzeCracks %.2f ms\n",
              1e3 * cold, 1e3 * warm, 1e3 * with_break, 1e3 * free_fn);
  EXPECT_EQ(sample.blocks, 2);
  EXPECT_GT(sample.crack_intensity, 0.0);
  EXPECT_LT(with_break, 0.2);
}

TEST_F(OutputsScaleTest, SnapshotCrackMapAndCheckpointTakeUnderSecondsEach) {
  std::unique_ptr<ResultFile> r;
  ASSERT_TRUE(ResultFile::Create((dir_ / "result.h5").string(), (dir_ / "result.xmf").string(), m_, &r).ok());
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(r->AddSnapshot(m_, s_, "w=120%", 1.2).ok());
  const double snap = Seconds(t0);
  CrackAnalyzer a;
  t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(WriteCrackMap((dir_ / "map.png").string(), m_, s_, &a).ok());
  const double map = Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(WriteCheckpoint((dir_ / "ck.h5").string(), m_, s_).ok());
  const double ck_write = Seconds(t0);
  State back;
  t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(ReadCheckpoint((dir_ / "ck.h5").string(), m_, &back).ok());
  const double ck_read = Seconds(t0);
  const auto size = [&](const char* f) { return std::filesystem::file_size(dir_ / f) / 1e6; };
  std::printf("snapshot %.3f s (result.h5 %.1f MB), crack map %.3f s, checkpoint write %.3f s read %.3f s (%.1f MB)\n",
              snap, size("result.h5"), map, ck_write, ck_read, size("ck.h5"));
  EXPECT_LT(snap, 5.0);
  EXPECT_LT(map, 2.0);
  EXPECT_LT(ck_write, 5.0);
}

}  // namespace
}  // namespace mudcrack
