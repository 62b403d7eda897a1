// JobObserver: a running job's progress into the store and to watchers, and its periodic checkpoints
// (contract in job_observer.h).
#include "job_observer.h"

#include <spdlog/spdlog.h>

#include "job_runner.h"

namespace mudcrack::server {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

JobObserver::JobObserver(const JobRecord& job, Simulation* sim, MetadataStore* store, WatchHub* hub, double wall_before,
                         double checkpoint_every_s, double flush_interval_s, std::string checkpoint_path,
                         const State& before)
    : job_(job),
      sim_(sim),
      store_(store),
      hub_(hub),
      wall_before_(wall_before),
      checkpoint_every_s_(checkpoint_every_s),
      flush_interval_s_(flush_interval_s),
      checkpoint_path_(std::move(checkpoint_path)),
      breaks_seen_(before.breaks.size()),
      rises_seen_(before.crack_history.rises.size()),
      last_flush_(Clock::now()),
      last_checkpoint_(Clock::now()),
      boundary_mechanical_steps_(before.counters.mechanical_steps),
      boundary_hydraulic_steps_(before.counters.hydraulic_steps) {
  job_.case_json.clear();
  for (const BreakEvent& e : before.breaks) batch_.cracks.Add(e);  // the breaks restored with a checkpoint
  batch_.first_break_index = static_cast<int64_t>(breaks_seen_);
  batch_.first_rise_index = static_cast<int64_t>(rises_seen_);
}

void JobObserver::OnSample(const Model& m, const State& s, const Sample& x) {
  CollectBreaks(s);
  CollectRises(s);
  boundary_mechanical_steps_ = s.counters.mechanical_steps;
  boundary_hydraulic_steps_ = s.counters.hydraulic_steps;
  batch_.samples.push_back(x);
  JobProgress& p = batch_.progress;
  p.has_sample = true;
  p.fraction = x.progress;
  p.time = x.time;
  p.w_mean = x.w_mean;
  p.microcracks_soil_soil = x.microcracks_soil_soil;
  p.microcracks_soil_boundary = x.microcracks_soil_boundary;
  p.blocks = x.blocks;
  p.crack_intensity = x.crack_intensity;
  p.eta_seconds = x.eta_seconds;
  p.wall_seconds = wall_before_ + x.wall_seconds;
  p.mechanical_steps = x.mechanical_steps;
  p.hydraulic_steps = x.hydraulic_steps;
  p.load = x.load;
  p.displacement = x.displacement;
  last_ = x;
  has_last_ = true;
  job_.progress = p;
  job_.update_ms = NowMs();
  hub_->Publish(JobUpdate::Kind::kProgress, job_);
  if (SecondsSince(last_flush_) >= flush_interval_s_) Flush();
  if (checkpoint_every_s_ > 0 && SecondsSince(last_checkpoint_) >= checkpoint_every_s_) Checkpoint(s);
}

void JobObserver::Flush() {
  if (sim_ != nullptr) {
    CollectBreaks(sim_->state());
    CollectRises(sim_->state());
  }
  if (batch_.samples.empty() && batch_.breaks.empty() && !batch_.progress.has_sample) return;
  ServiceStatus st = store_->RecordProgress(job_.id, batch_);
  if (!st.ok()) {
    spdlog::warn("job {}: progress not stored: {}", job_.id, st.ToString());
    if (store_failure_.ok()) store_failure_ = ServiceStatus::Error(st.code, "results not stored: " + st.message);
  }
  batch_.first_break_index += static_cast<int64_t>(batch_.breaks.size());
  batch_.first_rise_index += static_cast<int64_t>(batch_.rises.size());
  batch_.samples.clear();
  batch_.breaks.clear();
  batch_.rises.clear();
  last_flush_ = Clock::now();
}

bool JobObserver::Checkpoint(const State& s) {
  last_checkpoint_ = Clock::now();
  Flush();
  Status st = sim_->SaveCheckpoint(checkpoint_path_);
  if (!st.ok()) {
    spdlog::warn("job {}: checkpoint failed: {}", job_.id, st.ToString());
    return false;
  }
  if (ServiceStatus stored = store_->SetCheckpoint(job_.id, SimulationRunner::kCheckpointFile, s.time); !stored.ok()) {
    spdlog::warn("job {}: checkpoint not recorded in the store: {}", job_.id, stored.ToString());
    return false;
  }
  spdlog::debug("job {}: checkpoint at t = {:.4g} h", job_.id, s.time / 3600.0);
  return true;
}

void JobObserver::CollectBreaks(const State& s) {
  for (; breaks_seen_ < s.breaks.size(); ++breaks_seen_) {
    batch_.breaks.push_back(s.breaks[breaks_seen_]);
    batch_.cracks.Add(s.breaks[breaks_seen_]);
  }
}

void JobObserver::CollectRises(const State& s) {
  const CrackHistory& h = s.crack_history;
  for (; rises_seen_ < h.rises.size(); ++rises_seen_) batch_.rises.push_back(h.rises[rises_seen_]);
  batch_.initial_blocks = h.initial_blocks;
  batch_.max_blocks = h.max_blocks;
  JobProgress& p = batch_.progress;
  p.max_blocks = h.max_blocks;
  p.has_first_macro_crack = h.FirstMacroCrack() != nullptr;
  if (p.has_first_macro_crack) p.first_macro_crack = *h.FirstMacroCrack();
}

}  // namespace mudcrack::server
