// RunWriter: the run's output directory — time series, events, snapshots, crack maps and the
// summary — written from observer callbacks (contract in mudcrack/outputs.h). This file holds the
// callbacks and the snapshots and crack maps; the tables are in run_tables.cpp, the summary in
// run_summary.cpp.
#include <cmath>
#include <cstdio>
#include <functional>
#include <utility>

#include "io/crack_map.h"
#include "io/run_writer_impl.h"
#include "io/tables.h"
#include "util/cpu_time.h"

namespace mudcrack {
namespace {

std::string Pct(double w_pct) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", w_pct);
  return buf;
}

}  // namespace

std::string CrackMapFileName(double w_pct) { return "crack_map_w" + Pct(w_pct) + ".png"; }

void RunWriter::Impl::Snapshot(const Model& m, const State& s, const std::string& label, double target_w_pct) {
  if (result_ == nullptr) return;
  const double w = MeanWaterContent(m, s);
  Json observables = ObservablesJson(m, s);
  const Status st = result_->AddSnapshot(m, s, label, w, observables.dump());
  if (!st.ok()) {
    Report(kResultFile, st);
    result_.reset();
    return;
  }
  snapshots_.push_back({label, target_w_pct, 100.0 * w, s.time / 3600.0, std::move(observables)});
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

// The first target w of a snapshot labelled "w=<target>[,<target>…]%" (as Sample labels them), the
// configured value itself; NaN for the initial and final snapshots.
double RunWriter::Impl::SnapshotTarget(const std::string& label) const {
  for (const Target& t : snapshot_targets_) {
    const std::string head = "w=" + Pct(t.w_pct);
    if (label.compare(0, head.size(), head) == 0 && label.size() > head.size() &&
        (label[head.size()] == ',' || label[head.size()] == '%'))
      return t.w_pct;
  }
  return std::nan("");
}

void RunWriter::Impl::Start(const Model& m, const State& s) {
  if (started_) return;
  started_ = true;
  ScopeTimer timer(&writer_seconds_);
  wall_start_ = std::chrono::steady_clock::now();
  cpu_start_ = ProcessCpuSeconds();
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
        snapshots_.push_back({k.label, SnapshotTarget(k.label), 100.0 * k.w_mean, k.time_s / 3600.0,
                              k.observables.empty() ? Json(nullptr) : Json::parse(k.observables, nullptr, false)});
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
        if (png_) maps_.push_back({CrackMapFileName(t.w_pct), t.w_pct, 100.0 * k.w_mean, k.time / 3600.0});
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

void RunWriter::Impl::Break(const Model& m, const State& s, const BreakEvent& e) {
  Start(m, s);
  ScopeTimer timer(&writer_seconds_);
  // up to e only: the driver stamps each break's time and w just before reporting it, so a later
  // break of the same step is not final yet (it is written when reported, or at the next sample)
  const std::less<const BreakEvent*> before;  // a total order, also for a pointer from elsewhere
  const bool in_list = !s.breaks.empty() && !before(&e, s.breaks.data()) && before(&e, s.breaks.data() + s.breaks.size());
  FlushEvents(s, in_list ? static_cast<size_t>(&e - s.breaks.data()) + 1 : s.breaks.size());
}

void RunWriter::Impl::Finish(const Model& m, const State& s, const Status& status) {
  Start(m, s);
  ScopeTimer timer(&writer_seconds_);
  FlushEvents(s);
  // the final state, unless the last snapshot already shows it
  if (snapshots_.empty() || snapshots_.back().time_h != s.time / 3600.0) Snapshot(m, s, kFinalSnapshotLabel, std::nan(""));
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
void RunWriter::OnBreak(const Model& m, const State& s, const BreakEvent& e) { impl_->Break(m, s, e); }
void RunWriter::OnFinish(const Model& m, const State& s, const Status& status) { impl_->Finish(m, s, status); }

const Status& RunWriter::status() const { return impl_->status(); }
const std::string& RunWriter::dir() const { return impl_->dir(); }

}  // namespace mudcrack
