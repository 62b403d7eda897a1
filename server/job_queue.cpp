// JobQueue: per-user ordered sets and the fairness rule of job_queue.h.
#include "job_queue.h"

#include <algorithm>
#include <tuple>

namespace mudcrack::server {

void JobQueue::Push(const QueuedJob& job) {
  if (by_id_.count(job.id)) return;
  by_id_[job.id] = job;
  by_user_[job.owner].insert(job);
}

bool JobQueue::Remove(int64_t id) {
  auto it = by_id_.find(id);
  if (it == by_id_.end()) return false;
  auto u = by_user_.find(it->second.owner);
  u->second.erase(it->second);
  if (u->second.empty()) by_user_.erase(u);
  by_id_.erase(it);
  return true;
}

const QueuedJob* JobQueue::Best(const std::map<std::string, UserUsage>& usage, bool ignore_quota) const {
  const QueuedJob* best = nullptr;
  // smaller key starts first: (running, −priority, last start, submit time, id)
  std::tuple<int, int, uint64_t, int64_t, int64_t> best_key{};
  for (const auto& [owner, jobs] : by_user_) {
    UserUsage u;
    if (auto it = usage.find(owner); it != usage.end()) u = it->second;
    if (!ignore_quota && max_running_per_user_ > 0 && u.running >= max_running_per_user_) continue;
    const QueuedJob& head = *jobs.begin();
    auto key = std::make_tuple(u.running, -head.priority, u.last_start, head.submit_ms, head.id);
    if (best == nullptr || key < best_key) {
      best = &head;
      best_key = key;
    }
  }
  return best;
}

std::optional<QueuedJob> JobQueue::Next(const std::map<std::string, UserUsage>& usage) const {
  const QueuedJob* j = Best(usage, false);
  if (j == nullptr) return std::nullopt;
  return *j;
}

std::vector<int64_t> JobQueue::Order(std::map<std::string, UserUsage> usage) const {
  JobQueue rest = *this;
  std::vector<int64_t> order;
  order.reserve(by_id_.size());
  uint64_t tick = 0;
  for (const auto& [owner, u] : usage) tick = std::max(tick, u.last_start);
  while (!rest.empty()) {
    const QueuedJob* j = rest.Best(usage, false);
    if (j == nullptr) j = rest.Best(usage, true);
    QueuedJob job = *j;
    order.push_back(job.id);
    UserUsage& u = usage[job.owner];
    ++u.running;
    u.last_start = ++tick;
    rest.Remove(job.id);
  }
  return order;
}

}  // namespace mudcrack::server
