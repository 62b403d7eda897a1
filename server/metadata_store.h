// MetadataStore: the daemon's durable state in one SQLite file — users (token hashes), jobs and their
// state machine, progress samples, bond breaks, crack statistics, run summaries and each job's log —
// so that no accepted job is lost and dashboards can poll without touching HDF5.
//
// Contract:
//  - WAL journal, synchronous=NORMAL (FULL for the commit that accepts a job, so an accepted job
//    survives a power cut, not just a crash), busy_timeout 5 s, foreign keys on. Every transaction that may
//    write starts with BEGIN IMMEDIATE (a deferred read-then-write transaction fails at once with
//    "database is locked" when another connection committed in between). Other processes (e.g.
//    `mudcrackd user add`) may write the same file concurrently.
//  - The schema version lives in PRAGMA user_version; Open applies the compiled-in migrations in order,
//    each in its own IMMEDIATE transaction that also bumps the version, after copying the file to
//    `<path>.v<N>.bak` when it already held data. A file newer than this binary is refused.
//  - Thread safe: one writer connection and one read-only connection, each behind its own mutex.
//  - Job state changes are conditional (e.g. QUEUED → RUNNING only from QUEUED) and report whether they
//    applied, so racing cancels and claims cannot both win.
//  - Errors come back as ServiceStatus: kNotFound for unknown rows, kResourceExhausted when the disk is
//    full, kUnavailable when the file cannot be written, kInternal for other SQLite failures.
#ifndef MUDCRACK_SERVER_METADATA_STORE_H_
#define MUDCRACK_SERVER_METADATA_STORE_H_

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "job_types.h"
#include "mudcrack/observer.h"
#include "mudcrack/state.h"
#include "service_status.h"

struct sqlite3;

namespace mudcrack::server {

struct JobFilter {
  std::string owner;               // "" for every owner
  std::vector<JobState> states;    // empty for every state
  int64_t before_id = 0;           // only ids below this (pagination; 0: no bound)
  int limit = 50;                  // rows returned
};

// One batch of a running job's results, written in a single transaction.
struct ProgressBatch {
  JobProgress progress;            // the latest sample, stored on the job row
  std::vector<Sample> samples;     // new time-series rows (SI, as the engine reports them)
  std::vector<BreakEvent> breaks;  // new bond breaks
  int64_t first_break_index = 0;   // index of breaks[0] in the run
  CrackStats cracks;               // aggregates over all breaks so far
  std::vector<BlockRise> rises;    // new block rises (State::crack_history)
  int64_t first_rise_index = 0;    // index of rises[0] in the run's history
  int64_t initial_blocks = 0;      // the history's initial and largest block counts
  int64_t max_blocks = 0;
};

class MetadataStore {
 public:
  static constexpr int kSchemaVersion = 6;

  // Opens (creating or migrating) the store at `path`.
  static ServiceStatus Open(const std::string& path, std::unique_ptr<MetadataStore>* out);
  ~MetadataStore();
  MetadataStore(const MetadataStore&) = delete;
  MetadataStore& operator=(const MetadataStore&) = delete;

  // The schema version found in the file now.
  int SchemaVersion();
  // Increments and returns the daemon's boot counter (1 on the first start).
  ServiceStatus StartBoot(uint64_t* boot_id);

  // --- users
  ServiceStatus AddUser(const std::string& name, const std::string& token_hash, bool admin, User* out);
  ServiceStatus SetUserToken(const std::string& name, const std::string& token_hash);
  // Removes the user and archives their identity, in one transaction: their queued jobs are cancelled
  // ("cancelled: its owner was removed") and every job of theirs is re-owned by "<name>~removed-<id>",
  // a name no user can have, so that a user added again under the name starts with no jobs. A job
  // running at that moment runs to its end under the archived owner. Open watches of the user are
  // closed by the daemon (Server's user sweep).
  ServiceStatus RemoveUser(const std::string& name);
  ServiceStatus FindUserByTokenHash(const std::string& token_hash, User* out);
  ServiceStatus ListUsers(std::vector<User>* out);

  // --- jobs
  // Inserts a QUEUED job and assigns id and timestamps. When the owner already has a job with the same
  // non-empty request_id, fills *job with that one instead and sets *existed.
  ServiceStatus InsertJob(JobRecord* job, bool* existed);
  ServiceStatus GetJob(int64_t id, JobRecord* out);
  ServiceStatus ListJobs(const JobFilter& f, std::vector<JobRecord>* out, int64_t* total);
  // Every job in `state`, oldest first (case_json included).
  ServiceStatus JobsInState(JobState state, std::vector<JobRecord>* out);
  ServiceStatus CountByState(std::map<JobState, int64_t>* out);
  ServiceStatus CountJobs(const std::string& owner, JobState state, int64_t* n);

  // QUEUED → RUNNING, attempts + 1, start time now; *applied false when the job was not QUEUED.
  ServiceStatus MarkRunning(int64_t id, uint64_t boot_id, bool* applied);
  // QUEUED → CANCELLED; *applied false when it was not QUEUED.
  ServiceStatus CancelIfQueued(int64_t id, const std::string& message, bool* applied);
  ServiceStatus SetCancelRequested(int64_t id);
  // RUNNING → a final state with its error (kOk for SUCCEEDED) and, when given, the run summary.
  ServiceStatus FinishJob(int64_t id, JobState state, ErrorCode code, const std::string& message,
                          const RunSummary* summary);
  // RUNNING → QUEUED (graceful stop): keeps the checkpoint; the job's engine wall time so far becomes
  // `wall_total_s` (the next attempt adds to it).
  ServiceStatus RequeueJob(int64_t id, double wall_total_s);
  // After a crash: every RUNNING job goes back to QUEUED, or to CANCELLED when a cancel was asked, or
  // to FAILED after `max_crashes` interrupted runs. Writes one log line per job and returns the ids.
  ServiceStatus RecoverInterrupted(int max_crashes, std::vector<int64_t>* requeued, std::vector<int64_t>* ended);

  // --- studies (store_studies.cpp)
  // Inserts the study and every child (QUEUED, study_id/index/label set) in one transaction synced to
  // disk, so that an accepted study has all its children or none. When the owner already has a study
  // with the same non-empty request_id, fills *study with that one instead and sets *existed.
  ServiceStatus InsertStudy(StudyRecord* study, std::vector<JobRecord>* children, bool* existed);
  ServiceStatus GetStudy(int64_t id, StudyRecord* out);
  // The owner's studies (every owner's for ""), newest first, at most `limit`.
  ServiceStatus ListStudies(const std::string& owner, int limit, std::vector<StudyRecord>* out);
  // The study's children in study order (case_json included).
  ServiceStatus StudyChildren(int64_t study_id, std::vector<JobRecord>* out);
  // Studies whose cancel was asked and that still have a child that is not final.
  ServiceStatus StudiesBeingCancelled(std::vector<int64_t>* out);
  ServiceStatus SetStudyCancelRequested(int64_t id);
  // Adds children to a study that grows (a calibration's evaluations), each with its study_index and
  // label set, in one synced transaction; the study's child count follows.
  ServiceStatus AddStudyChildren(int64_t study_id, std::vector<JobRecord>* children);
  ServiceStatus SetStudyProgress(int64_t id, const std::string& progress_json);
  // Every study of `kind`, oldest first.
  ServiceStatus StudiesOfKind(const std::string& kind, std::vector<StudyRecord>* out);
  // The executor's handle of the job's current attempt (Slurm: its job id; "" clears it).
  ServiceStatus SetExecutorRef(int64_t id, const std::string& ref);

  // --- results
  ServiceStatus RecordProgress(int64_t id, const ProgressBatch& batch);
  // Forgets results past a checkpoint (samples after `time`, breaks from index `break_count`, block
  // rises from index `rise_count`), or all of them with time < 0, before a run resumes or reruns.
  ServiceStatus ResetResults(int64_t id, double time, int64_t break_count, int64_t rise_count);
  ServiceStatus SetCheckpoint(int64_t id, const std::string& file, double time);
  ServiceStatus SetParticles(int64_t id, int64_t particles);
  ServiceStatus SetWallDone(int64_t id, double wall_s);
  ServiceStatus AppendLog(int64_t id, const std::string& kind, const std::string& message);

  ServiceStatus Series(int64_t id, std::vector<Sample>* out);
  ServiceStatus Breaks(int64_t id, int limit, std::vector<BreakEvent>* out, int64_t* total);
  ServiceStatus GetCrackStats(int64_t id, CrackStats* out);
  // The job's crack history (block rises, first macro-crack); `started` false before any was stored.
  ServiceStatus GetCrackHistory(int64_t id, CrackHistory* out);
  ServiceStatus Log(int64_t id, std::vector<LogEntry>* out);
  // *found false when the job has no summary (yet).
  ServiceStatus GetSummary(int64_t id, RunSummary* out, bool* found);
  // Engine throughput over every job's latest progress: Σ steps, Σ simulated time [s], Σ wall time [s].
  ServiceStatus EngineTotals(int64_t* steps, double* simulated_s, double* wall_s);
  // Wall seconds of the job's earlier attempts.
  ServiceStatus GetWallDone(int64_t id, double* wall_s);

 private:
  explicit MetadataStore(std::string path);
  ServiceStatus Migrate();
  // Runs body on the writer connection, under its mutex, in BEGIN IMMEDIATE … COMMIT: committed when
  // body returns OK, rolled back otherwise. A failure (sql::StoreError) comes back as kInternal.
  ServiceStatus Write(const std::function<ServiceStatus()>& body);
  // Runs body on the read-only connection under its mutex; a failure comes back as kInternal.
  ServiceStatus Read(const std::function<ServiceStatus()>& body);

  std::string path_;
  std::mutex write_mu_;
  sqlite3* writer_ = nullptr;
  std::mutex read_mu_;
  sqlite3* reader_ = nullptr;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_METADATA_STORE_H_
