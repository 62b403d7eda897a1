// Calibration: fit free case parameters (scalar fields, or scale factors on whole tables) so that runs
// reproduce measured targets. A calibration is a short script of named steps over a spec resolved once
// (its experiments are complete cases) and a log of evaluations that is also its checkpoint:
//   1. an optimiser (NLopt, derivative-free, bounded: calibration/optimizer.cpp) proposes a point x;
//   2. the point is looked up in the log (a resumed calibration replays what it already measured);
//   3. otherwise an Evaluator measures it: every experiment at every packing seed, runs in parallel
//      (calibration/engine_evaluator.cpp), each target's observable read from the run's outputs
//      (calibration/observables.cpp);
//   4. the objective is Σ weight · residual², residual = (mean over seeds − value) / tolerance, a run that
//      cannot produce the observable charged an explicit penalty (calibration/objective.cpp);
//   5. the evaluation is appended to calibration.csv (flushed and synced: the checkpoint);
// and at the end calibration.json (the best point with its seed scatter) and the SVG plots are written.
// The JSON spec (mudcrack.v1.Calibration) is read and resolved by proto/convert/calibration_convert.h.
#ifndef MUDCRACK_CALIBRATION_H_
#define MUDCRACK_CALIBRATION_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/status.h"

namespace mudcrack {

enum class ParameterScale { kLinear, kLog };

// A free parameter: a scalar case field, or a factor on every y value of a case table.
struct CalibrationParameter {
  std::string name;         // its column in calibration.csv
  std::string field;        // a numeric case field path ("bond.mould_strength_factor"), or
  std::string table_scale;  // a table field path whose y values are multiplied ("bond.tensile_strength_kpa")
  double lower = 0.0, upper = 0.0;
  double initial = 0.0;     // the first point; NaN: the middle of the range (geometric for log)
  ParameterScale scale = ParameterScale::kLinear;
};

// The runs a target is measured on: one case at several packing seeds.
struct CalibrationExperiment {
  std::string name;
  CaseSpec base;             // the resolved case (preset, file and --set overrides applied)
  int seeds = 1;             // packing seeds first_seed .. first_seed + seeds − 1
  uint64_t first_seed = 1;
};

// An observable of a run, its target value and how far from it is one unit of residual.
struct CalibrationTarget {
  std::string name;
  std::string experiment;    // CalibrationExperiment::name
  std::string observable;    // observables.h syntax, e.g. "summary.first_macro_crack.w_mean_pct"
  double value = 0.0;
  double tolerance = 1.0;    // > 0, in the observable's unit
  double weight = 1.0;       // ≥ 0
  double missing_penalty = 10.0;  // residual charged for a seed whose run cannot produce the observable
};

struct CalibrationBudget {
  int max_evaluations = 20;   // points measured (replayed ones included)
  double max_wall_s = 0.0;    // wall time spent measuring, summed over resumes (0: off)
  int threads = 0;            // engine threads for all parallel runs together (0: all cores)
  double run_max_wall_s = 0;  // a run's own wall limit, stop.max_wall_s (0: the case's)
};

struct CalibrationSpec {
  std::string name;
  std::string algorithm = "sbplx";  // calibration/optimizer.cpp: sbplx | neldermead | bobyqa | cobyla | direct-l
  double initial_step = 0.25;       // the optimiser's first step, as a fraction of each parameter's range
  std::vector<CalibrationParameter> parameters;
  std::vector<CalibrationExperiment> experiments;
  std::vector<CalibrationTarget> targets;
  CalibrationBudget budget;
  std::string source_json;          // the spec as given, recorded in calibration.json
};

// Every problem in a resolved spec, each with its JSON path ("parameters[1].upper"). Empty: valid.
std::vector<FieldViolation> ValidateCalibration(const CalibrationSpec& spec);

// The names of the optimisers a spec may choose.
std::vector<std::string> CalibrationAlgorithms();

// The case one run of an evaluation measures: the experiment's case with the point's parameters applied
// and the seed set. Parameters were validated to name a numeric field or a table.
CaseSpec CaseAtPoint(const CalibrationSpec& spec, const CalibrationExperiment& experiment,
                     const std::vector<double>& x, uint64_t seed);

// What one evaluation measured: for each target (in spec order), each seed's observable (nullopt: that
// run could not produce it), and the runs that failed.
struct Measurement {
  std::vector<std::vector<std::optional<double>>> per_seed;  // [target][seed]
  std::vector<std::string> failures;                         // "experiment seed N: why"
  std::string spec_error;    // set: the spec asks for what no run has (an unknown summary key or column)
  double wall_s = 0.0;
};

// One run of an evaluation as an Evaluator got it: which experiment and seed, and either why it gave no
// outputs or its summary.json and timeseries.csv.
struct RunOutputs {
  size_t experiment = 0;     // index into CalibrationSpec::experiments
  uint64_t seed = 1;
  std::string failure;       // "" when the run gave its outputs
  std::string summary, timeseries;
};

// The measurement of an evaluation from its runs' outputs: each target's observable read from each run
// of its experiment (in the order given), a failed run noted in `failures` and its values nullopt, an
// observable naming what no run has set as spec_error. wall_s is left 0.
Measurement MeasurementFromRuns(const CalibrationSpec& spec, const std::vector<RunOutputs>& runs);

// Measures points. The engine implementation runs the cases; tests give analytic ones.
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Measures x (physical parameter values, spec order). `index` numbers the evaluation from 0.
  virtual Measurement Measure(const std::vector<double>& x, int index) = 0;
};

// Runs the experiments with the engine, `threads` in all: as many runs at once as there are threads (at
// most the runs of one evaluation), the threads shared among them. Each run writes its outputs to
// runs_dir/eNNNN/<experiment>-s<seed>/; a run already there whose case.json is the one wanted and whose
// summary says ok is read back instead of rerun. keep_runs false removes a run's directory after reading.
std::unique_ptr<Evaluator> MakeEngineEvaluator(const CalibrationSpec& spec, std::string runs_dir, int threads,
                                               bool keep_runs, const std::atomic<bool>* cancel);

// One row of calibration.csv.
struct EvaluationRecord {
  int index = 0;
  std::vector<double> x;                       // physical parameter values
  std::vector<double> mean, sd;                // per target over the seeds that produced it (NaN: none;
                                               // sd NaN with fewer than two: the sample sd is undefined)
  std::vector<int> missing;                    // per target: seeds that could not produce it
  std::vector<double> residual;                // per target, penalties included
  double objective = 0.0;
  double wall_s = 0.0;
  std::string failures;                        // "; "-joined
  Measurement measurement;                     // the per-seed values (not in the CSV: in calibration.json
                                               // for the best point; replayed rows keep only mean/sd)
};

// The objective of a measurement (calibration/objective.cpp).
EvaluationRecord ScoreMeasurement(const CalibrationSpec& spec, int index, const std::vector<double>& x,
                                  const Measurement& m);

struct CalibrationOptions {
  std::string out_dir;                 // calibration.csv, calibration.json, plots, runs/
  bool resume = true;                  // read calibration.csv there and replay it
  std::function<void(const EvaluationRecord&, bool replayed)> on_evaluation;  // progress (optional)
  const std::atomic<bool>* cancel = nullptr;  // set: stop after the evaluation in progress
};

struct CalibrationOutcome {
  std::vector<EvaluationRecord> evaluations;  // every one, replayed included, in order
  int best = -1;                              // index into evaluations (−1: none)
  int replayed = 0;
  std::string stop_reason;                    // "max_evaluations", "max_wall_s", "converged", "cancelled"
};

// Runs the calibration to its budget with `evaluator`, resuming from out_dir/calibration.csv, and writes
// calibration.csv, calibration.json and the plots.
Status RunCalibration(const CalibrationSpec& spec, Evaluator* evaluator, const CalibrationOptions& options,
                      CalibrationOutcome* outcome);

}  // namespace mudcrack

#endif  // MUDCRACK_CALIBRATION_H_
