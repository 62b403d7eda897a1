// JobObserver: how a running job reports — progress into the store (batched: samples, breaks, crack
// statistics, the engine's crack history, the latest progress on the job's row) and to watchers (every
// sample), and a checkpoint on a wall-clock period. SimulationRunner (job_runner.h) attaches one per run,
// before the output writers.
//
// Runs on the simulation's thread; the store write takes about a millisecond once per flush interval.
// Not thread safe: Flush and Checkpoint are called on that thread too, after the run.
#ifndef MUDCRACK_SERVER_JOB_OBSERVER_H_
#define MUDCRACK_SERVER_JOB_OBSERVER_H_

#include <chrono>
#include <string>

#include "job_types.h"
#include "metadata_store.h"
#include "mudcrack/observer.h"
#include "mudcrack/simulation.h"
#include "watch_hub.h"

namespace mudcrack::server {

class JobObserver : public Observer {
 public:
  // `before`: the state the run starts from (a resumed run's breaks and rises are already stored).
  // sim, store and hub are not owned and must outlive the observer.
  JobObserver(const JobRecord& job, Simulation* sim, MetadataStore* store, WatchHub* hub, double wall_before,
              double checkpoint_every_s, double flush_interval_s, std::string checkpoint_path, const State& before);

  void OnSample(const Model& m, const State& s, const Sample& x) override;

  // Writes pending samples, breaks and rises in one transaction.
  void Flush();
  // Saves a checkpoint of the current state, after flushing, so the store never holds results past it.
  bool Checkpoint(const State& s);

  // True when s is the state of the last sample (or the state the run started from): between two steps,
  // where a checkpoint resumes bit-identically. A run cancelled in the middle of a relaxation is not.
  bool AtStepBoundary(const State& s) const {
    return s.counters.mechanical_steps == boundary_mechanical_steps_ && s.counters.hydraulic_steps == boundary_hydraulic_steps_;
  }
  // The first write of this run's results to the store that failed (OK when none): a run whose results
  // are not all stored must not be reported as done.
  const ServiceStatus& store_failure() const { return store_failure_; }

  // Engine wall time of the job over all attempts so far [s].
  double wall_total() const { return batch_.progress.has_sample ? batch_.progress.wall_seconds : wall_before_; }
  const CrackStats& cracks() const { return batch_.cracks; }
  bool has_last() const { return has_last_; }
  const Sample& last() const { return last_; }

 private:
  using Clock = std::chrono::steady_clock;

  void CollectBreaks(const State& s);
  // The engine's block rises since the last call, its block counts and the first macro-crack.
  void CollectRises(const State& s);

  JobRecord job_;
  Simulation* sim_;
  MetadataStore* store_;
  WatchHub* hub_;
  double wall_before_;
  double checkpoint_every_s_;
  double flush_interval_s_;
  std::string checkpoint_path_;
  size_t breaks_seen_;
  size_t rises_seen_;
  ProgressBatch batch_;
  Sample last_;
  bool has_last_ = false;
  Clock::time_point last_flush_;
  Clock::time_point last_checkpoint_;
  int64_t boundary_mechanical_steps_ = 0;
  int64_t boundary_hydraulic_steps_ = 0;
  ServiceStatus store_failure_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_JOB_OBSERVER_H_
