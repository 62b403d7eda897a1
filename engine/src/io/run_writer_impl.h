// RunWriter::Impl, shared by the files of the run writer: run_writer.cpp (the observer callbacks, the
// snapshots and crack maps), run_tables.cpp (timeseries.csv and events.csv) and run_summary.cpp
// (summary.json). Internal to the engine; the contract is mudcrack/outputs.h.
#ifndef MUDCRACK_IO_RUN_WRITER_IMPL_H_
#define MUDCRACK_IO_RUN_WRITER_IMPL_H_

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/file_util.h"
#include "io/result_file.h"
#include "mudcrack/outputs.h"
#include "step/crack_analysis.h"

namespace mudcrack {

using Json = nlohmann::ordered_json;  // keys in the order written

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
  void Break(const Model& m, const State& s, const BreakEvent& e);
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
    Json observables = nullptr;  // a snapshot's observables (run_summary.cpp's ObservablesJson)
  };

  void Report(const char* channel, const Status& st);
  std::string Path(const std::string& name) const { return JoinPath(dir_, name); }
  std::FILE* OpenTable(const char* name, const std::string& header);
  void WriteLine(std::FILE** f, const char* name, const std::string& line);
  // writes the breaks not yet written, up to (not including) index `end` (all of them by default)
  void FlushEvents(const State& s, size_t end = static_cast<size_t>(-1));
  void ResumeTimeseries(const Model& m, const State& s);
  void Snapshot(const Model& m, const State& s, const std::string& label, double target_w_pct);
  void CrackMap(const Model& m, const State& s, const std::string& file, double target_w_pct);
  // a resumed run's kept snapshot: the target its label names (NaN: initial/final)
  double SnapshotTarget(const std::string& label) const;
  // summary.json (run_summary.cpp): the whole document, and its sections that list this writer's files
  Json SummaryJson(const Model& m, const State& s, const Status& status);
  Json OutputsJson() const;
  // the observables of observables.h for one state, and their definitions (run_summary.cpp)
  Json ObservablesJson(const Model& m, const State& s);
  static Json ObservablesDefinitions();
  static constexpr int kDepthBins = 10;
  Json CaseJson(const Model& m) const;

  std::string dir_;
  const StageProfile* profile_;
  RunOutputOptions options_;
  Status first_error_;
  std::vector<std::string> errors_;
  bool started_ = false;
  bool loading_ = false;
  std::chrono::steady_clock::time_point wall_start_;
  double cpu_start_ = 0.0;  // the process's CPU seconds at Start (util/cpu_time.h)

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

// Adds the wall time of a scope to *total.

// Adds the wall time of a scope to *total.
class ScopeTimer {
 public:
  explicit ScopeTimer(double* total) : total_(total), t0_(std::chrono::steady_clock::now()) {}
  ~ScopeTimer() { *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

 private:
  double* total_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace mudcrack

#endif  // MUDCRACK_IO_RUN_WRITER_IMPL_H_
