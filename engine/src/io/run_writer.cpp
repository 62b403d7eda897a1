// RunWriter: the run's output directory — time series, events, snapshots, crack maps and the
// summary — written from observer callbacks (contract in mudcrack/outputs.h).
#include "mudcrack/outputs.h"
#include "mudcrack/simulation.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

#include "io/case_json.h"
#include "io/crack_map.h"
#include "io/file_util.h"
#include "io/result_file.h"
#include "io/tables.h"
#include "step/crack_analysis.h"

namespace mudcrack {
namespace {

using Json = nlohmann::ordered_json;  // keys in the order written

const char* CodeName(Status::Code c) {
  switch (c) {
    case Status::Code::kOk: return "ok";
    case Status::Code::kInvalidArgument: return "invalid_argument";
    case Status::Code::kNotFound: return "not_found";
    case Status::Code::kUnstable: return "unstable";
    case Status::Code::kCancelled: return "cancelled";
    case Status::Code::kIoError: return "io_error";
    case Status::Code::kUnimplemented: return "unimplemented";
    case Status::Code::kInternal: return "internal";
  }
  return "unknown";
}

std::string Pct(double w_pct) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", w_pct);
  return buf;
}

// Non-finite numbers become null in JSON; keep them explicit instead of silently zero.
Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

std::string CrackMapFileName(double w_pct) { return "crack_map_w" + Pct(w_pct) + ".png"; }

class RunWriter::Impl {
 public:
  Impl(std::string dir, const StageProfile* profile, RunOutputOptions options)
      : dir_(std::move(dir)), profile_(profile), options_(std::move(options)) {}
  ~Impl() {
    if (timeseries_ != nullptr) std::fclose(timeseries_);
    if (events_ != nullptr) std::fclose(events_);
  }

  void Start(const Model& m, const State& s);
  void Sample(const Model& m, const State& s, const mudcrack::Sample& sample);
  void Break(const Model& m, const State& s);
  void Finish(const Model& m, const State& s, const Status& status);

  const Status& status() const { return first_error_; }
  const std::string& dir() const { return dir_; }

 private:
  struct Target {
    double w_pct = 0.0;
    bool done = false;
  };
  struct Written {  // a crack map or snapshot as listed in summary.json
    std::string name;
    double target_w_pct;  // NaN: initial/final
    double w_mean_pct;
    double time_h;
  };

  void Report(const char* channel, const Status& st);
  std::string Path(const std::string& name) const { return JoinPath(dir_, name); }
  std::FILE* OpenTable(const char* name, const std::string& header);
  void WriteLine(std::FILE** f, const char* name, const std::string& line);
  void FlushEvents(const State& s);
  void ResumeTimeseries(const Model& m, const State& s);
  void Snapshot(const Model& m, const State& s, const std::string& label, double target_w_pct);
  void CrackMap(const Model& m, const State& s, const std::string& file, double target_w_pct);
  Json SummaryJson(const Model& m, const State& s, const Status& status);

  std::string dir_;
  const StageProfile* profile_;
  RunOutputOptions options_;
  Status first_error_;
  std::vector<std::string> errors_;
  bool started_ = false;
  bool loading_ = false;
  std::chrono::steady_clock::time_point wall_start_;

  std::FILE* timeseries_ = nullptr;
  std::FILE* events_ = nullptr;
  size_t event_cursor_ = 0;
  int64_t event_rows_ = 0;
  std::vector<mudcrack::Sample> samples_;
  std::unique_ptr<ResultFile> result_;
  bool png_ = false;
  std::vector<Target> snapshot_targets_, map_targets_;
  std::vector<Written> snapshots_, maps_;

  // draws the crack maps and measures the final state; the crack history (block rises, the first
  // macro-crack) is the engine's, State::crack_history, recorded by the driver's analyser
  CrackAnalyzer analyzer_;
  double writer_seconds_ = 0.0;  // wall time spent in the callbacks
};

namespace {

// Adds the wall time of a scope to *total.
class ScopeTimer {
 public:
  explicit ScopeTimer(double* total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  ~ScopeTimer() { *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

 private:
  double* total_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

void RunWriter::Impl::Report(const char* channel, const Status& st) {
  if (st.ok()) return;
  const std::string line = std::string(channel) + ": " + st.ToString();
  errors_.push_back(line);
  if (first_error_.ok()) first_error_ = Status::IoError(line);
}

std::FILE* RunWriter::Impl::OpenTable(const char* name, const std::string& header) {
  std::FILE* f = std::fopen(Path(name).c_str(), "wb");
  if (f == nullptr) {
    Report(name, Status::IoError(Path(name) + ": cannot create (" + std::strerror(errno) + ")"));
    return nullptr;
  }
  WriteLine(&f, name, header);
  return f;
}

// Appends a line and flushes, so a crash loses nothing already sampled; on failure the table stops.
void RunWriter::Impl::WriteLine(std::FILE** f, const char* name, const std::string& line) {
  if (*f == nullptr) return;
  if (std::fputs(line.c_str(), *f) < 0 || std::fputc('\n', *f) == EOF || std::fflush(*f) != 0) {
    Report(name, Status::IoError(Path(name) + ": write failed (" + std::strerror(errno) + ")"));
    std::fclose(*f);
    *f = nullptr;
  }
}

void RunWriter::Impl::FlushEvents(const State& s) {
  if (s.breaks.size() < event_cursor_) event_cursor_ = 0;  // a different break list: never for one run
  for (; event_cursor_ < s.breaks.size(); ++event_cursor_) {
    const BreakEvent& e = s.breaks[event_cursor_];
    WriteLine(&events_, kEventsFile, EventRow(e, EffectiveBreakMode(s, e)));
    if (events_ != nullptr) ++event_rows_;
  }
}

void RunWriter::Impl::Snapshot(const Model& m, const State& s, const std::string& label, double target_w_pct) {
  if (result_ == nullptr) return;
  const double w = MeanWaterContent(m, s);
  const Status st = result_->AddSnapshot(m, s, label, w);
  if (!st.ok()) {
    Report(kResultFile, st);
    result_.reset();
    return;
  }
  snapshots_.push_back({label, target_w_pct, 100.0 * w, s.time / 3600.0});
}

void RunWriter::Impl::CrackMap(const Model& m, const State& s, const std::string& file, double target_w_pct) {
  if (!png_) return;
  const Status st = WriteCrackMap(Path(file), m, s, &analyzer_);
  if (!st.ok()) {
    Report("crack maps", st);
    png_ = false;
    return;
  }
  maps_.push_back({file, target_w_pct, 100.0 * MeanWaterContent(m, s), s.time / 3600.0});
}

// A resumed run: keeps the rows of timeseries.csv up to the state's time and appends after them.
void RunWriter::Impl::ResumeTimeseries(const Model& m, const State& s) {
  std::FILE* in = std::fopen(Path(kTimeseriesFile).c_str(), "rb");
  if (in == nullptr) return;  // nothing to continue
  std::string text, line;
  char buf[4096];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof(buf), in)) > 0) text.append(buf, got);
  std::fclose(in);
  const std::string header = SampleHeader(loading_);
  std::string kept = header + "\n";
  size_t pos = text.find('\n');
  if (pos == std::string::npos || text.substr(0, pos) != header) return;  // another layout: start over
  while (pos != std::string::npos && pos + 1 < text.size()) {
    const size_t end = text.find('\n', pos + 1);
    line = text.substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
    pos = end;
    mudcrack::Sample k;
    if (!ParseSampleRow(m, line, loading_, &k) || k.time > s.time * (1 + 1e-12) + 1e-9) break;
    samples_.push_back(k);
    kept += line + "\n";
  }
  Status st = WriteFileAtomically(Path(kTimeseriesFile), kept);
  if (!st.ok()) {
    Report(kTimeseriesFile, st);
    return;
  }
  timeseries_ = std::fopen(Path(kTimeseriesFile).c_str(), "ab");
  if (timeseries_ == nullptr)
    Report(kTimeseriesFile, Status::IoError(Path(kTimeseriesFile) + ": cannot append (" + std::strerror(errno) + ")"));
}

void RunWriter::Impl::Start(const Model& m, const State& s) {
  if (started_) return;
  started_ = true;
  ScopeTimer timer(&writer_seconds_);
  wall_start_ = std::chrono::steady_clock::now();
  if (options_.from_case) {
    const OutputSpec& o = m.source.output;
    options_.hdf5 = o.hdf5;
    options_.png = o.png;
    options_.snapshot_w_pct = o.snapshot_w_pct;
    options_.crack_map_w_pct = o.crack_map_w_pct;
  }
  for (double w : options_.snapshot_w_pct) snapshot_targets_.push_back({w, false});
  for (double w : options_.crack_map_w_pct) map_targets_.push_back({w, false});
  loading_ = HasLoadColumns(m);
  png_ = options_.png;

  if (options_.resume) ResumeTimeseries(m, s);
  if (timeseries_ == nullptr) {  // a fresh run (or nothing could be continued)
    samples_.clear();
    timeseries_ = OpenTable(kTimeseriesFile, SampleHeader(loading_));
  }
  events_ = OpenTable(kEventsFile, EventHeader());
  FlushEvents(s);  // a resumed run's earlier breaks
  if (options_.hdf5) {
    Status st = Status::NotFound("");
    if (options_.resume) st = ResultFile::Reopen(Path(kResultFile), Path(kResultXdmfFile), m, s.time, &result_);
    if (st.ok()) {
      for (const SnapshotInfo& k : result_->snapshots())
        snapshots_.push_back({k.label, std::nan(""), 100.0 * k.w_mean, k.time_s / 3600.0});
    } else {
      if (st.code() != Status::Code::kNotFound) Report(kResultFile, st);
      result_.reset();
      Report(kResultFile, ResultFile::Create(Path(kResultFile), Path(kResultXdmfFile), m, &result_));
      Snapshot(m, s, "initial", std::nan(""));
    }
  }
  // targets the kept rows of a resumed run already passed
  for (const mudcrack::Sample& k : samples_) {
    for (Target& t : snapshot_targets_) t.done = t.done || 100.0 * k.w_mean <= t.w_pct;
    for (Target& t : map_targets_)
      if (!t.done && 100.0 * k.w_mean <= t.w_pct) {
        t.done = true;
        maps_.push_back({CrackMapFileName(t.w_pct), t.w_pct, 100.0 * k.w_mean, k.time / 3600.0});
      }
  }
}

void RunWriter::Impl::Sample(const Model& m, const State& s, const mudcrack::Sample& sample) {
  Start(m, s);
  ScopeTimer timer(&writer_seconds_);
  samples_.push_back(sample);
  WriteLine(&timeseries_, kTimeseriesFile, SampleRow(m, sample, loading_));
  FlushEvents(s);
  // snapshots and maps whose target w has been reached (one snapshot for all reached at once)
  const double w_pct = 100.0 * sample.w_mean;
  std::string label;
  double first_target = std::nan("");
  for (Target& t : snapshot_targets_)
    if (!t.done && w_pct <= t.w_pct) {
      t.done = true;
      label += (label.empty() ? "w=" : ",") + Pct(t.w_pct);
      if (std::isnan(first_target)) first_target = t.w_pct;
    }
  if (!label.empty()) Snapshot(m, s, label + "%", first_target);
  for (Target& t : map_targets_)
    if (!t.done && w_pct <= t.w_pct) {
      t.done = true;
      CrackMap(m, s, CrackMapFileName(t.w_pct), t.w_pct);
    }
}

void RunWriter::Impl::Break(const Model& m, const State& s) {
  Start(m, s);
  ScopeTimer timer(&writer_seconds_);
  FlushEvents(s);
}

void RunWriter::Impl::Finish(const Model& m, const State& s, const Status& status) {
  Start(m, s);
  ScopeTimer timer(&writer_seconds_);
  FlushEvents(s);
  // the final state, unless the last snapshot already shows it
  if (snapshots_.empty() || snapshots_.back().time_h != s.time / 3600.0) Snapshot(m, s, "final", std::nan(""));
  CrackMap(m, s, "crack_map_final.png", std::nan(""));
  if (result_ != nullptr) {
    const Status st = result_->WriteTables(m, s, samples_);
    if (!st.ok()) {
      Report(kResultFile, st);
      result_.reset();
    }
  }
  std::string text;
  try {
    text = SummaryJson(m, s, status).dump(2, ' ', false, Json::error_handler_t::replace);
  } catch (const std::exception& e) {
    Report(kSummaryFile, Status::Internal(std::string("cannot format the summary: ") + e.what()));
    return;
  }
  Report(kSummaryFile, WriteFileAtomically(Path(kSummaryFile), text + "\n"));
}

Json RunWriter::Impl::SummaryJson(const Model& m, const State& s, const Status& status) {
  mudcrack::Sample fin;
  analyzer_.Analyze(m, s, &fin);
  const MicrocrackTally& tally = analyzer_.TallyBreaks(s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  Json j;
  j["format"] = "mudcrack-summary-1";
  j["status"] = {{"code", CodeName(status.code())}, {"message", status.message()}};
  const std::string stopped_by = status.ok() ? StopCriterionReached(m, s) : "";
  j["stopped_by"] = stopped_by.empty() ? Json(nullptr) : Json(stopped_by);
  j["scene"] = m.scene;
  j["dimension"] = m.dimension;
  j["particles"] = {{"total", m.n_particles}, {"soil", m.n_soil}, {"boundary", m.n_particles - m.n_soil}};
  int64_t ss = 0, sb = 0;
  for (BondType t : m.bond_type) (t == BondType::kSoilSoil ? ss : sb) += 1;
  j["bonds"] = {{"total", m.n_bonds0()},
                {"soil_soil", ss},
                {"soil_boundary", sb},
                {"broken", static_cast<int64_t>(s.breaks.size())},
                {"intact", m.n_bonds0() - static_cast<int64_t>(s.breaks.size())}};

  // water balance in grams: initial − final = evaporated (to round-off)
  double water_now = 0.0;
  for (size_t i = 0; i < s.hydraulics.water.size(); ++i) water_now += s.hydraulics.water[i];
  const double g0 = WaterGrams(m, s.hydraulics.water_initial), g1 = WaterGrams(m, water_now);
  const double ge = WaterGrams(m, s.hydraulics.evaporated), gs = WaterGrams(m, s.hydraulics.shortfall);
  j["water"] = {{"initial_g", g0},
                {"final_g", g1},
                {"evaporated_g", ge},
                {"prescribed_g", ge + gs},
                {"evaporation_shortfall_g", gs},
                {"balance_error_g", g0 - g1 - ge},
                {"relative_balance_error", g0 > 0 ? (g0 - g1 - ge) / g0 : 0.0}};
  j["final"] = {{"time_h", s.time / 3600.0},
                {"w_mean_pct", 100.0 * fin.w_mean},
                {"w_top_pct", 100.0 * fin.w_top},
                {"w_bottom_pct", 100.0 * fin.w_bottom},
                {"blocks", fin.blocks},
                {"cif", fin.crack_intensity},
                {"tension_fraction", fin.tension_fraction},
                {"mean_tensile_force_n", fin.mean_tensile_force},
                {"mean_compressive_force_n", fin.mean_compressive_force},
                {"curling_mm", 1e3 * fin.curling}};
  j["initial_w_pct"] = 100.0 * m.soil.w0;

  // blocks and macro-cracks: the engine's crack history
  const CrackHistory& history = s.crack_history;
  Json rises = Json::array();
  for (const BlockRise& r : history.rises)
    rises.push_back({{"blocks", r.blocks},
                     {"break_index", r.break_index},
                     {"time_h", r.time / 3600.0},
                     {"w_mean_pct", 100.0 * r.w_mean},
                     {"x_mm", 1e3 * r.position.x()},
                     {"y_mm", 1e3 * r.position.y()},
                     {"z_mm", 1e3 * r.position.z()}});
  j["blocks"] = {{"initial", history.initial_blocks},
                 {"final", fin.blocks},
                 {"max", history.max_blocks},
                 {"min_block_particles", history.min_block_particles},
                 {"macro_depth_fraction", analyzer_.options().macro_depth_fraction},
                 {"network_particles", history.network_particles},
                 {"rises", rises}};
  j["first_macro_crack"] = history.rises.empty() ? Json(nullptr) : rises[0];
  const double depth_fraction = analyzer_.options().macro_depth_fraction;
  const std::string upper = depth_fraction == 0.5 ? "upper half" : "upper macro_depth_fraction";
  j["first_macro_crack_criterion"] =
      "first bond break after which the block network has more blocks than the initial network, i.e. the first "
      "crack that cuts through the upper part of the layer. Block network: the soil particles whose initial "
      "centre lies in the " + upper + " of the layer's depth (z0 >= z_top - macro_depth_fraction "
      "(z_top - z_bottom), z_top / z_bottom the highest / lowest initial soil centre; network_particles of "
      "them), joined by intact soil-soil bonds between two of them; a block is a component of at least "
      "min_block_particles of them (>= 1 % of the network and >= 20 particles). w is the sample mean at that "
      "break";

  // micro-cracks by type and mode
  auto modes = [&](BondType t) {
    return Json{{"tensile", tally.At(t, BreakMode::kTensile)},
                {"shear", tally.At(t, BreakMode::kShear)},
                {"mixed", tally.At(t, BreakMode::kMixed)},
                {"unclassified", tally.At(t, BreakMode::kNone)}};
  };
  j["microcracks"] = {{"total", tally.Total()},
                      {"soil_soil", tally.ByType(BondType::kSoilSoil)},
                      {"soil_boundary", tally.ByType(BondType::kSoilBoundary)},
                      {"by_mode",
                       {{"tensile", tally.ByMode(BreakMode::kTensile)},
                        {"shear", tally.ByMode(BreakMode::kShear)},
                        {"mixed", tally.ByMode(BreakMode::kMixed)},
                        {"unclassified", tally.ByMode(BreakMode::kNone)}}},
                      {"soil_soil_by_mode", modes(BondType::kSoilSoil)},
                      {"soil_boundary_by_mode", modes(BondType::kSoilBoundary)},
                      {"mode_rule", BreakModeRule()}};

  // mechanics scenes: peak load
  if (loading_ && !samples_.empty()) {
    const auto peak = std::max_element(samples_.begin(), samples_.end(), [](const auto& a, const auto& b) {
      return std::abs(a.load) < std::abs(b.load);
    });
    j["loading"] = {{"peak_load_n", peak->load},
                    {"displacement_at_peak_mm", 1e3 * peak->displacement},
                    {"final_load_n", samples_.back().load},
                    {"final_displacement_mm", 1e3 * samples_.back().displacement}};
  }

  j["steps"] = {{"hydraulic", s.counters.hydraulic_steps},
                {"mechanical", s.counters.mechanical_steps},
                {"relaxations", s.counters.relaxations},
                {"unconverged_relaxations", s.counters.unconverged_relaxations},
                {"fire_restarts", s.counters.fire_restarts},
                // a relaxation that reaches the cap is unconverged by design in the capped presets: what
                // it left unsettled carries into the next one; the end state's ratio says what is left,
                // against the fixed force scale (the mean soil particle weight, or without gravity the mean
                // bond capacity; physics.md §6), which the bond forces of a dried sample exceed by orders
                // of magnitude
                {"relax_max_steps", m.motion.relax_max_steps},
                {"relax_tolerance", m.motion.relax_tolerance},
                {"final_unbalanced_ratio", s.mech.unbalanced},
                {"force_scale_n", s.force_scale}};
  j["wall_seconds"] = wall;
  Json stages = Json::object(), calls = Json::object();
  if (profile_ != nullptr)
    for (int k = 0; k < static_cast<int>(StageType::kCount); ++k) {
      stages[StageName(static_cast<StageType>(k))] = profile_->seconds[k];
      calls[StageName(static_cast<StageType>(k))] = profile_->calls[k];
    }
  j["stage_seconds"] = stages;
  j["stage_calls"] = calls;
  j["output_writer_seconds"] = writer_seconds_;  // this writer's callbacks, up to the summary
  j["hydraulics"] = {{"law", m.source.hydraulics.law},
                     {"alpha", m.source.hydraulics.alpha},
                     {"alpha_unit", m.source.hydraulics.alpha_unit},
                     {"alpha_per_m", m.hydraulics.alpha_per_m},
                     {"saturation_guard", m.hydraulics.saturation_guard}};
  j["saturation_guard"] = m.hydraulics.saturation_guard;

  // what was written
  auto listed = [](const std::vector<Written>& v) {
    Json a = Json::array();
    for (const Written& w : v)
      a.push_back({{"name", w.name},
                   {"target_w_pct", Number(w.target_w_pct)},
                   {"w_mean_pct", w.w_mean_pct},
                   {"time_h", w.time_h}});
    return a;
  };
  Json missed = Json::array();
  for (const Target& t : map_targets_)
    if (!t.done) missed.push_back(t.w_pct);
  Json missed_snap = Json::array();
  for (const Target& t : snapshot_targets_)
    if (!t.done) missed_snap.push_back(t.w_pct);
  j["outputs"] = {{"timeseries_rows", static_cast<int64_t>(samples_.size())},
                  {"event_rows", event_rows_},
                  {"snapshots", listed(snapshots_)},
                  {"crack_maps", listed(maps_)},
                  {"snapshot_w_pct_not_reached", missed_snap},
                  {"crack_map_w_pct_not_reached", missed}};
  j["output_errors"] = errors_;

  // the case
  Json c;
  if (!options_.case_json.empty()) c = Json::parse(options_.case_json, nullptr, false);
  if (c.is_discarded() || c.is_null()) c = CaseToJsonObject(m.source);
  j["case"] = c;
  return j;
}

Status RunWriter::Create(const std::string& dir, const StageProfile* profile, std::unique_ptr<RunWriter>* out,
                         const RunOutputOptions& options) {
  Status st = EnsureDirectory(dir);
  if (!st.ok()) return st;
  out->reset(new RunWriter(std::make_unique<Impl>(dir, profile, options)));
  return Status::Ok();
}

RunWriter::RunWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunWriter::~RunWriter() = default;

void RunWriter::OnStart(const Model& m, const State& s) { impl_->Start(m, s); }
void RunWriter::OnSample(const Model& m, const State& s, const Sample& sample) { impl_->Sample(m, s, sample); }
void RunWriter::OnBreak(const Model& m, const State& s, const BreakEvent& e) { impl_->Break(m, s); }
void RunWriter::OnFinish(const Model& m, const State& s, const Status& status) { impl_->Finish(m, s, status); }

const Status& RunWriter::status() const { return impl_->status(); }
const std::string& RunWriter::dir() const { return impl_->dir(); }

}  // namespace mudcrack
