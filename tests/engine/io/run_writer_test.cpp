// Tests for engine/src/io/run_writer.cpp.
#include "mudcrack/outputs.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "io/crack_map.h"
#include "io/hdf5_file.h"
#include "io/png_image.h"
#include "io/tables.h"
#include "lattice_sample.h"
#include "step/crack_analysis.h"
#include "step/crack_history.h"

namespace mudcrack {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

// A CSV file as a header→column map of text cells.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  size_t Col(const std::string& name) const {
    for (size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double Num(size_t row, const std::string& name) const { return std::stod(rows[row][Col(name)]); }
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  if (std::getline(in, line)) csv.header = Split(line);
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(Split(line));
  return csv;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class RunWriterTest : public ::testing::Test {
 protected:
  static constexpr double kH = 1e-3;
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("mudcrack_run_writer_test_" + std::to_string(::getpid()));
    dir_ = root_ / "run";
    SetUpSample();
    for (int k = 0; k < static_cast<int>(StageType::kCount); ++k) profile_.Add(static_cast<StageType>(k), 0.5 + k);
  }
  void TearDown() override { fs::remove_all(root_); }

  // The start, a sample and the end of a run, as the driver sends them: the crack history recorded by
  // the run's analyser first, then the observer.
  void SendStart(RunWriter* w) {
    RecordCrackHistory(m_, s_, &driver_analyzer_);
    w->OnStart(m_, s_);
  }
  void SendSample(RunWriter* w) {
    Sample sample;
    driver_analyzer_.Analyze(m_, s_, &sample);
    RecordCrackHistory(m_, s_, &driver_analyzer_);
    sample.time = s_.time;
    sample.hydraulic_steps = s_.counters.hydraulic_steps;
    sample.mechanical_steps = s_.counters.mechanical_steps;
    sample.wall_seconds = 0.01 * s_.counters.hydraulic_steps;
    w->OnSample(m_, s_, sample);
  }
  void SendFinish(RunWriter* w, const Status& st) {
    RecordCrackHistory(m_, s_, &driver_analyzer_);
    w->OnFinish(m_, s_, st);
  }
  void BreakAndReport(RunWriter* w, int32_t b, BreakMode mode) {
    testing::BreakBond(m_, &s_, b, s_.time, mode);
    w->OnBreak(m_, s_, s_.breaks.back());
  }
  // Dries by 2 % per 15 minutes of physical time.
  void Advance() {
    s_.time += 900.0;
    s_.counters.hydraulic_steps += 15;
    s_.counters.mechanical_steps += 300;
    testing::Dry(m_, &s_, 0.02);
  }

  // One step of the scripted run: soil–boundary breaks at step 2, a cut at x = 20 h completed at
  // step 6 and opened, a second cut at x = 30 h at step 8 (tensile labels and unlabelled ones).
  void ScriptStep(RunWriter* w, int step) {
    Advance();
    if (step == 2)
      for (int32_t b = 0; b < m_.n_bonds0(); ++b)
        if (m_.bond_type[b] == BondType::kSoilBoundary && m_.position0[m_.bond_i[b]].x() < 2 * kH)
          BreakAndReport(w, b, BreakMode::kShear);
    const std::vector<int32_t> cut = testing::BondsCrossingX(m_, 20 * kH);
    if (step == 5)
      for (size_t k = 0; k < cut.size() / 2; ++k) BreakAndReport(w, cut[k], BreakMode::kTensile);
    if (step == 6) {
      for (size_t k = cut.size() / 2; k < cut.size(); ++k) BreakAndReport(w, cut[k], BreakMode::kMixed);
      testing::ShiftBeyondX(m_, &s_, 20 * kH, 2 * kH);
    }
    if (step == 8) {
      const std::vector<int32_t> cut2 = testing::BondsCrossingX(m_, 30 * kH);
      for (size_t k = 0; k < cut2.size(); ++k) {
        const int32_t b = cut2[k];
        if (k % 2) {
          s_.bonds.plastic_s[b] = 1e-5;  // unlabelled, yielded in shear under compression: the writer
          s_.bonds.mode_angle[b] = 2.0;  // classifies it as shear
          BreakAndReport(w, b, BreakMode::kNone);
        } else {
          BreakAndReport(w, b, BreakMode::kTensile);
        }
      }
      testing::ShiftBeyondX(m_, &s_, 30 * kH, 2 * kH);
    }
    SendSample(w);
  }
  // The scripted run: a sample at the start and after each of 11 steps of 15 minutes.
  void ScriptedRun(RunWriter* w) {
    SendStart(w);
    SendSample(w);
    for (int step = 1; step <= 11; ++step) ScriptStep(w, step);
    SendFinish(w, Status::Ok());
  }
  // The scripted run resumed from `checkpoint` (the state after step 6, its crack history included)
  // with a new writer and a new run's analyser, on to the end.
  void ResumeAfterStep6AndFinish(const State& checkpoint) {
    s_ = checkpoint;
    driver_analyzer_ = CrackAnalyzer();
    RunOutputOptions o = Options();
    o.resume = true;
    auto w = MakeWriter(o);
    SendStart(w.get());
    for (int step = 7; step <= 11; ++step) ScriptStep(w.get(), step);
    SendFinish(w.get(), Status::Ok());
    ASSERT_TRUE(w->status().ok()) << w->status().ToString();
  }
  void FreshSample() {
    m_ = Model();
    s_ = State();
    driver_analyzer_ = CrackAnalyzer();
    SetUpSample();
  }
  void SetUpSample() {
    testing::MakeLattice(40, 6, 4, kH, 0.75 * kH, &m_, &s_);
    m_.soil.shrinkage_limit = 0.13;
    m_.soil.water_density = 1000.0;
    m_.source.scene = "drying";
    m_.source.hydraulics.alpha_unit = "1/m";
    m_.hydraulics.saturation_guard = 2e-3;
  }

  std::unique_ptr<RunWriter> MakeWriter(const RunOutputOptions& o) {
    std::unique_ptr<RunWriter> w;
    const Status st = RunWriter::Create(dir_.string(), &profile_, &w, o);
    EXPECT_TRUE(st.ok()) << st.ToString();
    return w;
  }
  static RunOutputOptions Options() {
    RunOutputOptions o;
    o.from_case = false;
    o.snapshot_w_pct = {150.0, 135.0, 10.0};  // 10 % is never reached
    o.crack_map_w_pct = {155.0, 140.0};
    return o;
  }

  fs::path root_, dir_;
  Model m_;
  State s_;
  CrackAnalyzer driver_analyzer_;  // the run's one analyser, as the driver owns it
  StageProfile profile_;
};

TEST_F(RunWriterTest, SummaryTimeseriesAndEventsAgree) {
  m_.motion.relax_max_steps = 777;  // values no default has
  m_.motion.relax_tolerance = 3e-3;
  s_.mech.unbalanced = 0.0125;
  s_.force_scale = 2.5e-4;
  auto w = MakeWriter(Options());
  ScriptedRun(w.get());
  ASSERT_TRUE(w->status().ok()) << w->status().ToString();
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  const Csv ts = ReadCsv(dir_ / kTimeseriesFile);
  const Csv ev = ReadCsv(dir_ / kEventsFile);
  ASSERT_EQ(ts.rows.size(), 12u);
  EXPECT_EQ(ts.header, Split(SampleHeader(false)));
  EXPECT_EQ(ev.header, Split(EventHeader()));
  EXPECT_EQ(sum["outputs"]["timeseries_rows"], 12);

  // counts: events rows = summary = last time-series row, by type and by mode
  const size_t last = ts.rows.size() - 1;
  std::map<std::string, int64_t> by_type, by_mode;
  for (const auto& r : ev.rows) {
    ++by_type[r[ev.Col("type")]];
    ++by_mode[r[ev.Col("mode")]];
  }
  EXPECT_EQ(static_cast<int64_t>(ev.rows.size()), static_cast<int64_t>(s_.breaks.size()));
  EXPECT_EQ(sum["outputs"]["event_rows"], ev.rows.size());
  EXPECT_EQ(sum["microcracks"]["total"], ev.rows.size());
  EXPECT_EQ(sum["microcracks"]["soil_soil"], by_type["soil-soil"]);
  EXPECT_EQ(sum["microcracks"]["soil_boundary"], by_type["soil-boundary"]);
  EXPECT_EQ(ts.Num(last, "microcracks_soil_soil"), by_type["soil-soil"]);
  EXPECT_EQ(ts.Num(last, "microcracks_soil_boundary"), by_type["soil-boundary"]);
  EXPECT_GT(by_type["soil-boundary"], 0);
  for (const char* mode : {"tensile", "shear", "mixed"}) EXPECT_EQ(sum["microcracks"]["by_mode"][mode], by_mode[mode]);
  EXPECT_EQ(by_mode["none"], 0) << "unlabelled breaks are classified";
  EXPECT_EQ(sum["microcracks"]["soil_soil_by_mode"]["shear"], 12) << "the 12 unlabelled bonds of the second cut";

  // final values: the last sample is the final state
  EXPECT_NEAR(sum["final"]["w_mean_pct"].get<double>(), ts.Num(last, "w_mean_pct"), 1e-9);
  EXPECT_NEAR(sum["final"]["w_top_pct"].get<double>(), ts.Num(last, "w_top_pct"), 1e-9);
  EXPECT_NEAR(sum["final"]["time_h"].get<double>(), ts.Num(last, "time_h"), 1e-12);
  EXPECT_NEAR(sum["final"]["cif"].get<double>(), ts.Num(last, "cif"), 1e-12);
  EXPECT_EQ(sum["final"]["blocks"], ts.Num(last, "blocks"));
  EXPECT_EQ(sum["blocks"]["final"], 3);
  EXPECT_NEAR(sum["water"]["evaporated_g"].get<double>(), ts.Num(last, "evaporated_g"), 1e-9);
  EXPECT_NEAR(sum["water"]["balance_error_g"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(sum["steps"]["hydraulic"], ts.Num(last, "hydraulic_steps"));
  EXPECT_EQ(sum["steps"]["mechanical"], ts.Num(last, "mechanical_steps"));
  // what a reader needs to tell a relaxation capped by design from the end state being unsettled
  EXPECT_EQ(sum["steps"]["relax_max_steps"], 777);
  EXPECT_EQ(sum["steps"]["relax_tolerance"], 3e-3);
  EXPECT_EQ(sum["steps"]["final_unbalanced_ratio"], 0.0125);
  EXPECT_EQ(sum["steps"]["force_scale_n"], 2.5e-4);

  // the first macro-crack is the break that completed the first cut (the last bond broken at step 6)
  const Json& first = sum["first_macro_crack"];
  ASSERT_FALSE(first.is_null());
  const int64_t k = first["break_index"];
  const int64_t n_boundary = by_type["soil-boundary"];
  EXPECT_EQ(k, n_boundary + 24 - 1);
  EXPECT_NEAR(first["w_mean_pct"].get<double>(), ev.Num(k, "w_mean_pct"), 1e-9);
  EXPECT_NEAR(first["time_h"].get<double>(), ev.Num(k, "time_h"), 1e-12);
  EXPECT_EQ(sum["blocks"]["rises"].size(), 2u);
  EXPECT_EQ(sum["blocks"]["rises"][1]["blocks"], 3);
  // blocks are counted in the upper half of the layer: its top two of four lattice layers
  EXPECT_EQ(sum["blocks"]["macro_depth_fraction"], 0.5);
  EXPECT_EQ(sum["blocks"]["network_particles"], 40 * 6 * 2);
  EXPECT_EQ(sum["blocks"]["min_block_particles"], 20);

  // run facts
  EXPECT_EQ(sum["particles"]["soil"], m_.n_soil);
  EXPECT_EQ(sum["bonds"]["total"], m_.n_bonds0());
  EXPECT_EQ(sum["saturation_guard"], 2e-3);
  EXPECT_EQ(sum["stage_seconds"]["crack_analysis"], profile_.seconds[static_cast<int>(StageType::kAnalyzeCracks)]);
  EXPECT_EQ(sum["status"]["code"], "ok");
  EXPECT_EQ(sum["case"]["hydraulics"]["alpha_unit"], "1/m");
  EXPECT_TRUE(sum["output_errors"].empty());
  EXPECT_EQ(sum["outputs"]["snapshot_w_pct_not_reached"], Json::array({10.0}));
}

TEST_F(RunWriterTest, EveryDatasetTheXdmfNamesExistsWithItsShape) {
  auto w = MakeWriter(Options());
  ScriptedRun(w.get());
  ASSERT_TRUE(w->status().ok()) << w->status().ToString();
  const std::string xmf = ReadText(dir_ / kResultXdmfFile);
  std::unique_ptr<H5File> f;
  ASSERT_TRUE(H5File::Open((dir_ / kResultFile).string(), H5File::Mode::kRead, &f).ok());
  const std::regex item("<DataItem Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):([^<]+)</DataItem>");
  int items = 0;
  for (auto it = std::sregex_iterator(xmf.begin(), xmf.end(), item); it != std::sregex_iterator(); ++it) {
    ++items;
    EXPECT_EQ((*it)[2].str(), kResultFile);
    std::vector<uint64_t> shape;
    const std::string path = (*it)[3].str();
    ASSERT_TRUE(f->Shape(path, &shape).ok()) << path;
    std::string dims;
    for (uint64_t d : shape) {
      if (!dims.empty()) dims += ' ';
      dims += std::to_string(d);
    }
    EXPECT_EQ(dims, (*it)[1].str()) << path;
  }
  // initial, w=150, w=135, final: 4 steps of particles and of bonds
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  EXPECT_EQ(sum["outputs"]["snapshots"].size(), 4u);
  const std::regex grid("<Grid Name=\"(particles|bonds) [^\"]*\" GridType=\"Uniform\">");
  EXPECT_EQ(std::distance(std::sregex_iterator(xmf.begin(), xmf.end(), grid), std::sregex_iterator()), 8);
  EXPECT_EQ(items, 4 * (2 + 8) + 4 * (2 + 6)) << "topology, geometry and attributes of every grid";
  // times increase through the collection
  const std::regex time("<Time Value=\"([^\"]+)\"/>");
  std::vector<double> times;
  for (auto it = std::sregex_iterator(xmf.begin(), xmf.end(), time); it != std::sregex_iterator(); ++it)
    times.push_back(std::stod((*it)[1].str()));
  ASSERT_EQ(times.size(), 8u);
  for (size_t k = 1; k < 4; ++k) EXPECT_GT(times[k], times[k - 1]);
  // the snapshot's contents are the state's: the final bonds' broken flags
  std::vector<uint8_t> broken;
  ASSERT_TRUE(f->Read("/snapshots/0003/bonds/broken", &broken).ok());
  EXPECT_EQ(broken, s_.bonds.broken);
  std::vector<double> w_pct;
  ASSERT_TRUE(f->Read("/snapshots/0003/particles/w_pct", &w_pct).ok());
  EXPECT_NEAR(w_pct[0], 100.0 * s_.hydraulics.water[0] / (2.66 * m_.solid_volume[0]), 1e-9);
  EXPECT_TRUE(std::isnan(w_pct[m_.n_soil])) << "boundary particles carry no water";
  // the tables at the end: one time-series entry per row
  std::vector<double> col;
  ASSERT_TRUE(f->Read("/timeseries/blocks", &col).ok());
  EXPECT_EQ(col.size(), 12u);
  ASSERT_TRUE(f->Read("/events/w_mean_pct", &col).ok());
  EXPECT_EQ(col.size(), s_.breaks.size());
}

TEST_F(RunWriterTest, CrackMapsShowTheCrackOnlyOnceItIsOpen) {
  auto w = MakeWriter(Options());
  ScriptedRun(w.get());
  auto crack_pixels = [&](const std::string& name) {
    RgbImage img;
    EXPECT_TRUE(ReadPng((dir_ / name).string(), &img).ok()) << name;
    int64_t n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += img.At(x, y) == kCrackColour;
    return n;
  };
  EXPECT_EQ(crack_pixels(CrackMapFileName(155.0)), 0) << "before any crack opened";
  EXPECT_GT(crack_pixels(CrackMapFileName(140.0)), 0) << "after the first cut opened";
  EXPECT_GT(crack_pixels("crack_map_final.png"), crack_pixels(CrackMapFileName(140.0))) << "two cracks";
}

TEST_F(RunWriterTest, TargetReachedAtTheEndGivesOneSnapshotNotTwo) {
  RunOutputOptions o = Options();
  o.snapshot_w_pct = {129.0};  // first reached by the last sample (w = 128.1 %)
  auto w = MakeWriter(o);
  ScriptedRun(w.get());
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  ASSERT_EQ(sum["outputs"]["snapshots"].size(), 2u);
  EXPECT_EQ(sum["outputs"]["snapshots"][1]["name"], "w=129%");
  EXPECT_NEAR(sum["outputs"]["snapshots"][1]["time_h"].get<double>(), s_.time / 3600.0, 1e-12);
}

TEST_F(RunWriterTest, TheFirstMacroCrackLineIsTheFirstSampleWithALineOfBrokenBondsAsLongAsTheLayerIsThick) {
  auto w = MakeWriter(Options());
  ScriptedRun(w.get());
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  const Csv ts = ReadCsv(dir_ / kTimeseriesFile);
  // the lattice is 6 h wide and about 4 h thick: the cut across it at x = 20 h, half broken at step 5 (the
  // sample at 1.25 h) and whole at step 6 (1.5 h), is a line of about 6 h; a second cut at step 8
  ASSERT_TRUE(sum["first_macro_crack_line"].is_object()) << sum["first_macro_crack_line"];
  const Json& first = sum["first_macro_crack_line"];
  EXPECT_GE(first["time_h"].get<double>(), 1.25);
  EXPECT_LE(first["time_h"].get<double>(), 1.5);
  EXPECT_GT(first["min_length_mm"].get<double>(), 3.0);
  EXPECT_LT(first["min_length_mm"].get<double>(), 5.0);
  EXPECT_GE(first["longest_mm"].get<double>(), first["min_length_mm"].get<double>());
  for (size_t r = 0; r < ts.rows.size(); ++r) {
    const double t = ts.Num(r, "time_h");
    if (t < 1.25) {
      EXPECT_EQ(ts.Num(r, "longest_crack_line_mm"), 0) << "nothing broken at the surface before step 5, t = " << t;
      EXPECT_EQ(ts.Num(r, "macro_crack_lines"), 0) << t;
    } else if (t >= 1.5 && t < 2.0) {
      EXPECT_EQ(ts.Num(r, "macro_crack_lines"), 1) << t;
      EXPECT_EQ(ts.Num(r, "strip_cracks_continuum"), 1) << t;
      EXPECT_NEAR(ts.Num(r, "longest_crack_line_mm"), 6.0, 1.0) << "across the 6 mm strip, t = " << t;
    } else if (t >= 2.0) {
      EXPECT_EQ(ts.Num(r, "macro_crack_lines"), 2) << t;
      EXPECT_EQ(ts.Num(r, "strip_cracks_continuum"), 2) << t;
    }
  }
  EXPECT_FALSE(sum["first_macro_crack_line_criterion"].get<std::string>().empty());
}

TEST_F(RunWriterTest, ResumedRunContinuesTheOutputsOfItsFirstPart) {
  // the reference: one uninterrupted run
  {
    auto w = MakeWriter(Options());
    ScriptedRun(w.get());
    ASSERT_TRUE(w->status().ok());
  }
  const Csv whole = ReadCsv(dir_ / kTimeseriesFile);
  const Json whole_sum = Json::parse(ReadText(dir_ / kSummaryFile));
  // the same run into a fresh directory, dying after step 9 (no OnFinish); its files hold rows and a
  // snapshot written after the checkpoint taken at step 6
  fs::remove_all(dir_);
  FreshSample();
  State checkpoint;
  {
    auto w = MakeWriter(Options());
    SendStart(w.get());
    SendSample(w.get());
    for (int step = 1; step <= 9; ++step) {
      ScriptStep(w.get(), step);
      if (step == 6) checkpoint = s_;
    }
  }
  ASSERT_NO_FATAL_FAILURE(ResumeAfterStep6AndFinish(checkpoint));
  const Csv resumed = ReadCsv(dir_ / kTimeseriesFile);
  ASSERT_EQ(resumed.rows.size(), whole.rows.size());
  for (size_t r = 0; r < whole.rows.size(); ++r)
    for (const char* c : {"time_h", "w_mean_pct", "microcracks_soil_soil", "blocks", "cif"})
      EXPECT_NEAR(resumed.Num(r, c), whole.Num(r, c), 1e-9) << "row " << r << " " << c;
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  EXPECT_EQ(sum["microcracks"], whole_sum["microcracks"]);
  EXPECT_EQ(sum["first_macro_crack"], whole_sum["first_macro_crack"]);
  EXPECT_EQ(sum["outputs"]["event_rows"], whole_sum["outputs"]["event_rows"]);
  EXPECT_EQ(sum["outputs"]["snapshots"].size(), whole_sum["outputs"]["snapshots"].size());
  std::unique_ptr<H5File> f;
  ASSERT_TRUE(H5File::Open((dir_ / kResultFile).string(), H5File::Mode::kRead, &f).ok());
  std::vector<double> col;
  ASSERT_TRUE(f->Read("/timeseries/time_h", &col).ok());
  EXPECT_EQ(col.size(), whole.rows.size());
}

TEST_F(RunWriterTest, ARunCancelledInTheStepOfItsCheckpointResumesWithoutThatAttemptsFinalSnapshot) {
  {
    auto w = MakeWriter(Options());
    ScriptedRun(w.get());
  }
  const Json whole = Json::parse(ReadText(dir_ / kSummaryFile));
  // cancelled right after the checkpoint of step 6: its end snapshot has the checkpoint's time
  fs::remove_all(dir_);
  FreshSample();
  State checkpoint;
  {
    auto w = MakeWriter(Options());
    SendStart(w.get());
    SendSample(w.get());
    for (int step = 1; step <= 6; ++step) ScriptStep(w.get(), step);
    checkpoint = s_;
    SendFinish(w.get(), Status::Cancelled("cancelled"));
  }
  ASSERT_NO_FATAL_FAILURE(ResumeAfterStep6AndFinish(checkpoint));
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  ASSERT_EQ(sum["outputs"]["snapshots"].size(), whole["outputs"]["snapshots"].size());
  for (size_t k = 0; k < whole["outputs"]["snapshots"].size(); ++k) {
    EXPECT_EQ(sum["outputs"]["snapshots"][k]["name"], whole["outputs"]["snapshots"][k]["name"]) << k;
    EXPECT_EQ(sum["outputs"]["snapshots"][k]["time_h"], whole["outputs"]["snapshots"][k]["time_h"]) << k;
  }
}

TEST_F(RunWriterTest, DirectoryThatCannotBeMadeIsAClearError) {
  fs::create_directories(root_);
  std::ofstream(root_ / "file") << "x";
  std::unique_ptr<RunWriter> w;
  const Status st = RunWriter::Create((root_ / "file" / "sub").string(), &profile_, &w);
  EXPECT_EQ(st.code(), Status::Code::kIoError);
  EXPECT_NE(st.message().find((root_ / "file").string()), std::string::npos) << st.message();
  EXPECT_EQ(w, nullptr);
  const Status st2 = RunWriter::Create((root_ / "file").string(), &profile_, &w);
  EXPECT_EQ(st2.code(), Status::Code::kIoError);
  EXPECT_NE(st2.message().find("not a directory"), std::string::npos) << st2.message();
}

TEST_F(RunWriterTest, DirectoryRemovedDuringTheRunIsReportedNotACrash) {
  auto w = MakeWriter(Options());
  SendStart(w.get());
  SendSample(w.get());
  fs::remove_all(dir_);
  for (int k = 0; k < 6; ++k) {
    Advance();
    SendSample(w.get());
  }
  SendFinish(w.get(), Status::Cancelled("stopped"));
  EXPECT_EQ(w->status().code(), Status::Code::kIoError);
  EXPECT_FALSE(w->status().message().empty());
}

TEST_F(RunWriterTest, OptionsFromTheCaseSwitchOffHdf5AndPng) {
  m_.source.output.hdf5 = false;
  m_.source.output.png = false;
  m_.source.output.snapshot_w_pct = {150.0};
  m_.source.output.crack_map_w_pct = {150.0};
  auto w = MakeWriter(RunOutputOptions());
  ScriptedRun(w.get());
  ASSERT_TRUE(w->status().ok());
  EXPECT_TRUE(fs::exists(dir_ / kSummaryFile));
  EXPECT_FALSE(fs::exists(dir_ / kResultFile));
  EXPECT_FALSE(fs::exists(dir_ / "crack_map_final.png"));
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  EXPECT_TRUE(sum["outputs"]["snapshots"].empty());
}

TEST_F(RunWriterTest, CaseJsonGivenByTheCallerIsEmbedded) {
  RunOutputOptions o = Options();
  o.case_json = R"({"preset": "demo", "seed": "7"})";
  auto w = MakeWriter(o);
  ScriptedRun(w.get());
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  EXPECT_EQ(sum["case"]["preset"], "demo");
  EXPECT_EQ(sum["case"]["seed"], "7");
}

TEST_F(RunWriterTest, MechanicsScenesGetLoadColumnsThePeakAndTheCurve) {
  m_.run_hydraulics = false;
  m_.run_mechanics = true;
  auto w = MakeWriter(Options());
  w->OnStart(m_, s_);
  const double loads[] = {0.0, 1.5, 3.0, 2.0};
  for (int k = 0; k < 4; ++k) {
    Sample sample;
    AnalyzeCracks(m_, s_, &sample);
    sample.load = loads[k];
    sample.displacement = 1e-4 * k;
    w->OnSample(m_, s_, sample);
  }
  w->OnFinish(m_, s_, Status::Ok());
  const Csv ts = ReadCsv(dir_ / kTimeseriesFile);
  EXPECT_EQ(ts.header.back(), "displacement_mm");
  EXPECT_NEAR(ts.Num(2, "load_n"), 3.0, 1e-12);
  EXPECT_NEAR(ts.Num(3, "displacement_mm"), 0.3, 1e-12);
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  EXPECT_EQ(sum["loading"]["peak_load_n"], 3.0);
  EXPECT_NEAR(sum["loading"]["displacement_at_peak_mm"].get<double>(), 0.2, 1e-12);
  // the load–displacement curve, one point per sample
  const Json& curve = sum["loading"]["curve"];
  ASSERT_EQ(curve["load_n"].size(), 4u);
  ASSERT_EQ(curve["displacement_mm"].size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(curve["load_n"][k].get<double>(), loads[k]);
    EXPECT_NEAR(curve["displacement_mm"][k].get<double>(), 0.1 * k, 1e-12);
  }
}

TEST_F(RunWriterTest, SummaryAndEverySnapshotCarryTheObservablesAndTheTimeSeriesTheirColumns) {
  auto w = MakeWriter(Options());
  ScriptedRun(w.get());
  ASSERT_TRUE(w->status().ok()) << w->status().ToString();
  const Json sum = Json::parse(ReadText(dir_ / kSummaryFile));
  const Json& o = sum["observables"];
  EXPECT_EQ(o["water_profile"]["w_pct"].size(), 10u);
  EXPECT_EQ(o["force_network"]["all"]["intact"].get<int64_t>(),
            o["force_network"]["near_lips"]["intact"].get<int64_t>() + o["force_network"]["interiors"]["intact"].get<int64_t>());
  EXPECT_TRUE(o["crack_pattern"]["strip"].get<bool>()) << "the 40 × 6 lattice is a strip";
  EXPECT_TRUE(o["void_ratio"]["sample"].is_number());
  EXPECT_TRUE(sum["observables_definitions"]["crack_pattern"].is_string());
  ASSERT_EQ(sum["outputs"]["snapshots"].size(), 4u);
  for (const Json& snap : sum["outputs"]["snapshots"]) EXPECT_TRUE(snap["observables"].is_object()) << snap["name"];
  const Csv ts = ReadCsv(dir_ / kTimeseriesFile);
  for (const char* col : {"compression_fraction", "fabric_tension_anisotropy", "fabric_compression_angle_deg",
                          "lip_compression_fraction", "interior_tension_fraction", "strip_cracks", "soil_cells",
                          "crack_width_mean_mm", "void_ratio_saturated", "void_ratio_particles", "void_ratio_sample"})
    EXPECT_NE(std::find(ts.header.begin(), ts.header.end(), col), ts.header.end()) << col;
  // result.h5: the force-network group of every bond
  std::unique_ptr<H5File> f;
  ASSERT_TRUE(H5File::Open((dir_ / kResultFile).string(), H5File::Mode::kRead, &f).ok());
  std::vector<uint8_t> near_lip;
  ASSERT_TRUE(f->Read("/snapshots/0003/bonds/near_lip", &near_lip).ok());
  EXPECT_EQ(near_lip.size(), static_cast<size_t>(m_.n_bonds0()));
}

}  // namespace
}  // namespace mudcrack
