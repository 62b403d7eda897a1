// StepMechanics (the ordered script of one DEM step) and RelaxToEquilibrium (quasi-static relaxation:
// steps until the unbalanced-force ratio against the FIXED force scale s.force_scale is below the
// tolerance, physics.md §6); a relaxation that reaches motion.relax_max_steps first is counted in
// s.counters.unconverged_relaxations, so a run's summary says how many equilibria were not reached).
#include "step/bond_forces.h"
#include "step/contact_forces.h"
#include "step/integration.h"
#include "step/mechanics.h"
#include "step/mechanics_init.h"
#include "step/neighbor_search.h"
#include "util/stage_timer.h"

namespace mudcrack {

Status StepMechanics(const Model& m, State& s, StageProfile* profile) {
  EnsureMechanicsWork(m, s);
  if (NeighborListStale(m, s)) {
    StageTimer t(profile, StageType::kBuildNeighborList);
    BuildNeighborList(m, s);
  }
  {
    StageTimer t(profile, StageType::kComputeBondForces);
    ComputeBondForces(m, s);
  }
  {
    StageTimer t(profile, StageType::kComputeContactForces);
    ComputeContactForces(m, s);
  }
  Status st;
  {
    StageTimer t(profile, StageType::kIntegrateMotion);
    st = IntegrateMotion(m, s);
  }
  ++s.counters.mechanical_steps;
  return st;
}

Status RelaxToEquilibrium(const Model& m, State& s, StageProfile* profile, RelaxReport* report,
                          const std::atomic<bool>* cancel) {
  RelaxReport rep;
  const int64_t cap = m.motion.relax_max_steps > 0 ? m.motion.relax_max_steps : 1;
  const double tol = m.motion.relax_tolerance;
  Status st;
  while (rep.steps < cap) {
    if (cancel != nullptr && (rep.steps & 255) == 0 && cancel->load(std::memory_order_relaxed)) {
      st = Status::Cancelled("relaxation cancelled");
      break;
    }
    st = StepMechanics(m, s, profile);
    ++rep.steps;
    if (!st.ok()) break;
    rep.unbalanced = s.mech.unbalanced;
    if (rep.unbalanced < tol) {
      rep.converged = true;
      break;
    }
  }
  ++s.counters.relaxations;
  if (st.ok() && !rep.converged) ++s.counters.unconverged_relaxations;
  if (report != nullptr) *report = rep;
  return st;
}

}  // namespace mudcrack
