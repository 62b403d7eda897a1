// RunCalibration: the calibration's script (mudcrack/calibration.h): replay the log, let the optimiser
// propose points, measure the new ones, log each, then write calibration.json and the plots.
#include <cmath>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "calibration/calibration_report.h"
#include "calibration/evaluation_log.h"
#include "calibration/optimizer.h"
#include "io/file_util.h"
#include "mudcrack/calibration.h"

namespace mudcrack {
namespace {

namespace fs = std::filesystem;

constexpr double kStoppedObjective = 1e300;  // returned to the optimiser for a point it will not use

// The spec without its budget: a resumed calibration may be given more evaluations or time, nothing else.
std::string WithoutBudget(const std::string& json) {
  nlohmann::json j = nlohmann::json::parse(json.empty() ? "{}" : json, nullptr, false);
  if (j.is_object()) j.erase("budget");
  return j.dump();
}

// The directory holds this spec's calibration, or none: the spec is recorded there on the first run and
// must match (apart from the budget) on a resume.
Status CheckOrRecordSpec(const fs::path& dir, const CalibrationSpec& spec, bool resume) {
  const fs::path recorded = dir / "calibration_spec.json";
  if (resume && fs::exists(recorded) && WithoutBudget(ReadWholeFile(recorded.string())) != WithoutBudget(spec.source_json))
    return Status::InvalidArgument(dir.string() + " holds a calibration of another spec (only its budget may change "
                                   "on a resume): choose another output directory, or --fresh to start over");
  return WriteFileAtomically(recorded.string(), spec.source_json.empty() ? "{}\n" : spec.source_json);
}

}  // namespace

Status RunCalibration(const CalibrationSpec& spec, Evaluator* evaluator, const CalibrationOptions& options,
                      CalibrationOutcome* outcome) {
  *outcome = CalibrationOutcome{};
  const fs::path dir = options.out_dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::IoError("cannot make " + dir.string() + ": " + ec.message());
  const fs::path csv = dir / "calibration.csv";
  if (!options.resume) fs::remove(csv, ec);
  if (Status s = CheckOrRecordSpec(dir, spec, options.resume); !s.ok()) return s;

  std::vector<EvaluationRecord> logged;
  if (Status s = ReadEvaluationLog(csv.string(), spec, &logged); !s.ok()) return s;
  std::map<std::vector<double>, EvaluationRecord> measured;
  for (const EvaluationRecord& r : logged) measured.emplace(r.x, r);
  std::unique_ptr<EvaluationLog> log;
  if (Status s = EvaluationLog::Open(csv.string(), spec, logged, &log); !s.ok()) return s;

  // The initial point's unit coordinates; a coordinate the optimiser leaves there maps back to the
  // initial value exactly, not through the round-off of the log mapping.
  std::vector<double> u0;
  const std::vector<double> x0 = InitialPoint(spec);
  for (size_t k = 0; k < spec.parameters.size(); ++k) u0.push_back(ToUnit(spec.parameters[k], x0[k]));

  double wall_spent = 0.0;
  Status failure;
  auto objective = [&](const std::vector<double>& u, bool* stop) -> double {
    std::vector<double> x;
    for (size_t k = 0; k < spec.parameters.size(); ++k)
      x.push_back(u[k] == u0[k] ? x0[k] : FromUnit(spec.parameters[k], u[k]));
    const int index = static_cast<int>(outcome->evaluations.size());
    if (auto it = measured.find(x); it != measured.end()) {  // replayed from the log
      EvaluationRecord r = it->second;
      r.index = index;
      wall_spent += r.wall_s;
      ++outcome->replayed;
      outcome->evaluations.push_back(r);
      if (options.on_evaluation) options.on_evaluation(r, true);
      return r.objective;
    }
    const bool cancelled = options.cancel != nullptr && options.cancel->load();
    if (cancelled || (spec.budget.max_wall_s > 0 && wall_spent >= spec.budget.max_wall_s)) {
      outcome->stop_reason = cancelled ? "cancelled" : "max_wall_s";
      *stop = true;
      return kStoppedObjective;
    }
    const Measurement m = evaluator->Measure(x, index);
    if (!m.spec_error.empty()) {
      failure = Status::InvalidArgument(m.spec_error);
      *stop = true;
      return kStoppedObjective;
    }
    if (options.cancel != nullptr && options.cancel->load()) {  // cut short: not a measurement
      outcome->stop_reason = "cancelled";
      *stop = true;
      return kStoppedObjective;
    }
    EvaluationRecord r = ScoreMeasurement(spec, index, x, m);
    if (Status s = log->Append(r); !s.ok()) {
      failure = s;
      *stop = true;
      return kStoppedObjective;
    }
    measured.emplace(x, r);
    wall_spent += r.wall_s;
    outcome->evaluations.push_back(r);
    if (options.on_evaluation) options.on_evaluation(r, false);
    return r.objective;
  };

  std::string message;
  const OptimizerStop stop = Minimize(spec.algorithm, u0, spec.initial_step, spec.budget.max_evaluations, objective, &message);
  if (outcome->stop_reason.empty())
    outcome->stop_reason = stop == OptimizerStop::kMaxEvaluations ? "max_evaluations"
                           : stop == OptimizerStop::kConverged    ? "converged"
                                                                  : "stopped";
  if (!message.empty()) outcome->stop_reason += " (" + message + ")";

  for (size_t k = 0; k < outcome->evaluations.size(); ++k)
    if (outcome->best < 0 || outcome->evaluations[k].objective < outcome->evaluations[outcome->best].objective)
      outcome->best = static_cast<int>(k);
  if (Status s = WriteFileAtomically((dir / "calibration.json").string(), CalibrationJson(spec, *outcome)); !s.ok()) return s;
  if (Status s = WriteFileAtomically((dir / "calibration_objective.svg").string(), ObjectivePlotSvg(spec, *outcome)); !s.ok()) return s;
  if (Status s = WriteFileAtomically((dir / "calibration_targets.svg").string(), TargetsPlotSvg(spec, *outcome)); !s.ok()) return s;
  return failure;
}

}  // namespace mudcrack
