// Scheduler: worker threads, claims, outcomes, cancellation and graceful stop (see scheduler.h).
#include "scheduler.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <exception>

namespace mudcrack::server {

Scheduler::Scheduler(SchedulerOptions options, MetadataStore* store, JobRunner* runner, WatchHub* hub, uint64_t boot_id)
    : options_(options),
      store_(store),
      runner_(runner),
      hub_(hub),
      boot_id_(boot_id),
      queue_(options.max_running_per_user),
      free_cores_(std::max(1, options.cores)) {
  options_.workers = std::max(1, options_.workers);
  options_.cores = std::max(1, options_.cores);
}

Scheduler::~Scheduler() { Shutdown(); }

ServiceStatus Scheduler::Start() {
  std::vector<JobRecord> queued;
  ServiceStatus st = store_->JobsInState(JobState::kQueued, &queued);
  if (!st.ok()) return st;
  std::lock_guard<std::mutex> lock(mu_);
  if (started_) return ServiceStatus::Ok();
  for (const JobRecord& j : queued)
    queue_.Push(QueuedJob{j.id, j.owner, j.priority, j.submit_ms, std::clamp(j.threads, 1, options_.cores)});
  started_ = true;
  for (int k = 0; k < options_.workers; ++k) workers_.emplace_back([this, k] { WorkerLoop(k); });
  if (!queued.empty()) spdlog::info("scheduler: {} queued jobs loaded from the store", queued.size());
  return ServiceStatus::Ok();
}

void Scheduler::Enqueue(const JobRecord& job) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.Push(QueuedJob{job.id, job.owner, job.priority, job.submit_ms, std::clamp(job.threads, 1, options_.cores)});
  }
  cv_.notify_all();
}

ServiceStatus Scheduler::Cancel(int64_t id, JobRecord* after) {
  bool cancelled_queued = false;
  bool was_running = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto run = running_.find(id);
    if (run != running_.end()) {
      was_running = true;
      store_->SetCancelRequested(id);
      store_->AppendLog(id, "cancel", "cancel requested while running");
      run->second->Cancel(RunControl::Reason::kUserCancel);
      spdlog::info("job {}: cancel requested while running", id);
    } else {
      ServiceStatus st = store_->CancelIfQueued(id, "cancelled while queued", &cancelled_queued);
      if (!st.ok()) return st;
      queue_.Remove(id);
      if (cancelled_queued) {
        spdlog::info("job {}: cancelled while queued", id);
        ++counts_.cancelled;
      }
    }
  }
  ServiceStatus st = store_->GetJob(id, after);
  if (!st.ok()) return st;
  if (cancelled_queued) {
    hub_->Publish(JobUpdate::Kind::kState, *after);
  } else if (!was_running && IsFinal(after->state)) {
    // (a running job may have reached its outcome by now: that is a success of the cancel)
    return ServiceStatus::Error(ErrorCode::kFailedPrecondition,
                                "job " + std::to_string(id) + " already " + JobStateName(after->state));
  }
  cv_.notify_all();
  return ServiceStatus::Ok();
}

void Scheduler::Shutdown() {
  std::vector<std::thread> workers;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!stopping_) {
      stopping_ = true;
      if (!running_.empty()) spdlog::info("scheduler: interrupting {} running jobs", running_.size());
      for (auto& [id, control] : running_) control->Cancel(RunControl::Reason::kShutdown);
    }
    workers.swap(workers_);
  }
  cv_.notify_all();
  for (std::thread& t : workers) t.join();
}

SchedulerStats Scheduler::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  SchedulerStats s = counts_;
  s.queued = static_cast<int>(queue_.size());
  s.running = static_cast<int>(running_.size());
  s.workers = options_.workers;
  s.cores = options_.cores;
  s.cores_busy = options_.cores - free_cores_;
  return s;
}

std::map<int64_t, int> Scheduler::QueuePositions() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::map<int64_t, int> out;
  int k = 0;
  for (int64_t id : queue_.Order(usage_)) out[id] = ++k;
  return out;
}

void Scheduler::PublishFromStore(int64_t id) {
  JobRecord j;
  if (store_->GetJob(id, &j).ok()) hub_->Publish(JobUpdate::Kind::kState, j);
}

void Scheduler::WorkerLoop(int worker) {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_) {
    std::optional<QueuedJob> next = queue_.Next(usage_);
    if (!next || next->threads > free_cores_) {
      cv_.wait(lock);
      continue;
    }
    queue_.Remove(next->id);
    bool claimed = false;
    ServiceStatus st = store_->MarkRunning(next->id, boot_id_, &claimed);
    if (!st.ok()) {
      // the store is busy or failing: keep the job queued and retry shortly
      spdlog::error("job {}: cannot claim: {}", next->id, st.ToString());
      queue_.Push(*next);
      cv_.wait_for(lock, std::chrono::seconds(1));
      continue;
    }
    if (!claimed) continue;  // cancelled or removed meanwhile
    auto control = std::make_shared<RunControl>();
    running_[next->id] = control;
    UserUsage& u = usage_[next->owner];
    ++u.running;
    u.last_start = ++tick_;
    free_cores_ -= next->threads;
    ++counts_.started;
    const size_t still_queued = queue_.size();
    lock.unlock();

    JobRecord job;
    RunOutcome outcome;
    st = store_->GetJob(next->id, &job);
    if (!st.ok()) {
      spdlog::error("job {}: claimed but unreadable: {}", next->id, st.ToString());
      store_->FinishJob(next->id, JobState::kFailed, ErrorCode::kInternal, st.message, nullptr);
    } else {
      hub_->Publish(JobUpdate::Kind::kState, job);
      spdlog::info("job {}: claimed by worker {} (user {}, {} threads, {} still queued)", job.id, worker, job.owner,
                   next->threads, still_queued);
      try {
        outcome = runner_->Run(job, *control);
      } catch (const std::exception& e) {
        outcome = RunOutcome{};
        outcome.kind = RunOutcome::Kind::kFailed;
        outcome.code = ErrorCode::kInternal;
        outcome.message = std::string("runner: ") + e.what();
      }
      Record(job, outcome);
    }

    lock.lock();
    running_.erase(next->id);
    UserUsage& uu = usage_[next->owner];
    --uu.running;
    free_cores_ += next->threads;
    if (outcome.kind == RunOutcome::Kind::kInterrupted && !stopping_) queue_.Push(*next);
    cv_.notify_all();
  }
}

ServiceStatus Scheduler::StoreOutcome(const JobRecord& job, const RunOutcome& o) {
  const RunSummary* summary = o.has_summary ? &o.summary : nullptr;
  ServiceStatus st;
  switch (o.kind) {
    case RunOutcome::Kind::kSucceeded:
      st = store_->FinishJob(job.id, JobState::kSucceeded, ErrorCode::kOk, "", summary);
      break;
    case RunOutcome::Kind::kFailed:
      st = store_->FinishJob(job.id, JobState::kFailed, o.code == ErrorCode::kOk ? ErrorCode::kInternal : o.code, o.message,
                             summary);
      break;
    case RunOutcome::Kind::kCancelled:
      st = store_->FinishJob(job.id, JobState::kCancelled, ErrorCode::kCancelled, o.message, summary);
      break;
    case RunOutcome::Kind::kInterrupted:
      st = store_->RequeueJob(job.id, o.wall_total_s);
      break;
  }
  return st;
}

void Scheduler::Record(const JobRecord& job, const RunOutcome& o) {
  // a job whose outcome cannot be stored (a full disk) must not stay RUNNING: retry with a growing
  // pause (0.5 s doubling to 30 s) until it is stored or the daemon stops (then the next start
  // recovers the job as interrupted)
  if (o.kind == RunOutcome::Kind::kFailed) spdlog::warn("job {}: failed: {}", job.id, o.message);
  ServiceStatus st = StoreOutcome(job, o);
  for (double wait_s = 0.5; !st.ok(); wait_s = std::min(30.0, 2 * wait_s)) {
    spdlog::error("job {}: outcome not stored: {}; retrying in {:.1f} s", job.id, st.ToString(), wait_s);
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, std::chrono::duration<double>(wait_s), [this] { return stopping_; });
      if (stopping_) break;
    }
    st = StoreOutcome(job, o);
    if (st.ok()) spdlog::info("job {}: outcome stored after a retry", job.id);
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    switch (o.kind) {
      case RunOutcome::Kind::kSucceeded: ++counts_.succeeded; break;
      case RunOutcome::Kind::kFailed: ++counts_.failed; break;
      case RunOutcome::Kind::kCancelled: ++counts_.cancelled; break;
      case RunOutcome::Kind::kInterrupted: ++counts_.interrupted; break;
    }
  }
  PublishFromStore(job.id);
}

}  // namespace mudcrack::server
