// Tests for server/metadata_store.cpp.
#include "metadata_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <thread>

#include "test_support.h"

namespace mudcrack::server {
namespace {

using testing::TempDir;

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
  ASSERT_TRUE(store_->ResetResults(j.id, 450.0, 5).ok());
  std::vector<Sample> series;
  store_->Series(j.id, &series);
  ASSERT_EQ(series.size(), 5u);
  EXPECT_DOUBLE_EQ(series.back().time, 400.0);
  std::vector<BreakEvent> breaks;
  int64_t total = 0;
  store_->Breaks(j.id, 100, &breaks, &total);
  EXPECT_EQ(total, 5);
  ASSERT_TRUE(store_->ResetResults(j.id, -1.0, 0).ok());
  store_->Series(j.id, &series);
  EXPECT_TRUE(series.empty());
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

}  // namespace
}  // namespace mudcrack::server
