// WatchHub: per-job channels of watchers with merging queues (see watch_hub.h).
#include "watch_hub.h"

#include <set>

#include <algorithm>

namespace mudcrack::server {

bool Watcher::Pop(JobUpdate* out) {
  std::lock_guard<std::mutex> lock(mu_);
  if (pending_.empty()) return false;
  *out = std::move(pending_.front());
  pending_.pop_front();
  return true;
}

bool Watcher::closed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return closed_;
}

uint64_t Watcher::merged() const {
  std::lock_guard<std::mutex> lock(mu_);
  return merged_;
}

bool Watcher::Push(const JobUpdate& u) {
  std::lock_guard<std::mutex> lock(mu_);
  if (closed_) return false;
  if (u.kind == JobUpdate::Kind::kProgress && !pending_.empty() && pending_.back().kind == JobUpdate::Kind::kProgress) {
    pending_.back() = u;  // the reader is behind: keep only the newest progress
    ++merged_;
  } else {
    pending_.push_back(u);
  }
  return true;
}

void Watcher::Close() {
  std::lock_guard<std::mutex> lock(mu_);
  closed_ = true;
}

bool Watcher::user_removed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return user_removed_;
}

std::shared_ptr<Watcher> WatchHub::Subscribe(const JobRecord& current, uint64_t resume_after_seq,
                                             std::function<void()> notify, int64_t user_id) {
  auto w = std::make_shared<Watcher>(std::move(notify), user_id);
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_) {
      w->Close();
    } else {
      JobUpdate replay;
      auto it = channels_.find(current.id);
      auto ended = ended_.find(current.id);
      if (it != channels_.end() && it->second.has_latest) {
        replay = it->second.latest;
      } else if (ended != ended_.end() && !IsFinal(current.state)) {
        replay = ended->second;  // `current` was read before the job ended
      } else {
        replay.seq = ++seq_;
        replay.job = current;
        replay.job.case_json.clear();
      }
      replay.kind = JobUpdate::Kind::kSnapshot;
      bool final = replay.final();
      if (replay.seq > resume_after_seq || final) wake = w->Push(replay);
      if (!final) channels_[current.id].watchers.push_back(w);
    }
  }
  if (wake) w->notify_();
  return w;
}

void WatchHub::Unsubscribe(int64_t job_id, const Watcher* w) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = channels_.find(job_id);
  if (it == channels_.end()) return;
  auto& ws = it->second.watchers;
  for (auto k = ws.begin(); k != ws.end(); ++k)
    if (k->get() == w) {
      merged_gone_ += (*k)->merged();
      ws.erase(k);
      break;
    }
  if (ws.empty() && !it->second.has_latest) channels_.erase(it);
}

void WatchHub::Publish(JobUpdate::Kind kind, const JobRecord& job) {
  std::vector<std::shared_ptr<Watcher>> wake;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_) return;
    Channel& ch = channels_[job.id];
    ch.latest.seq = ++seq_;
    ch.latest.kind = kind;
    ch.latest.job = job;
    ch.latest.job.case_json.clear();
    ch.has_latest = true;
    for (auto& w : ch.watchers)
      if (w->Push(ch.latest)) wake.push_back(w);
    if (ch.latest.final()) {
      // the job is over: its watchers end after this update; later ones replay the store's row, or
      // this update when the row they read is older
      for (auto& w : ch.watchers) merged_gone_ += w->merged();
      if (ended_.insert_or_assign(job.id, ch.latest).second) ended_order_.push_back(job.id);
      while (ended_order_.size() > kEndedKept) {
        ended_.erase(ended_order_.front());
        ended_order_.pop_front();
      }
      channels_.erase(job.id);
    }
  }
  for (auto& w : wake) w->notify_();
}

void WatchHub::CloseAll() {
  std::vector<std::shared_ptr<Watcher>> wake;
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
    for (auto& [id, ch] : channels_)
      for (auto& w : ch.watchers) {
        w->Close();
        wake.push_back(w);
      }
    channels_.clear();
  }
  for (auto& w : wake) w->notify_();
}

int WatchHub::CloseWatchersOfRemovedUsers(const std::vector<int64_t>& live_user_ids) {
  const std::set<int64_t> live(live_user_ids.begin(), live_user_ids.end());
  std::vector<std::shared_ptr<Watcher>> wake;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto& [id, ch] : channels_) {
      auto& ws = ch.watchers;
      for (auto it = ws.begin(); it != ws.end();) {
        if ((*it)->user_id() == 0 || live.count((*it)->user_id()) != 0) {
          ++it;
          continue;
        }
        {
          std::lock_guard<std::mutex> wl((*it)->mu_);
          (*it)->closed_ = true;
          (*it)->user_removed_ = true;
        }
        wake.push_back(*it);
        it = ws.erase(it);
      }
    }
  }
  for (auto& w : wake) w->notify_();
  return static_cast<int>(wake.size());
}

size_t WatchHub::watcher_count() const {
  std::lock_guard<std::mutex> lock(mu_);
  size_t n = 0;
  for (const auto& [id, ch] : channels_) n += ch.watchers.size();
  return n;
}

uint64_t WatchHub::merged_total() const {
  std::lock_guard<std::mutex> lock(mu_);
  uint64_t n = merged_gone_;
  for (const auto& [id, ch] : channels_)
    for (const auto& w : ch.watchers) n += w->merged();
  return n;
}

}  // namespace mudcrack::server
