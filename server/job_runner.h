// JobRunner: runs one claimed job to an outcome on a worker thread. The interface lets the scheduler
// be tested with a fake; SimulationRunner is the real one: it builds (or resumes) a mudcrack::Simulation
// from the job's stored case and attaches observers — progress into the store and to watchers, the
// run's output files in the job's directory, and a checkpoint every output.checkpoint_every_s of wall
// time — and turns the engine's final Status into an outcome.
//
// RunControl is how the scheduler stops a run from another thread: the runner registers a hook that
// calls Simulation::Cancel, so a running job stops at the next step boundary.
#ifndef MUDCRACK_SERVER_JOB_RUNNER_H_
#define MUDCRACK_SERVER_JOB_RUNNER_H_

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "job_types.h"
#include "metadata_store.h"
#include "service_status.h"
#include "watch_hub.h"

namespace mudcrack {
class Observer;
class Simulation;
struct Model;
}  // namespace mudcrack

namespace mudcrack::server {

// Thread safe.
class RunControl {
 public:
  // Why a run is asked to stop. A user's cancel overrides a shutdown.
  enum class Reason { kNone = 0, kShutdown = 1, kUserCancel = 2 };

  void Cancel(Reason r);
  Reason reason() const;
  bool cancelled() const { return reason() != Reason::kNone; }
  // `hook` stops the engine; it runs now when the run is already cancelled, later on Cancel().
  void SetCancelHook(std::function<void()> hook);
  // After this returns the hook is not running and will not run again.
  void ClearCancelHook();

 private:
  mutable std::mutex mu_;
  Reason reason_ = Reason::kNone;
  std::function<void()> hook_;
};

struct RunOutcome {
  enum class Kind {
    kSucceeded,    // reached its stop criterion
    kFailed,       // code and message say why
    kCancelled,    // stopped by a user's cancel
    kInterrupted,  // stopped by a shutdown after saving a checkpoint: goes back to the queue
  };
  Kind kind = Kind::kFailed;
  ErrorCode code = ErrorCode::kInternal;
  std::string message;
  bool has_summary = false;
  RunSummary summary;
  double wall_total_s = 0.0;  // engine wall time over all attempts so far [s]
};

class JobRunner {
 public:
  virtual ~JobRunner() = default;
  // Runs `job` (state RUNNING in the store) to an outcome. Blocks; called on a worker thread, several
  // jobs at once. Must return promptly once control.cancelled() (within seconds).
  virtual RunOutcome Run(const JobRecord& job, RunControl& control) = 0;
};

// Makes the observers that write a run's output files into `dir` (the run writer); `resumed` says the
// run continues from a checkpoint. Returns an empty list when the job writes no files.
using OutputObserverFactory =
    std::function<Status(const Model& model, const std::string& dir, bool resumed, std::vector<std::unique_ptr<Observer>>* out)>;

struct SimulationRunnerOptions {
  std::string jobs_dir;                   // each job runs in <jobs_dir>/<id>/
  int64_t max_particles = 0;              // a built scene with more particles fails the job (0: no limit)
  double min_checkpoint_interval_s = 5.0; // lower bound on the case's output.checkpoint_every_s [s]
  double flush_interval_s = 1.0;          // progress goes to the store at most this often [s]
  OutputObserverFactory outputs;          // null: mudcrack::RunWriter (mudcrack/outputs.h) into the job's directory
};

class SimulationRunner : public JobRunner {
 public:
  SimulationRunner(SimulationRunnerOptions options, MetadataStore* store, WatchHub* hub);
  RunOutcome Run(const JobRecord& job, RunControl& control) override;

  static constexpr const char* kCheckpointFile = "checkpoint.h5";

 private:
  // Makes the output observers (options_.outputs, else the run writer) and adds them to sim.
  Status AttachOutputs(const JobRecord& job, const std::string& dir, bool resumed, Simulation* sim,
                       std::vector<std::unique_ptr<Observer>>* outputs) const;

  SimulationRunnerOptions options_;
  MetadataStore* store_;
  WatchHub* hub_;
};

// <jobs_dir>/<id>
std::string JobDirectory(const std::string& jobs_dir, int64_t id);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_JOB_RUNNER_H_
