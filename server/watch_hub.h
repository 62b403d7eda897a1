// WatchHub: fan-out of job updates to watchers (the service's WatchJob streams) without ever blocking
// the publisher (an engine thread or the scheduler).
//
// Each watcher has its own small queue. Consecutive progress updates merge (the newer replaces the
// pending one), so a slow or vanished reader holds at most one pending progress update plus the few
// state changes of a job's life: memory per watcher is bounded and the publisher never waits for it.
// Publishing takes the hub's mutex for a few copies, then calls each woken watcher's `notify` after
// releasing it; notify must not block (the gRPC reactor just starts an asynchronous write).
//
// Sequence numbers come from one per-daemon counter, offset by the boot id (boot << 32), so they
// increase across restarts and a client can pass the last one it saw as resume_after_seq.
#ifndef MUDCRACK_SERVER_WATCH_HUB_H_
#define MUDCRACK_SERVER_WATCH_HUB_H_

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "job_types.h"

namespace mudcrack::server {

struct JobUpdate {
  enum class Kind { kSnapshot, kProgress, kState };
  uint64_t seq = 0;
  Kind kind = Kind::kSnapshot;
  JobRecord job;  // case_json left empty
  bool final() const { return IsFinal(job.state); }
};

class Watcher {
 public:
  explicit Watcher(std::function<void()> notify, int64_t user_id = 0) : notify_(std::move(notify)), user_id_(user_id) {}
  // The next pending update; false when none is pending.
  bool Pop(JobUpdate* out);
  // True once the hub closed this watcher (daemon shutting down, or its user removed); pending
  // updates may remain.
  bool closed() const;
  // True when it was closed because its user was removed (CloseWatchersOfRemovedUsers).
  bool user_removed() const;
  int64_t user_id() const { return user_id_; }
  // Progress updates merged into a newer one because the reader was behind.
  uint64_t merged() const;

 private:
  friend class WatchHub;
  // Queues u (merging consecutive progress); returns true when the reader should be woken.
  bool Push(const JobUpdate& u);
  void Close();

  std::function<void()> notify_;
  const int64_t user_id_;  // the subscriber (0: not tied to a user)
  mutable std::mutex mu_;
  bool user_removed_ = false;
  std::deque<JobUpdate> pending_;
  bool closed_ = false;
  uint64_t merged_ = 0;
};

class WatchHub {
 public:
  explicit WatchHub(uint64_t boot_id) : seq_(boot_id << 32) {}

  // Subscribes to job `current.id`. The replay comes first: the hub's latest update for the job when it
  // has one (its final state when it ended recently, so a row read just before the job ended cannot
  // leave the watcher waiting forever), else `current` (the store's row) as a snapshot — unless its seq
  // is ≤ resume_after_seq. When that replay is final the watcher gets nothing more.
  // `user_id` is the subscriber's (User::id), for CloseWatchersOfRemovedUsers.
  std::shared_ptr<Watcher> Subscribe(const JobRecord& current, uint64_t resume_after_seq, std::function<void()> notify,
                                     int64_t user_id = 0);
  void Unsubscribe(int64_t job_id, const Watcher* w);
  // Publishes a job's new state or progress to its watchers. A final state ends the job's channel.
  void Publish(JobUpdate::Kind kind, const JobRecord& job);
  // Closes every watcher (shutdown); later subscriptions are closed at once.
  void CloseAll();
  // Closes the watchers of users not in `live_user_ids` (removed since they subscribed); returns how
  // many. Users are never given a removed user's id (users.id is AUTOINCREMENT, docs/store.md).
  int CloseWatchersOfRemovedUsers(const std::vector<int64_t>& live_user_ids);

  size_t watcher_count() const;
  uint64_t merged_total() const;

 private:
  struct Channel {
    bool has_latest = false;
    JobUpdate latest;
    std::vector<std::shared_ptr<Watcher>> watchers;
  };
  mutable std::mutex mu_;
  uint64_t seq_;
  bool closed_ = false;
  std::map<int64_t, Channel> channels_;
  // the final updates of the jobs that ended most recently (at most kEndedKept), oldest first
  static constexpr size_t kEndedKept = 1024;
  std::map<int64_t, JobUpdate> ended_;
  std::deque<int64_t> ended_order_;
  uint64_t merged_gone_ = 0;  // merges counted by watchers that are gone
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_WATCH_HUB_H_
