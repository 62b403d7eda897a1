// ChildJobEvaluator: an evaluation's runs as child jobs of the study, matched again after a restart
// (see study_evaluator.h).
#include "study_evaluator.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "io/csv.h"
#include "job_runner.h"

namespace mudcrack::server {
namespace fs = std::filesystem;

namespace {

std::string ReadJobFile(const std::string& jobs_dir, int64_t id, const char* name) {
  std::ifstream in(fs::path(JobDirectory(jobs_dir, id)) / name, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string CalibrationChildLabel(const CalibrationSpec& spec, int evaluation, size_t experiment, uint64_t seed,
                                  const std::vector<double>& x) {
  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on `"literal" + std::string&&`
  std::string label = "e";
  label.append(std::to_string(evaluation)).append(" ").append(spec.experiments[experiment].name);
  label.append(" seed=").append(std::to_string(seed));
  for (size_t k = 0; k < spec.parameters.size() && k < x.size(); ++k)
    label.append(" ").append(spec.parameters[k].name).append("=").append(CsvNumber(x[k]));
  return label;
}

ChildJobEvaluator::ChildJobEvaluator(const CalibrationSpec& spec, const StudyRecord& study, int priority, JobService* jobs,
                                     MetadataStore* store, std::string jobs_dir, const std::atomic<bool>* stop)
    : spec_(spec), study_(study), priority_(priority), jobs_(jobs), store_(store), jobs_dir_(std::move(jobs_dir)), stop_(stop) {
  owner_.name = study.owner;
}

bool ChildJobEvaluator::Submit(const std::vector<double>& x, int index, std::vector<RunOutputs>* runs,
                               std::vector<int64_t>* ids, std::string* error) {
  std::vector<JobRecord> existing;
  if (ServiceStatus st = store_->StudyChildren(study_.id, &existing); !st.ok()) {
    *error = "cannot read the study's children: " + st.ToString();
    return false;
  }
  std::map<int, const JobRecord*> by_index;
  for (const JobRecord& j : existing) by_index[j.study_index] = &j;

  int per_evaluation = 0;
  for (const CalibrationExperiment& e : spec_.experiments) per_evaluation += e.seeds;
  std::vector<JobRecord> fresh;
  std::vector<bool> capped;
  std::vector<size_t> fresh_run;  // the run each fresh child measures
  for (size_t e = 0; e < spec_.experiments.size(); ++e) {
    for (int k = 0; k < spec_.experiments[e].seeds; ++k) {
      RunOutputs run;
      run.experiment = e;
      run.seed = spec_.experiments[e].first_seed + static_cast<uint64_t>(k);
      const int child_index = index * per_evaluation + static_cast<int>(runs->size());
      const std::string label = CalibrationChildLabel(spec_, index, e, run.seed, x);
      runs->push_back(run);
      ids->push_back(0);
      if (auto it = by_index.find(child_index); it != by_index.end()) {  // submitted before a restart
        if (it->second->study_label != label) {
          *error = "child " + std::to_string(child_index) + " (job " + std::to_string(it->second->id) + ") is \"" +
                   it->second->study_label + "\" where the resumed optimiser asks for \"" + label + "\"";
          return false;
        }
        ids->back() = it->second->id;
        continue;
      }
      SubmitArgs args;
      args.spec = CaseAtPoint(spec_, spec_.experiments[e], x, run.seed);
      args.name = (study_.name.empty() ? std::string("calibration") : study_.name) + " #" + std::to_string(child_index);
      args.priority = priority_;
      JobRecord job;
      bool wall_capped = false;
      if (ServiceStatus st = jobs_->Admit(owner_, args, &job, &wall_capped); !st.ok()) {
        runs->back().failure = "the case was refused: " + st.message;  // a failed run, as `mudcrack calibrate`
        continue;
      }
      job.study_index = child_index;
      job.study_label = label;
      fresh.push_back(std::move(job));
      capped.push_back(wall_capped);
      fresh_run.push_back(runs->size() - 1);
    }
  }
  if (fresh.empty()) return true;
  // the children count against the owner's queue quota: wait for room rather than fail the study
  for (bool told = false;;) {
    const ServiceStatus st = jobs_->CheckQueueQuota(owner_, static_cast<int64_t>(fresh.size()));
    if (st.ok()) break;
    if (st.code != ErrorCode::kResourceExhausted) {
      *error = st.ToString();
      return false;
    }
    if (!told) spdlog::info("study {}: evaluation {} waits for queue room: {}", study_.id, index, st.message);
    told = true;
    if (stop_->load()) return true;
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  if (ServiceStatus st = store_->AddStudyChildren(study_.id, &fresh); !st.ok()) {
    *error = "cannot store the children of evaluation " + std::to_string(index) + ": " + st.ToString();
    return false;
  }
  for (size_t k = 0; k < fresh.size(); ++k) {
    jobs_->Accepted(fresh[k], capped[k]);
    (*ids)[fresh_run[k]] = fresh[k].id;
  }
  return true;
}

bool ChildJobEvaluator::Wait(const std::vector<int64_t>& ids) {
  for (;;) {
    std::vector<JobRecord> children;
    if (store_->StudyChildren(study_.id, &children).ok()) {
      std::map<int64_t, JobState> state;
      for (const JobRecord& j : children) state[j.id] = j.state;
      bool all_ended = true;
      for (int64_t id : ids) all_ended = all_ended && (id == 0 || IsFinal(state[id]));
      if (all_ended) return true;
    }
    if (stop_->load()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
}

Measurement ChildJobEvaluator::Measure(const std::vector<double>& x, int index) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<RunOutputs> runs;
  std::vector<int64_t> ids;
  std::string error;
  Measurement m;
  if (!Submit(x, index, &runs, &ids, &error)) {
    m.spec_error = "study " + std::to_string(study_.id) + ", evaluation " + std::to_string(index) + ": " + error;
    return m;
  }
  // stopped (a cancel, the daemon's shutdown): RunCalibration sees the flag and logs nothing
  if (stop_->load() || !Wait(ids)) return m;
  std::vector<JobRecord> children;
  store_->StudyChildren(study_.id, &children);
  std::map<int64_t, const JobRecord*> by_id;
  for (const JobRecord& j : children) by_id[j.id] = &j;
  for (size_t k = 0; k < runs.size(); ++k) {
    if (ids[k] == 0) continue;  // refused at the point: already a failure
    const JobRecord* job = by_id[ids[k]];
    if (job == nullptr) {
      runs[k].failure = "job " + std::to_string(ids[k]) + " is gone";
    } else if (job->state != JobState::kSucceeded) {
      runs[k].failure = "job " + std::to_string(job->id) + " " + JobStateName(job->state) +
                        (job->error_message.empty() ? "" : ": " + job->error_message);
    } else {
      runs[k].summary = ReadJobFile(jobs_dir_, job->id, "summary.json");
      runs[k].timeseries = ReadJobFile(jobs_dir_, job->id, "timeseries.csv");
      if (runs[k].summary.empty()) runs[k].failure = "job " + std::to_string(job->id) + " left no summary.json";
    }
  }
  m = MeasurementFromRuns(spec_, runs);
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m;
}

}  // namespace mudcrack::server
