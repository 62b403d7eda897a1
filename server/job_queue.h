// JobQueue: the in-memory order in which queued jobs start. Pure data structure (no threads, no I/O);
// the Scheduler owns one, guards it with its mutex and rebuilds it from the store at start-up.
//
// Start order, the fairness rule:
//   1. fair across users: the next job belongs to the user with the fewest running jobs (a user at
//      their running quota is skipped), so one user's 50 queued jobs never starve another's one;
//   2. then priority: among those users, the one whose best queued job has the highest priority;
//   3. then round robin: the user who started a job least recently;
//   4. then age: the user whose best job was submitted first.
// Within one user, jobs go by priority (high first), then age (oldest first, then lowest id).
#ifndef MUDCRACK_SERVER_JOB_QUEUE_H_
#define MUDCRACK_SERVER_JOB_QUEUE_H_

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mudcrack::server {

struct QueuedJob {
  int64_t id = 0;
  std::string owner;
  int priority = 0;
  int64_t submit_ms = 0;  // [Unix ms]
  int threads = 1;        // engine threads the job needs
};

// What the fairness rule needs to know about one user's running jobs.
struct UserUsage {
  int running = 0;          // jobs running now
  uint64_t last_start = 0;  // scheduler tick of the user's latest start (0: never)
};

class JobQueue {
 public:
  // max_running_per_user: a user with this many running jobs gets no more started (0: no limit).
  explicit JobQueue(int max_running_per_user = 0) : max_running_per_user_(max_running_per_user) {}

  void Push(const QueuedJob& job);
  // False when the id is not queued.
  bool Remove(int64_t id);
  bool Contains(int64_t id) const { return by_id_.count(id) != 0; }
  size_t size() const { return by_id_.size(); }
  bool empty() const { return by_id_.empty(); }

  // The job that should start next, or nothing when every queued job's user is at their quota.
  std::optional<QueuedJob> Next(const std::map<std::string, UserUsage>& usage) const;
  // The whole predicted start order, assuming nothing finishes meanwhile (for queue positions;
  // users at their running quota come last, in the same order).
  std::vector<int64_t> Order(std::map<std::string, UserUsage> usage) const;

 private:
  // one user's queued jobs, best first
  struct ByPriorityAge {
    bool operator()(const QueuedJob& a, const QueuedJob& b) const {
      if (a.priority != b.priority) return a.priority > b.priority;
      if (a.submit_ms != b.submit_ms) return a.submit_ms < b.submit_ms;
      return a.id < b.id;
    }
  };
  using UserQueue = std::set<QueuedJob, ByPriorityAge>;
  const QueuedJob* Best(const std::map<std::string, UserUsage>& usage, bool ignore_quota) const;

  int max_running_per_user_;
  std::map<std::string, UserQueue> by_user_;
  std::map<int64_t, QueuedJob> by_id_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_JOB_QUEUE_H_
