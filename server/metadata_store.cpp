// MetadataStore on SQLite: schema and migrations, a small RAII layer over sqlite3 statements and
// IMMEDIATE transactions, and the job state machine's conditional updates.
#include "metadata_store.h"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace mudcrack::server {
namespace {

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
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == MetadataStore::kSchemaVersion,
              "one migration per schema version");

struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Fail(sqlite3* db, const std::string& what) {
  throw StoreError(what + ": " + sqlite3_errmsg(db));
}

void Exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err != nullptr ? err : "unknown error";
    sqlite3_free(err);
    throw StoreError(std::string("sqlite: ") + msg);
  }
}

// A prepared statement; Bind* are 1-based, column readers 0-based.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) Fail(db, "prepare");
  }
  ~Stmt() { sqlite3_finalize(st_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& Bind(int k, int64_t v) { return Check(sqlite3_bind_int64(st_, k, v)); }
  Stmt& Bind(int k, int v) { return Bind(k, static_cast<int64_t>(v)); }
  Stmt& Bind(int k, double v) { return Check(sqlite3_bind_double(st_, k, v)); }
  Stmt& Bind(int k, const std::string& v) {
    return Check(sqlite3_bind_text(st_, k, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  Stmt& BindNull(int k) { return Check(sqlite3_bind_null(st_, k)); }

  // True while a row is available.
  bool Step() {
    int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail(db_, "step");
  }
  void Run() {
    while (Step()) {
    }
  }
  void Reset() {
    sqlite3_reset(st_);
    sqlite3_clear_bindings(st_);
  }
  int64_t Int(int c) const { return sqlite3_column_int64(st_, c); }
  double Real(int c) const { return sqlite3_column_double(st_, c); }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(st_, c);
    return t != nullptr ? std::string(reinterpret_cast<const char*>(t), sqlite3_column_bytes(st_, c)) : std::string();
  }
  bool IsNull(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }

 private:
  Stmt& Check(int rc) {
    if (rc != SQLITE_OK) Fail(db_, "bind");
    return *this;
  }
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

// BEGIN IMMEDIATE … COMMIT; rolls back when not committed.
class WriteTxn {
 public:
  explicit WriteTxn(sqlite3* db) : db_(db) { Exec(db_, "BEGIN IMMEDIATE"); }
  ~WriteTxn() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void Commit() {
    Exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

// A read transaction on the reader connection, so multi-statement reads see one snapshot.
class ReadTxn {
 public:
  explicit ReadTxn(sqlite3* db) : db_(db) { Exec(db_, "BEGIN"); }
  ~ReadTxn() { sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr); }

 private:
  sqlite3* db_;
};

sqlite3* OpenConnection(const std::string& path, bool read_only) {
  sqlite3* db = nullptr;
  int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string msg = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw StoreError("cannot open " + path + ": " + msg);
  }
  sqlite3_busy_timeout(db, 5000);
  Exec(db, "PRAGMA foreign_keys=ON; PRAGMA synchronous=NORMAL;");
  if (read_only) Exec(db, "PRAGMA query_only=ON;");
  return db;
}

ServiceStatus Internal(const std::exception& e) { return ServiceStatus::Error(ErrorCode::kInternal, std::string("store: ") + e.what()); }

constexpr const char* kJobColumns =
    "id, owner, name, COALESCE(request_id, ''), scene, preset, case_json, state, priority, threads, particles, "
    "submit_ms, start_ms, end_ms, update_ms, attempts, cancel_requested, checkpoint, checkpoint_time, "
    "p_has, p_fraction, p_time, p_w_mean, p_ss, p_sb, p_blocks, p_cif, p_eta, p_wall, p_mech, p_hyd, p_load, p_disp, "
    "error_code, error_message, p_max_blocks, p_macro_blocks, p_macro_break, p_macro_bond, p_macro_time, p_macro_w, "
    "p_macro_x, p_macro_y, p_macro_z";

JobRecord ReadJob(const Stmt& s) {
  JobRecord j;
  int c = 0;
  j.id = s.Int(c++);
  j.owner = s.Text(c++);
  j.name = s.Text(c++);
  j.request_id = s.Text(c++);
  j.scene = s.Text(c++);
  j.preset = s.Text(c++);
  j.case_json = s.Text(c++);
  j.state = static_cast<JobState>(s.Int(c++));
  j.priority = static_cast<int>(s.Int(c++));
  j.threads = static_cast<int>(s.Int(c++));
  j.particles = s.Int(c++);
  j.submit_ms = s.Int(c++);
  j.start_ms = s.Int(c++);
  j.end_ms = s.Int(c++);
  j.update_ms = s.Int(c++);
  j.attempts = static_cast<int>(s.Int(c++));
  j.cancel_requested = s.Int(c++) != 0;
  j.checkpoint = s.Text(c++);
  j.checkpoint_time = s.Real(c++);
  JobProgress& p = j.progress;
  p.has_sample = s.Int(c++) != 0;
  p.fraction = s.Real(c++);
  p.time = s.Real(c++);
  p.w_mean = s.Real(c++);
  p.microcracks_soil_soil = s.Int(c++);
  p.microcracks_soil_boundary = s.Int(c++);
  p.blocks = s.Int(c++);
  p.crack_intensity = s.Real(c++);
  p.eta_seconds = s.Real(c++);
  p.wall_seconds = s.Real(c++);
  p.mechanical_steps = s.Int(c++);
  p.hydraulic_steps = s.Int(c++);
  p.load = s.Real(c++);
  p.displacement = s.Real(c++);
  j.error_code = static_cast<ErrorCode>(s.Int(c++));
  j.error_message = s.Text(c++);
  p.max_blocks = s.Int(c++);
  BlockRise& r = p.first_macro_crack;
  r.blocks = s.Int(c++);
  r.break_index = s.Int(c++);
  r.bond = static_cast<int32_t>(s.Int(c++));
  r.time = s.Real(c++);
  r.w_mean = s.Real(c++);
  const double x = s.Real(c++), y = s.Real(c++), z = s.Real(c++);
  r.position = Vec3{x, y, z};
  p.has_first_macro_crack = r.blocks > 0;
  return j;
}

void InsertLog(sqlite3* db, int64_t id, const std::string& kind, const std::string& message) {
  Stmt s(db, "INSERT INTO job_log(job_id, time_ms, kind, message) VALUES(?, ?, ?, ?)");
  s.Bind(1, id).Bind(2, NowMs()).Bind(3, kind).Bind(4, message).Run();
}

// SQLite REAL columns cannot hold NaN (it reads back as NULL); store non-finite values as 0.
double Finite(double v) { return std::isfinite(v) ? v : 0.0; }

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
    // re-read inside the lock: another process may have migrated meanwhile
    Stmt s(writer_, "PRAGMA user_version");
    int now = s.Step() ? static_cast<int>(s.Int(0)) : 0;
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

// --- users

ServiceStatus MetadataStore::AddUser(const std::string& name, const std::string& token_hash, bool admin, User* out) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    {
      Stmt q(writer_, "SELECT 1 FROM users WHERE name = ?");
      q.Bind(1, name);
      if (q.Step()) return ServiceStatus::Error(ErrorCode::kAlreadyExists, "user '" + name + "' already exists");
    }
    int64_t now = NowMs();
    Stmt s(writer_, "INSERT INTO users(name, token_hash, admin, created_ms) VALUES(?, ?, ?, ?) RETURNING id");
    s.Bind(1, name).Bind(2, token_hash).Bind(3, admin ? 1 : 0).Bind(4, now);
    if (!s.Step()) throw StoreError("insert user");
    if (out != nullptr) *out = User{s.Int(0), name, admin, now};
    s.Reset();
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::SetUserToken(const std::string& name, const std::string& token_hash) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "UPDATE users SET token_hash = ? WHERE name = ?");
    s.Bind(1, token_hash).Bind(2, name).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "no user '" + name + "'");
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::RemoveUser(const std::string& name) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "DELETE FROM users WHERE name = ?");
    s.Bind(1, name).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "no user '" + name + "'");
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::FindUserByTokenHash(const std::string& token_hash, User* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  try {
    Stmt s(reader_, "SELECT id, name, admin, created_ms FROM users WHERE token_hash = ?");
    s.Bind(1, token_hash);
    if (!s.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "no user with that token");
    *out = User{s.Int(0), s.Text(1), s.Int(2) != 0, s.Int(3)};
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::ListUsers(std::vector<User>* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  out->clear();
  try {
    Stmt s(reader_, "SELECT id, name, admin, created_ms FROM users ORDER BY name");
    while (s.Step()) out->push_back(User{s.Int(0), s.Text(1), s.Int(2) != 0, s.Int(3)});
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

// --- jobs

ServiceStatus MetadataStore::InsertJob(JobRecord* job, bool* existed) {
  std::lock_guard<std::mutex> lock(write_mu_);
  *existed = false;
  try {
    // an accepted job survives even a power cut: this commit is synced to disk (FULL), the others
    // (progress, state changes that a restart can redo) stay NORMAL
    Exec(writer_, "PRAGMA synchronous=FULL");
    struct Restore {
      sqlite3* db;
      ~Restore() { sqlite3_exec(db, "PRAGMA synchronous=NORMAL", nullptr, nullptr, nullptr); }
    } restore{writer_};
    WriteTxn txn(writer_);
    if (!job->request_id.empty()) {
      Stmt q(writer_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE owner = ? AND request_id = ?").c_str());
      q.Bind(1, job->owner).Bind(2, job->request_id);
      if (q.Step()) {
        *job = ReadJob(q);
        *existed = true;
        return ServiceStatus::Ok();
      }
    }
    int64_t now = NowMs();
    Stmt s(writer_,
           "INSERT INTO jobs(owner, name, request_id, scene, preset, case_json, state, priority, threads, submit_ms, "
           "update_ms) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
    s.Bind(1, job->owner).Bind(2, job->name);
    if (job->request_id.empty()) s.BindNull(3); else s.Bind(3, job->request_id);
    s.Bind(4, job->scene).Bind(5, job->preset).Bind(6, job->case_json).Bind(7, static_cast<int>(JobState::kQueued));
    s.Bind(8, job->priority).Bind(9, job->threads).Bind(10, now).Bind(11, now);
    if (!s.Step()) throw StoreError("insert job");
    job->id = s.Int(0);
    s.Reset();
    job->state = JobState::kQueued;
    job->submit_ms = job->update_ms = now;
    InsertLog(writer_, job->id, "submitted",
              "accepted from " + job->owner + " (scene " + job->scene + ", " + std::to_string(job->threads) +
                  (job->threads == 1 ? " thread)" : " threads)"));
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::GetJob(int64_t id, JobRecord* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  try {
    Stmt s(reader_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?").c_str());
    s.Bind(1, id);
    if (!s.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " not found");
    *out = ReadJob(s);
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::ListJobs(const JobFilter& f, std::vector<JobRecord>* out, int64_t* total) {
  std::lock_guard<std::mutex> lock(read_mu_);
  out->clear();
  try {
    std::string where = " WHERE 1";
    if (!f.owner.empty()) where += " AND owner = ?1";
    if (!f.states.empty()) {
      where += " AND state IN (";
      for (size_t k = 0; k < f.states.size(); ++k)
      {
        if (k > 0) where += ',';
        where += std::to_string(static_cast<int>(f.states[k]));
      }
      where += ")";
    }
    ReadTxn txn(reader_);
    {
      Stmt c(reader_, ("SELECT COUNT(*) FROM jobs" + where).c_str());
      if (!f.owner.empty()) c.Bind(1, f.owner);
      *total = c.Step() ? c.Int(0) : 0;
    }
    std::string page = where;
    if (f.before_id > 0) page += " AND id < ?2";
    Stmt s(reader_, (std::string("SELECT ") + kJobColumns + " FROM jobs" + page + " ORDER BY id DESC LIMIT ?3").c_str());
    if (!f.owner.empty()) s.Bind(1, f.owner);
    if (f.before_id > 0) s.Bind(2, f.before_id);
    s.Bind(3, f.limit);
    while (s.Step()) out->push_back(ReadJob(s));
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::JobsInState(JobState state, std::vector<JobRecord>* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  out->clear();
  try {
    Stmt s(reader_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE state = ? ORDER BY id").c_str());
    s.Bind(1, static_cast<int>(state));
    while (s.Step()) out->push_back(ReadJob(s));
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::CountByState(std::map<JobState, int64_t>* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  out->clear();
  try {
    Stmt s(reader_, "SELECT state, COUNT(*) FROM jobs GROUP BY state");
    while (s.Step()) (*out)[static_cast<JobState>(s.Int(0))] = s.Int(1);
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::CountJobs(const std::string& owner, JobState state, int64_t* n) {
  std::lock_guard<std::mutex> lock(read_mu_);
  try {
    Stmt s(reader_, "SELECT COUNT(*) FROM jobs WHERE owner = ? AND state = ?");
    s.Bind(1, owner).Bind(2, static_cast<int>(state));
    *n = s.Step() ? s.Int(0) : 0;
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::MarkRunning(int64_t id, uint64_t boot_id, bool* applied) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    int64_t now = NowMs();
    Stmt s(writer_,
           "UPDATE jobs SET state = ?, attempts = attempts + 1, start_ms = ?, update_ms = ?, boot_id = ? "
           "WHERE id = ? AND state = ?");
    s.Bind(1, static_cast<int>(JobState::kRunning)).Bind(2, now).Bind(3, now).Bind(4, static_cast<int64_t>(boot_id));
    s.Bind(5, id).Bind(6, static_cast<int>(JobState::kQueued)).Run();
    *applied = sqlite3_changes(writer_) > 0;
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::CancelIfQueued(int64_t id, const std::string& message, bool* applied) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    int64_t now = NowMs();
    Stmt s(writer_,
           "UPDATE jobs SET state = ?, end_ms = ?, update_ms = ?, error_code = ?, error_message = ?, cancel_requested = 1 "
           "WHERE id = ? AND state = ?");
    s.Bind(1, static_cast<int>(JobState::kCancelled)).Bind(2, now).Bind(3, now);
    s.Bind(4, static_cast<int>(ErrorCode::kCancelled)).Bind(5, message).Bind(6, id);
    s.Bind(7, static_cast<int>(JobState::kQueued)).Run();
    *applied = sqlite3_changes(writer_) > 0;
    if (*applied) InsertLog(writer_, id, "finished", message);
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::SetCancelRequested(int64_t id) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "UPDATE jobs SET cancel_requested = 1, update_ms = ? WHERE id = ?");
    s.Bind(1, NowMs()).Bind(2, id).Run();
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::FinishJob(int64_t id, JobState state, ErrorCode code, const std::string& message,
                                       const RunSummary* summary) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    int64_t now = NowMs();
    Stmt s(writer_, "UPDATE jobs SET state = ?, end_ms = ?, update_ms = ?, error_code = ?, error_message = ? WHERE id = ?");
    s.Bind(1, static_cast<int>(state)).Bind(2, now).Bind(3, now).Bind(4, static_cast<int>(code)).Bind(5, message);
    s.Bind(6, id).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " not found");
    if (summary != nullptr) {
      Stmt u(writer_,
             "INSERT OR REPLACE INTO summaries(job_id, time, w_mean, ss, sb, blocks, cif, wall, mech, hyd, particles, bonds, "
             "status) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      u.Bind(1, id).Bind(2, Finite(summary->time)).Bind(3, Finite(summary->w_mean)).Bind(4, summary->microcracks_soil_soil);
      u.Bind(5, summary->microcracks_soil_boundary).Bind(6, summary->blocks).Bind(7, Finite(summary->crack_intensity));
      u.Bind(8, Finite(summary->wall_seconds)).Bind(9, summary->mechanical_steps).Bind(10, summary->hydraulic_steps);
      u.Bind(11, summary->particles).Bind(12, summary->bonds).Bind(13, summary->status).Run();
    }
    InsertLog(writer_, id, "finished", std::string(JobStateName(state)) + (message.empty() ? "" : ": " + message));
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::RequeueJob(int64_t id, double wall_total_s) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "UPDATE jobs SET state = ?, update_ms = ?, wall_done = ? WHERE id = ? AND state = ?");
    s.Bind(1, static_cast<int>(JobState::kQueued)).Bind(2, NowMs()).Bind(3, Finite(wall_total_s)).Bind(4, id);
    s.Bind(5, static_cast<int>(JobState::kRunning)).Run();
    InsertLog(writer_, id, "interrupted", "the daemon stopped; the job goes back to the queue");
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::RecoverInterrupted(int max_crashes, std::vector<int64_t>* requeued,
                                                std::vector<int64_t>* ended) {
  std::lock_guard<std::mutex> lock(write_mu_);
  requeued->clear();
  ended->clear();
  try {
    WriteTxn txn(writer_);
    struct Row {
      int64_t id;
      int crashes;
      bool cancel;
      std::string checkpoint;
      double checkpoint_time;
    };
    std::vector<Row> rows;
    {
      Stmt q(writer_, "SELECT id, crashes, cancel_requested, checkpoint, checkpoint_time FROM jobs WHERE state = ?");
      q.Bind(1, static_cast<int>(JobState::kRunning));
      while (q.Step())
        rows.push_back({q.Int(0), static_cast<int>(q.Int(1)), q.Int(2) != 0, q.Text(3), q.Real(4)});
    }
    int64_t now = NowMs();
    for (const Row& r : rows) {
      if (r.cancel || r.crashes + 1 >= max_crashes) {
        bool cancel = r.cancel;
        std::string msg = cancel ? "cancelled (the daemon stopped while the job was being cancelled)"
                                 : "the daemon was interrupted " + std::to_string(r.crashes + 1) +
                                       " times while running this job; giving up";
        Stmt u(writer_,
               "UPDATE jobs SET state = ?, crashes = crashes + 1, end_ms = ?, update_ms = ?, error_code = ?, "
               "error_message = ? WHERE id = ?");
        u.Bind(1, static_cast<int>(cancel ? JobState::kCancelled : JobState::kFailed)).Bind(2, now).Bind(3, now);
        u.Bind(4, static_cast<int>(cancel ? ErrorCode::kCancelled : ErrorCode::kInternal)).Bind(5, msg).Bind(6, r.id).Run();
        InsertLog(writer_, r.id, "finished", msg);
        ended->push_back(r.id);
      } else {
        Stmt u(writer_,
               "UPDATE jobs SET state = ?, crashes = crashes + 1, update_ms = ?, wall_done = MAX(wall_done, p_wall) "
               "WHERE id = ?");
        u.Bind(1, static_cast<int>(JobState::kQueued)).Bind(2, now).Bind(3, r.id).Run();
        InsertLog(writer_, r.id, "recovered",
                  r.checkpoint.empty() ? "the daemon stopped while the job ran; it reruns from the start"
                                       : "the daemon stopped while the job ran; it resumes from its checkpoint at t = " +
                                             std::to_string(r.checkpoint_time / 3600.0) + " h");
        requeued->push_back(r.id);
      }
    }
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

// --- results

ServiceStatus MetadataStore::RecordProgress(int64_t id, const ProgressBatch& b) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    if (!b.samples.empty()) {
      Stmt s(writer_,
             "INSERT OR REPLACE INTO samples(job_id, time, w_mean, w_top, w_bottom, ss, sb, blocks, cif, tension_fraction, "
             "mean_tensile, mean_compressive, curling, evaporated, shortfall, load, displacement, mech, hyd, wall, progress, "
             "eta) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      for (const Sample& x : b.samples) {
        s.Bind(1, id).Bind(2, Finite(x.time)).Bind(3, Finite(x.w_mean)).Bind(4, Finite(x.w_top)).Bind(5, Finite(x.w_bottom));
        s.Bind(6, x.microcracks_soil_soil).Bind(7, x.microcracks_soil_boundary).Bind(8, x.blocks);
        s.Bind(9, Finite(x.crack_intensity)).Bind(10, Finite(x.tension_fraction)).Bind(11, Finite(x.mean_tensile_force));
        s.Bind(12, Finite(x.mean_compressive_force)).Bind(13, Finite(x.curling)).Bind(14, Finite(x.evaporated));
        s.Bind(15, Finite(x.evaporation_shortfall)).Bind(16, Finite(x.load)).Bind(17, Finite(x.displacement));
        s.Bind(18, x.mechanical_steps).Bind(19, x.hydraulic_steps).Bind(20, Finite(x.wall_seconds));
        s.Bind(21, Finite(x.progress)).Bind(22, Finite(x.eta_seconds));
        s.Run();
        s.Reset();
      }
    }
    if (!b.breaks.empty()) {
      Stmt s(writer_,
             "INSERT OR REPLACE INTO breaks(job_id, idx, time, bond, i, j, type, mode, w, w_mean, x, y, z) "
             "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      int64_t idx = b.first_break_index;
      for (const BreakEvent& e : b.breaks) {
        s.Bind(1, id).Bind(2, idx++).Bind(3, Finite(e.time)).Bind(4, e.bond).Bind(5, e.i).Bind(6, e.j);
        s.Bind(7, static_cast<int>(e.type)).Bind(8, static_cast<int>(e.mode)).Bind(9, Finite(e.w));
        s.Bind(10, Finite(e.w_mean)).Bind(11, Finite(e.position.x())).Bind(12, Finite(e.position.y()));
        s.Bind(13, Finite(e.position.z()));
        s.Run();
        s.Reset();
      }
    }
    if (!b.rises.empty()) {
      Stmt s(writer_,
             "INSERT OR REPLACE INTO block_rises(job_id, idx, blocks, break_index, bond, time, w_mean, x, y, z) "
             "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      int64_t idx = b.first_rise_index;
      for (const BlockRise& r : b.rises) {
        s.Bind(1, id).Bind(2, idx++).Bind(3, r.blocks).Bind(4, r.break_index).Bind(5, r.bond);
        s.Bind(6, Finite(r.time)).Bind(7, Finite(r.w_mean)).Bind(8, Finite(r.position.x()));
        s.Bind(9, Finite(r.position.y())).Bind(10, Finite(r.position.z()));
        s.Run();
        s.Reset();
      }
    }
    const JobProgress& p = b.progress;
    Stmt j(writer_,
           "UPDATE jobs SET p_has = ?, p_fraction = ?, p_time = ?, p_w_mean = ?, p_ss = ?, p_sb = ?, p_blocks = ?, p_cif = ?, "
           "p_eta = ?, p_wall = ?, p_mech = ?, p_hyd = ?, p_load = ?, p_disp = ?, update_ms = ?, p_max_blocks = ?, "
           "p_macro_blocks = ?, p_macro_break = ?, p_macro_bond = ?, p_macro_time = ?, p_macro_w = ?, p_macro_x = ?, "
           "p_macro_y = ?, p_macro_z = ? WHERE id = ?");
    j.Bind(1, p.has_sample ? 1 : 0).Bind(2, Finite(p.fraction)).Bind(3, Finite(p.time)).Bind(4, Finite(p.w_mean));
    j.Bind(5, p.microcracks_soil_soil).Bind(6, p.microcracks_soil_boundary).Bind(7, p.blocks);
    j.Bind(8, Finite(p.crack_intensity)).Bind(9, Finite(p.eta_seconds)).Bind(10, Finite(p.wall_seconds));
    j.Bind(11, p.mechanical_steps).Bind(12, p.hydraulic_steps).Bind(13, Finite(p.load)).Bind(14, Finite(p.displacement));
    const BlockRise none{0, -1, -1, 0.0, 0.0, Vec3::Zero()};
    const BlockRise& r = p.has_first_macro_crack ? p.first_macro_crack : none;
    j.Bind(15, NowMs()).Bind(16, p.max_blocks).Bind(17, r.blocks).Bind(18, r.break_index).Bind(19, r.bond);
    j.Bind(20, Finite(r.time)).Bind(21, Finite(r.w_mean)).Bind(22, Finite(r.position.x()));
    j.Bind(23, Finite(r.position.y())).Bind(24, Finite(r.position.z())).Bind(25, id).Run();
    Stmt h(writer_, "INSERT OR REPLACE INTO crack_history(job_id, initial_blocks, max_blocks) VALUES(?, ?, ?)");
    h.Bind(1, id).Bind(2, b.initial_blocks).Bind(3, b.max_blocks).Run();
    const CrackStats& c = b.cracks;
    Stmt cs(writer_,
            "INSERT OR REPLACE INTO crack_stats(job_id, soil_soil, soil_boundary, tensile, shear, mixed, first_crack_time, "
            "first_crack_w, first_detach_time, first_detach_w) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    cs.Bind(1, id).Bind(2, c.soil_soil).Bind(3, c.soil_boundary).Bind(4, c.tensile).Bind(5, c.shear).Bind(6, c.mixed);
    cs.Bind(7, c.first_crack_time).Bind(8, c.first_crack_w).Bind(9, c.first_detach_time).Bind(10, c.first_detach_w).Run();
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::ResetResults(int64_t id, double time, int64_t break_count, int64_t rise_count) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    if (time < 0) {
      Stmt a(writer_, "DELETE FROM samples WHERE job_id = ?");
      a.Bind(1, id).Run();
      Stmt b(writer_, "DELETE FROM breaks WHERE job_id = ?");
      b.Bind(1, id).Run();
      Stmt c(writer_, "DELETE FROM crack_stats WHERE job_id = ?");
      c.Bind(1, id).Run();
      Stmt e(writer_, "DELETE FROM block_rises WHERE job_id = ?");
      e.Bind(1, id).Run();
      Stmt h(writer_, "DELETE FROM crack_history WHERE job_id = ?");
      h.Bind(1, id).Run();
      Stmt d(writer_,
             "UPDATE jobs SET p_has = 0, p_max_blocks = 0, p_macro_blocks = 0, checkpoint = '', checkpoint_time = 0, "
             "wall_done = 0 WHERE id = ?");
      d.Bind(1, id).Run();
    } else {
      Stmt a(writer_, "DELETE FROM samples WHERE job_id = ? AND time > ?");
      a.Bind(1, id).Bind(2, time).Run();
      Stmt b(writer_, "DELETE FROM breaks WHERE job_id = ? AND idx >= ?");
      b.Bind(1, id).Bind(2, break_count).Run();
      Stmt r(writer_, "DELETE FROM block_rises WHERE job_id = ? AND idx >= ?");
      r.Bind(1, id).Bind(2, rise_count).Run();
    }
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::SetCheckpoint(int64_t id, const std::string& file, double time) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "UPDATE jobs SET checkpoint = ?, checkpoint_time = ? WHERE id = ?");
    s.Bind(1, file).Bind(2, Finite(time)).Bind(3, id).Run();
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::SetParticles(int64_t id, int64_t particles) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "UPDATE jobs SET particles = ? WHERE id = ?");
    s.Bind(1, particles).Bind(2, id).Run();
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::SetWallDone(int64_t id, double wall_s) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    Stmt s(writer_, "UPDATE jobs SET wall_done = ? WHERE id = ?");
    s.Bind(1, Finite(wall_s)).Bind(2, id).Run();
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::AppendLog(int64_t id, const std::string& kind, const std::string& message) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    WriteTxn txn(writer_);
    InsertLog(writer_, id, kind, message);
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::Series(int64_t id, std::vector<Sample>* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  out->clear();
  try {
    Stmt s(reader_,
           "SELECT time, w_mean, w_top, w_bottom, ss, sb, blocks, cif, tension_fraction, mean_tensile, mean_compressive, "
           "curling, evaporated, shortfall, load, displacement, mech, hyd, wall, progress, eta FROM samples WHERE job_id = ? "
           "ORDER BY time");
    s.Bind(1, id);
    while (s.Step()) {
      Sample x;
      int c = 0;
      x.time = s.Real(c++);
      x.w_mean = s.Real(c++);
      x.w_top = s.Real(c++);
      x.w_bottom = s.Real(c++);
      x.microcracks_soil_soil = s.Int(c++);
      x.microcracks_soil_boundary = s.Int(c++);
      x.blocks = s.Int(c++);
      x.crack_intensity = s.Real(c++);
      x.tension_fraction = s.Real(c++);
      x.mean_tensile_force = s.Real(c++);
      x.mean_compressive_force = s.Real(c++);
      x.curling = s.Real(c++);
      x.evaporated = s.Real(c++);
      x.evaporation_shortfall = s.Real(c++);
      x.load = s.Real(c++);
      x.displacement = s.Real(c++);
      x.mechanical_steps = s.Int(c++);
      x.hydraulic_steps = s.Int(c++);
      x.wall_seconds = s.Real(c++);
      x.progress = s.Real(c++);
      x.eta_seconds = s.Real(c++);
      out->push_back(x);
    }
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::Breaks(int64_t id, int limit, std::vector<BreakEvent>* out, int64_t* total) {
  std::lock_guard<std::mutex> lock(read_mu_);
  out->clear();
  try {
    ReadTxn txn(reader_);
    {
      Stmt c(reader_, "SELECT COUNT(*) FROM breaks WHERE job_id = ?");
      c.Bind(1, id);
      *total = c.Step() ? c.Int(0) : 0;
    }
    Stmt s(reader_,
           "SELECT time, bond, i, j, type, mode, w, w_mean, x, y, z FROM breaks WHERE job_id = ? ORDER BY idx LIMIT ?");
    s.Bind(1, id).Bind(2, limit);
    while (s.Step()) {
      BreakEvent e;
      e.time = s.Real(0);
      e.bond = static_cast<int32_t>(s.Int(1));
      e.i = static_cast<int32_t>(s.Int(2));
      e.j = static_cast<int32_t>(s.Int(3));
      e.type = static_cast<BondType>(s.Int(4));
      e.mode = static_cast<BreakMode>(s.Int(5));
      e.w = s.Real(6);
      e.w_mean = s.Real(7);
      e.position = Vec3{s.Real(8), s.Real(9), s.Real(10)};
      out->push_back(e);
    }
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::GetCrackStats(int64_t id, CrackStats* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  *out = CrackStats{};
  try {
    Stmt s(reader_,
           "SELECT soil_soil, soil_boundary, tensile, shear, mixed, first_crack_time, first_crack_w, first_detach_time, "
           "first_detach_w FROM crack_stats WHERE job_id = ?");
    s.Bind(1, id);
    if (s.Step()) {
      out->soil_soil = s.Int(0);
      out->soil_boundary = s.Int(1);
      out->tensile = s.Int(2);
      out->shear = s.Int(3);
      out->mixed = s.Int(4);
      out->first_crack_time = s.Real(5);
      out->first_crack_w = s.Real(6);
      out->first_detach_time = s.Real(7);
      out->first_detach_w = s.Real(8);
    }
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::GetCrackHistory(int64_t id, CrackHistory* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  *out = CrackHistory{};
  try {
    ReadTxn txn(reader_);
    Stmt h(reader_, "SELECT initial_blocks, max_blocks FROM crack_history WHERE job_id = ?");
    h.Bind(1, id);
    if (h.Step()) {
      out->started = true;
      out->initial_blocks = h.Int(0);
      out->max_blocks = h.Int(1);
    }
    Stmt s(reader_,
           "SELECT blocks, break_index, bond, time, w_mean, x, y, z FROM block_rises WHERE job_id = ? ORDER BY idx");
    s.Bind(1, id);
    while (s.Step()) {
      BlockRise r;
      r.blocks = s.Int(0);
      r.break_index = s.Int(1);
      r.bond = static_cast<int32_t>(s.Int(2));
      r.time = s.Real(3);
      r.w_mean = s.Real(4);
      r.position = Vec3{s.Real(5), s.Real(6), s.Real(7)};
      out->rises.push_back(r);
    }
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::Log(int64_t id, std::vector<LogEntry>* out) {
  std::lock_guard<std::mutex> lock(read_mu_);
  out->clear();
  try {
    Stmt s(reader_, "SELECT time_ms, kind, message FROM job_log WHERE job_id = ? ORDER BY id");
    s.Bind(1, id);
    while (s.Step()) out->push_back(LogEntry{s.Int(0), s.Text(1), s.Text(2)});
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::GetSummary(int64_t id, RunSummary* out, bool* found) {
  std::lock_guard<std::mutex> lock(read_mu_);
  *found = false;
  try {
    Stmt s(reader_,
           "SELECT time, w_mean, ss, sb, blocks, cif, wall, mech, hyd, particles, bonds, status FROM summaries WHERE job_id = ?");
    s.Bind(1, id);
    if (s.Step()) {
      *found = true;
      out->time = s.Real(0);
      out->w_mean = s.Real(1);
      out->microcracks_soil_soil = s.Int(2);
      out->microcracks_soil_boundary = s.Int(3);
      out->blocks = s.Int(4);
      out->crack_intensity = s.Real(5);
      out->wall_seconds = s.Real(6);
      out->mechanical_steps = s.Int(7);
      out->hydraulic_steps = s.Int(8);
      out->particles = s.Int(9);
      out->bonds = s.Int(10);
      out->status = s.Text(11);
    }
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::EngineTotals(int64_t* steps, double* simulated_s, double* wall_s) {
  std::lock_guard<std::mutex> lock(read_mu_);
  try {
    Stmt s(reader_, "SELECT COALESCE(SUM(p_mech + p_hyd), 0), COALESCE(SUM(p_time), 0), COALESCE(SUM(p_wall), 0) FROM jobs");
    if (s.Step()) {
      *steps = s.Int(0);
      *simulated_s = s.Real(1);
      *wall_s = s.Real(2);
    }
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::GetWallDone(int64_t id, double* wall_s) {
  std::lock_guard<std::mutex> lock(read_mu_);
  try {
    Stmt s(reader_, "SELECT wall_done FROM jobs WHERE id = ?");
    s.Bind(1, id);
    if (!s.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " not found");
    *wall_s = s.Real(0);
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

}  // namespace mudcrack::server
