// The mechanical stages the drivers call (implemented in engine/src/step/ and engine/src/driver/):
// mass properties, bond-parameter refresh, one DEM step, and relaxation to quasi-static equilibrium.
#ifndef MUDCRACK_STEP_MECHANICS_H_
#define MUDCRACK_STEP_MECHANICS_H_

#include <atomic>
#include <cstdint>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/stages.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

// Sizes and initialises the mechanical parts of the state (velocities, bond history, gap0, contacts,
// neighbour list) for a freshly built model. Called once by every scene builder that runs mechanics.
// (mechanics_init.cpp)
void InitMechanics(const Model& m, State& s);

// Masses and moments of inertia from the current radius and, for soil in hydraulic scenes, from solids
// plus current water (otherwise Model::particle_density × volume). (mass_properties.cpp)
void UpdateMassProperties(const Model& m, State& s);

// Refreshes each intact bond's cached stiffness, strength and softening from its current mean water
// content and radii (docs/model.md §4). Called when w or radii changed, not every step.
// (bond_parameters.cpp)
void UpdateBondParameters(const Model& m, State& s);

// One leap-frog DEM step of pseudo-time s.dt_mech: neighbour list (if needed), bond forces (with
// damage and breakage, appending to s.breaks), contact forces, damping, integration.
// Returns Unstable naming the step, the particle and the quantity if anything became non-finite.
Status StepMechanics(const Model& m, State& s, StageProfile* profile);

struct RelaxReport {
  int64_t steps = 0;          // DEM steps taken
  double unbalanced = 0.0;    // final unbalanced-force ratio
  bool converged = false;     // ratio fell below Model::motion.relax_tolerance within the cap
  int64_t ramp_steps = 0;     // length of the radius ramp applied (0: none), the cap included
  int64_t fire_restarts = 0;  // FIRE restarts on a stalled ratio (motion.fire_restart_steps)
};

// The water-dependent bond parameters of BondState (UpdateBondParameters), as a set that a ramp can
// start from.
struct BondParameterSet {
  std::vector<double> kn, strength, softening, area;
};

// A radius change applied gradually (coupling.radius_ramp_steps): over the relaxation's first `steps`
// DEM steps the soil radii move linearly from `from` to the values they had when the relaxation began,
// which they reach exactly at step `steps`. Applied at once, a drying increment is a step load: the
// dynamic response overshoots the static strains and breaks bonds that a quasi-static drying would
// not, more the larger the increment (docs/speed-vs-error.md, "Radius ramps"). With `bonds_from` (the
// parameters of the last update) the bond parameters follow the same path, in kBondRampLevels steps of
// the fraction (exact at the end), so that along the ramp the bonds are as strong as the water their
// radii stand for, not already as strong as at its end. The particles' cached bond stiffness, which sets
// the critical step, stays that of the new parameters (the stiffer end while the soil dries).
struct RadiusRamp {
  const std::vector<double>* from = nullptr;  // soil radii at the last mechanical update (n_soil) [m]
  int64_t steps = 0;
  const BondParameterSet* bonds_from = nullptr;  // may be null: the bond parameters stay the new ones
};
inline constexpr int64_t kBondRampLevels = 16;

// Runs DEM steps until the unbalanced-force ratio (against s's fixed force scale) is below the case's
// tolerance, or the step cap. `cancel` (may be null) is polled every few hundred steps. With a ramp
// (may be null) the relaxation does not end before the ramp has, and a relaxation stopped early
// (cancelled, unstable) still leaves the radii at their new values.
Status RelaxToEquilibrium(const Model& m, State& s, StageProfile* profile, RelaxReport* report,
                          const std::atomic<bool>* cancel = nullptr, const RadiusRamp* ramp = nullptr);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_MECHANICS_H_
