// Scheduler: N worker threads that start queued jobs in the JobQueue's fair order, keep the engine
// threads of all running jobs within the core budget, cancel queued and running jobs, and stop
// gracefully (running jobs checkpoint and go back to the queue).
//
// The store is the source of truth: a job is claimed with a conditional QUEUED → RUNNING update, and
// every outcome is written to the store before it is published to watchers. The in-memory queue is
// rebuilt from the store's QUEUED rows at Start (after MetadataStore::RecoverInterrupted).
// Head-of-line: when the next job in fair order needs more threads than are free, nothing else starts
// before it (no backfilling past it, so a wide job is never starved by narrow ones).
//
// Thread safe. Runs the JobRunner on its worker threads; includes no gRPC.
#ifndef MUDCRACK_SERVER_SCHEDULER_H_
#define MUDCRACK_SERVER_SCHEDULER_H_

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "job_queue.h"
#include "job_runner.h"
#include "job_types.h"
#include "metadata_store.h"
#include "service_status.h"
#include "watch_hub.h"

namespace mudcrack::server {

struct SchedulerOptions {
  int workers = 1;               // jobs that may run at once
  int cores = 1;                 // engine threads all running jobs may use together
  int max_running_per_user = 0;  // 0: no per-user limit beyond `workers`
};

struct SchedulerStats {
  int queued = 0;
  int running = 0;
  int workers = 0;
  int cores = 0;
  int cores_busy = 0;
  int64_t started = 0;      // since this daemon started
  int64_t succeeded = 0;
  int64_t failed = 0;
  int64_t cancelled = 0;
  int64_t interrupted = 0;
};

class Scheduler {
 public:
  Scheduler(SchedulerOptions options, MetadataStore* store, JobRunner* runner, WatchHub* hub, uint64_t boot_id);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Loads the store's QUEUED jobs and starts the workers.
  ServiceStatus Start();
  // Queues a job the store has just accepted (state QUEUED).
  void Enqueue(const JobRecord& job);
  // A queued job is CANCELLED at once; a running one is asked to stop (its outcome is recorded as
  // CANCELLED when the engine returns, within seconds). kFailedPrecondition for a finished job.
  // *after is the job as the store has it when this returns.
  ServiceStatus Cancel(int64_t id, JobRecord* after);
  // Stops starting jobs, interrupts the running ones (they save a checkpoint and go back to QUEUED)
  // and joins the workers. Idempotent.
  void Shutdown();

  SchedulerStats stats() const;
  // 1-based predicted start position of every queued job.
  std::map<int64_t, int> QueuePositions() const;

 private:
  void WorkerLoop(int worker);
  void Record(const JobRecord& job, const RunOutcome& outcome);
  // One try at writing the outcome to the store.
  ServiceStatus StoreOutcome(const JobRecord& job, const RunOutcome& outcome);
  void PublishFromStore(int64_t id);

  SchedulerOptions options_;
  MetadataStore* store_;
  JobRunner* runner_;
  WatchHub* hub_;
  uint64_t boot_id_;

  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool started_ = false;
  bool stopping_ = false;
  JobQueue queue_;
  std::map<std::string, UserUsage> usage_;
  uint64_t tick_ = 0;
  int free_cores_;
  std::map<int64_t, std::shared_ptr<RunControl>> running_;
  SchedulerStats counts_;
  std::vector<std::thread> workers_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_SCHEDULER_H_
