// SlurmRunner: the Slurm executor — a JobRunner that, instead of running the engine in the daemon,
// submits the job with `sbatch` to run `mudcrack run case.json --out .` in the job's directory (under a
// data directory every node shares), follows it with `squeue` (then `sacct`, then the exit-code file
// the batch script leaves), and turns Slurm's final state into the job's outcome:
//   COMPLETED → SUCCEEDED (the summary from the run's summary.json);  FAILED, OUT_OF_MEMORY → FAILED
//   with the exit code and the tail of the Slurm output;  TIMEOUT, DEADLINE → FAILED naming the limit;
//   CANCELLED (a scancel from outside) → CANCELLED;  NODE_FAIL, PREEMPTED, BOOT_FAIL → submitted again
//   (at most max_resubmits times), from the start (`mudcrack run` writes no checkpoint to resume from).
// A user's cancel calls `scancel`. A daemon stop leaves the Slurm job running: the job goes back to the
// queue with its Slurm id (executor_ref) and the next start re-adopts it (by id, or by its unique job
// name when the daemon died between sbatch and storing the id), so no child runs twice.
// A refused submission (an unknown partition or account, a limit) fails the job with sbatch's message.
//
// The daemon (login node) runs only sbatch/squeue/sacct/scancel and reads the outputs; the compute node
// runs mudcrack. Thread safe (each Run is independent).
#ifndef MUDCRACK_SERVER_SLURM_RUNNER_H_
#define MUDCRACK_SERVER_SLURM_RUNNER_H_

#include <string>
#include <vector>

#include "job_runner.h"
#include "job_types.h"
#include "metadata_store.h"
#include "service_status.h"

namespace mudcrack::server {

struct SlurmConfig {
  std::string jobs_dir;                 // <data>/jobs, on the shared file system
  std::string mudcrack;                 // the mudcrack binary as the compute nodes see it
  std::vector<std::string> partitions;  // allowed; the first is the default (none: the cluster's default)
  std::vector<std::string> accounts;    // allowed; the first is the default (none: no --account)
  int time_limit_min = 0;               // per child, default and maximum [min] (0: the partition's)
  int cores_per_run = 1;                // per child, default and maximum [count]
  double poll_s = 2.0;                  // squeue period [s]
  int max_resubmits = 2;                // after node failures or preemptions, per job
  std::string bin_dir;                  // where sbatch & co. are ("": PATH)
  std::string name_tag;                 // makes job names unique to this data directory
};

// "mudcrack-<name_tag>": a job's Slurm name is this, "-", its id.
std::string SlurmJobNamePrefix(const SlurmConfig& config);
// Checks a study's narrowing against the config: kInvalidArgument naming slurm.<field>.
ServiceStatus CheckSlurmNarrowing(const SlurmConfig& config, const SlurmNarrowing& n);
// Where Slurm's state names go: "run" (keep following), "succeeded", "failed", "cancelled", "lost"
// (resubmit), "" for a name not known.
std::string SlurmStateClass(const std::string& state);

class SlurmRunner : public JobRunner {
 public:
  SlurmRunner(SlurmConfig config, MetadataStore* store);
  RunOutcome Run(const JobRecord& job, RunControl& control) override;

  // The Slurm job name of a mudcrack job ("mudcrack-<tag>-<id>").
  std::string JobName(int64_t id) const;

 private:
  struct Query {
    bool known = false;
    std::string state;   // Slurm's state name (COMPLETED, …)
    int exit_code = -1;  // the run's exit code when known
  };
  ServiceStatus Submit(const JobRecord& job, const SlurmNarrowing& n, std::string* ref);
  Query Ask(const std::string& ref, const std::string& dir) const;
  std::string FindByName(int64_t id) const;
  void Scancel(const std::string& ref) const;
  std::string Bin(const char* name) const;

  SlurmConfig config_;
  MetadataStore* store_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_SLURM_RUNNER_H_
