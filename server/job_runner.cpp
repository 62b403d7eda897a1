// SimulationRunner: one job's run as a short script of named steps — resolve the stored case, resume
// or create the Simulation, reset the stored results to where it starts, attach the progress/checkpoint
// observer (job_observer.h) and the output writers, run, and turn the engine's status into an outcome
// and a summary.
#include "job_runner.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <system_error>

#include "case_convert.h"
#include "job_observer.h"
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

// A created or resumed Simulation and what it starts from.
struct StartedRun {
  std::unique_ptr<Simulation> sim;
  bool resumed = false;
  double wall_before = 0.0;  // engine wall time of earlier attempts [s]
};

// Resumes from the job's checkpoint when it has a usable one (the wall-time limit reduced by what
// earlier attempts used, and *spec becomes that case); otherwise logs why and leaves *run fresh.
void TryResume(const JobRecord& job, const std::string& checkpoint, MetadataStore* store, CaseSpec* spec,
               StartedRun* run) {
  if (job.checkpoint.empty()) return;
  if (!fs::exists(checkpoint)) {  // the store recorded one, the file is gone (deleted, or the disk lost it)
    spdlog::warn("job {}: its checkpoint {} is missing; rerunning from the start", job.id, checkpoint);
    store->AppendLog(job.id, "rerun", "checkpoint missing (the store recorded one at t = " +
                                          std::to_string(job.checkpoint_time / 3600.0) +
                                          " h, the file is gone); rerunning from the start");
    return;
  }
  store->GetWallDone(job.id, &run->wall_before);
  CaseSpec resume_spec = *spec;
  if (spec->stop.max_wall_s > 0) resume_spec.stop.max_wall_s = std::max(1.0, spec->stop.max_wall_s - run->wall_before);
  Status st = Simulation::Resume(resume_spec, checkpoint, &run->sim);
  if (st.ok()) {
    run->resumed = true;
    *spec = resume_spec;
    return;
  }
  spdlog::warn("job {}: cannot resume from {} ({}); rerunning from the start", job.id, checkpoint, st.ToString());
  store->AppendLog(job.id, "rerun", "checkpoint unusable (" + st.message() + "); rerunning from the start");
  run->sim.reset();
  run->wall_before = 0.0;
}

// The outcome of a run stopped before the engine started: nothing to save.
RunOutcome StoppedBeforeStart(const RunControl& control, double wall_before) {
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

// The store forgets results past the state the run starts from (all of them for a fresh run).
void ResetStoredResults(int64_t id, const StartedRun& run, MetadataStore* store) {
  if (!run.resumed) {
    store->ResetResults(id, -1.0, 0, 0);
    return;
  }
  const State& restored = run.sim->state();
  store->ResetResults(id, restored.time, static_cast<int64_t>(restored.breaks.size()),
                      static_cast<int64_t>(restored.crack_history.rises.size()));
}

void LogStart(const JobRecord& job, const CaseSpec& spec, const StartedRun& run, MetadataStore* store) {
  const Model& model = run.sim->model();
  if (run.resumed) {
    spdlog::info("job {}: resumed from its checkpoint at t = {:.4g} h ({} particles, {} threads)", job.id,
                 run.sim->state().time / 3600.0, model.n_particles, spec.threads);
    store->AppendLog(job.id, "resumed", "from the checkpoint at t = " + std::to_string(run.sim->state().time / 3600.0) + " h");
  } else {
    spdlog::info("job {}: started ({} particles, {} threads, attempt {})", job.id, model.n_particles, spec.threads,
                 job.attempts);
    store->AppendLog(job.id, "started",
                     std::to_string(model.n_particles) + " particles, " + std::to_string(spec.threads) +
                         (spec.threads == 1 ? " thread" : " threads"));
  }
}

// The outcome of a run that ended with st. A shutdown saves a fresh checkpoint of where it stopped and
// goes back to the queue (kInterrupted: no summary).
RunOutcome Outcome(int64_t id, const Status& st, const RunControl& control, Simulation* sim, JobObserver* progress,
                   MetadataStore* store) {
  RunOutcome out;
  out.wall_total_s = progress->wall_total();
  if (st.code() == Status::Code::kCancelled || (!st.ok() && control.cancelled())) {
    switch (control.reason()) {
      case RunControl::Reason::kShutdown:
        // back to the queue from a fresh checkpoint of where it stopped, else from the previous one. A
        // step cut in the middle (a relaxation) is not checkpointed: its resume would not continue the
        // step, so the run would differ from an uninterrupted one
        out.kind = RunOutcome::Kind::kInterrupted;
        if (!progress->AtStepBoundary(sim->state())) {
          spdlog::info("job {}: interrupted in the middle of a step; it resumes from its last checkpoint", id);
          store->AppendLog(id, "interrupted", "stopped in the middle of a step; resumes from its last checkpoint, if any");
        } else if (progress->Checkpoint(sim->state())) {
          spdlog::info("job {}: interrupted at t = {:.4g} h; checkpoint saved", id, sim->state().time / 3600.0);
        }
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
      store->AppendLog(id, "stopped",
                       "stopped by the wall-time limit (stop.max_wall_s) at t = " +
                           std::to_string(sim->state().time / 3600.0) + " h, before its end time or end w");
  } else {
    out.kind = RunOutcome::Kind::kFailed;
    out.code = EngineCode(st);
    out.message = "engine: " + st.ToString();
  }
  return out;
}

// A run that reached its end but whose results are not all stored (progress rows, the output files;
// e.g. a full disk) is not done: it fails with the first write that failed.
void FailIfResultsLost(const JobObserver& progress, const std::vector<std::unique_ptr<Observer>>& outputs, RunOutcome* out) {
  ServiceStatus lost = progress.store_failure();
  for (const auto& o : outputs) {
    const auto* writer = dynamic_cast<const RunWriter*>(o.get());
    if (lost.ok() && writer != nullptr && !writer->status().ok())
      lost = ServiceStatus::Error(ErrorCode::kInternal, "output files not written: " + writer->status().message());
  }
  if (lost.ok()) return;
  out->kind = RunOutcome::Kind::kFailed;
  out->code = lost.code;
  out->message = lost.message;
}

// The summary of what the run reached.
RunSummary Summarize(const Status& st, const Simulation& sim, const JobObserver& progress) {
  RunSummary s;
  const State& state = sim.state();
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
  s.particles = sim.model().n_particles;
  s.bonds = sim.model().n_bonds0();
  s.status = st.ToString();
  if (st.ok()) s.stopped_by = StopCriterionReached(sim.model(), state);
  return s;
}

}  // namespace

SimulationRunner::SimulationRunner(SimulationRunnerOptions options, MetadataStore* store, WatchHub* hub)
    : options_(std::move(options)), store_(store), hub_(hub) {}

Status SimulationRunner::AttachOutputs(const JobRecord& job, const std::string& dir, bool resumed, Simulation* sim,
                                       std::vector<std::unique_ptr<Observer>>* outputs) const {
  if (options_.outputs) {
    if (Status st = options_.outputs(sim->model(), dir, resumed, outputs); !st.ok()) return st;
  } else {
    // the run writer: summary.json, timeseries.csv, events.csv, result.h5/.xmf, crack maps
    RunOutputOptions ro;
    ro.case_json = job.case_json;
    ro.resume = resumed;  // keep the files' rows up to the checkpoint, drop later ones
    std::unique_ptr<RunWriter> writer;
    if (Status st = RunWriter::Create(dir, &sim->profile(), &writer, ro); !st.ok()) return st;
    outputs->push_back(std::move(writer));
  }
  for (auto& o : *outputs) sim->AddObserver(o.get());
  return Status::Ok();
}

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

  StartedRun run;
  TryResume(job, checkpoint, store_, &spec, &run);
  if (control.cancelled()) return StoppedBeforeStart(control, run.wall_before);
  if (!run.resumed)
    if (Status st = Simulation::Create(spec, &run.sim); !st.ok()) return Failed(EngineCode(st), st.message());
  ResetStoredResults(id, run, store_);
  const Model& model = run.sim->model();
  store_->SetParticles(id, model.n_particles);
  if (options_.max_particles > 0 && model.n_particles > options_.max_particles)
    return Failed(ErrorCode::kInvalidArgument,
                  "resolution: the case builds " + std::to_string(model.n_particles) + " particles; this server allows at most " +
                      std::to_string(options_.max_particles) + " (lower resolution or shrink the geometry)");
  LogStart(job, spec, run, store_);

  // observers: progress/checkpoints first, then the output files
  const double every = spec.output.checkpoint_every_s > 0
                           ? std::max(spec.output.checkpoint_every_s, options_.min_checkpoint_interval_s)
                           : 0.0;
  JobRecord running = job;
  running.particles = model.n_particles;
  JobObserver progress(running, run.sim.get(), store_, hub_, run.wall_before, every, options_.flush_interval_s, checkpoint,
                       run.sim->state());
  run.sim->AddObserver(&progress);
  std::vector<std::unique_ptr<Observer>> outputs;
  if (Status st = AttachOutputs(job, dir, run.resumed, run.sim.get(), &outputs); !st.ok())
    return Failed(ErrorCode::kInternal, "output writer: " + st.message());

  Simulation* raw = run.sim.get();
  control.SetCancelHook([raw] { raw->Cancel(); });
  const Status st = run.sim->Run();
  control.ClearCancelHook();
  progress.Flush();

  RunOutcome out = Outcome(id, st, control, run.sim.get(), &progress, store_);
  if (out.kind == RunOutcome::Kind::kInterrupted) return out;
  if (out.kind == RunOutcome::Kind::kSucceeded) FailIfResultsLost(progress, outputs, &out);
  out.has_summary = true;
  out.summary = Summarize(st, *run.sim, progress);
  spdlog::info("job {}: finished: {} (t = {:.4g} h, {:.1f} s wall)", id, st.ToString(), out.summary.time / 3600.0,
               out.summary.wall_seconds);
  return out;
}

}  // namespace mudcrack::server
