// Tests for server/job_queue.cpp.
#include "job_queue.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

namespace mudcrack::server {
namespace {

class JobQueueTest : public ::testing::Test {
 protected:
  // Pushes a job with an increasing id and submit time.
  int64_t Add(const std::string& owner, int priority = 0) {
    ++next_;
    q_.Push(QueuedJob{next_, owner, priority, 1000 + next_, 1});
    return next_;
  }
  // Starts jobs one after another with `workers` slots, finishing the oldest running job whenever all
  // slots are busy; returns the owners in start order.
  std::vector<std::string> Drain(int workers) {
    std::map<std::string, UserUsage> usage;
    std::vector<std::pair<int64_t, std::string>> running;
    std::vector<std::string> order;
    uint64_t tick = 0;
    while (!q_.empty()) {
      if (static_cast<int>(running.size()) == workers) {
        --usage[running.front().second].running;
        running.erase(running.begin());
      }
      auto next = q_.Next(usage);
      if (!next) break;
      q_.Remove(next->id);
      order.push_back(next->owner);
      ++usage[next->owner].running;
      usage[next->owner].last_start = ++tick;
      running.emplace_back(next->id, next->owner);
    }
    return order;
  }

  JobQueue q_;
  int64_t next_ = 0;
};

TEST_F(JobQueueTest, OneUsersFiftyQueuedJobsDoNotStarveAnothersOne) {
  for (int k = 0; k < 50; ++k) Add("alice");
  Add("bob");
  std::vector<std::string> order = Drain(2);
  ASSERT_EQ(order.size(), 51u);
  // bob's single job starts second: as soon as alice has one running
  EXPECT_EQ(order[0], "alice");
  EXPECT_EQ(order[1], "bob");
}

TEST_F(JobQueueTest, TwentyJobsFromFourUsersStartRoundRobin) {
  // each user submits all five jobs before the next user submits any
  for (const char* u : {"a", "b", "c", "d"})
    for (int k = 0; k < 5; ++k) Add(u);
  std::vector<std::string> order = Drain(2);
  ASSERT_EQ(order.size(), 20u);
  // every prefix has per-user start counts within one of each other
  std::map<std::string, int> count;
  for (size_t k = 0; k < order.size(); ++k) {
    ++count[order[k]];
    int lo = 1000, hi = 0;
    for (const char* u : {"a", "b", "c", "d"}) {
      lo = std::min(lo, count[u]);
      hi = std::max(hi, count[u]);
    }
    EXPECT_LE(hi - lo, 1) << "after " << k + 1 << " starts";
  }
  EXPECT_EQ((std::vector<std::string>{order.begin(), order.begin() + 4}), (std::vector<std::string>{"a", "b", "c", "d"}));
}

TEST_F(JobQueueTest, PriorityOrdersAUsersOwnJobsThenAge) {
  int64_t low = Add("alice", -5);
  int64_t old_normal = Add("alice", 0);
  int64_t high = Add("alice", 7);
  int64_t new_normal = Add("alice", 0);
  std::vector<int64_t> order = q_.Order({});
  EXPECT_EQ(order, (std::vector<int64_t>{high, old_normal, new_normal, low}));
}

TEST_F(JobQueueTest, PriorityBreaksTiesBetweenUsersWithEqualRunningJobs) {
  Add("alice", 0);
  int64_t urgent = Add("bob", 5);
  auto next = q_.Next({});
  ASSERT_TRUE(next);
  EXPECT_EQ(next->id, urgent);
}

TEST_F(JobQueueTest, FairnessComesBeforePriority) {
  Add("alice", 10);
  int64_t bob = Add("bob", -10);
  std::map<std::string, UserUsage> usage{{"alice", UserUsage{1, 1}}};
  auto next = q_.Next(usage);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->id, bob);
}

TEST_F(JobQueueTest, UserAtTheirRunningQuotaIsSkipped) {
  q_ = JobQueue(1);
  Add("alice");
  std::map<std::string, UserUsage> usage{{"alice", UserUsage{1, 1}}};
  EXPECT_FALSE(q_.Next(usage));
  int64_t bob = Add("bob");
  auto next = q_.Next(usage);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->id, bob);
}

TEST_F(JobQueueTest, RemovedJobsNeverStart) {
  int64_t a = Add("alice");
  int64_t b = Add("alice");
  EXPECT_TRUE(q_.Remove(a));
  EXPECT_FALSE(q_.Remove(a));
  EXPECT_FALSE(q_.Contains(a));
  EXPECT_EQ(q_.Order({}), (std::vector<int64_t>{b}));
}

TEST_F(JobQueueTest, PushingTheSameIdTwiceQueuesItOnce) {
  q_.Push(QueuedJob{7, "alice", 0, 1, 1});
  q_.Push(QueuedJob{7, "alice", 0, 1, 1});
  EXPECT_EQ(q_.size(), 1u);
}

}  // namespace
}  // namespace mudcrack::server
