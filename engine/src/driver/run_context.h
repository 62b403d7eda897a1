// RunContext: what a driver needs besides model and state — observers, the cancel flag, the stage
// profile, the wall clock, and the physical time to stop at. Simulation (simulation.cpp) owns it and
// dispatches to the driver its scene's registry row names (Model::driver): RunDrying or RunLoading.
#ifndef MUDCRACK_DRIVER_RUN_CONTEXT_H_
#define MUDCRACK_DRIVER_RUN_CONTEXT_H_

#include <atomic>
#include <chrono>
#include <limits>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/observer.h"
#include "mudcrack/stages.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"
#include "step/crack_analysis.h"

namespace mudcrack {

struct RunContext {
  std::vector<Observer*> observers;                 // not owned
  const std::atomic<bool>* cancel = nullptr;        // polled between steps
  StageProfile* profile = nullptr;
  CrackAnalyzer analyzer;  // the run's one crack analyser: every sample and the crack history
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  double until_time = std::numeric_limits<double>::infinity();  // RunUntil's bound [s]
  // Observers have had OnStart (the driver sends it on its first call for this Simulation, fresh or
  // resumed, and sets this; later RunUntil chunks of the same run do not repeat it).
  bool started = false;
  // The run reached its stop criterion (or failed) and observers have had OnFinish.
  bool finished = false;

  double WallSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  }
  bool Cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
};

// Drying (and hydraulics-only) scenes: physical time by hydraulic steps, relaxation on radius change.
Status RunDrying(const Model& m, State& s, RunContext& ctx);    // driver/drying_driver.cpp
// Mechanics-only scenes: prescribed boundary velocities in increments, relaxation, load–displacement.
Status RunLoading(const Model& m, State& s, RunContext& ctx);   // driver/loading_driver.cpp

}  // namespace mudcrack

#endif  // MUDCRACK_DRIVER_RUN_CONTEXT_H_
