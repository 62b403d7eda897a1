// StudyService: a study's expansion into child jobs, its atomic acceptance, a calibration's checks
// and its driver, cancel, results table (with a speed-vs-error study's errors against its references)
// and a calibration's files (see study_service.h).
#include "study_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "calibration/optimizer.h"
#include "calibration_convert.h"
#include "case_convert.h"
#include "job_runner.h"
#include "study_speed_error.h"

namespace mudcrack::server {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxListed = 500;

// "children[3] (seed=4): " (or the plan's field it comes from: "speed_vs_error.variants[1] (…)") before
// each violation of a child's case.
ServiceStatus ChildProblem(const PlannedChild& c, int index, ServiceStatus st) {
  const std::string where = (c.origin.empty() ? "children[" + std::to_string(index) + "]" : c.origin) + " (" + c.label + ")";
  for (FieldViolation& v : st.violations) v.description = where + ": " + v.description;
  st.message = where + ": " + st.message;
  return st;
}

// "calibration." before each violation's path: the request's field.
ServiceStatus SpecProblems(std::vector<FieldViolation> problems, const std::string& prefix) {
  for (FieldViolation& v : problems) v.field = prefix + (v.field.empty() ? "" : "." + v.field);
  std::string message = problems.size() == 1 ? "invalid field " : std::to_string(problems.size()) + " invalid fields: ";
  for (size_t k = 0; k < problems.size(); ++k)
    message += (k ? "; " : "") + problems[k].field + ": " + problems[k].description;
  return ServiceStatus{ErrorCode::kInvalidArgument, message, std::move(problems)};
}

// A speed-vs-error child's resolved case must differ from the reference's and every other variant's of
// its seed (a setting that changes nothing, or the reference twice, measures nothing).
ServiceStatus DistinctSetting(const std::vector<PlannedChild>& planned, size_t k, std::string case_json,
                              std::vector<std::string>* resolved) {
  resolved->push_back(std::move(case_json));
  const PlannedChild& c = planned[k];
  for (size_t j = static_cast<size_t>(c.reference_index); j < k; ++j)
    if ((*resolved)[j] == (*resolved)[k])
      return ServiceStatus::BadField(c.origin, "resolves to the same case as " + planned[j].origin + " (\"" + planned[j].label +
                                                   "\"): a variant must change a setting of the reference");
  return ServiceStatus::Ok();
}

}  // namespace

StudyService::StudyService(JobService* jobs, MetadataStore* store, std::string jobs_dir, NarrowingCheck check_narrowing)
    : jobs_(jobs), store_(store), jobs_dir_(std::move(jobs_dir)), check_narrowing_(std::move(check_narrowing)) {
  studies_dir_ = (fs::path(jobs_dir_).parent_path() / "studies").string();
  calibrations_ = std::make_unique<CalibrationDrivers>(jobs_, store_, jobs_dir_, studies_dir_);
}

ServiceStatus StudyService::SubmitCalibration(const User& user, StudySubmitArgs& args, StudyView* out) {
  // the daemon reads no client file: a case_file would be a path on the daemon's machine
  const nlohmann::json j = nlohmann::json::parse(args.plan.calibration_json, nullptr, false);
  if (j.is_object() && j.contains("experiments") && j["experiments"].is_array())
    for (size_t k = 0; k < j["experiments"].size(); ++k)
      if (j["experiments"][k].is_object() && j["experiments"][k].contains("case_file"))
        return ServiceStatus::BadField("calibration.experiments[" + std::to_string(k) + "].case_file",
                                       "mudcrackd reads no client file: give the case inline as `case` "
                                       "(`mudcrack study submit --calibration SPEC` inlines case_file)");
  CalibrationSpec spec;
  std::vector<FieldViolation> problems;
  if (!ResolveCalibration(args.plan.calibration_json, ".", &spec, &problems).ok())
    return SpecProblems(std::move(problems), "calibration");
  int per_evaluation = 0;
  for (const CalibrationExperiment& e : spec.experiments) per_evaluation += e.seeds;
  if (static_cast<int64_t>(spec.budget.max_evaluations) * per_evaluation > kMaxStudyChildren)
    return ServiceStatus::BadField("calibration.budget.max_evaluations",
                                   "max_evaluations × runs per evaluation (" + std::to_string(per_evaluation) +
                                       ") must be ≤ " + std::to_string(kMaxStudyChildren) + " children");
  // each experiment's case, at the initial point, admitted as a job would be (limits, particle count)
  const std::vector<double> x0 = InitialPoint(spec);
  for (size_t e = 0; e < spec.experiments.size(); ++e) {
    SubmitArgs child;
    child.spec = CaseAtPoint(spec, spec.experiments[e], x0, spec.experiments[e].first_seed);
    child.priority = args.priority;
    JobRecord job;
    bool capped = false;
    ServiceStatus st = jobs_->Admit(user, child, &job, &capped);
    if (!st.ok()) {
      const std::string where = "calibration.experiments[" + std::to_string(e) + "].case";
      for (FieldViolation& v : st.violations) v.field = v.field == "name" || v.field == "priority" ? v.field : where + "." + v.field;
      st.message = where + " (at the initial point): " + st.message;
      return st;
    }
  }
  if (args.request_id.size() > 128)
    return ServiceStatus::BadField("request_id", "at most 128 bytes (got " + std::to_string(args.request_id.size()) + ")");
  if (args.priority < -10 || args.priority > 10)
    return ServiceStatus::BadField("priority", "must be in −10 … 10 (got " + std::to_string(args.priority) + ")");

  args.plan.calibration_json = spec.source_json;  // canonical: what the driver resolves again
  args.plan.priority = args.priority;
  StudyRecord study;
  study.owner = user.name;
  study.name = args.name.empty() ? spec.name : args.name;
  study.request_id = args.request_id;
  study.kind = StudyKindName(args.plan.kind);
  study.plan_json = PlanToJson(args.plan);
  study.base_case_json = "{}";
  study.slurm = args.slurm;
  study.progress_json = CalibrationStateToJson(InitialCalibrationState(spec));
  std::vector<JobRecord> none;  // the optimiser submits them, evaluation by evaluation
  bool existed = false;
  ServiceStatus st = store_->InsertStudy(&study, &none, &existed);
  if (!st.ok()) return st;
  if (existed) {
    spdlog::info("study {}: resubmitted by {} with the same request_id; returning the existing study", study.id, user.name);
  } else {
    spdlog::info("study {}: calibration submitted by {} ({} parameters, {} runs per evaluation, at most {} evaluations)",
                 study.id, user.name, spec.parameters.size(), per_evaluation, spec.budget.max_evaluations);
    calibrations_->Start(study);
  }
  return Visible(user, study.id, out);
}

ServiceStatus StudyService::Submit(const User& user, StudySubmitArgs args, StudyView* out) {
  if (args.name.size() > 200)
    return ServiceStatus::BadField("name", "at most 200 bytes (got " + std::to_string(args.name.size()) + ")");
  if (args.plan.kind == StudyPlan::Kind::kCalibration) {
    ServiceStatus st = check_narrowing_(args.slurm);
    return st.ok() ? SubmitCalibration(user, args, out) : st;
  }
  std::vector<PlannedChild> planned;
  ServiceStatus st = ExpandPlan(args.plan, args.base.seed, &planned);
  if (!st.ok()) return st;
  if (!(st = check_narrowing_(args.slurm)).ok()) return st;

  // every child is admitted as a job would be: its resolved case validated against this server's limits
  const std::string base_json = CaseToJson(args.base);
  std::vector<JobRecord> children;
  std::vector<bool> capped;
  std::vector<std::string> resolved_json;  // speed_vs_error: each child's resolved case
  for (size_t k = 0; k < planned.size(); ++k) {
    SubmitArgs child;
    std::vector<FieldViolation> problems;
    Status resolved = ResolveCase(base_json, planned[k].overrides, &child.spec, &problems);
    if (!resolved.ok()) {
      if (problems.empty()) problems.push_back({"", resolved.message()});
      for (FieldViolation& v : problems)
        if (v.field.empty()) v.field = "case";
      ServiceStatus bad{ErrorCode::kInvalidArgument, problems.front().field + ": " + problems.front().description, problems};
      return ChildProblem(planned[k], static_cast<int>(k), bad);
    }
    if (args.plan.kind == StudyPlan::Kind::kSpeedVsError &&
        !(st = DistinctSetting(planned, k, CaseToJson(child.spec), &resolved_json)).ok())
      return st;
    child.name = (args.name.empty() ? std::string("study") : args.name) + " #" + std::to_string(k);
    child.priority = args.priority;
    JobRecord job;
    bool wall_capped = false;
    st = jobs_->Admit(user, child, &job, &wall_capped);
    if (!st.ok()) return ChildProblem(planned[k], static_cast<int>(k), st);
    job.study_label = planned[k].label;
    children.push_back(std::move(job));
    capped.push_back(wall_capped);
  }
  if (args.request_id.size() > 128)
    return ServiceStatus::BadField("request_id", "at most 128 bytes (got " + std::to_string(args.request_id.size()) + ")");
  if (!(st = jobs_->CheckQueueQuota(user, static_cast<int64_t>(children.size()))).ok()) return st;

  StudyRecord study;
  study.owner = user.name;
  study.name = args.name;
  study.request_id = args.request_id;
  study.kind = StudyKindName(args.plan.kind);
  study.plan_json = PlanToJson(args.plan);
  study.base_case_json = base_json;
  study.slurm = args.slurm;
  bool existed = false;
  if (!(st = store_->InsertStudy(&study, &children, &existed)).ok()) return st;
  if (existed) {
    spdlog::info("study {}: resubmitted by {} with the same request_id; returning the existing study", study.id, user.name);
  } else {
    spdlog::info("study {}: submitted by {} ({}, {} children)", study.id, user.name, study.kind, children.size());
    for (size_t k = 0; k < children.size(); ++k) jobs_->Accepted(children[k], capped[k]);
  }
  return Visible(user, study.id, out);
}

ServiceStatus StudyService::Visible(const User& user, int64_t id, StudyView* out) {
  ServiceStatus st = store_->GetStudy(id, &out->study);
  if (!st.ok()) return st;
  if (!user.admin && out->study.owner != user.name)
    return ServiceStatus::Error(ErrorCode::kNotFound, "study " + std::to_string(id) + " not found");
  if (!(st = store_->StudyChildren(id, &out->children)).ok()) return st;
  for (JobRecord& j : out->children) {
    j.case_json.clear();
    jobs_->AddQueuePosition(&j);
  }
  out->counts = CountChildren(out->children, out->study.cancel_requested);
  out->has_calibration = out->study.kind == StudyKindName(StudyPlan::Kind::kCalibration);
  if (out->has_calibration) {
    CalibrationStateFromJson(out->study.progress_json, &out->calibration);
    out->counts.state = CalibrationStudyState(out->calibration);
  }
  return ServiceStatus::Ok();
}

ServiceStatus StudyService::Get(const User& user, int64_t id, StudyView* out) { return Visible(user, id, out); }

ServiceStatus StudyService::List(const User& user, bool all_users, int limit, std::vector<StudyView>* out) {
  if (limit < 0 || limit > kMaxListed)
    return ServiceStatus::BadField("page_size", "must be in 0 … " + std::to_string(kMaxListed) + " (got " +
                                                    std::to_string(limit) + ")");
  std::vector<StudyRecord> studies;
  ServiceStatus st = store_->ListStudies(user.admin && all_users ? "" : user.name, limit == 0 ? 50 : limit, &studies);
  if (!st.ok()) return st;
  out->clear();
  for (const StudyRecord& s : studies) {
    StudyView v;
    if (!(st = Visible(user, s.id, &v)).ok()) return st;
    out->push_back(std::move(v));
  }
  return ServiceStatus::Ok();
}

void StudyService::CancelChildren(const User& user, const std::vector<JobRecord>& children) {
  CancelStudyChildren(jobs_, user, children);
}

ServiceStatus StudyService::Cancel(const User& user, int64_t id, StudyView* out) {
  ServiceStatus st = Visible(user, id, out);
  if (!st.ok()) return st;
  const bool optimising = out->has_calibration && !out->calibration.finished;
  if (out->counts.queued + out->counts.running == 0 && !optimising)
    return ServiceStatus::Error(ErrorCode::kFailedPrecondition, "study " + std::to_string(id) + " already " +
                                                                    JobStateName(out->counts.state) + "; nothing to cancel");
  // durable first: a daemon stopped in the middle finishes the cancel when it starts again
  if (!(st = store_->SetStudyCancelRequested(id)).ok()) return st;
  spdlog::info("study {}: cancel by {}", id, user.name);
  if (out->has_calibration) calibrations_->Cancel(id);  // no evaluation after this one
  CancelChildren(user, out->children);
  return Visible(user, id, out);
}

void StudyService::FinishInterruptedCancels() {
  std::vector<int64_t> ids;
  if (ServiceStatus st = store_->StudiesBeingCancelled(&ids); !st.ok()) {
    spdlog::error("studies: cannot read the studies being cancelled: {}", st.ToString());
    return;
  }
  User system;
  system.name = "mudcrackd";
  system.admin = true;
  for (int64_t id : ids) {
    StudyView v;
    if (!Visible(system, id, &v).ok()) continue;
    spdlog::info("study {}: finishing the cancel asked before the daemon stopped", id);
    CancelChildren(system, v.children);
  }
  calibrations_->ResumeAll();
}

void StudyService::Shutdown() { calibrations_->Shutdown(); }

const std::vector<std::string>& CalibrationOutputs() {
  static const std::vector<std::string> names = {"calibration.csv", "calibration.json", "calibration_objective.svg",
                                                 "calibration_targets.svg"};
  return names;
}

ServiceStatus StudyService::CalibrationFile(const User& user, int64_t id, const std::string& name, std::string* path) {
  StudyView v;
  ServiceStatus st = Visible(user, id, &v);
  if (!st.ok()) return st;
  const std::vector<std::string>& names = CalibrationOutputs();
  if (!v.has_calibration || std::find(names.begin(), names.end(), name) == names.end())
    return ServiceStatus::Error(ErrorCode::kNotFound, "study " + std::to_string(id) + " has no file \"" + name.substr(0, 80) +
                                                          "\" (a calibration study has calibration.csv, calibration.json "
                                                          "and the two .svg plots)");
  *path = (fs::path(StudyDirectory(studies_dir_, id)) / name).string();
  if (!fs::is_regular_file(*path))
    return ServiceStatus::Error(ErrorCode::kNotFound, "study " + std::to_string(id) + ": " + name +
                                                          " is not written yet (calibration.json and the plots come at the end)");
  return ServiceStatus::Ok();
}

namespace {

// A file of a child's directory ("" when it has none).
std::string ChildFile(const std::string& jobs_dir, int64_t job, const char* name) {
  std::ifstream in(fs::path(JobDirectory(jobs_dir, job)) / name, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return in ? text.str() : std::string();
}

}  // namespace

ServiceStatus StudyService::Results(const User& user, int64_t id, StudyView* view, StudyTable* table) {
  ServiceStatus st = Visible(user, id, view);
  if (!st.ok()) return st;
  table->rows.clear();
  StudyPlan speed;
  const bool speed_vs_error = view->study.kind == StudyKindName(StudyPlan::Kind::kSpeedVsError) &&
                              SpeedVsErrorPlanFromJson(view->study.plan_json, &speed);
  std::vector<SpeedRunFigures> figures;
  std::vector<bool> has_figures;
  for (const JobRecord& c : view->children) {
    StudyRow row;
    row.job = c;
    RunOutputText outputs;
    if (c.state == JobState::kSucceeded) {
      outputs.summary = ChildFile(jobs_dir_, c.id, "summary.json");
      row.has_summary = ReadSummaryFigures(outputs.summary, &row.values);
    }
    if (!row.has_summary) row.values.assign(StudyMetrics().size(), 0.0);
    if (speed_vs_error) {
      if (row.has_summary) {
        outputs.timeseries = ChildFile(jobs_dir_, c.id, "timeseries.csv");
        outputs.events = ChildFile(jobs_dir_, c.id, "events.csv");
      }
      figures.push_back(row.has_summary ? ReadSpeedRunFigures(outputs, speed.has_at_w, speed.at_w_pct) : SpeedRunFigures{});
      figures.back().cost_s = ChildCost(figures.back().cost_s, c.attempts, c.progress.wall_seconds);
      has_figures.push_back(row.has_summary);
    }
    table->rows.push_back(std::move(row));
  }
  AggregateStudy(table);
  if (speed_vs_error) {
    // the children's places are the plan's: per seed, its reference first (ExpandPlan)
    std::vector<PlannedChild> planned;
    std::vector<int> reference_index;
    if (ExpandPlan(speed, 0, &planned).ok())
      for (const PlannedChild& p : planned) reference_index.push_back(p.reference_index);
    std::vector<bool> scored(SpeedErrorMetrics().size(), speed.score_metrics.empty());
    for (const std::string& m : speed.score_metrics)
      if (const int k = SpeedErrorMetricIndex(m); k >= 0) scored[k] = true;
    FillSpeedErrors(reference_index, figures, has_figures, scored, table);
  }
  return ServiceStatus::Ok();
}

}  // namespace mudcrack::server
