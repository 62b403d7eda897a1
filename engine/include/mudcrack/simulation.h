// Simulation: the engine's entry point. Create() validates a case and builds its scene; Run() advances
// it to the case's stop criterion, reporting through observers; checkpoints save and resume a run.
//
// Thread safety: one Simulation is driven by one thread; the engine parallelises inside a step with
// OpenMP using case.threads threads. Cancel() may be called from any thread; the run stops at the next
// step boundary with Status::Cancelled. Results are bit-identical for a given case and thread count.
#ifndef MUDCRACK_SIMULATION_H_
#define MUDCRACK_SIMULATION_H_

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/model.h"
#include "mudcrack/observer.h"
#include "mudcrack/stages.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

class Simulation {
 public:
  // Validates `c` (InvalidArgument listing every violation) and builds its scene.
  static Status Create(const CaseSpec& c, std::unique_ptr<Simulation>* out);
  // Rebuilds the scene of `c` and restores the state saved at `checkpoint_path` by SaveCheckpoint.
  static Status Resume(const CaseSpec& c, const std::string& checkpoint_path, std::unique_ptr<Simulation>* out);

  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Observers are not owned and must outlive Run().
  void AddObserver(Observer* o);
  // Runs to the stop criterion (or a cancel, or an instability, each reported in the status).
  Status Run();
  // Runs until physical time reaches `time_s` or the stop criterion, whichever comes first.
  Status RunUntil(double time_s);
  void Cancel();

  Status SaveCheckpoint(const std::string& path) const;

  const Model& model() const;
  const State& state() const;
  const StageProfile& profile() const;

  class Impl;

 private:
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Which stop criterion of a drying case its state has reached, by the test the drying driver stops on
// (same order, same mean w): "end_time_h", "end_w_pct", else "max_wall_s" when the case has a wall-time
// limit (a run that ended without error and reached neither was cut short by it); "" for scenes without
// drying or none. summary.json's "stopped_by" (null for a failed or cancelled run).
std::string StopCriterionReached(const Model& m, const State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_SIMULATION_H_
