// Simulation: validates a case, builds its scene, owns the model, state, profile and run context, and
// dispatches runs to the driver the scene's registry row names; checkpoints save and restore the state.
#include "mudcrack/simulation.h"

#include <omp.h>

#include <limits>
#include <utility>

#include "driver/run_context.h"
#include "io/checkpoint.h"
#include "mudcrack/scene.h"
#include "step/hydraulics.h"

namespace mudcrack {

class Simulation::Impl {
 public:
  Model model;
  State state;
  StageProfile profile;
  std::atomic<bool> cancel{false};
  RunContext ctx;
  int threads = 0;

  void ApplyThreads() const { omp_set_num_threads(threads > 0 ? threads : omp_get_num_procs()); }
};

namespace {

Status BuildImpl(const CaseSpec& c, std::unique_ptr<Simulation::Impl>* out) {
  const std::vector<FieldViolation> problems = ValidateCase(c);
  if (!problems.empty()) {
    std::string msg = "invalid case (" + std::to_string(problems.size()) + " problem" +
                      (problems.size() == 1 ? "" : "s") + "):";
    for (const FieldViolation& v : problems) msg += "\n  " + v.field + ": " + v.description;
    return Status::InvalidArgument(msg);
  }
  const SceneInfo* scene = FindScene(c.scene);
  if (scene == nullptr) {
    std::string names;
    for (const SceneInfo& s : Scenes()) names += std::string(names.empty() ? "" : ", ") + s.name;
    return Status::InvalidArgument("scene: unknown scene \"" + c.scene + "\" (registered: " + names + ")");
  }
  auto impl = std::make_unique<Simulation::Impl>();
  impl->threads = c.threads;
  impl->ApplyThreads();
  if (Status st = scene->build(c, &impl->model, &impl->state); !st.ok()) return st;
  impl->model.driver = scene->driver;
  impl->ctx.cancel = &impl->cancel;
  impl->ctx.profile = &impl->profile;
  *out = std::move(impl);
  return Status::Ok();
}

}  // namespace

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;

Status Simulation::Create(const CaseSpec& c, std::unique_ptr<Simulation>* out) {
  std::unique_ptr<Impl> impl;
  if (Status st = BuildImpl(c, &impl); !st.ok()) return st;
  out->reset(new Simulation(std::move(impl)));
  return Status::Ok();
}

Status Simulation::Resume(const CaseSpec& c, const std::string& checkpoint_path, std::unique_ptr<Simulation>* out) {
  std::unique_ptr<Impl> impl;
  if (Status st = BuildImpl(c, &impl); !st.ok()) return st;
  if (Status st = ReadCheckpoint(checkpoint_path, impl->model, &impl->state); !st.ok()) return st;
  ResizeState(impl->model, impl->state);  // arrays the checkpoint stored empty get the model's sizes
  if (impl->model.run_hydraulics) EnsureHydraulicWork(impl->model, impl->state);
  out->reset(new Simulation(std::move(impl)));
  return Status::Ok();
}

void Simulation::AddObserver(Observer* o) { impl_->ctx.observers.push_back(o); }

Status Simulation::Run() { return RunUntil(std::numeric_limits<double>::infinity()); }

Status Simulation::RunUntil(double time_s) {
  Impl& im = *impl_;
  im.ApplyThreads();
  im.ctx.until_time = time_s;
  if (!im.ctx.started) im.ctx.wall_start = std::chrono::steady_clock::now();  // wall time of the whole run
  switch (im.model.driver) {
    case DriverKind::kLoading:
      return RunLoading(im.model, im.state, im.ctx);
    case DriverKind::kDrying:
      break;
  }
  return RunDrying(im.model, im.state, im.ctx);
}

void Simulation::Cancel() { impl_->cancel.store(true, std::memory_order_relaxed); }

Status Simulation::SaveCheckpoint(const std::string& path) const {
  return WriteCheckpoint(path, impl_->model, impl_->state);
}

const Model& Simulation::model() const { return impl_->model; }
const State& Simulation::state() const { return impl_->state; }
const StageProfile& Simulation::profile() const { return impl_->profile; }

}  // namespace mudcrack
