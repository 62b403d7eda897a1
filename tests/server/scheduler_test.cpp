// Tests for server/scheduler.cpp (with a fake runner: no engine).
#include "scheduler.h"

#include <gtest/gtest.h>

#include <map>

#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using testing::FakeRunner;
using testing::WaitFor;

class SchedulerTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(MetadataStore::Open(dir_ / "store.db", &store_).ok()); }

  void Start(SchedulerOptions so, FakeRunner::Options fo) {
    runner_ = std::make_unique<FakeRunner>(store_.get(), &hub_, fo);
    scheduler_ = std::make_unique<Scheduler>(so, store_.get(), runner_.get(), &hub_, 1);
    ASSERT_TRUE(scheduler_->Start().ok());
  }
  JobRecord Submit(const std::string& owner, int threads = 1, int priority = 0, bool enqueue = true) {
    JobRecord j;
    j.owner = owner;
    j.case_json = "{}";
    j.threads = threads;
    j.priority = priority;
    bool existed;
    EXPECT_TRUE(store_->InsertJob(&j, &existed).ok());
    if (enqueue) scheduler_->Enqueue(j);
    return j;
  }
  JobState StateOf(int64_t id) {
    JobRecord j;
    store_->GetJob(id, &j);
    return j.state;
  }
  bool AllFinal(const std::vector<int64_t>& ids) {
    for (int64_t id : ids)
      if (!IsFinal(StateOf(id))) return false;
    return true;
  }

  testing::TempDir dir_;
  std::unique_ptr<MetadataStore> store_;
  WatchHub hub_{1};
  std::unique_ptr<FakeRunner> runner_;
  std::unique_ptr<Scheduler> scheduler_;
};

TEST_F(SchedulerTest, TwentyJobsFromFourUsersOnTwoWorkersAllCompleteInFairOrder) {
  FakeRunner::Options fo;
  fo.steps = 4;
  fo.step = 2ms;
  // the jobs are queued before the workers start, each user's five in a row
  std::vector<int64_t> ids;
  std::map<int64_t, std::string> owner;
  for (const char* u : {"a", "b", "c", "d"})
    for (int k = 0; k < 5; ++k) {
      JobRecord j;
      j.owner = u;
      j.case_json = "{}";
      bool existed;
      ASSERT_TRUE(store_->InsertJob(&j, &existed).ok());
      ids.push_back(j.id);
      owner[j.id] = u;
    }
  Start(SchedulerOptions{2, 2, 0}, fo);
  ASSERT_TRUE(WaitFor([&] { return AllFinal(ids); }, 20s));
  for (int64_t id : ids) EXPECT_EQ(StateOf(id), JobState::kSucceeded);
  std::vector<int64_t> started = runner_->started();
  ASSERT_EQ(started.size(), 20u);
  std::map<std::string, int> count;
  for (size_t k = 0; k < started.size(); ++k) {
    ++count[owner[started[k]]];
    int lo = 100, hi = 0;
    for (const char* u : {"a", "b", "c", "d"}) {
      lo = std::min(lo, count[u]);
      hi = std::max(hi, count[u]);
    }
    // two workers may swap neighbours, never more
    EXPECT_LE(hi - lo, 2) << "after " << k + 1 << " starts";
  }
  std::set<std::string> first4;
  for (int k = 0; k < 4; ++k) first4.insert(owner[started[k]]);
  EXPECT_EQ(first4.size(), 4u);
  EXPECT_EQ(scheduler_->stats().succeeded, 20);
}

TEST_F(SchedulerTest, EngineThreadsOfRunningJobsNeverExceedTheCores) {
  FakeRunner::Options fo;
  fo.steps = 5;
  fo.step = 3ms;
  Start(SchedulerOptions{4, 4, 0}, fo);
  std::vector<int64_t> ids;
  for (int k = 0; k < 12; ++k) ids.push_back(Submit(k % 2 ? "a" : "b", k % 3 == 0 ? 3 : 2).id);
  ASSERT_TRUE(WaitFor([&] { return AllFinal(ids); }, 20s));
  EXPECT_LE(runner_->max_threads(), 4);
  EXPECT_GE(runner_->max_threads(), 2);
}

TEST_F(SchedulerTest, CancellingAQueuedJobEndsItAtOnce) {
  FakeRunner::Options fo;
  fo.steps = 1000;
  fo.step = 2ms;
  Start(SchedulerOptions{1, 1, 0}, fo);
  JobRecord blocker = Submit("a");
  JobRecord queued = Submit("a");
  ASSERT_TRUE(WaitFor([&] { return StateOf(blocker.id) == JobState::kRunning; }, 5s));
  JobRecord after;
  ASSERT_TRUE(scheduler_->Cancel(queued.id, &after).ok());
  EXPECT_EQ(after.state, JobState::kCancelled);
  EXPECT_EQ(scheduler_->Cancel(queued.id, &after).code, ErrorCode::kFailedPrecondition);
  ServiceStatus st = scheduler_->Cancel(blocker.id, &after);
  ASSERT_TRUE(st.ok()) << st.ToString();
  ASSERT_TRUE(WaitFor([&] { return StateOf(blocker.id) == JobState::kCancelled; }, 5s));
  // the cancelled queued job never started
  EXPECT_EQ(runner_->started(), std::vector<int64_t>{blocker.id});
}

TEST_F(SchedulerTest, CancellingARunningJobStopsItWithinItsNextStep) {
  FakeRunner::Options fo;
  fo.steps = 100000;
  fo.step = 1ms;
  Start(SchedulerOptions{1, 1, 0}, fo);
  JobRecord j = Submit("a");
  ASSERT_TRUE(WaitFor([&] { return StateOf(j.id) == JobState::kRunning; }, 5s));
  auto t0 = std::chrono::steady_clock::now();
  JobRecord after;
  ASSERT_TRUE(scheduler_->Cancel(j.id, &after).ok());
  ASSERT_TRUE(WaitFor([&] { return StateOf(j.id) == JobState::kCancelled; }, 5s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
}

TEST_F(SchedulerTest, ShutdownPutsRunningJobsBackInTheQueue) {
  FakeRunner::Options fo;
  fo.steps = 100000;
  fo.step = 1ms;
  Start(SchedulerOptions{2, 2, 0}, fo);
  JobRecord a = Submit("a");
  JobRecord b = Submit("b");
  JobRecord c = Submit("c");
  ASSERT_TRUE(WaitFor([&] { return StateOf(a.id) == JobState::kRunning && StateOf(b.id) == JobState::kRunning; }, 5s));
  scheduler_->Shutdown();
  EXPECT_EQ(StateOf(a.id), JobState::kQueued);
  EXPECT_EQ(StateOf(b.id), JobState::kQueued);
  EXPECT_EQ(StateOf(c.id), JobState::kQueued);
  // a new scheduler over the same store picks all three up again
  fo.steps = 3;
  Start(SchedulerOptions{2, 2, 0}, fo);
  ASSERT_TRUE(WaitFor([&] { return AllFinal({a.id, b.id, c.id}); }, 10s));
  EXPECT_EQ(StateOf(a.id), JobState::kSucceeded);
  JobRecord back;
  store_->GetJob(a.id, &back);
  EXPECT_EQ(back.attempts, 2);
}

TEST_F(SchedulerTest, APerUserRunningQuotaLeavesRoomForOthers) {
  FakeRunner::Options fo;
  fo.steps = 20;
  fo.step = 5ms;
  Start(SchedulerOptions{3, 3, 1}, fo);
  std::vector<int64_t> ids;
  for (int k = 0; k < 4; ++k) ids.push_back(Submit("a").id);
  int64_t b = Submit("b").id;
  ids.push_back(b);
  ASSERT_TRUE(WaitFor([&] { return AllFinal(ids); }, 20s));
  std::vector<int64_t> started = runner_->started();
  // a's second job cannot start before a's first finished, so b's job is second
  ASSERT_GE(started.size(), 2u);
  EXPECT_EQ(started[1], b);
}

}  // namespace
}  // namespace mudcrack::server
