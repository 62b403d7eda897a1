// JobService: the daemon's operations in domain terms — submit (validation, limits, quotas), get, list,
// cancel, resubmit, watch, results, artefacts, server info and metrics — with per-user visibility. The gRPC
// adapter (simulation_service_impl) and the HTTP endpoint are thin layers over it; it includes no gRPC.
//
// Visibility: a user sees only their own jobs; another user's job is reported as kNotFound (its
// existence is not revealed); an admin sees every job. Listing another user's jobs as a non-admin is
// kPermissionDenied.
#ifndef MUDCRACK_SERVER_JOB_SERVICE_H_
#define MUDCRACK_SERVER_JOB_SERVICE_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "auth.h"
#include "job_types.h"
#include "metadata_store.h"
#include "mudcrack/case.h"
#include "scheduler.h"
#include "service_status.h"
#include "watch_hub.h"

namespace mudcrack::server {

struct ServiceLimits {
  int max_queued_per_user = 100;    // QUEUED jobs one user may have [count] (0: no limit)
  int max_running_per_user = 0;     // RUNNING jobs per user [count] (0: as many as workers)
  int max_queued_total = 10000;     // QUEUED jobs on the server [count] (0: no limit)
  int64_t max_particles = 0;        // per job [count] (0: no limit)
  double max_wall_s = 0.0;          // per job engine wall time [s] (0: no limit)
  int default_engine_threads = 1;   // for a case asking threads = 0 [count]
  int cores = 1;                    // engine-thread budget; a case asking more gets this many [count]
  int workers = 1;                  // [count]
  std::string executor = "local";   // where jobs run: "local" | "slurm"
};

struct SubmitArgs {
  CaseSpec spec;           // resolved (preset + fields + overrides), not yet validated
  std::string name;        // ≤ 200 bytes
  int priority = 0;        // −10 … 10
  std::string request_id;  // ≤ 128 bytes
};

struct ListArgs {
  std::vector<JobState> states;
  std::string owner;       // "" : the caller (admin: every user when all_users)
  bool all_users = false;
  int page_size = 0;       // 0: 50; 1 … 500
  std::string page_token;  // "" or the previous page's next_page_token
};

struct ListResult {
  std::vector<JobRecord> jobs;
  std::string next_page_token;
  int64_t total = 0;
};

struct ResultsArgs {
  int max_points = 0;  // 0: all
  int max_breaks = 0;  // 0: 1000; ≤ 100000
};

struct JobResults {
  JobRecord job;
  std::vector<Sample> series;
  CrackStats cracks;
  CrackHistory crack_history;  // block rises and the first macro-crack (the engine's)
  std::vector<BreakEvent> breaks;
  int64_t breaks_total = 0;
  std::vector<LogEntry> log;
  bool has_summary = false;
  RunSummary summary;
};

struct ArtefactInfo {
  std::string name;        // relative to the job's directory, '/'-separated
  int64_t size_bytes = 0;
  int64_t modify_ms = 0;   // [Unix ms]
};

// An open artefact file (read-only, never a symlink, always inside the job's directory).
class ArtefactFile {
 public:
  ArtefactFile() = default;
  ~ArtefactFile();
  ArtefactFile(const ArtefactFile&) = delete;
  ArtefactFile& operator=(const ArtefactFile&) = delete;
  // Reads up to `max_bytes` at `offset` into *out (empty at the end of the file).
  ServiceStatus Read(int64_t offset, size_t max_bytes, std::string* out) const;
  int64_t size() const { return size_; }

 private:
  friend class JobService;
  int fd_ = -1;
  int64_t size_ = 0;
};

struct ServerCounts {
  SchedulerStats scheduler;
  std::map<JobState, int64_t> jobs_by_state;
  size_t watchers = 0;
  uint64_t merged_progress = 0;  // watch progress events merged for slow readers
  int64_t users = 0;
};

class JobService {
 public:
  JobService(ServiceLimits limits, std::string jobs_dir, MetadataStore* store, Scheduler* scheduler, WatchHub* hub,
             Authenticator* auth);

  const ServiceLimits& limits() const { return limits_; }

  ServiceStatus Authenticate(std::string_view authorization, User* user) const;
  // Parses a job id as it appears in requests ("42"); kInvalidArgument naming `field` otherwise.
  static ServiceStatus ParseJobId(const std::string& text, const std::string& field, int64_t* id);

  ServiceStatus Submit(const User& user, SubmitArgs args, JobRecord* out);
  // Submit's steps, for a study's children: validates the request and the case against this server's
  // per-job limits (capping an unbounded wall time; *wall_capped says so) and makes the job's record,
  // not stored yet;
  ServiceStatus Admit(const User& user, SubmitArgs& args, JobRecord* job, bool* wall_capped) const;
  // checks that `adding` more queued jobs fit the user's and the server's queue quotas;
  ServiceStatus CheckQueueQuota(const User& user, int64_t adding) const;
  // after the store accepted the job: its case file, its log, the queue.
  void Accepted(const JobRecord& job, bool wall_capped);
  ServiceStatus Get(const User& user, int64_t id, JobRecord* out);
  ServiceStatus List(const User& user, const ListArgs& args, ListResult* out);
  ServiceStatus Cancel(const User& user, int64_t id, JobRecord* out);
  // Submits a job the user may see again, as the user's own new job: its stored (resolved) case, name
  // and priority, with the same validation, limits and quotas as Submit.
  ServiceStatus Resubmit(const User& user, int64_t id, JobRecord* out);
  // Subscribes to a job's updates; notify is called (from any thread, never blocking) when one is ready.
  ServiceStatus Watch(const User& user, int64_t id, uint64_t resume_after_seq, std::function<void()> notify,
                      std::shared_ptr<Watcher>* out);
  void Unwatch(int64_t id, const Watcher* w);
  // The job's queue position when it is queued (0 otherwise).
  void AddQueuePosition(JobRecord* j) const;
  ServiceStatus Results(const User& user, int64_t id, const ResultsArgs& args, JobResults* out);
  ServiceStatus Artefacts(const User& user, int64_t id, std::vector<ArtefactInfo>* out);
  ServiceStatus OpenArtefact(const User& user, int64_t id, const std::string& name, ArtefactFile* out);
  ServiceStatus Counts(ServerCounts* out);
  // Engine throughput over all jobs: Σ steps, Σ simulated time [s], Σ engine wall time [s].
  ServiceStatus EngineTotals(int64_t* steps, double* simulated_s, double* wall_s);

 private:
  // Loads a job the user may see; kNotFound otherwise.
  ServiceStatus Visible(const User& user, int64_t id, JobRecord* out);

  ServiceLimits limits_;
  std::string jobs_dir_;
  MetadataStore* store_;
  Scheduler* scheduler_;
  WatchHub* hub_;
  Authenticator* auth_;
};

// Rough particle count of a case, from its mould volume (or area in 2D) and mean particle size, for
// refusing clearly oversized cases at submit (the exact count is checked when the scene is built).
double EstimateParticles(const CaseSpec& c);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_JOB_SERVICE_H_
