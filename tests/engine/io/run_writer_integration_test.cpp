// Tests for engine/src/io/run_writer.cpp, crack_map.cpp and checkpoint.cpp on the real `demo` scene:
// a fresh packing's crack map shows no crack, an opened cut through it does; a short real run's
// summary, time series and events agree; a run resumed from a checkpoint is bit-identical.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/crack_map.h"
#include "io/hdf5_file.h"
#include "mudcrack/outputs.h"
#include "mudcrack/scene.h"
#include "mudcrack/simulation.h"
#include "step/crack_analysis.h"

namespace mudcrack {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::vector<std::vector<std::string>> ReadCsvRows(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

int64_t CrackPixels(const RgbImage& img) {
  int64_t n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += img.At(x, y) == kCrackColour;
  return n;
}

class DemoOutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mudcrack_demo_outputs_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    ASSERT_TRUE(GetPreset("demo", &case_).ok());
    case_.threads = 1;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  CaseSpec case_;
};

TEST_F(DemoOutputsTest, FreshDemoPackingShowsNoCrackPixels) {
  std::unique_ptr<Simulation> sim;
  ASSERT_TRUE(Simulation::Create(case_, &sim).ok());
  CrackAnalyzer a;
  RgbImage img;
  RenderCrackMap(sim->model(), sim->state(), &a, &img);
  EXPECT_EQ(CrackPixels(img), 0);
  Sample sample;
  AnalyzeCracks(sim->model(), sim->state(), &sample);
  EXPECT_EQ(sample.crack_intensity, 0.0);
  EXPECT_EQ(sample.blocks, 1);
}

TEST_F(DemoOutputsTest, CutOpenedThroughTheDemoPackingShowsAsACrack) {
  std::unique_ptr<Simulation> sim;
  ASSERT_TRUE(Simulation::Create(case_, &sim).ok());
  const Model& m = sim->model();
  State s = sim->state();
  // break every soil–soil bond across the middle of the strip and pull the far half 2 mm away
  const double x_mid = 0.5 * (m.box_lo.x() + m.box_hi.x()), gap = 2e-3;
  for (int32_t b = 0; b < m.n_bonds0(); ++b) {
    const double xi = m.position0[m.bond_i[b]].x(), xj = m.position0[m.bond_j[b]].x();
    if (m.bond_type[b] == BondType::kSoilSoil && (xi - x_mid) * (xj - x_mid) < 0) s.bonds.broken[b] = 1;
  }
  for (int32_t i = 0; i < m.n_soil; ++i)
    if (m.position0[i].x() > x_mid) s.particles.x[i].x() += gap;
  CrackAnalyzer a;
  RgbImage img;
  RenderCrackMap(m, s, &a, &img);
  EXPECT_GT(CrackPixels(img), 0);
  Sample sample;
  AnalyzeCracks(m, s, &sample);
  EXPECT_EQ(sample.blocks, 2);
  // the visible gap is the opening less the grains' roughness: between a third and all of it
  const double length = m.box_hi.x() - m.box_lo.x();
  EXPECT_GT(sample.crack_intensity, gap / length / 3);
  EXPECT_LT(sample.crack_intensity, gap / length);
}

TEST_F(DemoOutputsTest, ShortRealRunWritesOutputsThatAgree) {
  case_.stop.end_time_h = 0.04;
  case_.output.snapshot_w_pct = {157.0};
  case_.output.crack_map_w_pct = {157.0};
  std::unique_ptr<Simulation> sim;
  ASSERT_TRUE(Simulation::Create(case_, &sim).ok());
  std::unique_ptr<RunWriter> w;
  ASSERT_TRUE(RunWriter::Create(dir_.string(), &sim->profile(), &w).ok());
  sim->AddObserver(w.get());
  const Status run = sim->Run();
  ASSERT_TRUE(run.ok()) << run.ToString();
  ASSERT_TRUE(w->status().ok()) << w->status().ToString();
  const State& s = sim->state();

  std::ifstream in(dir_ / kSummaryFile);
  const Json sum = Json::parse(in);
  const auto ts = ReadCsvRows(dir_ / kTimeseriesFile);
  const auto ev = ReadCsvRows(dir_ / kEventsFile);
  ASSERT_GE(ts.size(), 3u);
  // the producers' counters, the summary, the last time-series row and the events all agree
  int64_t ss = 0, sb = 0;
  for (size_t r = 1; r < ev.size(); ++r) (ev[r][6] == "soil-soil" ? ss : sb) += 1;
  EXPECT_EQ(ss, s.counters.broken_soil_soil);
  EXPECT_EQ(sb, s.counters.broken_soil_boundary);
  EXPECT_EQ(sum["microcracks"]["soil_soil"], ss);
  EXPECT_EQ(sum["microcracks"]["soil_boundary"], sb);
  EXPECT_EQ(std::stoll(ts.back()[4]), ss);
  EXPECT_EQ(std::stoll(ts.back()[5]), sb);
  EXPECT_GT(ss + sb, 0) << "the demo breaks bonds within 0.04 h";
  // first_break is the earliest row of each type in events.csv
  for (const char* type : {"soil-soil", "soil-boundary"}) {
    double first = INFINITY;
    for (size_t r = 1; r < ev.size(); ++r)
      if (ev[r][6] == type) first = std::min(first, std::stod(ev[r][0]));
    const Json& fb = sum["first_break"][std::string(type) == "soil-soil" ? "soil_soil" : "soil_boundary"];
    if (std::isinf(first)) EXPECT_TRUE(fb.is_null()) << type;
    else EXPECT_NEAR(fb["time_h"].get<double>(), first, 1e-12 * first) << type;
  }
  EXPECT_NEAR(sum["final"]["w_mean_pct"].get<double>(), std::stod(ts.back()[1]), 1e-9);
  EXPECT_LT(std::abs(sum["water"]["relative_balance_error"].get<double>()), 1e-12);
  EXPECT_EQ(sum["steps"]["mechanical"], s.counters.mechanical_steps);
  EXPECT_GT(sum["stage_seconds"]["bond_forces"].get<double>(), 0.0);
  EXPECT_EQ(sum["saturation_guard"], case_.hydraulics.saturation_guard);
  EXPECT_EQ(sum["stopped_by"], "end_time_h");
  // result.h5 holds what the XDMF points at: the initial, the w=157 % and the final snapshot
  std::unique_ptr<H5File> f;
  ASSERT_TRUE(H5File::Open((dir_ / kResultFile).string(), H5File::Mode::kRead, &f).ok());
  std::vector<uint64_t> shape;
  ASSERT_TRUE(f->Shape("/snapshots/0002/particles/position", &shape).ok());
  EXPECT_EQ(shape, (std::vector<uint64_t>{static_cast<uint64_t>(sim->model().n_particles), 3}));
  EXPECT_TRUE(fs::exists(dir_ / CrackMapFileName(157.0)));
  EXPECT_TRUE(fs::exists(dir_ / "crack_map_final.png"));
}

TEST_F(DemoOutputsTest, ARunCutShortByTheWallTimeLimitSaysSoInItsSummary) {
  case_.stop.end_time_h = 0.0;
  case_.stop.max_wall_s = 0.5;
  case_.output.hdf5 = false;
  case_.output.png = false;
  std::unique_ptr<Simulation> sim;
  ASSERT_TRUE(Simulation::Create(case_, &sim).ok());
  std::unique_ptr<RunWriter> w;
  ASSERT_TRUE(RunWriter::Create(dir_.string(), &sim->profile(), &w).ok());
  sim->AddObserver(w.get());
  ASSERT_TRUE(sim->Run().ok());
  std::ifstream in(dir_ / kSummaryFile);
  const Json sum = Json::parse(in);
  EXPECT_EQ(sum["status"]["code"], "ok");
  EXPECT_EQ(sum["stopped_by"], "max_wall_s");
  EXPECT_GT(sum["final"]["w_mean_pct"].get<double>(), 100.0);  // far from dry: the limit ended it
}

TEST_F(DemoOutputsTest, RunResumedFromACheckpointIsBitIdentical) {
  const double t1 = 0.02 * 3600, t2 = 0.04 * 3600;
  std::unique_ptr<Simulation> straight, first, resumed;
  ASSERT_TRUE(Simulation::Create(case_, &straight).ok());
  ASSERT_TRUE(Simulation::Create(case_, &first).ok());
  ASSERT_TRUE(straight->RunUntil(t1).ok());
  ASSERT_TRUE(straight->RunUntil(t2).ok());
  ASSERT_TRUE(first->RunUntil(t1).ok());
  const std::string ck = (dir_ / "ck.h5").string();
  ASSERT_TRUE(first->SaveCheckpoint(ck).ok());
  const Status st = Simulation::Resume(case_, ck, &resumed);
  ASSERT_TRUE(st.ok()) << st.ToString();
  ASSERT_TRUE(resumed->RunUntil(t2).ok());
  const State &a = straight->state(), &b = resumed->state();
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.counters.mechanical_steps, b.counters.mechanical_steps);
  EXPECT_EQ(a.breaks.size(), b.breaks.size());
  EXPECT_TRUE(SameBits(a.particles.x, b.particles.x));
  EXPECT_TRUE(SameBits(a.particles.v, b.particles.v));
  EXPECT_TRUE(SameBits(a.hydraulics.water, b.hydraulics.water));
  EXPECT_TRUE(SameBits(a.bonds.damage, b.bonds.damage));
  EXPECT_TRUE(SameBits(a.bonds.broken, b.bonds.broken));
}

}  // namespace
}  // namespace mudcrack
