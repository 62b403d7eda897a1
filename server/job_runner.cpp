// SimulationRunner: one job's run — resolve the stored case, create or resume the Simulation, attach the
// progress/checkpoint observer and the output writers, run, and report the outcome.
#include "job_runner.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <system_error>

#include "case_convert.h"
#include "mudcrack/observer.h"
#include "mudcrack/outputs.h"
#include "mudcrack/simulation.h"

namespace mudcrack::server {
namespace fs = std::filesystem;

void RunControl::Cancel(Reason r) {
  std::lock_guard<std::mutex> lock(mu_);
  if (static_cast<int>(r) <= static_cast<int>(reason_)) return;
  reason_ = r;
  if (hook_) hook_();
}

RunControl::Reason RunControl::reason() const {
  std::lock_guard<std::mutex> lock(mu_);
  return reason_;
}

void RunControl::SetCancelHook(std::function<void()> hook) {
  std::lock_guard<std::mutex> lock(mu_);
  hook_ = std::move(hook);
  if (reason_ != Reason::kNone && hook_) hook_();
}

void RunControl::ClearCancelHook() {
  std::lock_guard<std::mutex> lock(mu_);
  hook_ = nullptr;
}

std::string JobDirectory(const std::string& jobs_dir, int64_t id) {
  return (fs::path(jobs_dir) / std::to_string(id)).string();
}

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Progress into the store (batched) and to watchers (every sample), checkpoints on a wall-clock period.
// Runs on the simulation's thread; the store write takes about a millisecond once per flush interval.
class JobObserver : public Observer {
 public:
  JobObserver(const JobRecord& job, Simulation* sim, MetadataStore* store, WatchHub* hub, double wall_before,
              double checkpoint_every_s, double flush_interval_s, std::string checkpoint_path, const State& before)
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
        last_checkpoint_(Clock::now()) {
    job_.case_json.clear();
    for (const BreakEvent& e : before.breaks) batch_.cracks.Add(e);  // the breaks restored with a checkpoint
    batch_.first_break_index = static_cast<int64_t>(breaks_seen_);
    batch_.first_rise_index = static_cast<int64_t>(rises_seen_);
  }

  void OnSample(const Model& m, const State& s, const Sample& x) override {
    CollectBreaks(s);
    CollectRises(s);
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

  // Writes pending samples and breaks in one transaction.
  void Flush() {
    if (sim_ != nullptr) {
      CollectBreaks(sim_->state());
      CollectRises(sim_->state());
    }
    if (batch_.samples.empty() && batch_.breaks.empty() && !batch_.progress.has_sample) return;
    ServiceStatus st = store_->RecordProgress(job_.id, batch_);
    if (!st.ok()) spdlog::warn("job {}: progress not stored: {}", job_.id, st.ToString());
    batch_.first_break_index += static_cast<int64_t>(batch_.breaks.size());
    batch_.first_rise_index += static_cast<int64_t>(batch_.rises.size());
    batch_.samples.clear();
    batch_.breaks.clear();
    batch_.rises.clear();
    last_flush_ = Clock::now();
  }

  // Saves a checkpoint of the current state, after flushing, so the store never holds results past it.
  bool Checkpoint(const State& s) {
    last_checkpoint_ = Clock::now();
    Flush();
    Status st = sim_->SaveCheckpoint(checkpoint_path_);
    if (!st.ok()) {
      spdlog::warn("job {}: checkpoint failed: {}", job_.id, st.ToString());
      return false;
    }
    store_->SetCheckpoint(job_.id, SimulationRunner::kCheckpointFile, s.time);
    spdlog::debug("job {}: checkpoint at t = {:.4g} h", job_.id, s.time / 3600.0);
    return true;
  }

  double wall_total() const { return batch_.progress.has_sample ? batch_.progress.wall_seconds : wall_before_; }
  const CrackStats& cracks() const { return batch_.cracks; }
  bool has_last() const { return has_last_; }
  const Sample& last() const { return last_; }

 private:
  void CollectBreaks(const State& s) {
    for (; breaks_seen_ < s.breaks.size(); ++breaks_seen_) {
      batch_.breaks.push_back(s.breaks[breaks_seen_]);
      batch_.cracks.Add(s.breaks[breaks_seen_]);
    }
  }
  // The engine's block rises since the last call, its block counts and the first macro-crack.
  void CollectRises(const State& s) {
    const CrackHistory& h = s.crack_history;
    for (; rises_seen_ < h.rises.size(); ++rises_seen_) batch_.rises.push_back(h.rises[rises_seen_]);
    batch_.initial_blocks = h.initial_blocks;
    batch_.max_blocks = h.max_blocks;
    JobProgress& p = batch_.progress;
    p.max_blocks = h.max_blocks;
    p.has_first_macro_crack = h.FirstMacroCrack() != nullptr;
    if (p.has_first_macro_crack) p.first_macro_crack = *h.FirstMacroCrack();
  }

  JobRecord job_;
  Simulation* sim_;
  MetadataStore* store_;
  WatchHub* hub_;
  double wall_before_;
  double checkpoint_every_s_;
  double flush_interval_s_;
  std::string checkpoint_path_;
  size_t breaks_seen_;
  size_t rises_seen_;
  ProgressBatch batch_;
  Sample last_;
  bool has_last_ = false;
  Clock::time_point last_flush_;
  Clock::time_point last_checkpoint_;
};

RunOutcome Failed(ErrorCode code, std::string message) {
  RunOutcome o;
  o.kind = RunOutcome::Kind::kFailed;
  o.code = code;
  o.message = std::move(message);
  return o;
}

ErrorCode EngineCode(const Status& st) {
  switch (st.code()) {
    case Status::Code::kInvalidArgument: return ErrorCode::kInvalidArgument;
    case Status::Code::kNotFound: return ErrorCode::kNotFound;
    case Status::Code::kCancelled: return ErrorCode::kCancelled;
    case Status::Code::kUnimplemented: return ErrorCode::kFailedPrecondition;
    default: return ErrorCode::kInternal;
  }
}

}  // namespace

SimulationRunner::SimulationRunner(SimulationRunnerOptions options, MetadataStore* store, WatchHub* hub)
    : options_(std::move(options)), store_(store), hub_(hub) {}

RunOutcome SimulationRunner::Run(const JobRecord& job, RunControl& control) {
  const int64_t id = job.id;
  // the stored case is complete and already validated at submit
  CaseSpec spec;
  std::vector<FieldViolation> problems;
  Status rs = ResolveCase(job.case_json, {}, &spec, &problems);
  if (!rs.ok()) return Failed(ErrorCode::kInvalidArgument, "stored case does not resolve: " + rs.message());
  spec.threads = job.threads;

  const std::string dir = JobDirectory(options_.jobs_dir, id);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Failed(ErrorCode::kInternal, "cannot create " + dir + ": " + ec.message());
  const std::string checkpoint = (fs::path(dir) / kCheckpointFile).string();

  // wall-time limit: what earlier attempts used counts against stop.max_wall_s
  double wall_before = 0.0;
  std::unique_ptr<Simulation> sim;
  bool resumed = false;
  if (!job.checkpoint.empty() && fs::exists(checkpoint)) {
    store_->GetWallDone(id, &wall_before);
    CaseSpec resume_spec = spec;
    if (spec.stop.max_wall_s > 0) resume_spec.stop.max_wall_s = std::max(1.0, spec.stop.max_wall_s - wall_before);
    Status st = Simulation::Resume(resume_spec, checkpoint, &sim);
    if (st.ok()) {
      resumed = true;
      spec = resume_spec;
    } else {
      spdlog::warn("job {}: cannot resume from {} ({}); rerunning from the start", id, checkpoint, st.ToString());
      store_->AppendLog(id, "rerun", "checkpoint unusable (" + st.message() + "); rerunning from the start");
      sim.reset();
      wall_before = 0.0;
    }
  }
  // stopped before the engine started: nothing to save
  if (control.cancelled()) {
    RunOutcome o;
    o.wall_total_s = wall_before;
    if (control.reason() == RunControl::Reason::kShutdown) {
      o.kind = RunOutcome::Kind::kInterrupted;
    } else {
      o.kind = RunOutcome::Kind::kCancelled;
      o.code = ErrorCode::kCancelled;
      o.message = "cancelled before it started";
    }
    return o;
  }
  if (!resumed) {
    Status st = Simulation::Create(spec, &sim);
    if (!st.ok()) return Failed(EngineCode(st), st.message());
    store_->ResetResults(id, -1.0, 0, 0);
  } else {
    const State& restored = sim->state();
    store_->ResetResults(id, restored.time, static_cast<int64_t>(restored.breaks.size()),
                         static_cast<int64_t>(restored.crack_history.rises.size()));
  }

  const Model& model = sim->model();
  store_->SetParticles(id, model.n_particles);
  if (options_.max_particles > 0 && model.n_particles > options_.max_particles)
    return Failed(ErrorCode::kInvalidArgument,
                  "resolution: the case builds " + std::to_string(model.n_particles) + " particles; this server allows at most " +
                      std::to_string(options_.max_particles) + " (lower resolution or shrink the geometry)");

  if (resumed) {
    spdlog::info("job {}: resumed from its checkpoint at t = {:.4g} h ({} particles, {} threads)", id,
                 sim->state().time / 3600.0, model.n_particles, spec.threads);
    store_->AppendLog(id, "resumed", "from the checkpoint at t = " + std::to_string(sim->state().time / 3600.0) + " h");
  } else {
    spdlog::info("job {}: started ({} particles, {} threads, attempt {})", id, model.n_particles, spec.threads, job.attempts);
    store_->AppendLog(id, "started",
                      std::to_string(model.n_particles) + " particles, " + std::to_string(spec.threads) +
                          (spec.threads == 1 ? " thread" : " threads"));
  }

  // observers: progress/checkpoints first, then the output files
  double every = spec.output.checkpoint_every_s > 0
                     ? std::max(spec.output.checkpoint_every_s, options_.min_checkpoint_interval_s)
                     : 0.0;
  JobRecord running = job;
  running.particles = model.n_particles;
  JobObserver progress(running, sim.get(), store_, hub_, wall_before, every, options_.flush_interval_s, checkpoint,
                       sim->state());
  sim->AddObserver(&progress);
  std::vector<std::unique_ptr<Observer>> outputs;
  if (options_.outputs) {
    Status st = options_.outputs(model, dir, resumed, &outputs);
    if (!st.ok()) return Failed(ErrorCode::kInternal, "output writer: " + st.message());
  } else {
    // the run writer: summary.json, timeseries.csv, events.csv, result.h5/.xmf, crack maps
    RunOutputOptions ro;
    ro.case_json = job.case_json;
    ro.resume = resumed;  // keep the files' rows up to the checkpoint, drop later ones
    std::unique_ptr<RunWriter> writer;
    Status st = RunWriter::Create(dir, &sim->profile(), &writer, ro);
    if (!st.ok()) return Failed(ErrorCode::kInternal, "output writer: " + st.message());
    outputs.push_back(std::move(writer));
  }
  for (auto& o : outputs) sim->AddObserver(o.get());

  Simulation* raw = sim.get();
  control.SetCancelHook([raw] { raw->Cancel(); });
  Status st = sim->Run();
  control.ClearCancelHook();
  progress.Flush();

  RunOutcome out;
  out.wall_total_s = progress.wall_total();
  if (st.code() == Status::Code::kCancelled || (!st.ok() && control.cancelled())) {
    switch (control.reason()) {
      case RunControl::Reason::kShutdown:
        // back to the queue from a fresh checkpoint of where it stopped
        if (progress.Checkpoint(sim->state())) {
          out.kind = RunOutcome::Kind::kInterrupted;
          spdlog::info("job {}: interrupted at t = {:.4g} h; checkpoint saved", id, sim->state().time / 3600.0);
          return out;
        }
        out.kind = RunOutcome::Kind::kInterrupted;  // reruns or resumes from the previous checkpoint
        return out;
      case RunControl::Reason::kUserCancel:
        out.kind = RunOutcome::Kind::kCancelled;
        out.code = ErrorCode::kCancelled;
        out.message = "cancelled at t = " + std::to_string(sim->state().time / 3600.0) + " h";
        break;
      case RunControl::Reason::kNone:
        out.kind = RunOutcome::Kind::kFailed;
        out.code = ErrorCode::kCancelled;
        out.message = st.message();
        break;
    }
  } else if (st.ok()) {
    out.kind = RunOutcome::Kind::kSucceeded;
    out.code = ErrorCode::kOk;
    if (StopCriterionReached(sim->model(), sim->state()) == "max_wall_s")
      store_->AppendLog(id, "stopped",
                        "stopped by the wall-time limit (stop.max_wall_s) at t = " +
                            std::to_string(sim->state().time / 3600.0) + " h, before its end time or end w");
  } else {
    out.kind = RunOutcome::Kind::kFailed;
    out.code = EngineCode(st);
    out.message = "engine: " + st.ToString();
  }

  // the summary of what the run reached
  RunSummary& s = out.summary;
  out.has_summary = true;
  const State& state = sim->state();
  s.time = state.time;
  if (progress.has_last()) {
    const Sample& x = progress.last();
    s.w_mean = x.w_mean;
    s.blocks = x.blocks;
    s.crack_intensity = x.crack_intensity;
  }
  s.microcracks_soil_soil = progress.cracks().soil_soil;
  s.microcracks_soil_boundary = progress.cracks().soil_boundary;
  s.wall_seconds = progress.wall_total();
  s.mechanical_steps = state.counters.mechanical_steps;
  s.hydraulic_steps = state.counters.hydraulic_steps;
  s.particles = model.n_particles;
  s.bonds = model.n_bonds0();
  s.status = st.ToString();
  spdlog::info("job {}: finished: {} (t = {:.4g} h, {:.1f} s wall)", id, st.ToString(), s.time / 3600.0, s.wall_seconds);
  return out;
}

}  // namespace mudcrack::server
