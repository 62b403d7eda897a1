// StepMechanics (the ordered script of one DEM step) and RelaxToEquilibrium (quasi-static relaxation:
// steps until the unbalanced-force ratio against the FIXED force scale s.force_scale is below the
// tolerance, docs/model.md §6, optionally moving the radii to their new values over its first steps); a
// relaxation that reaches motion.relax_max_steps first is counted in s.counters.unconverged_relaxations,
// so a run's summary says how many equilibria were not reached; with motion.fire_restart_steps, FIRE is
// restarted where the ratio stalls, counted in s.counters.fire_restarts).
#include <algorithm>
#include <limits>
#include <vector>

#include "step/adjacency.h"
#include "step/bond_forces.h"
#include "step/contact_forces.h"
#include "step/integration.h"
#include "step/mechanics.h"
#include "step/neighbor_search.h"
#include "step/threads.h"
#include "util/stage_timer.h"

namespace mudcrack {
namespace {

// out[0, to.size()) a fraction f ∈ (0, 1] of the way from `from` to `to` (exactly `to` at f = 1).
void MoveToward(const Model& m, const std::vector<double>& from, const std::vector<double>& to, double f,
                double* out) {
  const int32_t n = static_cast<int32_t>(to.size());
  if (f >= 1.0) {
    std::copy(to.begin(), to.end(), out);
    return;
  }
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, n))
  for (int32_t i = 0; i < n; ++i) out[i] = from[i] + (to[i] - from[i]) * f;
}

void SetRampRadii(const Model& m, State& s, const std::vector<double>& from, const std::vector<double>& to,
                  double f) {
  MoveToward(m, from, to, f, s.particles.radius.data());
}

void SetRampBondParameters(const Model& m, State& s, const BondParameterSet& from, const BondParameterSet& to,
                           double f) {
  BondState& b = s.bonds;
  MoveToward(m, from.kn, to.kn, f, b.kn.data());
  MoveToward(m, from.strength, to.strength, f, b.strength.data());
  MoveToward(m, from.softening, to.softening, f, b.softening.data());
  MoveToward(m, from.area, to.area, f, b.area.data());
}

bool SameSize(const BondParameterSet& p, size_t nb) {
  return p.kn.size() == nb && p.strength.size() == nb && p.softening.size() == nb && p.area.size() == nb;
}

}  // namespace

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
                          const std::atomic<bool>* cancel, const RadiusRamp* ramp) {
  RelaxReport rep;
  const int64_t cap = m.motion.relax_max_steps > 0 ? m.motion.relax_max_steps : 1;
  const double tol = m.motion.relax_tolerance;
  // the ramp's end point: the radii as the caller left them (n_soil values, once per relaxation)
  const int64_t ramp_steps = ramp != nullptr && ramp->from != nullptr &&
                                     static_cast<int32_t>(ramp->from->size()) >= m.n_soil &&
                                     static_cast<int32_t>(s.particles.radius.size()) >= m.n_soil
                                 ? std::min(ramp->steps, cap)
                                 : 0;
  std::vector<double> target;
  if (ramp_steps > 0) target.assign(s.particles.radius.begin(), s.particles.radius.begin() + m.n_soil);
  // the bond parameters' end point likewise, when the ramp carries their start
  const size_t nb = static_cast<size_t>(m.n_bonds0());
  const BondParameterSet* bonds_from = ramp_steps > 0 && ramp->bonds_from != nullptr &&
                                               SameSize(*ramp->bonds_from, nb) && s.bonds.kn.size() == nb
                                           ? ramp->bonds_from
                                           : nullptr;
  BondParameterSet bonds_to;
  if (bonds_from != nullptr) bonds_to = {s.bonds.kn, s.bonds.strength, s.bonds.softening, s.bonds.area};
  const int64_t level_steps = std::max<int64_t>(1, ramp_steps / kBondRampLevels);
  rep.ramp_steps = ramp_steps;
  // FIRE restart on a stalled ratio: after the ramp, motion.fire_restart_steps steps without a new
  // minimum stop everything and restart FIRE. Why: past its minimum the ratio of a late sr1 relaxation
  // (paper size) drifted up again for 100–200 steps while α decayed towards 0 and the kinetic energy
  // grew, until the power turned negative; from a stop it fell below the tolerance within ~30 steps.
  const int64_t restart_after = m.motion.integrator == Integrator::kFire ? m.motion.fire_restart_steps : 0;
  double best = std::numeric_limits<double>::infinity();
  int64_t since_best = 0;
  Status st;
  while (rep.steps < cap) {
    if (cancel != nullptr && (rep.steps & 255) == 0 && cancel->load(std::memory_order_relaxed)) {
      st = Status::Cancelled("relaxation cancelled");
      break;
    }
    if (rep.steps < ramp_steps) {
      const double f = static_cast<double>(rep.steps + 1) / ramp_steps;
      SetRampRadii(m, s, *ramp->from, target, f);
      if (bonds_from != nullptr && (rep.steps % level_steps == 0 || rep.steps + 1 == ramp_steps))
        SetRampBondParameters(m, s, *bonds_from, bonds_to, f);
    }
    st = StepMechanics(m, s, profile);
    ++rep.steps;
    if (!st.ok()) break;
    rep.unbalanced = s.mech.unbalanced;
    if (rep.unbalanced < tol && rep.steps >= ramp_steps) {
      rep.converged = true;
      break;
    }
    if (restart_after > 0 && rep.steps >= ramp_steps) {
      if (rep.unbalanced < best) {
        best = rep.unbalanced;
        since_best = 0;
      } else if (++since_best >= restart_after) {
        RestartFire(m, s);
        ++rep.fire_restarts;
        best = rep.unbalanced;
        since_best = 0;
      }
    }
  }
  if (rep.steps < ramp_steps) {  // stopped early
    SetRampRadii(m, s, *ramp->from, target, 1.0);
    if (bonds_from != nullptr) SetRampBondParameters(m, s, *bonds_from, bonds_to, 1.0);
  }
  ++s.counters.relaxations;
  if (st.ok() && !rep.converged) ++s.counters.unconverged_relaxations;
  s.counters.fire_restarts += rep.fire_restarts;
  if (report != nullptr) *report = rep;
  return st;
}

}  // namespace mudcrack
