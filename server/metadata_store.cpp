// MetadataStore on SQLite: the schema and its migrations, opening (and migrating) the store, the boot
// counter. The rest of the store is one file per table group: store_users.cpp, store_jobs.cpp,
// store_results.cpp, store_log.cpp; the SQL layer is sqlite_wrapper.h.
#include "metadata_store.h"

#include <filesystem>
#include <utility>

#include "sqlite_wrapper.h"

namespace mudcrack::server {
namespace {

using sql::Exec;
using sql::Internal;
using sql::OpenConnection;
using sql::Stmt;
using sql::StoreError;
using sql::WriteTxn;

// Ordered migrations: kMigrations[k] takes user_version k to k + 1. Never edit a released entry;
// append a new one (and bump kSchemaVersion).
const char* const kMigrations[] = {
    // 0 → 1: the initial schema.
    R"sql(
CREATE TABLE meta(
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL) STRICT;
CREATE TABLE users(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  token_hash TEXT NOT NULL UNIQUE,          -- hex SHA-256 of the bearer token; the token is never stored
  admin INTEGER NOT NULL DEFAULT 0,
  created_ms INTEGER NOT NULL) STRICT;
CREATE TABLE jobs(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  owner TEXT NOT NULL,
  name TEXT NOT NULL DEFAULT '',
  request_id TEXT,                          -- idempotency key; NULL for none
  scene TEXT NOT NULL DEFAULT '',
  preset TEXT NOT NULL DEFAULT '',
  case_json TEXT NOT NULL,                  -- the resolved, complete case
  state INTEGER NOT NULL,                   -- mudcrack.v1.JobState
  priority INTEGER NOT NULL DEFAULT 0,
  threads INTEGER NOT NULL DEFAULT 1,
  particles INTEGER NOT NULL DEFAULT 0,
  submit_ms INTEGER NOT NULL,
  start_ms INTEGER NOT NULL DEFAULT 0,
  end_ms INTEGER NOT NULL DEFAULT 0,
  update_ms INTEGER NOT NULL,
  attempts INTEGER NOT NULL DEFAULT 0,      -- worker starts
  crashes INTEGER NOT NULL DEFAULT 0,       -- runs interrupted by a daemon crash
  boot_id INTEGER NOT NULL DEFAULT 0,       -- the daemon boot that last started it
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  checkpoint TEXT NOT NULL DEFAULT '',      -- file in the job's directory
  checkpoint_time REAL NOT NULL DEFAULT 0,  -- [s]
  wall_done REAL NOT NULL DEFAULT 0,        -- engine wall time of finished attempts [s]
  p_has INTEGER NOT NULL DEFAULT 0,         -- latest sample, SI units
  p_fraction REAL NOT NULL DEFAULT 0,
  p_time REAL NOT NULL DEFAULT 0,
  p_w_mean REAL NOT NULL DEFAULT 0,
  p_ss INTEGER NOT NULL DEFAULT 0,
  p_sb INTEGER NOT NULL DEFAULT 0,
  p_blocks INTEGER NOT NULL DEFAULT 0,
  p_cif REAL NOT NULL DEFAULT 0,
  p_eta REAL NOT NULL DEFAULT -1,
  p_wall REAL NOT NULL DEFAULT 0,
  p_mech INTEGER NOT NULL DEFAULT 0,
  p_hyd INTEGER NOT NULL DEFAULT 0,
  p_load REAL NOT NULL DEFAULT 0,
  p_disp REAL NOT NULL DEFAULT 0,
  error_code INTEGER NOT NULL DEFAULT 0,
  error_message TEXT NOT NULL DEFAULT '',
  UNIQUE(owner, request_id)) STRICT;
CREATE INDEX jobs_by_state ON jobs(state, id);
CREATE INDEX jobs_by_owner ON jobs(owner, id);
CREATE TABLE samples(                       -- the time series, SI units (mudcrack::Sample)
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  time REAL NOT NULL,
  w_mean REAL NOT NULL, w_top REAL NOT NULL, w_bottom REAL NOT NULL,
  ss INTEGER NOT NULL, sb INTEGER NOT NULL, blocks INTEGER NOT NULL,
  cif REAL NOT NULL, tension_fraction REAL NOT NULL,
  mean_tensile REAL NOT NULL, mean_compressive REAL NOT NULL, curling REAL NOT NULL,
  evaporated REAL NOT NULL, shortfall REAL NOT NULL, load REAL NOT NULL, displacement REAL NOT NULL,
  mech INTEGER NOT NULL, hyd INTEGER NOT NULL, wall REAL NOT NULL, progress REAL NOT NULL, eta REAL NOT NULL,
  PRIMARY KEY(job_id, time)) WITHOUT ROWID, STRICT;
CREATE TABLE breaks(                        -- bond breaks in run order, SI units
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  time REAL NOT NULL, bond INTEGER NOT NULL, i INTEGER NOT NULL, j INTEGER NOT NULL,
  type INTEGER NOT NULL, mode INTEGER NOT NULL, w REAL NOT NULL, w_mean REAL NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
  PRIMARY KEY(job_id, idx)) WITHOUT ROWID, STRICT;
CREATE TABLE crack_stats(
  job_id INTEGER PRIMARY KEY REFERENCES jobs(id) ON DELETE CASCADE,
  soil_soil INTEGER NOT NULL, soil_boundary INTEGER NOT NULL,
  tensile INTEGER NOT NULL, shear INTEGER NOT NULL, mixed INTEGER NOT NULL,
  first_crack_time REAL NOT NULL, first_crack_w REAL NOT NULL,
  first_detach_time REAL NOT NULL, first_detach_w REAL NOT NULL) STRICT;
CREATE TABLE summaries(
  job_id INTEGER PRIMARY KEY REFERENCES jobs(id) ON DELETE CASCADE,
  time REAL NOT NULL, w_mean REAL NOT NULL, ss INTEGER NOT NULL, sb INTEGER NOT NULL,
  blocks INTEGER NOT NULL, cif REAL NOT NULL, wall REAL NOT NULL, mech INTEGER NOT NULL,
  hyd INTEGER NOT NULL, particles INTEGER NOT NULL, bonds INTEGER NOT NULL, status TEXT NOT NULL) STRICT;
CREATE TABLE job_log(
  id INTEGER PRIMARY KEY,
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  time_ms INTEGER NOT NULL,
  kind TEXT NOT NULL,
  message TEXT NOT NULL) STRICT;
CREATE INDEX job_log_by_job ON job_log(job_id, id);
)sql",
    // 1 → 2: the engine's crack history (State::crack_history): block rises and the first macro-crack.
    R"sql(
CREATE TABLE crack_history(
  job_id INTEGER PRIMARY KEY REFERENCES jobs(id) ON DELETE CASCADE,
  initial_blocks INTEGER NOT NULL,          -- blocks with no bond broken
  max_blocks INTEGER NOT NULL) STRICT;      -- largest block count so far
CREATE TABLE block_rises(                   -- every rise of the block count, in order; idx 0 is the
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,  -- first macro-crack; SI units
  idx INTEGER NOT NULL,
  blocks INTEGER NOT NULL,                  -- the block count reached
  break_index INTEGER NOT NULL,             -- breaks.idx of the break that completed it (-1: not pinned)
  bond INTEGER NOT NULL,                    -- that break's bond (-1: not pinned)
  time REAL NOT NULL, w_mean REAL NOT NULL, x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
  PRIMARY KEY(job_id, idx)) WITHOUT ROWID, STRICT;
ALTER TABLE jobs ADD COLUMN p_max_blocks INTEGER NOT NULL DEFAULT 0;  -- latest sample: largest block count
ALTER TABLE jobs ADD COLUMN p_macro_blocks INTEGER NOT NULL DEFAULT 0;  -- first macro-crack (0: none yet)
ALTER TABLE jobs ADD COLUMN p_macro_break INTEGER NOT NULL DEFAULT -1;
ALTER TABLE jobs ADD COLUMN p_macro_bond INTEGER NOT NULL DEFAULT -1;
ALTER TABLE jobs ADD COLUMN p_macro_time REAL NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN p_macro_w REAL NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN p_macro_x REAL NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN p_macro_y REAL NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN p_macro_z REAL NOT NULL DEFAULT 0;
)sql",
    // 2 → 3: user identity. users.id becomes AUTOINCREMENT (a new user never gets a removed user's id),
    // and the jobs of users removed before this version, whose owner names no user any more, are
    // archived under "<name>~removed" (a name no user can have) so that a user added again under that
    // name does not inherit them; their queued jobs are cancelled (error code 9: CANCELLED).
    R"sql(
CREATE TABLE users_v3(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL UNIQUE,
  token_hash TEXT NOT NULL UNIQUE,          -- hex SHA-256 of the bearer token; the token is never stored
  admin INTEGER NOT NULL DEFAULT 0,
  created_ms INTEGER NOT NULL) STRICT;
INSERT INTO users_v3(id, name, token_hash, admin, created_ms) SELECT id, name, token_hash, admin, created_ms FROM users;
DROP TABLE users;
ALTER TABLE users_v3 RENAME TO users;
UPDATE jobs SET state = 5, error_code = 9, error_message = 'cancelled: its owner was removed',
  end_ms = CAST((julianday('now') - 2440587.5) * 86400000 AS INTEGER), update_ms = CAST((julianday('now') - 2440587.5) * 86400000 AS INTEGER)
  WHERE state = 1 AND owner NOT IN (SELECT name FROM users);
UPDATE jobs SET owner = owner || '~removed' WHERE owner NOT IN (SELECT name FROM users) AND instr(owner, '~') = 0;
)sql",
    // 3 → 4: the stop criterion a finished job reached, so that one cut by the wall-time limit says so.
    R"sql(
ALTER TABLE jobs ADD COLUMN stopped_by TEXT NOT NULL DEFAULT '';  -- StopCriterionReached ('': none)
)sql",
    // 4 → 5: studies (a parent of child jobs) and the executor's handle of a job's current attempt.
    R"sql(
CREATE TABLE studies(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  owner TEXT NOT NULL,
  name TEXT NOT NULL DEFAULT '',
  request_id TEXT,                          -- idempotency key; NULL for none
  kind TEXT NOT NULL,                       -- ensemble | sweep
  plan_json TEXT NOT NULL,                  -- the plan as submitted
  base_case_json TEXT NOT NULL,             -- the resolved base case
  submit_ms INTEGER NOT NULL,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  slurm_partition TEXT NOT NULL DEFAULT '', -- per-study narrowing of the daemon's Slurm settings
  slurm_account TEXT NOT NULL DEFAULT '',
  slurm_time_limit_min INTEGER NOT NULL DEFAULT 0,
  slurm_cores_per_run INTEGER NOT NULL DEFAULT 0,
  children INTEGER NOT NULL) STRICT;
CREATE INDEX studies_owner ON studies(owner, id);
ALTER TABLE jobs ADD COLUMN study_id INTEGER;                          -- studies.id; NULL: a job of its own
ALTER TABLE jobs ADD COLUMN study_index INTEGER NOT NULL DEFAULT 0;     -- 0-based place in its study
ALTER TABLE jobs ADD COLUMN study_label TEXT NOT NULL DEFAULT '';       -- what varies for it ("seed=3")
ALTER TABLE jobs ADD COLUMN executor_ref TEXT NOT NULL DEFAULT '';      -- Slurm job id of the current attempt
CREATE INDEX jobs_study ON jobs(study_id, study_index) WHERE study_id IS NOT NULL;
)sql",
    // 5 → 6: a calibration study's progress (its optimiser's state: evaluations, best so far, finished).
    R"sql(
ALTER TABLE studies ADD COLUMN progress_json TEXT NOT NULL DEFAULT '';  -- calibration: study_calibration.h
)sql",
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == MetadataStore::kSchemaVersion,
              "one migration per schema version");

}  // namespace

MetadataStore::MetadataStore(std::string path) : path_(std::move(path)) {}

MetadataStore::~MetadataStore() {
  if (reader_ != nullptr) sqlite3_close(reader_);
  if (writer_ != nullptr) {
    sqlite3_exec(writer_, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr);
    sqlite3_close(writer_);
  }
}

ServiceStatus MetadataStore::Open(const std::string& path, std::unique_ptr<MetadataStore>* out) {
  std::unique_ptr<MetadataStore> s(new MetadataStore(path));
  try {
    s->writer_ = OpenConnection(path, false);
    Exec(s->writer_, "PRAGMA journal_mode=WAL;");
    ServiceStatus st = s->Migrate();
    if (!st.ok()) return st;
    s->reader_ = OpenConnection(path, true);
  } catch (const std::exception& e) {
    return Internal(e);
  }
  *out = std::move(s);
  return ServiceStatus::Ok();
}

int MetadataStore::SchemaVersion() {
  std::lock_guard<std::mutex> lock(write_mu_);
  Stmt s(writer_, "PRAGMA user_version");
  return s.Step() ? static_cast<int>(s.Int(0)) : 0;
}

ServiceStatus MetadataStore::Migrate() {
  std::lock_guard<std::mutex> lock(write_mu_);
  int version;
  {
    Stmt s(writer_, "PRAGMA user_version");
    version = s.Step() ? static_cast<int>(s.Int(0)) : 0;
  }
  if (version > kSchemaVersion)
    return ServiceStatus::Error(ErrorCode::kFailedPrecondition,
                                path_ + " has schema version " + std::to_string(version) + "; this mudcrackd knows up to " +
                                    std::to_string(kSchemaVersion) + " (use a newer mudcrackd)");
  if (version > 0 && version < kSchemaVersion) {
    // keep a copy of the old file before changing its schema
    std::string backup = path_ + ".v" + std::to_string(version) + ".bak";
    std::error_code ec;
    std::filesystem::remove(backup, ec);
    Stmt v(writer_, "VACUUM INTO ?");
    v.Bind(1, backup).Run();
  }
  while (version < kSchemaVersion) {
    WriteTxn txn(writer_);
    // re-read inside the lock: another process may have migrated meanwhile (the statement is finished
    // before the step runs: a step may drop a table, which an open statement would lock)
    int now = 0;
    {
      Stmt s(writer_, "PRAGMA user_version");
      now = s.Step() ? static_cast<int>(s.Int(0)) : 0;
    }
    if (now != version) {
      version = now;
      continue;
    }
    Exec(writer_, kMigrations[version]);
    Exec(writer_, ("PRAGMA user_version=" + std::to_string(version + 1)).c_str());
    txn.Commit();
    ++version;
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::Write(const std::function<ServiceStatus()>& body) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    ServiceStatus st = body();
    if (st.ok()) txn.Commit();
    return st;
  } catch (const std::exception& e) {
    return Internal(e);
  }
}

ServiceStatus MetadataStore::Read(const std::function<ServiceStatus()>& body) {
  std::lock_guard<std::mutex> lock(read_mu_);
  try {
    return body();
  } catch (const std::exception& e) {
    return Internal(e);
  }
}

ServiceStatus MetadataStore::StartBoot(uint64_t* boot_id) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt up(writer_,
            "INSERT INTO meta(key, value) VALUES('boot', '1') "
            "ON CONFLICT(key) DO UPDATE SET value = CAST(CAST(value AS INTEGER) + 1 AS TEXT) RETURNING value");
    if (!up.Step()) throw StoreError("boot counter");
    *boot_id = static_cast<uint64_t>(std::stoll(up.Text(0)));
    up.Reset();
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

}  // namespace mudcrack::server
