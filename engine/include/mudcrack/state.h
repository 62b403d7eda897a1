// State: everything that changes during a run, as arrays per quantity (structure of arrays), grouped
// by the stage that writes them (MuJoCo's mjData). Stages take `(const Model&, State&)`.
// A State plus its Model is a complete checkpoint: saving and restoring it resumes bit-identically.
#ifndef MUDCRACK_STATE_H_
#define MUDCRACK_STATE_H_

#include <cstdint>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/vec3.h"

namespace mudcrack {

// Why a bond broke: which part of its yield surface it damaged on (ClassifyBreakMode in
// engine/src/step/crack_analysis.h): the tension cap, the frictional shear branch, or in between.
enum class BreakMode : uint8_t { kNone = 0, kTensile = 1, kShear = 2, kMixed = 3 };
// "tensile" | "shear" | "mixed" | "none" (engine/src/step/microcracks.cpp)
const char* BreakModeName(BreakMode mode);

// A bond break (a micro-crack), stamped with physical time and the bond's water content.
struct BreakEvent {
  int32_t bond = -1;
  int32_t i = -1, j = -1;
  BondType type = BondType::kSoilSoil;
  BreakMode mode = BreakMode::kNone;
  double time = 0.0;       // physical time [s]
  double w = 0.0;          // bond's gravimetric water content at breaking [-]
  double w_mean = 0.0;     // sample mean w at breaking [-]
  Vec3 position{0, 0, 0};  // contact point [m]
  int64_t step = -1;       // mechanical step of the break (State::counters; not checkpointed: the drying
                           // driver reads it only to stamp the breaks of the relaxation just run)
};

struct ParticleState {   // written by IntegrateMotion / ApplyShrinkage (n_particles each)
  std::vector<Vec3> x;        // centre [m]
  std::vector<Vec3> v;        // velocity [m/s] (leap-frog: at half steps)
  std::vector<Vec3> omega;    // angular velocity [rad/s]
  std::vector<Vec3> force;    // total force of the current step [N]
  std::vector<Vec3> torque;   // total torque of the current step [N·m]
  std::vector<double> radius; // current radius [m]
  std::vector<double> mass;   // current mass (solids + water), density scaling excluded [kg]
  std::vector<double> inertia;// current moment of inertia [kg·m²]
  std::vector<double> stiffness;  // summed contact stiffness of the last step, for Eq. 41 [N/m]
};

struct BondState {       // written by ComputeBondForces (n_bonds0 each, indexed like Model::bond_i)
  std::vector<uint8_t> broken;      // 1 once D ≥ D_break; never reset
  std::vector<double> gap0;         // surface gap when the bond was made [m]
  std::vector<double> un_plastic;   // plastic normal displacement u_n^p [m]
  std::vector<Vec3> us;             // total shear displacement vector, in the contact plane [m]
  std::vector<Vec3> us_plastic;     // plastic shear displacement vector [m]
  std::vector<double> plastic_n;    // accumulated |δu_n^p| [m]
  std::vector<double> plastic_s;    // accumulated |δu_s^p| [m]
  std::vector<double> damage;       // D ∈ [0, 1]
  std::vector<double> mode_angle;   // damage-weighted mean of atan2(σ_s/σs0, σ_n/σt0) at the yield steps [rad]:
                                    // 0 tension cap tip, π/2 pure shear, > π/2 shear under compression
  std::vector<double> normal_stress;// σ_n of the last step, + tension [Pa]
  std::vector<Vec3> force;          // force on particle i from j of the last step [N]
  std::vector<Vec3> normal;         // unit normal i→j of the last step
  // cached parameters, refreshed by UpdateBondParameters when w or radii change (not every step)
  std::vector<double> kn;           // normal stiffness per unit area k_n0 [Pa/m]
  std::vector<double> strength;     // σt0 = σs0 [Pa]
  std::vector<double> softening;    // u0n = u0s [m]
  std::vector<double> area;         // contact area A_c [m²] (π r_min² in 3D, 2 r_min × 1 m in 2D)
};

struct ContactState {    // frictional contacts of unbonded or broken pairs, written by the neighbour search
  std::vector<int32_t> i, j;        // candidate pairs within cutoff + skin (i < j), sorted
  std::vector<Vec3> shear;          // tangential spring displacement [m]
  std::vector<Vec3> force;          // force on i from j of the last step [N]
  std::vector<Vec3> x_at_build;     // particle centres when the list was built (n_particles) [m]
  std::vector<double> r_at_build;   // radii when the list was built (n_particles) [m]
  double skin = 0.0;                // Verlet skin [m]
  int64_t rebuilds = 0;
};

// Scratch of the implicit hydraulic step (hydraulics.scheme == "implicit", UpdateHydraulicsImplicit in
// step/hydraulics.h): sized on first use, every entry overwritten before it is read in each step, so a
// checkpoint does not hold it (a restored state starts with it empty). Empty under the explicit scheme.
struct HydraulicSolverWork {
  std::vector<double> x;         // CG iterate, θ^{n+1} [-] (n_soil)
  std::vector<double> r;         // residual b − A x [m³] (n_soil)
  std::vector<double> p;         // search direction [-] (n_soil)
  std::vector<double> q;         // A p [m³] (n_soil)
  std::vector<double> rhs;       // b = W^n − Δt E' (evaporation after the residual pre-limiter) [m³] (n_soil)
  std::vector<double> volume;    // V_i [m³] (n_soil)
  std::vector<double> inv_diag;  // 1 / (V_i + Δt Σ_j d_ij/L_ij), the Jacobi preconditioner [1/m³] (n_soil)
  std::vector<double> entry_conductance;  // Δt d_ij/L_ij per CSR entry of bond_list, 0 off soil–soil [m³]
  std::vector<int32_t> entry_neighbor;    // the other soil end per CSR entry (the particle itself where 0)
  std::vector<double> block_sums;         // per block of particles: p·q, r·z, max |r|/V (3 per block)
  int64_t iterations = 0;        // CG iterations of the last implicit step [-] (diagnostic)
  double residual = 0.0;         // max_i |r_i| / V_i at its end: bounds max |θ − θ_exact| [-] (diagnostic)
};

struct HydraulicState {  // written by UpdateHydraulics (n_soil each)
  std::vector<double> water;        // W_i, water volume [m³] — the conserved quantity
  std::vector<double> evap_rate;    // Qevap_i of the last step [m³/s]
  std::vector<uint8_t> surface;     // 0: interior, 1: top surface, 2: crack surface
  double evaporated = 0.0;          // ∫ Σ Qevap dt [m³]
  double shortfall = 0.0;           // prescribed minus delivered evaporation (residual limiter) [m³]
  double water_initial = 0.0;       // Σ W at t = 0 [m³]
  double last_dt = 0.0;             // last hydraulic step [s]
  // work arrays derived from water, geometry and bonds at every hydraulic step (a checkpoint need not
  // hold them: they are recomputed before use)
  std::vector<double> theta;              // θ_i = W_i / V_i [-] (n_soil)
  std::vector<double> micro_diffusivity;  // d_i of Eq. 39 [m⁴/s] (n_soil)
  std::vector<double> conductance;        // d_ij / L_ij, 0 unless hydraulically connected [m³/s] (n_bonds0)
  std::vector<double> demand;             // prescribed Qevap_i before the residual limiter [m³/s] (n_soil)
  std::vector<int32_t> bond_offset;       // CSR of each soil particle's bonds: offsets (n_soil + 1)
  std::vector<int32_t> bond_list;         // CSR: bond indices, ascending per particle (Σ bonds of soil)
  HydraulicSolverWork solver;             // scratch of the implicit scheme (not checkpointed, see above)
};

struct ShrinkState {     // written by ApplyShrinkage (n_soil each) and MarkRadiusUpdate
  std::vector<double> strain;       // εsk_i [-]
  std::vector<double> radius_at_update;  // radius at the last mechanical update [m]
  std::vector<double> water_at_update;   // W_i at the last mechanical update [m³] (empty: not known, as in a
                                         // checkpoint from before the field existed)
  double time_at_update = 0.0;           // physical time of the last mechanical update [s]
};

// Derived adjacency and work arrays of the mechanical stages (engine/src/step/). Rebuilt from the bonds
// and the contact list whenever `valid` is false or a size disagrees, so a checkpoint need not hold it.
struct MechanicsWork {
  bool valid = false;
  bool rebuild_contacts = true;          // force a neighbour-list rebuild at the next step
  std::vector<int32_t> bond_offset;      // CSR over particles of bond ends (n_particles + 1)
  std::vector<int32_t> bond_entry;       // 2·bond + side (0: the particle is i, 1: j); per particle the
                                         // intact bonds first, each part in ascending bond order
  std::vector<int32_t> bond_intact_end;  // per particle: [bond_offset[q], bond_intact_end[q]) holds every
                                         // intact bond of q (n_particles; the force gather reads no more)
  std::vector<int32_t> contact_offset;   // CSR over particles of contact ends (n_particles + 1)
  std::vector<int32_t> contact_entry;    // 2·contact + side, ascending per particle
  std::vector<Vec3> contact_normal;      // unit normal i→j of the last step (n_contacts)
  std::vector<double> contact_kn;        // per-area normal stiffness of the pair k_n [Pa/m] (n_contacts)
  std::vector<double> contact_area;      // contact area A_c [m²] (n_contacts)
  std::vector<double> contact_friction;  // Coulomb μ of the pair [-] (n_contacts)
  std::vector<double> inertial_mass;     // density-scaled mass for inertia [kg] (n_particles; empty: physical)
  std::vector<double> inertial_inertia;  // density-scaled moment of inertia [kg·m²] (n_particles; empty: physical)
  std::vector<double> bond_stiffness;    // Σ (K_n + K_s) of the particle's intact bonds [N/m] (n_particles)
  double travel_bound = 0.0;             // upper bound of any particle's travel since the last check [m]
  double fire_alpha = 0.1;               // FIRE mixing parameter α [-] (Integrator::kFire)
  double fire_scale = 1.0;               // FIRE step as a multiple of the damped critical step [-]
  int64_t fire_positive = 0;             // FIRE: consecutive steps with positive power
  double unbalanced = 0.0;               // mean |net force| of free soil particles / force_scale, last step [-]
  double kinetic_energy = 0.0;           // Σ ½ m v² + ½ I ω² at the last step (inertial masses) [J]
  int64_t last_rebuild_step = -1;        // mechanical step of the last neighbour-list rebuild
};

struct Counters {
  int64_t hydraulic_steps = 0;
  int64_t mechanical_steps = 0;
  int64_t relaxations = 0;
  int64_t unconverged_relaxations = 0;  // relaxations stopped by motion.relax_max_steps, not the tolerance
  int64_t fire_restarts = 0;            // FIRE restarts on a stalled ratio (motion.fire_restart_steps)
  int64_t broken_soil_soil = 0;
  int64_t broken_soil_boundary = 0;
};

// A rise of the soil's block count above its running maximum: a macro-crack that cut the upper part
// of the layer into one more block (crack_analysis.h), pinned to the bond break that completed it.
struct BlockRise {
  int64_t blocks = 0;        // the block count reached [count]
  int64_t break_index = -1;  // index in State::breaks of the break that completed it (−1: not pinned,
                             // the break list and the bond flags disagree)
  int32_t bond = -1;         // that break's bond (−1: not pinned)
  double time = 0.0;         // physical time of that break (not pinned: of the state) [s]
  double w_mean = 0.0;       // sample mean w at that break [-]
  Vec3 position{0, 0, 0};    // that break's contact point (not pinned: 0) [m]
};

// The run's macro-crack history, written by RecordCrackHistory (engine/src/step/crack_history.h) at the
// start, at every sample and at the end of a run; rises[0] is the first macro-crack, the headline result.
struct CrackHistory {
  bool started = false;             // the initial network has been counted
  int64_t initial_blocks = 0;       // blocks with no bond broken [count]
  int64_t max_blocks = 0;           // largest block count so far (= initial + rises) [count]
  int64_t network_particles = 0;    // soil particles in the block network (the upper part) [count]
  int64_t min_block_particles = 0;  // smallest component counted as a block [particles]
  int64_t search_from = 0;          // break index from which the next rise is searched
  std::vector<BlockRise> rises;     // every rise, in order
  const BlockRise* FirstMacroCrack() const { return rises.empty() ? nullptr : &rises.front(); }
};

struct State {
  double time = 0.0;       // physical time [s]
  double dt_mech = 0.0;    // current mechanical (pseudo-)time step [s]
  double force_scale = 0.0;// fixed force scale of the relaxation criterion [N] (docs/model.md §6)
  ParticleState particles;
  BondState bonds;
  ContactState contacts;
  HydraulicState hydraulics;
  ShrinkState shrink;
  Counters counters;
  std::vector<BreakEvent> breaks;  // every bond break so far, in order
  CrackHistory crack_history;      // block rises and the first macro-crack
  MechanicsWork mech;              // derived, rebuilt on demand (not part of a checkpoint)
};

// The one constructor of a State for a model (MuJoCo's mj_makeData): every per-particle array sized
// n_particles and every per-bond array n_bonds0, centres and radii at the model's initial values,
// everything else zero. The stages the scene runs then initialise their parts (InitHydraulics, which
// also sizes the hydraulic and shrinkage arrays, left empty without a water model; InitMechanics).
State MakeState(const Model& m);
// Gives every per-particle and per-bond array of s that has another length than the model's its
// MakeState value (a checkpoint written before a field existed); arrays of the right length are left
// alone. Defined with MakeState in engine/src/state.cpp.
void ResizeState(const Model& m, State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STATE_H_
