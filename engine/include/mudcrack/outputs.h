// RunWriter: the output directory of one run, written while it runs, as an Observer.
//
//   summary.json     what the run was and what came out (written at OnFinish, atomically): counts of
//                    particles and bonds, water initial/final/evaporated and the evaporation shortfall,
//                    first macro-crack, blocks, micro-cracks by type and mode, steps, wall and
//                    per-stage seconds, the saturation guard used, the outputs written, the case
//   timeseries.csv   one row per OnSample (columns in engine/src/io/tables.h), flushed per row
//   events.csv       one row per bond break, in the order of State::breaks
//   result.h5 + result.xmf   particle and bond snapshots for ParaView: initial, at every
//                    output.snapshot_w_pct, final; the time series and events as tables at the end
//   crack_map_w<W>.png, crack_map_final.png   top views at output.crack_map_w_pct and at the end
//
// A snapshot or crack map "at w" is taken at the first sample whose mean w is at or below w.
//
// First macro-crack: the first bond break that cuts through the upper part of the layer, i.e. after
// which the block network — the soil particles whose initial centre lies in the upper half of the
// layer's depth (CrackAnalysisOptions::macro_depth_fraction = 0.5), joined by intact soil–soil bonds
// between two of them — holds more soil blocks (components of ≥ 1 % of those particles and ≥ 20 of
// them, see step/crack_analysis.h) than the initial network. The engine records it with every later
// rise of the block count (State::crack_history, engine/src/step/crack_history.h): detected at a
// sample and pinned to the exact break by bisection over the break list; its w is that break's
// sample-mean w. The writer writes the history out as it is. summary.json gives the fraction and the network's size
// (blocks.macro_depth_fraction, blocks.network_particles).
//
// Errors: Create fails with a Status naming the directory when it cannot be made or written. A
// failure while writing (disk full, removed directory) never stops the run or crashes: that output
// stops, the others go on, the first error is kept in status() and every error is listed in
// summary.json ("output_errors").
//
// Thread safety: callbacks on the simulation's thread only. The writer reads the StageProfile given
// at construction (not owned; may be null) when it writes the summary.
#ifndef MUDCRACK_OUTPUTS_H_
#define MUDCRACK_OUTPUTS_H_

#include <memory>
#include <string>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/observer.h"
#include "mudcrack/stages.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

inline constexpr const char* kSummaryFile = "summary.json";
inline constexpr const char* kTimeseriesFile = "timeseries.csv";
inline constexpr const char* kEventsFile = "events.csv";
inline constexpr const char* kResultFile = "result.h5";
inline constexpr const char* kResultXdmfFile = "result.xmf";

struct RunOutputOptions {
  bool from_case = true;               // take the fields below from the model's case at OnStart
  bool hdf5 = true;                    // result.h5 + result.xmf
  bool png = true;                     // crack maps
  std::vector<double> snapshot_w_pct;  // snapshot targets, mean w [%]
  std::vector<double> crack_map_w_pct; // crack-map targets, mean w [%]
  std::string case_json;               // the case as JSON text for summary.json ("": the writer's own)
  // A run resumed from a checkpoint into the directory of its first part: keep the time-series rows
  // and snapshots up to the resumed state's time (drop later ones, written after the checkpoint),
  // rewrite events.csv from the state's break list, and count targets already reached as done.
  bool resume = false;
};

// The crack-map file name for a target water content, e.g. 120 → "crack_map_w120.png".
std::string CrackMapFileName(double w_pct);

class RunWriter : public Observer {
 public:
  // Makes `dir` (and parents) if needed and checks that files can be created in it.
  static Status Create(const std::string& dir, const StageProfile* profile, std::unique_ptr<RunWriter>* out,
                       const RunOutputOptions& options = RunOutputOptions());
  ~RunWriter() override;

  // OnStart truncates and starts the files (a second OnStart is ignored); OnSample appends a row and
  // takes due snapshots and maps; OnBreak appends the new events; OnFinish writes the final snapshot,
  // map, tables and summary.json (again on a later OnFinish).
  void OnStart(const Model& m, const State& s) override;
  void OnSample(const Model& m, const State& s, const Sample& sample) override;
  void OnBreak(const Model& m, const State& s, const BreakEvent& e) override;
  void OnFinish(const Model& m, const State& s, const Status& status) override;

  // OK, or the first output error.
  const Status& status() const;
  const std::string& dir() const;

  class Impl;

 private:
  explicit RunWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mudcrack

#endif  // MUDCRACK_OUTPUTS_H_
