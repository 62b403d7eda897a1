// CaseSpec: everything a researcher sets for one run, in the lab's units (mm, hours, percent water
// content, kPa), mirroring the `mudcrack.v1.Case` protobuf message field by field; the field table
// (mudcrack/case_fields.h) lists every field once with its path, unit and allowed values. A scene
// converts the case once into the SI Model (ModelParamsFromCase, engine/src/scenes/scene_params.cpp):
// no stage reads CaseSpec; only the run writer reads Model::source, to record the case it ran.
//
// Field names here are the proto's snake_case names; validation errors name fields by the proto JSON
// path (e.g. "hydraulics.alpha"), so a message points at the line a user must change.
#ifndef MUDCRACK_CASE_H_
#define MUDCRACK_CASE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "mudcrack/case_options.h"

namespace mudcrack {

// A piecewise-linear table as it appears in a case file: parallel arrays, x strictly increasing.
struct CaseTable {
  std::vector<double> x;
  std::vector<double> y;
  bool operator==(const CaseTable&) const = default;
};

struct GeometrySpec {
  std::string mould = "rectangular";  // "rectangular" | "circular"
  double length_mm = 251.0;           // rectangular: inner length along x [mm]
  double width_mm = 25.0;             // rectangular: inner width along y [mm]
  double diameter_mm = 140.0;         // circular: inner diameter [mm]
  double height_mm = 12.4;            // soil layer thickness [mm]
  double r_min_mm = 0.45;             // smallest particle radius at resolution 1 [mm]
  double r_max_mm = 0.70;             // largest particle radius at resolution 1 [mm]
  int dimension = 3;                  // 3: spheres; 2: discs in the x–z plane (a vertical slice)
  double boundary_layers = 1.0;       // thickness of the mould's particle layer, in r_max
};

struct SoilSpec {
  double w0_pct = 159.6;               // initial gravimetric water content [%]
  double specific_gravity = 2.66;      // Gs [-]
  double water_density = 1000.0;       // ρw [kg/m³]
  double shrinkage_coefficient = 0.0056;  // α_sh: volumetric strain per percent of w lost [1/%]
  double shrinkage_limit_pct = 13.0;   // w_SL: no shrinkage below it [%]
};

struct HydraulicsSpec {
  std::string law = "van-genuchten";   // registered hydraulic law: "van-genuchten" | "constant"
  double theta_s = 0.81;               // saturated volumetric water content [-]
  double theta_r = 0.06;               // residual volumetric water content [-]
  double alpha = 8.0772e-3;            // van Genuchten α, in alpha_unit
  std::string alpha_unit = "1/m";      // "1/m" (of water head) | "1/kPa" | "1/cm"
  double n = 1.2176;                   // van Genuchten n [-] (> 1)
  double ks_m_per_h = 7.92e-7;         // saturated conductivity Ks [m/h]
  double constant_diffusivity_mm2_per_h = 0.0;  // law "constant": D [mm²/h]
  double saturation_guard = 1e-3;      // ε_sat: D is evaluated at min(Se, 1 − ε_sat) [-]
  double fourier_number = 0.5;         // Fn of Eq. 40, the explicit step (unused by "implicit") [-]
  double max_step_s = 60.0;            // upper bound on the hydraulic step [s]
  std::string scheme = "explicit";     // time integration: "explicit" (Eq. 40 step) | "implicit" (backward
                                       // Euler, steps of max_step_s; step/hydraulics.h)
};

struct EvaporationSpec {
  CaseTable rate_mm_per_h;             // x: time [h], y: E(t) per unit initial top area [mm/h]
  double crack_flux_factor = 0.1;      // E_cs / E_ss [-]
  double crack_open_gap = 0.05;        // opening that exposes a crack face, in mean radii [-]
  bool enabled = true;
};

struct BondSpec {
  std::string law = "cohesive-frictional";  // registered bond law
  CaseTable young_modulus_kpa;         // E*(w): x: w [%], y: [kPa]
  CaseTable tensile_strength_kpa;      // σt0(w) = σs0(w): x: w [%], y: [kPa]
  CaseTable softening_um;              // u0n(w) = u0s(w): x: w [%], y: [µm]
  double stiffness_ratio = 2.0;        // k* = kn/ks [-]
  double tan_friction = 0.5;           // tanφ [-]
  double tan_dilatancy = 0.1;          // tanψ [-]
  double break_damage = 0.99;          // D_break [-]
  double mould_stiffness_factor = 0.25;  // soil–mould E* factor [-]
  double mould_strength_factor = 0.5;    // soil–mould σt0, σs0 factor [-]
  double mould_softening_factor = 0.5;   // soil–mould u0 factor [-]
  double bond_gap_tolerance = 0.05;    // pairs closer than this gap (in mean radii) are bonded [-]
  double yield_tolerance = 1e-9;       // return-mapping tolerance on F, relative to c² [-]
  double strength_cov = 0.0;           // bond-strength disorder: CoV of each bond's σt0, σs0 factor (Weibull,
                                       // mean 1, seeded by `seed`; 0: every bond has the table's strength) [-]
};

struct ContactSpec {
  std::string law = "linear-coulomb";  // registered law for unbonded and broken pairs
  double normal_stiffness_factor = 1.0;  // kn = factor · E*(w)·A_c/(r_i + r_j) of the pair [-]
  double stiffness_ratio = 2.0;        // kn/ks [-]
  double friction = 0.5;               // Coulomb μ [-]
  double mould_friction = 0.5;         // μ against mould particles (0: greased) [-]
};

struct MotionSpec {
  double local_damping = 0.7;          // Cundall α [-]
  double gravity_m_per_s2 = 9.81;      // along −z [m/s²]
  double safety_factor = 0.3;          // Δt = safety · min √(m/k) (Eq. 41) [-]
  std::string relaxation = "local-damping";  // "local-damping" | "density-scaling" | "fire" | "fire-scaled"
  double fire_max_step = 1.0;          // FIRE's largest step, in critical steps √(m/k) of Eq. 41 [-]
  double relax_tolerance = 1e-3;       // unbalanced-force ratio against the fixed force scale [-]
  int64_t relax_max_steps = 20000;     // step cap per relaxation [-]
  int64_t fire_restart_steps = 0;      // FIRE: stop and restart when the unbalanced ratio has made no new
                                       // minimum for this many steps after the ramp (0: only on P ≤ 0) [-]
  double density = 1316.0;             // bulk density of the slurry for inertia when not derived [kg/m³]
};

struct CouplingSpec {
  double radius_threshold = 1e-4;      // mechanical update when max Δr/r since the last one exceeds this [-]
  int64_t radius_ramp_steps = 0;       // a mechanical update moves the radii to their new values over this many
                                       // DEM steps instead of at once (0: at once) [-]
  bool hydraulics = true;              // run the hydraulic stages
  bool mechanics = true;               // run the mechanical stages
};

struct LoadingSpec {                   // mechanics-only scenes (bending, tension)
  double rate_mm_per_s = 0.01;         // prescribed plate/grip speed [mm/s] (quasi-static pseudo-rate)
  double max_displacement_mm = 1.0;    // stop when the plate/grip has moved this far [mm]
  double water_content_pct = 21.3;     // w at which the bond tables are evaluated [%]
  double notch_mm = 10.0;              // three-point bending: notch depth [mm]
  double span_mm = 100.0;              // three-point bending: support spacing [mm]
};

struct OutputSpec {
  double sample_every_h = 0.25;        // time-series spacing [h]
  std::vector<double> snapshot_w_pct;  // HDF5 snapshots at these mean w [%]
  std::vector<double> crack_map_w_pct; // top-view PNGs at these mean w [%]
  bool hdf5 = true;
  bool png = true;
  double checkpoint_every_s = 60.0;    // wall-clock spacing of checkpoints when a sink asks for them [s]
};

struct StopSpec {
  double end_time_h = 60.0;            // stop at this physical time [h]
  double end_w_pct = 0.0;              // or when the mean w falls to this [%] (0: off)
  double max_wall_s = 0.0;             // or after this much wall time [s] (0: off)
};

struct CaseSpec {
  std::string preset;                  // the preset this case started from ("" for none)
  std::string scene = "drying";        // registered scene: drying | column | three-point-bending | bonded-bar-tension
  std::string fidelity = "default";    // quick | default | reference (speed-knob bundle)
  double resolution = 1.0;             // particle fineness: radii = geometry r_min/r_max ÷ resolution (2: half-size particles, ~8× as many) [-]
  uint64_t seed = 1;                   // packing seed
  int threads = 0;                     // engine threads (0: all cores)
  GeometrySpec geometry;
  SoilSpec soil;
  HydraulicsSpec hydraulics;
  EvaporationSpec evaporation;
  BondSpec bond;
  ContactSpec contact;
  MotionSpec motion;
  CouplingSpec coupling;
  LoadingSpec loading;
  OutputSpec output;
  StopSpec stop;
};

// What a case's fidelity does to its speed knobs (docs/speed-vs-error.md): multipliers on
// coupling.radius_threshold, coupling.radius_ramp_steps, motion.relax_tolerance, motion.relax_max_steps
// and hydraulics.max_step_s, whether it takes the explicit hydraulic step, and the FIRE restart it
// turns on where the case has none. "quick" updates at 1.5× the radius change, moves the radii 4× faster,
// to a 3× looser tolerance under half the step cap, with 2× the hydraulic step and a restart after 20
// steps without progress; "reference" updates 4× more often at the same ramp rate, to a 10× tighter
// tolerance, with the step cap lifted 20× and the explicit step; "default" (and any other name) changes
// nothing.
struct FidelityKnobs {
  double radius_threshold = 1.0;
  double radius_ramp_steps = 1.0;
  double relax_tolerance = 1.0;
  double relax_max_steps = 1.0;
  double hydraulic_max_step = 1.0;
  bool explicit_hydraulics = false;
  int64_t fire_restart_steps = 0;  // used when the case's motion.fire_restart_steps is 0
};
// The step cap as the fidelity makes it (≥ 1).
int64_t ScaledRelaxMaxSteps(int64_t case_cap, const FidelityKnobs& k);
FidelityKnobs FidelityKnobsOf(Fidelity fidelity);
FidelityKnobs FidelityKnobsOf(const std::string& fidelity);  // by name; an unknown name changes nothing

// One problem found in a case: the proto JSON field path, what is wrong and what is allowed.
struct FieldViolation {
  std::string field;        // e.g. "hydraulics.n"
  std::string description;  // e.g. "must be > 1 (got 0.9)"
};

// Every problem in the case, not just the first. Empty means valid.
std::vector<FieldViolation> ValidateCase(const CaseSpec& c);

}  // namespace mudcrack

#endif  // MUDCRACK_CASE_H_
