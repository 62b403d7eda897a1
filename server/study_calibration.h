// Calibration studies: the daemon's side of `mudcrack calibrate`. CalibrationDrivers runs, on a thread
// per study, RunCalibration (mudcrack/calibration.h) with a ChildJobEvaluator (study_evaluator.h), its
// outputs — calibration.csv (the checkpoint), calibration.json, calibration_spec.json and the plots — in
// the study's directory (<data>/studies/<id>/). After each evaluation the study's progress
// (CalibrationState: evaluations, the best point so far with its per-target mean and seed scatter) is
// stored; when the optimiser stops it is marked finished with its stop reason or error. A daemon that
// stops (gracefully or killed) leaves it unfinished: ResumeAll on the next start replays calibration.csv
// and goes on, the children already submitted matched rather than run again. Cancel stops the optimiser
// after the children in flight are cancelled (StudyService cancels them).
#ifndef MUDCRACK_SERVER_STUDY_CALIBRATION_H_
#define MUDCRACK_SERVER_STUDY_CALIBRATION_H_

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "job_service.h"
#include "job_types.h"
#include "metadata_store.h"
#include "mudcrack/calibration.h"

namespace mudcrack::server {

// A calibration study's progress, as stored (StudyRecord::progress_json).
struct CalibrationState {
  struct Target {
    std::string name;
    double value = 0.0, tolerance = 1.0;
    double mean = 0.0, sd = 0.0, residual = 0.0;  // at the best point (NaN: not produced)
    int missing = 0;
    std::vector<double> seeds;                     // per seed (NaN: not produced)
  };
  int evaluations = 0;
  int max_evaluations = 0;
  int best = -1;                   // index of the best evaluation (−1: none yet)
  double best_objective = 0.0;
  std::vector<std::string> parameters;
  std::vector<double> best_x;      // per parameter, at the best point
  std::vector<Target> targets;     // names and targets from the spec; figures at the best point
  bool finished = false;
  std::string stop_reason;
  std::string error;
};

// The state before any evaluation (names, targets and budget from the spec).
CalibrationState InitialCalibrationState(const CalibrationSpec& spec);
// Counts an evaluation, and takes it as the best when its objective is lower.
void RecordEvaluation(const EvaluationRecord& r, CalibrationState* state);
std::string CalibrationStateToJson(const CalibrationState& s);
// false when the text is not such a state (an empty one included).
bool CalibrationStateFromJson(const std::string& json, CalibrationState* out);

// The study's state from its driver's: RUNNING until finished, then CANCELLED (stopped by a cancel),
// FAILED (an error) or SUCCEEDED.
JobState CalibrationStudyState(const CalibrationState& s);

// <data>/studies/<id>: a calibration study's outputs.
std::string StudyDirectory(const std::string& studies_dir, int64_t id);

// The study's spec from its plan_json ({"kind": "calibration", "priority": p, "spec": {…}}).
Status CalibrationSpecOfStudy(const StudyRecord& study, CalibrationSpec* spec, int* priority);

// Cancels each child that has not ended (one that ends meanwhile is not an error).
void CancelStudyChildren(JobService* jobs, const User& user, const std::vector<JobRecord>& children);

class CalibrationDrivers {
 public:
  CalibrationDrivers(JobService* jobs, MetadataStore* store, std::string jobs_dir, std::string studies_dir);
  ~CalibrationDrivers();

  // Starts (or resumes) the study's calibration on its own thread; a study already driven is left.
  void Start(const StudyRecord& study);
  // Every calibration study not finished: resumed (one whose cancel was asked is marked cancelled).
  void ResumeAll();
  // Stops the study's optimiser after its evaluation in flight (whose children are being cancelled).
  void Cancel(int64_t id);
  // Stops every driver without finishing its study (the next start resumes it) and joins them.
  void Shutdown();

 private:
  struct Driver {
    std::atomic<bool> stop{false};
    std::atomic<bool> cancelled{false};
    std::thread thread;
  };
  void Run(StudyRecord study, Driver* driver);
  void Finish(int64_t id, CalibrationState state, const std::string& stop_reason, const std::string& error);

  JobService* jobs_;
  MetadataStore* store_;
  std::string jobs_dir_;
  std::string studies_dir_;
  std::mutex mu_;
  bool shutting_down_ = false;
  std::map<int64_t, std::unique_ptr<Driver>> drivers_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_STUDY_CALIBRATION_H_
