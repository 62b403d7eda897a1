// Calibration studies: their progress as stored, and the driver threads that run their optimisers
// (see study_calibration.h).
#include "study_calibration.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "calibration_convert.h"
#include "study_evaluator.h"

namespace mudcrack::server {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// NaN is stored as null (JSON has no NaN) and read back as NaN.
double Number(const json& j) { return j.is_number() ? j.get<double>() : kNaN; }
json Numbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? json(x) : json(nullptr));
  return a;
}
std::vector<double> NumbersOf(const json& j) {
  std::vector<double> v;
  if (j.is_array())
    for (const json& x : j) v.push_back(Number(x));
  return v;
}
json FiniteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

CalibrationState InitialCalibrationState(const CalibrationSpec& spec) {
  CalibrationState s;
  s.max_evaluations = spec.budget.max_evaluations;
  for (const CalibrationParameter& p : spec.parameters) s.parameters.push_back(p.name);
  for (const CalibrationTarget& t : spec.targets) {
    CalibrationState::Target target;
    target.name = t.name;
    target.value = t.value;
    target.tolerance = t.tolerance;
    target.mean = target.sd = target.residual = kNaN;
    s.targets.push_back(target);
  }
  return s;
}

void RecordEvaluation(const EvaluationRecord& r, CalibrationState* s) {
  ++s->evaluations;
  if (s->best >= 0 && !(r.objective < s->best_objective)) return;
  s->best = r.index;
  s->best_objective = r.objective;
  s->best_x = r.x;
  for (size_t t = 0; t < s->targets.size(); ++t) {
    CalibrationState::Target& target = s->targets[t];
    target.mean = t < r.mean.size() ? r.mean[t] : kNaN;
    target.sd = t < r.sd.size() ? r.sd[t] : kNaN;
    target.missing = t < r.missing.size() ? r.missing[t] : 0;
    target.residual = t < r.residual.size() ? r.residual[t] : kNaN;
    target.seeds.clear();
    if (t < r.measurement.per_seed.size())
      for (const std::optional<double>& v : r.measurement.per_seed[t]) target.seeds.push_back(v ? *v : kNaN);
  }
}

std::string CalibrationStateToJson(const CalibrationState& s) {
  json j = {{"evaluations", s.evaluations}, {"max_evaluations", s.max_evaluations}, {"best", s.best},
            {"best_objective", FiniteOrNull(s.best_objective)}, {"parameters", s.parameters},
            {"best_x", Numbers(s.best_x)}, {"finished", s.finished}, {"stop_reason", s.stop_reason},
            {"error", s.error}, {"targets", json::array()}};
  for (const CalibrationState::Target& t : s.targets)
    j["targets"].push_back({{"name", t.name}, {"value", t.value}, {"tolerance", t.tolerance}, {"mean", FiniteOrNull(t.mean)},
                            {"sd", FiniteOrNull(t.sd)}, {"missing", t.missing}, {"residual", FiniteOrNull(t.residual)},
                            {"seeds", Numbers(t.seeds)}});
  return j.dump();
}

bool CalibrationStateFromJson(const std::string& text, CalibrationState* out) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("evaluations")) return false;
  CalibrationState s;
  s.evaluations = j.value("evaluations", 0);
  s.max_evaluations = j.value("max_evaluations", 0);
  s.best = j.value("best", -1);
  s.best_objective = Number(j.value("best_objective", json()));
  s.parameters = j.value("parameters", std::vector<std::string>{});
  s.best_x = NumbersOf(j.value("best_x", json()));
  s.finished = j.value("finished", false);
  s.stop_reason = j.value("stop_reason", std::string());
  s.error = j.value("error", std::string());
  for (const json& t : j.value("targets", json::array())) {
    CalibrationState::Target target;
    target.name = t.value("name", std::string());
    target.value = Number(t.value("value", json()));
    target.tolerance = Number(t.value("tolerance", json()));
    target.mean = Number(t.value("mean", json()));
    target.sd = Number(t.value("sd", json()));
    target.missing = t.value("missing", 0);
    target.residual = Number(t.value("residual", json()));
    target.seeds = NumbersOf(t.value("seeds", json()));
    s.targets.push_back(std::move(target));
  }
  *out = std::move(s);
  return true;
}

JobState CalibrationStudyState(const CalibrationState& s) {
  if (!s.finished) return JobState::kRunning;
  if (!s.error.empty()) return JobState::kFailed;
  return s.stop_reason.rfind("cancelled", 0) == 0 ? JobState::kCancelled : JobState::kSucceeded;
}

std::string StudyDirectory(const std::string& studies_dir, int64_t id) {
  return (fs::path(studies_dir) / std::to_string(id)).string();
}

Status CalibrationSpecOfStudy(const StudyRecord& study, CalibrationSpec* spec, int* priority) {
  const json plan = json::parse(study.plan_json, nullptr, false);
  if (!plan.is_object() || !plan.contains("spec"))
    return Status::InvalidArgument("study " + std::to_string(study.id) + " holds no calibration spec");
  *priority = plan.value("priority", 0);
  std::vector<FieldViolation> problems;
  const Status st = ResolveCalibration(plan["spec"].dump(), ".", spec, &problems);
  if (st.ok()) return st;
  return Status::InvalidArgument("the stored spec of study " + std::to_string(study.id) + " no longer resolves: " +
                                 (problems.empty() ? st.message() : problems.front().field + ": " + problems.front().description));
}

void CancelStudyChildren(JobService* jobs, const User& user, const std::vector<JobRecord>& children) {
  for (const JobRecord& c : children) {
    if (IsFinal(c.state)) continue;
    JobRecord after;
    ServiceStatus st = jobs->Cancel(user, c.id, &after);
    // a child that ended meanwhile is not an error of the study's cancel
    if (!st.ok() && st.code != ErrorCode::kFailedPrecondition)
      spdlog::warn("study {}: cancel of child job {} failed: {}", c.study_id, c.id, st.ToString());
  }
}

CalibrationDrivers::CalibrationDrivers(JobService* jobs, MetadataStore* store, std::string jobs_dir, std::string studies_dir)
    : jobs_(jobs), store_(store), jobs_dir_(std::move(jobs_dir)), studies_dir_(std::move(studies_dir)) {}

CalibrationDrivers::~CalibrationDrivers() { Shutdown(); }

void CalibrationDrivers::Start(const StudyRecord& study) {
  std::lock_guard<std::mutex> lock(mu_);
  if (shutting_down_ || drivers_.count(study.id) > 0) return;
  auto d = std::make_unique<Driver>();
  Driver* raw = d.get();
  drivers_[study.id] = std::move(d);
  raw->thread = std::thread([this, study, raw] { Run(study, raw); });
}

void CalibrationDrivers::ResumeAll() {
  std::vector<StudyRecord> studies;
  if (ServiceStatus st = store_->StudiesOfKind("calibration", &studies); !st.ok()) {
    spdlog::error("studies: cannot read the calibration studies: {}", st.ToString());
    return;
  }
  for (const StudyRecord& s : studies) {
    CalibrationState state;
    if (CalibrationStateFromJson(s.progress_json, &state) && state.finished) continue;
    if (s.cancel_requested) {  // cancelled while the daemon was down, or before it marked it
      Finish(s.id, state, "cancelled", "");
      continue;
    }
    spdlog::info("study {}: resuming its calibration", s.id);
    Start(s);
  }
}

void CalibrationDrivers::Cancel(int64_t id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = drivers_.find(id);
  if (it == drivers_.end()) return;
  it->second->cancelled = true;
  it->second->stop = true;
}

void CalibrationDrivers::Shutdown() {
  std::map<int64_t, std::unique_ptr<Driver>> drivers;
  {
    std::lock_guard<std::mutex> lock(mu_);
    shutting_down_ = true;
    for (auto& [id, d] : drivers_) d->stop = true;
    drivers.swap(drivers_);
  }
  for (auto& [id, d] : drivers)
    if (d->thread.joinable()) d->thread.join();
}

void CalibrationDrivers::Finish(int64_t id, CalibrationState state, const std::string& stop_reason, const std::string& error) {
  state.finished = true;
  state.stop_reason = stop_reason;
  state.error = error;
  if (ServiceStatus st = store_->SetStudyProgress(id, CalibrationStateToJson(state)); !st.ok())
    spdlog::error("study {}: cannot store the end of its calibration: {}", id, st.ToString());
  spdlog::info("study {}: calibration {} after {} evaluations{}", id, error.empty() ? "stopped (" + stop_reason + ")" : "failed",
               state.evaluations, error.empty() ? "" : ": " + error);
}

void CalibrationDrivers::Run(StudyRecord study, Driver* driver) {
  CalibrationSpec spec;
  int priority = 0;
  CalibrationState state;
  CalibrationStateFromJson(study.progress_json, &state);
  if (Status st = CalibrationSpecOfStudy(study, &spec, &priority); !st.ok()) {
    Finish(study.id, state, "", st.message());
    return;
  }
  // counted again from the start: the replayed evaluations come through on_evaluation too
  state = InitialCalibrationState(spec);
  ChildJobEvaluator evaluator(spec, study, priority, jobs_, store_, jobs_dir_, &driver->stop);
  CalibrationOptions options;
  options.out_dir = StudyDirectory(studies_dir_, study.id);
  options.resume = true;
  options.cancel = &driver->stop;
  options.on_evaluation = [&](const EvaluationRecord& r, bool replayed) {
    RecordEvaluation(r, &state);
    if (!replayed) spdlog::info("study {}: evaluation {} objective {} (best {})", study.id, r.index, r.objective, state.best_objective);
    if (ServiceStatus st = store_->SetStudyProgress(study.id, CalibrationStateToJson(state)); !st.ok())
      spdlog::warn("study {}: cannot store its progress: {}", study.id, st.ToString());
  };
  CalibrationOutcome outcome;
  const Status st = RunCalibration(spec, &evaluator, options, &outcome);
  if (driver->stop.load() && !driver->cancelled.load()) {
    spdlog::info("study {}: calibration interrupted by the daemon's stop after {} evaluations; it resumes on the next start",
                 study.id, outcome.evaluations.size());
    return;
  }
  if (driver->cancelled.load()) {  // children submitted while the cancel ran are cancelled too
    std::vector<JobRecord> children;
    User system;
    system.name = "mudcrackd";
    system.admin = true;
    if (store_->StudyChildren(study.id, &children).ok()) CancelStudyChildren(jobs_, system, children);
  }
  Finish(study.id, state, driver->cancelled.load() ? "cancelled" : outcome.stop_reason, st.ok() ? "" : st.message());
}

}  // namespace mudcrack::server
