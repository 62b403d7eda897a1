// The daemon's domain records: users, jobs and their progress, crack statistics, log entries and run
// summaries. Plain structs in SI units (like the engine's Sample), shared by the store, the scheduler,
// the runner and the service; the API layer converts them to the lab-unit proto messages.
#ifndef MUDCRACK_SERVER_JOB_TYPES_H_
#define MUDCRACK_SERVER_JOB_TYPES_H_

#include <cstdint>
#include <string>

#include "mudcrack/observer.h"
#include "mudcrack/state.h"
#include "service_status.h"

namespace mudcrack::server {

// Values equal mudcrack.v1.JobState's.
enum class JobState : int { kQueued = 1, kRunning = 2, kSucceeded = 3, kFailed = 4, kCancelled = 5 };

inline bool IsFinal(JobState s) { return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled; }
// "QUEUED", "RUNNING", "SUCCEEDED", "FAILED", "CANCELLED".
const char* JobStateName(JobState s);
// Accepts the names above in any case (and "COMPLETED"/"PENDING" as aliases); false otherwise.
bool ParseJobState(const std::string& name, JobState* out);

struct User {
  int64_t id = 0;
  std::string name;
  bool admin = false;
  int64_t created_ms = 0;  // [Unix ms]
};

// The latest sample of a job, SI units (as mudcrack::Sample).
struct JobProgress {
  bool has_sample = false;
  double fraction = 0.0;          // [0, 1]
  double time = 0.0;              // physical time [s]
  double w_mean = 0.0;            // gravimetric water content [-]
  int64_t microcracks_soil_soil = 0;
  int64_t microcracks_soil_boundary = 0;
  int64_t blocks = 0;
  double crack_intensity = 0.0;   // [-]
  double eta_seconds = -1.0;      // [s] (−1: unknown)
  double wall_seconds = 0.0;      // engine wall time of the job over all attempts [s]
  int64_t mechanical_steps = 0;
  int64_t hydraulic_steps = 0;
  double load = 0.0;              // [N]
  double displacement = 0.0;      // [m]
  int64_t max_blocks = 0;         // largest block count so far (State::crack_history) [count]
  bool has_first_macro_crack = false;
  BlockRise first_macro_crack;    // the engine's first macro-crack (valid when has_first_macro_crack)
};

struct JobRecord {
  int64_t id = 0;
  std::string owner;
  std::string name;
  std::string request_id;       // idempotency key ("" for none)
  std::string scene;
  std::string preset;
  std::string case_json;        // the resolved case, complete (CaseToJson)
  JobState state = JobState::kQueued;
  int priority = 0;             // −10 … 10
  int threads = 1;              // engine threads allotted
  int64_t particles = 0;        // of the built scene (0: not built yet)
  int64_t submit_ms = 0;        // [Unix ms]
  int64_t start_ms = 0;
  int64_t end_ms = 0;
  int64_t update_ms = 0;
  int attempts = 0;             // worker starts
  bool cancel_requested = false;
  std::string checkpoint;       // file name of the last checkpoint in the job's directory ("" for none)
  double checkpoint_time = 0.0; // physical time of that checkpoint [s]
  JobProgress progress;
  ErrorCode error_code = ErrorCode::kOk;  // why it FAILED or was CANCELLED
  std::string error_message;
  std::string stopped_by;       // SUCCEEDED: the stop criterion reached ("max_wall_s": cut by the wall limit)
  int queue_position = 0;       // QUEUED: 1-based predicted start position (computed, not stored)
  int64_t study_id = 0;         // the study this job is a child of (0: a job of its own)
  int study_index = 0;          // its 0-based place in the study
  std::string study_label;      // what varies for it, as overrides ("seed=3", "hydraulics.n=2; soil.x=1")
  std::string executor_ref;     // the executor's handle of the current attempt (Slurm: the job id; "": none)
};

// What a study's children run on, and the Slurm settings a study may narrow (empty / 0: the daemon's).
struct SlurmNarrowing {
  std::string partition;
  std::string account;
  int time_limit_min = 0;  // [min]
  int cores_per_run = 0;   // [count]
};

// A study: a parent of child jobs made from one base case (study_plan.h); its state is its children's.
struct StudyRecord {
  int64_t id = 0;
  std::string owner;
  std::string name;
  std::string request_id;   // idempotency key ("" for none)
  std::string kind;         // "ensemble" | "sweep" | "calibration"
  std::string plan_json;    // the plan as submitted (kind, varied fields and values), for reference
  std::string base_case_json;  // the resolved base case
  int64_t submit_ms = 0;    // [Unix ms]
  bool cancel_requested = false;
  SlurmNarrowing slurm;
  int children = 0;         // child jobs [count]
  std::string progress_json;  // calibration: its driver's progress (study_calibration.h); "" otherwise
};

// Aggregates over a run's bond breaks.
struct CrackStats {
  int64_t soil_soil = 0;
  int64_t soil_boundary = 0;
  int64_t tensile = 0;
  int64_t shear = 0;
  int64_t mixed = 0;
  double first_crack_time = -1.0;   // first soil–soil break [s] (−1: none)
  double first_crack_w = -1.0;      // mean w then [-]
  double first_detach_time = -1.0;  // first soil–boundary break [s]
  double first_detach_w = -1.0;     // mean w then [-]

  void Add(const BreakEvent& e);
};

struct LogEntry {
  int64_t time_ms = 0;  // [Unix ms]
  std::string kind;     // submitted | started | resumed | checkpoint | interrupted | recovered | finished | …
  std::string message;
};

// End-of-run figures, SI units.
struct RunSummary {
  double time = 0.0;          // [s]
  double w_mean = 0.0;        // [-]
  int64_t microcracks_soil_soil = 0;
  int64_t microcracks_soil_boundary = 0;
  int64_t blocks = 0;
  double crack_intensity = 0.0;
  double wall_seconds = 0.0;  // over all attempts [s]
  int64_t mechanical_steps = 0;
  int64_t hydraulic_steps = 0;
  int64_t particles = 0;
  int64_t bonds = 0;
  std::string status;         // the engine's final status text
  std::string stopped_by;     // the stop criterion reached (StopCriterionReached; "" for none)
};

// Unix time now [ms].
int64_t NowMs();

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_JOB_TYPES_H_
