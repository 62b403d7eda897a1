// StudyService: studies in domain terms — submit (expand the plan, validate every child as a job,
// check the queue quotas for all of them, store the study with all its children in one transaction,
// then queue them), get, list, cancel (the parent's cancel cancels every child that has not ended) and
// results (the children's table and statistics, study_results.h; a speed-vs-error study's errors
// against its references and Pareto front, study_speed_error.h). Children are ordinary jobs of the
// study's owner: they count against that user's quotas and share the scheduler's fair order with the
// user's other jobs, and each can be watched, fetched and downloaded as a job. Same visibility as
// JobService (another user's study is kNotFound). A calibration study is checked whole at submission
// (its spec, with field paths, and each experiment's case at the initial point as a job), then driven by
// CalibrationDrivers (study_calibration.h), which submits its children evaluation by evaluation.
// Includes no gRPC.
#ifndef MUDCRACK_SERVER_STUDY_SERVICE_H_
#define MUDCRACK_SERVER_STUDY_SERVICE_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "job_service.h"
#include "job_types.h"
#include "metadata_store.h"
#include "mudcrack/case.h"
#include "study_calibration.h"
#include "study_plan.h"
#include "study_results.h"

namespace mudcrack::server {

struct StudySubmitArgs {
  CaseSpec base;           // the resolved base case (not yet validated; unused by a calibration)
  StudyPlan plan;
  std::string name;        // ≤ 200 bytes
  int priority = 0;        // −10 … 10, every child's
  std::string request_id;  // ≤ 128 bytes
  SlurmNarrowing slurm;    // per-study narrowing of the daemon's Slurm settings (empty: none)
};

struct StudyView {
  StudyRecord study;
  std::vector<JobRecord> children;  // in study order (case_json cleared)
  StudyCounts counts;
  bool has_calibration = false;  // kind "calibration": its progress
  CalibrationState calibration;
};

// The outputs of a calibration study a client may fetch, in its directory.
const std::vector<std::string>& CalibrationOutputs();

// Checks a study's Slurm narrowing against the daemon's executor (kInvalidArgument naming the field).
using NarrowingCheck = std::function<ServiceStatus(const SlurmNarrowing&)>;

class StudyService {
 public:
  StudyService(JobService* jobs, MetadataStore* store, std::string jobs_dir, NarrowingCheck check_narrowing);

  ServiceStatus Submit(const User& user, StudySubmitArgs args, StudyView* out);
  ServiceStatus Get(const User& user, int64_t id, StudyView* out);
  // The caller's studies (an admin with all_users: everyone's), newest first, at most `limit` (1 … 500).
  ServiceStatus List(const User& user, bool all_users, int limit, std::vector<StudyView>* out);
  // Marks the study cancelled (durably), then cancels each child that has not ended. kFailedPrecondition
  // when every child had already ended.
  ServiceStatus Cancel(const User& user, int64_t id, StudyView* out);
  ServiceStatus Results(const User& user, int64_t id, StudyView* view, StudyTable* table);
  // The path of one of a calibration study's outputs (CalibrationOutputs()); kNotFound for another
  // name, a study of another kind, or an output not written yet.
  ServiceStatus CalibrationFile(const User& user, int64_t id, const std::string& name, std::string* path);
  // After a restart: finishes the cancels of studies whose cancel was asked before the daemon stopped,
  // then resumes the calibrations that had not finished.
  void FinishInterruptedCancels();
  // Stops the calibration drivers (their studies resume on the next start).
  void Shutdown();

 private:
  ServiceStatus Visible(const User& user, int64_t id, StudyView* out);
  void CancelChildren(const User& user, const std::vector<JobRecord>& children);
  ServiceStatus SubmitCalibration(const User& user, StudySubmitArgs& args, StudyView* out);

  JobService* jobs_;
  MetadataStore* store_;
  std::string jobs_dir_;
  std::string studies_dir_;  // <data>/studies: calibration outputs
  NarrowingCheck check_narrowing_;
  std::unique_ptr<CalibrationDrivers> calibrations_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_STUDY_SERVICE_H_
