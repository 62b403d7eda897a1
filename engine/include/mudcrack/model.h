// Model: the immutable description of one simulation in SI units — particles' initial geometry and
// solids, material laws and their parameters, boundary conditions, and which stages the scene needs.
// Built once by a scene from a CaseSpec; every stage reads it as `const Model&` (MuJoCo's mjModel).
//
// Particle numbering: soil particles are [0, n_soil), boundary (mould, plate, support) particles are
// [n_soil, n_particles). Boundary particles never move unless they have a prescribed velocity.
#ifndef MUDCRACK_MODEL_H_
#define MUDCRACK_MODEL_H_

#include <cstdint>
#include <string>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/case_options.h"
#include "mudcrack/table.h"
#include "mudcrack/vec3.h"

namespace mudcrack {

class ContactLaw;
class HydraulicLaw;

enum class BondType : uint8_t { kSoilSoil = 0, kSoilBoundary = 1 };

// Moisture-dependent parameters of the cohesive-frictional bond, tables in gravimetric w (fraction).
struct BondParams {
  Table young_modulus;     // E*(w) [Pa]
  Table tensile_strength;  // σt0(w) = σs0(w) [Pa]
  Table softening;         // u0(w) [m]
  double stiffness_ratio = 2.0;  // k* [-]
  double tan_friction = 0.5;     // tanφ [-]
  double tan_dilatancy = 0.1;    // tanψ [-]
  double break_damage = 0.99;    // D_break [-]
  double mould_stiffness_factor = 0.25;
  double mould_strength_factor = 0.5;
  double mould_softening_factor = 0.5;
  double yield_tolerance = 1e-9; // relative to c²
};

struct FrictionParams {
  double normal_stiffness_factor = 1.0;
  double stiffness_ratio = 2.0;
  double friction = 0.5;
  double mould_friction = 0.5;
};

struct HydraulicParams {
  double theta_s = 0.81, theta_r = 0.06;
  double alpha_per_m = 8.0772e-3;  // van Genuchten α converted to 1/m of water head
  double n = 1.2176;
  double ks = 2.2e-10;             // [m/s]
  double constant_diffusivity = 0.0;  // [m²/s]
  double saturation_guard = 1e-3;
  double fourier_number = 0.5;
  double max_step = 60.0;          // [s]
  HydraulicScheme scheme = HydraulicScheme::kExplicit;  // hydraulics.scheme
};

struct SoilParams {
  double w0 = 1.596;               // initial gravimetric water content [-]
  double specific_gravity = 2.66;
  double water_density = 1000.0;   // [kg/m³]
  double shrinkage_coefficient = 0.56;  // per unit w [-]
  double shrinkage_limit = 0.13;   // [-]
};

struct EvaporationParams {
  bool enabled = true;
  Table rate;                      // E(t): x [s], y [m/s] per unit initial top area
  double crack_flux_factor = 0.1;
  double crack_open_gap = 0.0;     // [m]
  double top_area0 = 0.0;          // A_ss0 [m²]
};

// The two strategies of a relaxation method (a row of mudcrack/relaxation_method.h), chosen once per run.
enum class Integrator : uint8_t {
  kLocalDamping = 0,  // Cundall local damping
  kFire = 1,          // FIRE (Bitzek et al. 2006)
};
enum class MassScaling : uint8_t {
  kNone = 0,           // inertial masses are the physical ones
  kRaiseToMedian = 1,  // soil masses raised (never lowered) to the median critical step
  kMatchMedian = 2,    // every stiff soil particle's mass set to k t² (t² the median m/k)
};

struct MotionParams {
  double local_damping = 0.7;
  Vec3 gravity{0.0, 0.0, -9.81};   // [m/s²]
  double safety_factor = 0.3;
  Integrator integrator = Integrator::kLocalDamping;  // from motion.relaxation's registry row
  MassScaling mass_scaling = MassScaling::kNone;      // likewise
  double fire_max_step = 1.0;      // FIRE's largest step / the critical step √(m/k) [-]
  double relax_tolerance = 1e-3;
  int64_t relax_max_steps = 20000;
  int64_t fire_restart_steps = 0;  // FIRE restart after this many steps without a new minimum ratio (0: off)
};

struct CouplingParams {
  double radius_threshold = 1e-4;
  int64_t radius_ramp_steps = 0;   // DEM steps over which a relaxation moves the radii to their new values [-]
  double end_time = 0.0;           // [s]
  double end_w = 0.0;              // [-]
  double max_wall = 0.0;           // [s]
  double sample_every = 900.0;     // [s]
};

// The driver that runs a model (engine/src/driver/), from its scene's registry row (mudcrack/scene.h).
enum class DriverKind : uint8_t {
  kDrying = 0,   // physical time by hydraulic steps, a relaxation on each radius change
  kLoading = 1,  // prescribed boundary velocities in increments, a relaxation each, load–displacement
};

// Mechanics-only (loading) scenes: the water content the bond tables are read at and the stop.
struct LoadingParams {
  double water_content = 21.3 / 100.0;   // w of every pair without a water model [-]
  double max_displacement = 1.0 * 1e-3;  // the plate or grip travel that ends the run [m]
};

struct Model {
  std::string scene;               // registered scene name that built it
  int dimension = 3;               // 3: spheres, 2: discs in x–z
  Mould mould = Mould::kRectangular;  // the mould's shape (geometry.mould)
  Fidelity fidelity = Fidelity::kDefault;  // the knob bundle already applied to the parameters below
  bool run_hydraulics = true;      // stages this scene needs
  bool run_mechanics = true;
  DriverKind driver = DriverKind::kDrying;  // set from the scene's registry row

  int32_t n_particles = 0;
  int32_t n_soil = 0;

  // per particle (n_particles)
  std::vector<double> radius0;     // initial radius [m]
  std::vector<Vec3> position0;     // initial centre [m]
  std::vector<Vec3> prescribed_velocity;  // boundary particles' imposed velocity [m/s] (zero: fixed;
                                          // empty: all fixed, and IntegrateMotion skips them)
  // per soil particle (n_soil)
  std::vector<double> solid_volume;    // Vs_i [m³]
  std::vector<double> volume0;         // V0_i, equivalent continuum volume, Σ = sample volume [m³]

  // initial bonds (n_bonds0): pairs (i < j); a soil–boundary bond has its soil particle first
  std::vector<int32_t> bond_i, bond_j;
  std::vector<BondType> bond_type;
  std::vector<float> bond_strength_factor;  // each bond's factor on σt0, σs0 (bond.strength_cov; empty: all 1)

  SoilParams soil;
  HydraulicParams hydraulics;
  EvaporationParams evaporation;
  BondParams bond;
  FrictionParams friction;
  MotionParams motion;
  CouplingParams coupling;
  LoadingParams loading;
  double particle_density = 1316.0;  // ρ used for mechanical inertia when no water model runs [kg/m³]
  int threads = 0;                 // OpenMP threads of the mechanical loops (0: the runtime default)
  Vec3 box_lo{0, 0, 0}, box_hi{0, 0, 0};  // bounding box of the mould interior [m]

  const ContactLaw* bond_law = nullptr;      // from the contact-law registry (not owned)
  const ContactLaw* friction_law = nullptr;
  const HydraulicLaw* hydraulic_law = nullptr;  // from the hydraulic-law registry (not owned)

  CaseSpec source;                 // the case this model was built from: the run writer records it; no stage reads it

  bool IsSoil(int32_t i) const { return i < n_soil; }
  int32_t n_bonds0() const { return static_cast<int32_t>(bond_i.size()); }
};

}  // namespace mudcrack

#endif  // MUDCRACK_MODEL_H_
