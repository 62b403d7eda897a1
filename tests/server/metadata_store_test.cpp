// Tests for server/metadata_store.cpp.
#include "metadata_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <thread>

#include "test_support.h"

namespace mudcrack::server {
namespace {

using testing::TempDir;

// Turns a store back into version 4: no studies, no study or executor columns on jobs.
constexpr const char* kUndoVersion5 =
    "DROP INDEX jobs_study; ALTER TABLE jobs DROP COLUMN study_id; ALTER TABLE jobs DROP COLUMN study_index; "
    "ALTER TABLE jobs DROP COLUMN study_label; ALTER TABLE jobs DROP COLUMN executor_ref; DROP TABLE studies; ";

class MetadataStoreTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(MetadataStore::Open(Path(), &store_).ok()); }
  std::string Path() const { return dir_ / "store.db"; }

  JobRecord Insert(const std::string& owner, const std::string& request_id = "") {
    JobRecord j;
    j.owner = owner;
    j.scene = "column";
    j.case_json = "{}";
    j.request_id = request_id;
    bool existed = false;
    EXPECT_TRUE(store_->InsertJob(&j, &existed).ok());
    return j;
  }

  // Adds a user called `name` and returns how many jobs it owns.
  int64_t JobsOfANewUserNamed(const std::string& name) {
    EXPECT_TRUE(store_->AddUser(name, "token-of-new-" + name, false, nullptr).ok());
    JobFilter f;
    f.owner = name;
    std::vector<JobRecord> jobs;
    int64_t total = -1;
    EXPECT_TRUE(store_->ListJobs(f, &jobs, &total).ok());
    return total;
  }

  TempDir dir_;
  std::unique_ptr<MetadataStore> store_;
};

TEST_F(MetadataStoreTest, NewStoreHasTheCurrentSchemaVersionAndWalJournal) {
  EXPECT_EQ(store_->SchemaVersion(), MetadataStore::kSchemaVersion);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(Path().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST_F(MetadataStoreTest, ReopeningKeepsJobsAndUsers) {
  JobRecord j = Insert("alice");
  ASSERT_TRUE(store_->AddUser("alice", "hash-a", false, nullptr).ok());
  store_.reset();
  ASSERT_TRUE(MetadataStore::Open(Path(), &store_).ok());
  JobRecord back;
  ASSERT_TRUE(store_->GetJob(j.id, &back).ok());
  EXPECT_EQ(back.owner, "alice");
  EXPECT_EQ(back.state, JobState::kQueued);
  User u;
  ASSERT_TRUE(store_->FindUserByTokenHash("hash-a", &u).ok());
  EXPECT_EQ(u.name, "alice");
}

TEST_F(MetadataStoreTest, AStoreWithANewerSchemaIsRefused) {
  store_.reset();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(Path().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version=99", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  ServiceStatus st = MetadataStore::Open(Path(), &store_);
  EXPECT_EQ(st.code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(st.message.find("schema version 99"), std::string::npos) << st.message;
}

TEST_F(MetadataStoreTest, BootCounterIncreasesAcrossOpens) {
  uint64_t a = 0, b = 0;
  ASSERT_TRUE(store_->StartBoot(&a).ok());
  store_.reset();
  ASSERT_TRUE(MetadataStore::Open(Path(), &store_).ok());
  ASSERT_TRUE(store_->StartBoot(&b).ok());
  EXPECT_EQ(b, a + 1);
}

TEST_F(MetadataStoreTest, ARequestIdReturnsTheFirstJobInsteadOfASecond) {
  JobRecord first = Insert("alice", "req-1");
  JobRecord again;
  again.owner = "alice";
  again.case_json = "{}";
  again.request_id = "req-1";
  bool existed = false;
  ASSERT_TRUE(store_->InsertJob(&again, &existed).ok());
  EXPECT_TRUE(existed);
  EXPECT_EQ(again.id, first.id);
  // another user may use the same key
  JobRecord other = Insert("bob", "req-1");
  EXPECT_NE(other.id, first.id);
}

TEST_F(MetadataStoreTest, OnlyAQueuedJobCanBeClaimedAndOnlyOnce) {
  JobRecord j = Insert("alice");
  bool applied = false;
  ASSERT_TRUE(store_->MarkRunning(j.id, 1, &applied).ok());
  EXPECT_TRUE(applied);
  ASSERT_TRUE(store_->MarkRunning(j.id, 1, &applied).ok());
  EXPECT_FALSE(applied);
  ASSERT_TRUE(store_->CancelIfQueued(j.id, "x", &applied).ok());
  EXPECT_FALSE(applied);
  JobRecord back;
  ASSERT_TRUE(store_->GetJob(j.id, &back).ok());
  EXPECT_EQ(back.state, JobState::kRunning);
  EXPECT_EQ(back.attempts, 1);
}

TEST_F(MetadataStoreTest, RecoveryRequeuesRunningJobsAndFailsThemAfterTooManyCrashes) {
  JobRecord j = Insert("alice");
  JobRecord c = Insert("alice");
  bool applied = false;
  store_->MarkRunning(j.id, 1, &applied);
  store_->MarkRunning(c.id, 1, &applied);
  store_->SetCancelRequested(c.id);
  std::vector<int64_t> requeued, ended;
  ASSERT_TRUE(store_->RecoverInterrupted(2, &requeued, &ended).ok());
  EXPECT_EQ(requeued, std::vector<int64_t>{j.id});
  EXPECT_EQ(ended, std::vector<int64_t>{c.id});
  JobRecord back;
  store_->GetJob(c.id, &back);
  EXPECT_EQ(back.state, JobState::kCancelled);
  // the second crash during the same job reaches max_crashes = 2
  store_->MarkRunning(j.id, 2, &applied);
  ASSERT_TRUE(store_->RecoverInterrupted(2, &requeued, &ended).ok());
  EXPECT_TRUE(requeued.empty());
  EXPECT_EQ(ended, std::vector<int64_t>{j.id});
  store_->GetJob(j.id, &back);
  EXPECT_EQ(back.state, JobState::kFailed);
  EXPECT_NE(back.error_message.find("2 times"), std::string::npos) << back.error_message;
}

TEST_F(MetadataStoreTest, ResetAfterACheckpointForgetsOnlyLaterResults) {
  JobRecord j = Insert("alice");
  ProgressBatch b;
  for (int k = 0; k < 10; ++k) {
    Sample s;
    s.time = 100.0 * k;
    b.samples.push_back(s);
    BreakEvent e;
    e.time = 100.0 * k;
    b.breaks.push_back(e);
  }
  ASSERT_TRUE(store_->RecordProgress(j.id, b).ok());
  ASSERT_TRUE(store_->ResetResults(j.id, 450.0, 5, 0).ok());
  std::vector<Sample> series;
  store_->Series(j.id, &series);
  ASSERT_EQ(series.size(), 5u);
  EXPECT_DOUBLE_EQ(series.back().time, 400.0);
  std::vector<BreakEvent> breaks;
  int64_t total = 0;
  store_->Breaks(j.id, 100, &breaks, &total);
  EXPECT_EQ(total, 5);
  ASSERT_TRUE(store_->ResetResults(j.id, -1.0, 0, 0).ok());
  store_->Series(j.id, &series);
  EXPECT_TRUE(series.empty());
}

// A rise of the block count to `blocks`, completed by break `k` at time t.
BlockRise Rise(int64_t blocks, int64_t k, double t) {
  BlockRise r;
  r.blocks = blocks;
  r.break_index = k;
  r.bond = static_cast<int32_t>(100 + k);
  r.time = t;
  r.w_mean = 1.5 - 1e-4 * t;
  r.position = Vec3(1e-3 * k, 2e-3, 3e-3);
  return r;
}

TEST_F(MetadataStoreTest, CrackHistoryIsStoredWithTheFirstMacroCrackOnTheJobsProgress) {
  JobRecord j = Insert("alice");
  CrackHistory none;
  ASSERT_TRUE(store_->GetCrackHistory(j.id, &none).ok());
  EXPECT_FALSE(none.started);
  EXPECT_TRUE(none.rises.empty());
  // two flushes: the first macro-crack, then two more rises
  ProgressBatch b;
  b.progress.has_sample = true;
  b.initial_blocks = 1;
  b.max_blocks = 2;
  b.rises = {Rise(2, 7, 1800.0)};
  b.progress.max_blocks = 2;
  b.progress.has_first_macro_crack = true;
  b.progress.first_macro_crack = b.rises[0];
  ASSERT_TRUE(store_->RecordProgress(j.id, b).ok());
  b.first_rise_index = 1;
  b.rises = {Rise(3, 9, 2000.0), Rise(4, 15, 2500.0)};
  b.max_blocks = b.progress.max_blocks = 4;
  ASSERT_TRUE(store_->RecordProgress(j.id, b).ok());

  CrackHistory h;
  ASSERT_TRUE(store_->GetCrackHistory(j.id, &h).ok());
  EXPECT_TRUE(h.started);
  EXPECT_EQ(h.initial_blocks, 1);
  EXPECT_EQ(h.max_blocks, 4);
  ASSERT_EQ(h.rises.size(), 3u);
  const BlockRise want = Rise(2, 7, 1800.0);
  ASSERT_NE(h.FirstMacroCrack(), nullptr);
  EXPECT_EQ(h.FirstMacroCrack()->blocks, 2);
  EXPECT_EQ(h.FirstMacroCrack()->break_index, 7);
  EXPECT_EQ(h.FirstMacroCrack()->bond, 107);
  EXPECT_EQ(h.FirstMacroCrack()->time, 1800.0);
  EXPECT_EQ(h.FirstMacroCrack()->w_mean, want.w_mean);
  EXPECT_EQ(h.FirstMacroCrack()->position, want.position);
  EXPECT_EQ(h.rises[2].blocks, 4);
  EXPECT_EQ(h.rises[2].break_index, 15);

  JobRecord back;
  ASSERT_TRUE(store_->GetJob(j.id, &back).ok());
  EXPECT_EQ(back.progress.max_blocks, 4);
  ASSERT_TRUE(back.progress.has_first_macro_crack);
  EXPECT_EQ(back.progress.first_macro_crack.break_index, 7);
  EXPECT_EQ(back.progress.first_macro_crack.time, 1800.0);
  EXPECT_EQ(back.progress.first_macro_crack.position, want.position);
}

TEST_F(MetadataStoreTest, ResetAfterACheckpointForgetsOnlyTheLaterBlockRises) {
  JobRecord j = Insert("alice");
  ProgressBatch b;
  b.progress.has_sample = true;
  b.progress.has_first_macro_crack = true;
  b.rises = {Rise(2, 7, 1800.0), Rise(3, 9, 2000.0), Rise(4, 15, 2500.0)};
  b.progress.first_macro_crack = b.rises[0];
  ASSERT_TRUE(store_->RecordProgress(j.id, b).ok());
  ASSERT_TRUE(store_->ResetResults(j.id, 2100.0, 10, 2).ok());  // the checkpoint held two rises
  CrackHistory h;
  ASSERT_TRUE(store_->GetCrackHistory(j.id, &h).ok());
  ASSERT_EQ(h.rises.size(), 2u);
  EXPECT_EQ(h.rises[1].break_index, 9);
  ASSERT_TRUE(store_->ResetResults(j.id, -1.0, 0, 0).ok());  // a rerun from the start
  ASSERT_TRUE(store_->GetCrackHistory(j.id, &h).ok());
  EXPECT_FALSE(h.started);
  EXPECT_TRUE(h.rises.empty());
  JobRecord back;
  ASSERT_TRUE(store_->GetJob(j.id, &back).ok());
  EXPECT_FALSE(back.progress.has_first_macro_crack);
}

TEST_F(MetadataStoreTest, VersionOneStoreIsMigratedToTheCrackHistoryKeepingItsJobs) {
  ASSERT_TRUE(store_->AddUser("alice", "h1", false, nullptr).ok());  // (jobs of no user are archived by 2 → 3)
  JobRecord j = Insert("alice");
  store_.reset();
  // turn the file back into a version-1 store: no crack-history tables or progress columns
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(Path().c_str(), &db), SQLITE_OK);
    std::string sql = std::string(kUndoVersion5) + "DROP TABLE block_rises; DROP TABLE crack_history;";
    for (const char* c : {"p_max_blocks", "p_macro_blocks", "p_macro_break", "p_macro_bond", "p_macro_time", "p_macro_w",
                          "p_macro_x", "p_macro_y", "p_macro_z", "stopped_by"})
      sql += std::string(" ALTER TABLE jobs DROP COLUMN ") + c + ";";
    sql += " PRAGMA user_version = 1;";
    char* err = nullptr;
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
    sqlite3_close(db);
  }
  ASSERT_TRUE(MetadataStore::Open(Path(), &store_).ok());
  EXPECT_EQ(store_->SchemaVersion(), MetadataStore::kSchemaVersion);
  EXPECT_TRUE(std::filesystem::exists(Path() + ".v1.bak"));
  JobRecord back;
  ASSERT_TRUE(store_->GetJob(j.id, &back).ok());
  EXPECT_EQ(back.owner, "alice");
  EXPECT_FALSE(back.progress.has_first_macro_crack);
  ProgressBatch b;
  b.rises = {Rise(2, 3, 60.0)};
  ASSERT_TRUE(store_->RecordProgress(j.id, b).ok());
  CrackHistory h;
  ASSERT_TRUE(store_->GetCrackHistory(j.id, &h).ok());
  EXPECT_EQ(h.rises.size(), 1u);
}

TEST_F(MetadataStoreTest, RemovingAUserCancelsTheirQueuedJobsAndArchivesTheirIdentity) {
  User alice;
  ASSERT_TRUE(store_->AddUser("alice", "h1", false, &alice).ok());
  const JobRecord queued = Insert("alice"), ran = Insert("alice"), other = Insert("bob");
  bool applied = false;
  ASSERT_TRUE(store_->MarkRunning(ran.id, 1, &applied).ok());
  ASSERT_TRUE(store_->RemoveUser("alice").ok());
  JobRecord q, r, o;
  ASSERT_TRUE(store_->GetJob(queued.id, &q).ok());
  ASSERT_TRUE(store_->GetJob(ran.id, &r).ok());
  ASSERT_TRUE(store_->GetJob(other.id, &o).ok());
  EXPECT_EQ(q.state, JobState::kCancelled);
  EXPECT_EQ(q.error_message, "cancelled: its owner was removed");
  EXPECT_EQ(r.state, JobState::kRunning) << "a running job runs to its end";
  const std::string archived = "alice~removed-" + std::to_string(alice.id);
  EXPECT_EQ(q.owner, archived);
  EXPECT_EQ(r.owner, archived);
  EXPECT_EQ(o.owner, "bob");
  EXPECT_EQ(JobsOfANewUserNamed("alice"), 0) << "a new alice owns nothing";
}

TEST_F(MetadataStoreTest, AUserAddedAfterARemovalNeverGetsTheRemovedUsersId) {
  User a, b, c;
  ASSERT_TRUE(store_->AddUser("a", "ha", false, &a).ok());
  ASSERT_TRUE(store_->AddUser("b", "hb", false, &b).ok());
  ASSERT_TRUE(store_->RemoveUser("b").ok());
  ASSERT_TRUE(store_->AddUser("c", "hc", false, &c).ok());
  EXPECT_GT(c.id, b.id);
}

TEST_F(MetadataStoreTest, VersionTwoStoreIsMigratedArchivingTheJobsOfUsersRemovedBeforeIt) {
  ASSERT_TRUE(store_->AddUser("alice", "h1", false, nullptr).ok());
  const JobRecord kept = Insert("alice"), orphan_queued = Insert("gone"), orphan_done = Insert("gone");
  bool applied = false;
  ASSERT_TRUE(store_->MarkRunning(orphan_done.id, 1, &applied).ok());
  ASSERT_TRUE(store_->FinishJob(orphan_done.id, JobState::kSucceeded, ErrorCode::kOk, "", nullptr).ok());
  store_.reset();
  // back to a version-2 store: users.id without AUTOINCREMENT
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(Path().c_str(), &db), SQLITE_OK);
    const std::string sql = std::string(kUndoVersion5) +
        "CREATE TABLE users_v2(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, token_hash TEXT NOT NULL UNIQUE, "
        "admin INTEGER NOT NULL DEFAULT 0, created_ms INTEGER NOT NULL) STRICT;"
        "INSERT INTO users_v2 SELECT * FROM users; DROP TABLE users; ALTER TABLE users_v2 RENAME TO users;"
        "ALTER TABLE jobs DROP COLUMN stopped_by; PRAGMA user_version = 2;";
    char* err = nullptr;
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
    sqlite3_close(db);
  }
  ASSERT_TRUE(MetadataStore::Open(Path(), &store_).ok());
  EXPECT_EQ(store_->SchemaVersion(), MetadataStore::kSchemaVersion);
  EXPECT_TRUE(std::filesystem::exists(Path() + ".v2.bak"));
  JobRecord k, q, d;
  ASSERT_TRUE(store_->GetJob(kept.id, &k).ok());
  ASSERT_TRUE(store_->GetJob(orphan_queued.id, &q).ok());
  ASSERT_TRUE(store_->GetJob(orphan_done.id, &d).ok());
  EXPECT_EQ(k.owner, "alice");
  EXPECT_EQ(q.owner, "gone~removed");
  EXPECT_EQ(q.state, JobState::kCancelled);
  EXPECT_EQ(q.error_code, ErrorCode::kCancelled);
  EXPECT_EQ(d.owner, "gone~removed");
  EXPECT_EQ(d.state, JobState::kSucceeded);
  EXPECT_EQ(JobsOfANewUserNamed("gone"), 0) << "a user \"gone\" added now starts with nothing";
}

TEST_F(MetadataStoreTest, SecondConnectionWritingConcurrentlyNeverSeesDatabaseLocked) {
  // another process (e.g. `mudcrackd user add`) writes the same file while the daemon does
  std::unique_ptr<MetadataStore> other;
  ASSERT_TRUE(MetadataStore::Open(Path(), &other).ok());
  JobRecord j = Insert("alice");
  std::atomic<int> failures{0};
  std::thread t([&] {
    for (int k = 0; k < 200; ++k) {
      std::string name = "u", hash = "h";
      name += std::to_string(k);
      hash += std::to_string(k);
      if (!other->AddUser(name, hash, false, nullptr).ok()) ++failures;
    }
  });
  ProgressBatch b;
  b.progress.has_sample = true;
  for (int k = 0; k < 200; ++k) {
    b.progress.time = k;
    if (!store_->RecordProgress(j.id, b).ok()) ++failures;
  }
  t.join();
  EXPECT_EQ(failures.load(), 0);
  std::vector<User> users;
  store_->ListUsers(&users);
  EXPECT_EQ(users.size(), 200u);
}

TEST_F(MetadataStoreTest, ListingPagesNewestFirstWithATotal) {
  for (int k = 0; k < 7; ++k) Insert(k % 2 ? "bob" : "alice");
  JobFilter f;
  f.owner = "alice";
  f.limit = 3;
  std::vector<JobRecord> page;
  int64_t total = 0;
  ASSERT_TRUE(store_->ListJobs(f, &page, &total).ok());
  EXPECT_EQ(total, 4);
  ASSERT_EQ(page.size(), 3u);
  EXPECT_GT(page[0].id, page[1].id);
  f.before_id = page.back().id;
  ASSERT_TRUE(store_->ListJobs(f, &page, &total).ok());
  ASSERT_EQ(page.size(), 1u);
  for (const JobRecord& r : page) EXPECT_EQ(r.owner, "alice");
}

TEST_F(MetadataStoreTest, AFinishedJobKeepsTheStopCriterionItReachedAndAVersionThreeStoreGainsItEmpty) {
  ASSERT_TRUE(store_->AddUser("alice", "h1", false, nullptr).ok());
  JobRecord cut = Insert("alice"), old = Insert("alice");
  bool applied = false;
  ASSERT_TRUE(store_->MarkRunning(cut.id, 1, &applied).ok());
  RunSummary summary;
  summary.status = "OK";
  summary.stopped_by = "max_wall_s";
  ASSERT_TRUE(store_->FinishJob(cut.id, JobState::kSucceeded, ErrorCode::kOk, "", &summary).ok());
  JobRecord back;
  ASSERT_TRUE(store_->GetJob(cut.id, &back).ok());
  EXPECT_EQ(back.stopped_by, "max_wall_s");
  store_.reset();
  {  // back to a version-3 store: no stopped_by column
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(Path().c_str(), &db), SQLITE_OK);
    char* err = nullptr;
    const std::string sql = std::string(kUndoVersion5) + "ALTER TABLE jobs DROP COLUMN stopped_by; PRAGMA user_version = 3;";
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK)
        << (err ? err : "");
    sqlite3_close(db);
  }
  ASSERT_TRUE(MetadataStore::Open(Path(), &store_).ok());
  EXPECT_EQ(store_->SchemaVersion(), MetadataStore::kSchemaVersion);
  ASSERT_TRUE(store_->GetJob(old.id, &back).ok());
  EXPECT_EQ(back.stopped_by, "") << "a job of an older store has no stop criterion recorded";
}

}  // namespace
}  // namespace mudcrack::server
