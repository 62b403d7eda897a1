// ValidateCase: every problem in a CaseSpec, each named by its proto JSON path with the allowed range
// and the value found. The ranges are deliberately generous (what is physically meaningful for a clay
// layer and numerically safe for the engine), not a calibration: a value inside them may still be a poor
// choice, a value outside them is refused. All comparisons are written so that NaN fails them.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/contact_law.h"
#include "mudcrack/hydraulic_law.h"
#include "mudcrack/relaxation_method.h"
#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

// The names a case may use for options, in one place. Laws and scenes are looked up in their registries.
const std::vector<std::string> kMoulds = {"rectangular", "circular"};
const std::vector<std::string> kAlphaUnits = {"1/m", "1/kPa", "1/cm"};
const std::vector<std::string> kRelaxations = [] {
  std::vector<std::string> names;
  for (const RelaxationMethod& r : RelaxationMethods()) names.push_back(r.name);
  return names;
}();
const std::vector<std::string> kHydraulicSchemes = {"explicit", "implicit"};
const std::vector<std::string> kFidelities = {"quick", "default", "reference"};

constexpr double kMinResolution = 0.05;  // particle fineness: radii = geometry radii ÷ resolution [-]
constexpr double kMaxResolution = 100.0;
constexpr double kMaxParticles = 2e7;    // estimated soil particles a case may ask for [-]
constexpr double kMaxRadiusRatio = 5.0;  // r_max / r_min [-]
constexpr double kMaxShrinkage = 0.95;   // largest volumetric shrinkage strain α_sh·(w0 − w_SL) [-]
constexpr size_t kMaxTablePoints = 10000;
constexpr size_t kMaxListEntries = 1000;

std::string Number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string Quoted(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "\"" : ", \"") + n + "\"";
  return s;
}

// An interval of allowed values, each end open or closed.
struct Interval {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool Contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string ToString() const {
    return std::string(lo_open ? "(" : "[") + Number(lo) + ", " + Number(hi) + (hi_open ? ")" : "]");
  }
};
Interval Closed(double lo, double hi) { return {lo, hi, false, false}; }
Interval Positive(double hi) { return {0.0, hi, true, false}; }  // (0, hi]

class Checker {
 public:
  void Add(const std::string& field, const std::string& description) { problems_.push_back({field, description}); }

  // v within `range` (unit appended to the message when given). True when it is.
  bool Range(const std::string& field, double v, const Interval& range, const std::string& unit = "") {
    if (range.Contains(v)) return true;
    Add(field, "must be in " + range.ToString() + (unit.empty() ? "" : " " + unit) + " (got " + Number(v) + ")");
    return false;
  }

  bool Integer(const std::string& field, long long v, long long lo, long long hi) {
    if (v >= lo && v <= hi) return true;
    Add(field, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                   std::to_string(v) + ")");
    return false;
  }

  bool OneOf(const std::string& field, const std::string& v, const std::vector<std::string>& allowed,
             const char* what = "one of") {
    for (const std::string& a : allowed)
      if (v == a) return true;
    Add(field, std::string("must be ") + what + " " + Quoted(allowed) + " (got \"" + v + "\")");
    return false;
  }

  // A piecewise-linear table: same lengths, finite x strictly increasing within x_range, y within
  // y_range. `required`: it must have at least one point.
  void Table(const std::string& field, const CaseTable& t, bool required, const Interval& x_range,
             const std::string& x_unit, const Interval& y_range, const std::string& y_unit) {
    if (t.x.empty() && t.y.empty()) {
      if (required) Add(field, "must not be empty: give x and y with at least one point");
      return;
    }
    if (t.x.size() != t.y.size())
      Add(field + ".y", "must have as many entries as " + field + ".x (" + std::to_string(t.x.size()) + "), got " +
                            std::to_string(t.y.size()));
    if (t.x.size() > kMaxTablePoints)
      Add(field + ".x", "must have at most " + std::to_string(kMaxTablePoints) + " points (got " +
                            std::to_string(t.x.size()) + ")");
    for (size_t k = 0; k < t.x.size() && k < kMaxTablePoints; ++k) {
      const std::string at = Index(field + ".x", k);
      if (!Range(at, t.x[k], x_range, x_unit)) continue;
      if (k > 0 && !(t.x[k] > t.x[k - 1]))
        Add(at, "must be greater than x[" + std::to_string(k - 1) + "] = " + Number(t.x[k - 1]) +
                    " (x must be strictly increasing; got " + Number(t.x[k]) + ")");
    }
    for (size_t k = 0; k < t.y.size() && k < kMaxTablePoints; ++k) Range(Index(field + ".y", k), t.y[k], y_range, y_unit);
  }

  void List(const std::string& field, const std::vector<double>& values, const Interval& range,
            const std::string& unit) {
    if (values.size() > kMaxListEntries)
      Add(field, "must have at most " + std::to_string(kMaxListEntries) + " entries (got " +
                     std::to_string(values.size()) + ")");
    for (size_t k = 0; k < values.size() && k < kMaxListEntries; ++k) Range(Index(field, k), values[k], range, unit);
  }

  static std::string Index(const std::string& field, size_t k) {
    std::string s = field;
    s.append("[").append(std::to_string(k)).append("]");
    return s;
  }

  std::vector<FieldViolation> Take() { return std::move(problems_); }

 private:
  std::vector<FieldViolation> problems_;
};

bool Finite(double v) { return std::isfinite(v); }

// A registered contact law of the wanted kind (bonded: a bond law; else a law for unbonded pairs).
void CheckContactLaw(const std::string& field, const std::string& name, bool bonded, Checker& k) {
  const ContactLaw* law = FindContactLaw(name);
  if (law != nullptr && law->bonded() == bonded) return;
  std::vector<std::string> names;
  for (const ContactLawInfo& l : ContactLaws())
    if (l.instance()->bonded() == bonded) names.emplace_back(l.name);
  k.OneOf(field, name, names, bonded ? "a registered bond law:" : "a registered law for unbonded pairs:");
}

void CheckTop(const CaseSpec& c, Checker& k) {
  if (!c.preset.empty()) {
    std::vector<std::string> names;
    bool found = false;
    for (const PresetInfo& p : Presets()) {
      names.emplace_back(p.name);
      found = found || c.preset == p.name;
    }
    if (!found) k.OneOf("preset", c.preset, names, "empty or one of the presets");
  }
  if (FindScene(c.scene) == nullptr) {
    std::vector<std::string> names;
    for (const SceneInfo& s : Scenes()) names.emplace_back(s.name);
    k.OneOf("scene", c.scene, names, "a registered scene:");
  }
  k.OneOf("fidelity", c.fidelity, kFidelities);
  k.Range("resolution", c.resolution, Closed(kMinResolution, kMaxResolution));
  k.Integer("threads", c.threads, 0, 4096);
}

void CheckGeometry(const CaseSpec& c, Checker& k) {
  const GeometrySpec& g = c.geometry;
  const Interval size = Positive(10000.0);
  const bool rectangular = g.mould == "rectangular";
  const bool circular = g.mould == "circular";
  k.OneOf("geometry.mould", g.mould, kMoulds);
  // the mould's unused sizes need only be harmless
  const bool length_ok = rectangular ? k.Range("geometry.length_mm", g.length_mm, size, "mm")
                                     : k.Range("geometry.length_mm", g.length_mm, Closed(0.0, 10000.0), "mm");
  const bool width_ok = rectangular ? k.Range("geometry.width_mm", g.width_mm, size, "mm")
                                    : k.Range("geometry.width_mm", g.width_mm, Closed(0.0, 10000.0), "mm");
  const bool diameter_ok = circular ? k.Range("geometry.diameter_mm", g.diameter_mm, size, "mm")
                                    : k.Range("geometry.diameter_mm", g.diameter_mm, Closed(0.0, 10000.0), "mm");
  const bool height_ok = k.Range("geometry.height_mm", g.height_mm, size, "mm");
  const bool rmin_ok = k.Range("geometry.r_min_mm", g.r_min_mm, Positive(100.0), "mm");
  const bool rmax_ok = k.Range("geometry.r_max_mm", g.r_max_mm, Positive(100.0), "mm");
  if (rmin_ok && rmax_ok) {
    if (!(g.r_max_mm >= g.r_min_mm))
      k.Add("geometry.r_max_mm", "must be at least geometry.r_min_mm = " + Number(g.r_min_mm) + " mm (got " +
                                     Number(g.r_max_mm) + ")");
    else if (!(g.r_max_mm <= kMaxRadiusRatio * g.r_min_mm))
      k.Add("geometry.r_max_mm", "must be at most " + Number(kMaxRadiusRatio) + " × geometry.r_min_mm = " +
                                     Number(kMaxRadiusRatio * g.r_min_mm) + " mm (got " + Number(g.r_max_mm) + ")");
  }
  const bool dimension_ok = g.dimension == 2 || g.dimension == 3;
  if (!dimension_ok) k.Add("geometry.dimension", "must be 2 (discs) or 3 (spheres) (got " + std::to_string(g.dimension) + ")");
  k.Range("geometry.boundary_layers", g.boundary_layers, Closed(0.5, 10.0), "× r_max");

  // the sample must hold a particle across every size, and not ask for more particles than fit in memory
  const bool resolution_ok = c.resolution >= kMinResolution && c.resolution <= kMaxResolution;
  if (!(rmin_ok && rmax_ok && resolution_ok && dimension_ok && (rectangular || circular))) return;
  const double scale = 1.0 / c.resolution;  // radii = geometry radii ÷ resolution (case.h)
  const double d_max = 2.0 * g.r_max_mm * scale;  // largest particle diameter [mm]
  const std::string needs = "must hold at least one particle: at least 2 × r_max_mm ÷ resolution = " + Number(d_max) +
                            " mm";
  if (height_ok && g.height_mm < d_max) k.Add("geometry.height_mm", needs + " (got " + Number(g.height_mm) + ")");
  if (rectangular && length_ok && g.length_mm < d_max)
    k.Add("geometry.length_mm", needs + " (got " + Number(g.length_mm) + ")");
  if (rectangular && g.dimension == 3 && width_ok && g.width_mm < d_max)
    k.Add("geometry.width_mm", needs + " (got " + Number(g.width_mm) + ")");
  if (circular && diameter_ok && g.diameter_mm < d_max)
    k.Add("geometry.diameter_mm", needs + " (got " + Number(g.diameter_mm) + ")");
  if (!(height_ok && (rectangular ? length_ok && width_ok : diameter_ok))) return;
  const double r_mean = 0.5 * (g.r_min_mm + g.r_max_mm) * scale;  // [mm]
  const double span = rectangular ? g.length_mm : g.diameter_mm;            // [mm]
  double estimate = 0.0;
  if (g.dimension == 3) {
    const double area = rectangular ? g.length_mm * g.width_mm : std::numbers::pi * 0.25 * g.diameter_mm * g.diameter_mm;
    estimate = 0.6 * area * g.height_mm / (4.0 / 3.0 * std::numbers::pi * r_mean * r_mean * r_mean);
  } else {
    estimate = 0.8 * span * g.height_mm / (std::numbers::pi * r_mean * r_mean);
  }
  if (!(estimate <= kMaxParticles))
    k.Add("resolution", "gives about " + Number(std::round(estimate)) + " soil particles for this geometry; at most " +
                            Number(kMaxParticles) + " are allowed (lower resolution or shrink the sample) (got " +
                            Number(c.resolution) + ")");
}

void CheckSoil(const CaseSpec& c, Checker& k) {
  const SoilSpec& s = c.soil;
  const bool w0_ok = k.Range("soil.w0_pct", s.w0_pct, Positive(1000.0), "%");
  k.Range("soil.specific_gravity", s.specific_gravity, Closed(1.0, 10.0));
  k.Range("soil.water_density", s.water_density, Closed(500.0, 2000.0), "kg/m³");
  const bool alpha_ok = k.Range("soil.shrinkage_coefficient", s.shrinkage_coefficient, Closed(0.0, 0.1), "1/%");
  bool limit_ok = k.Range("soil.shrinkage_limit_pct", s.shrinkage_limit_pct, Closed(0.0, 1000.0), "%");
  if (w0_ok && limit_ok && !(s.shrinkage_limit_pct <= s.w0_pct)) {
    k.Add("soil.shrinkage_limit_pct", "must not exceed soil.w0_pct = " + Number(s.w0_pct) + " % (got " +
                                          Number(s.shrinkage_limit_pct) + ")");
    limit_ok = false;
  }
  if (w0_ok && limit_ok && alpha_ok) {
    const double strain = s.shrinkage_coefficient * (s.w0_pct - s.shrinkage_limit_pct);
    if (!(strain < kMaxShrinkage))
      k.Add("soil.shrinkage_coefficient",
            "gives a largest volumetric shrinkage α_sh·(w0_pct − shrinkage_limit_pct) = " + Number(strain) +
                "; it must stay below " + Number(kMaxShrinkage) + " (at most " +
                Number(kMaxShrinkage / (s.w0_pct - s.shrinkage_limit_pct)) + " 1/% here) (got " +
                Number(s.shrinkage_coefficient) + ")");
  }
}

void CheckHydraulics(const CaseSpec& c, Checker& k) {
  const HydraulicsSpec& h = c.hydraulics;
  if (FindHydraulicLaw(h.law) == nullptr) {
    std::vector<std::string> names;
    for (const HydraulicLawInfo& l : HydraulicLaws()) names.emplace_back(l.name);
    k.OneOf("hydraulics.law", h.law, names, "a registered hydraulic law:");
  }
  const bool ts_ok = k.Range("hydraulics.theta_s", h.theta_s, Positive(1.0));
  const bool tr_ok = k.Range("hydraulics.theta_r", h.theta_r, Closed(0.0, 1.0));
  if (ts_ok && tr_ok && !(h.theta_r < h.theta_s))
    k.Add("hydraulics.theta_r", "must be below hydraulics.theta_s = " + Number(h.theta_s) + " (got " +
                                    Number(h.theta_r) + ")");
  k.Range("hydraulics.alpha", h.alpha, Positive(1e4), "(in alpha_unit)");
  k.OneOf("hydraulics.alpha_unit", h.alpha_unit, kAlphaUnits);
  k.Range("hydraulics.n", h.n, Interval{1.0, 20.0, true, false});
  k.Range("hydraulics.ks_m_per_h", h.ks_m_per_h, Positive(10.0), "m/h");
  if (h.law == "constant")
    k.Range("hydraulics.constant_diffusivity_mm2_per_h", h.constant_diffusivity_mm2_per_h, Positive(1e8),
            "mm²/h (law \"constant\" needs D > 0)");
  else
    k.Range("hydraulics.constant_diffusivity_mm2_per_h", h.constant_diffusivity_mm2_per_h, Closed(0.0, 1e8), "mm²/h");
  k.Range("hydraulics.saturation_guard", h.saturation_guard, Positive(0.5));
  k.Range("hydraulics.fourier_number", h.fourier_number, Positive(1.0));
  k.Range("hydraulics.max_step_s", h.max_step_s, Positive(86400.0), "s");
  k.OneOf("hydraulics.scheme", h.scheme, kHydraulicSchemes);
}

void CheckEvaporation(const CaseSpec& c, Checker& k) {
  const EvaporationSpec& e = c.evaporation;
  const bool required = e.enabled && c.coupling.hydraulics;
  k.Table("evaporation.rate_mm_per_h", e.rate_mm_per_h, required, Closed(0.0, 1e6), "h", Closed(0.0, 100.0), "mm/h");
  k.Range("evaporation.crack_flux_factor", e.crack_flux_factor, Closed(0.0, 1.0));
  k.Range("evaporation.crack_open_gap", e.crack_open_gap, Closed(0.0, 10.0), "mean radii");
}

void CheckBond(const CaseSpec& c, Checker& k) {
  const BondSpec& b = c.bond;
  const bool required = c.coupling.mechanics;
  const Interval w = Closed(0.0, 1000.0);
  CheckContactLaw("bond.law", b.law, true, k);
  k.Table("bond.young_modulus_kpa", b.young_modulus_kpa, required, w, "%", Positive(1e9), "kPa");
  k.Table("bond.tensile_strength_kpa", b.tensile_strength_kpa, required, w, "%", Positive(1e7), "kPa");
  k.Table("bond.softening_um", b.softening_um, required, w, "%", Positive(1e5), "µm");
  k.Range("bond.stiffness_ratio", b.stiffness_ratio, Positive(100.0));
  // the yield surface needs tanφ ≤ σs0/σt0 = 1 and the potential tanψ ≤ 1 (physics.md §4)
  k.Range("bond.tan_friction", b.tan_friction, Closed(0.0, 1.0), "(the yield surface needs tanφ ≤ σs0/σt0 = 1)");
  k.Range("bond.tan_dilatancy", b.tan_dilatancy, Closed(0.0, 1.0));
  k.Range("bond.break_damage", b.break_damage, Interval{0.0, 1.0, true, true});
  k.Range("bond.mould_stiffness_factor", b.mould_stiffness_factor, Positive(100.0));
  k.Range("bond.mould_strength_factor", b.mould_strength_factor, Closed(0.0, 100.0));
  k.Range("bond.mould_softening_factor", b.mould_softening_factor, Positive(100.0));
  k.Range("bond.bond_gap_tolerance", b.bond_gap_tolerance, Closed(0.0, 1.0), "mean radii");
  k.Range("bond.yield_tolerance", b.yield_tolerance, Positive(1e-2));
}

void CheckContact(const CaseSpec& c, Checker& k) {
  const ContactSpec& t = c.contact;
  CheckContactLaw("contact.law", t.law, false, k);
  k.Range("contact.normal_stiffness_factor", t.normal_stiffness_factor, Positive(100.0));
  k.Range("contact.stiffness_ratio", t.stiffness_ratio, Positive(100.0));
  k.Range("contact.friction", t.friction, Closed(0.0, 10.0));
  k.Range("contact.mould_friction", t.mould_friction, Closed(0.0, 10.0));
}

void CheckMotion(const CaseSpec& c, Checker& k) {
  const MotionSpec& m = c.motion;
  k.Range("motion.local_damping", m.local_damping, Interval{0.0, 1.0, false, true});
  k.Range("motion.gravity_m_per_s2", m.gravity_m_per_s2, Closed(0.0, 1000.0), "m/s²");
  k.Range("motion.safety_factor", m.safety_factor, Positive(1.0));
  k.OneOf("motion.relaxation", m.relaxation, kRelaxations);
  k.Range("motion.relax_tolerance", m.relax_tolerance, Interval{0.0, 1.0, true, true});
  k.Integer("motion.relax_max_steps", m.relax_max_steps, 1, 10'000'000'000LL);
  k.Range("motion.density", m.density, Closed(1.0, 1e5), "kg/m³");
  // above √2 critical steps the explicit step may exceed the stability limit 2/ω_max that the
  // Gershgorin bound ω_max² ≤ 2 k/m guarantees
  k.Range("motion.fire_max_step", m.fire_max_step, Interval{0.0, 1.41, true, false}, "critical steps");
  k.Integer("motion.fire_restart_steps", m.fire_restart_steps, 0, 1'000'000);
}

void CheckCoupling(const CaseSpec& c, Checker& k) {
  k.Range("coupling.radius_threshold", c.coupling.radius_threshold, Positive(0.1));
  // a relaxation cannot end before its ramp does, so the ramp must fit under the step cap, both as the
  // fidelity makes them (quick shortens the ramp 4×, reference also lifts the cap 20×)
  const FidelityKnobs fk = FidelityKnobsOf(c.fidelity);
  const int64_t ramp = std::llround(static_cast<double>(c.coupling.radius_ramp_steps) * fk.radius_ramp_steps);
  const int64_t cap = ScaledRelaxMaxSteps(c.motion.relax_max_steps, fk);
  if (k.Integer("coupling.radius_ramp_steps", c.coupling.radius_ramp_steps, 0, 1'000'000) && ramp >= cap &&
      c.motion.relax_max_steps >= 1) {
    const bool scaled = fk.radius_ramp_steps != 1.0 || fk.relax_max_steps != 1.0;
    k.Add("coupling.radius_ramp_steps",
          "must be below motion.relax_max_steps (" + std::to_string(c.motion.relax_max_steps) + "), got " +
              std::to_string(c.coupling.radius_ramp_steps) +
              (scaled ? " (with fidelity " + c.fidelity + ": a ramp of " + std::to_string(ramp) + " steps under a cap of " +
                            std::to_string(cap) + ")"
                      : ""));
  }
  if (!c.coupling.hydraulics && !c.coupling.mechanics)
    k.Add("coupling.mechanics", "coupling.hydraulics and coupling.mechanics are both false: at least one must run");
}

void CheckLoading(const CaseSpec& c, Checker& k) {
  const LoadingSpec& l = c.loading;
  k.Range("loading.rate_mm_per_s", l.rate_mm_per_s, Positive(1000.0), "mm/s");
  k.Range("loading.max_displacement_mm", l.max_displacement_mm, Positive(10000.0), "mm");
  k.Range("loading.water_content_pct", l.water_content_pct, Closed(0.0, 1000.0), "%");
  const bool notch_ok = k.Range("loading.notch_mm", l.notch_mm, Closed(0.0, 10000.0), "mm");
  const bool span_ok = k.Range("loading.span_mm", l.span_mm, Positive(10000.0), "mm");
  if (c.scene != "three-point-bending") return;
  const GeometrySpec& g = c.geometry;
  if (notch_ok && Finite(g.height_mm) && !(l.notch_mm < g.height_mm))
    k.Add("loading.notch_mm", "must be less than the beam depth geometry.height_mm = " + Number(g.height_mm) +
                                  " mm (got " + Number(l.notch_mm) + ")");
  if (span_ok && Finite(g.length_mm) && !(l.span_mm <= g.length_mm))
    k.Add("loading.span_mm", "must not exceed the beam length geometry.length_mm = " + Number(g.length_mm) +
                                 " mm (got " + Number(l.span_mm) + ")");
}

void CheckOutput(const CaseSpec& c, Checker& k) {
  const OutputSpec& o = c.output;
  k.Range("output.sample_every_h", o.sample_every_h, Positive(1e4), "h");
  k.List("output.snapshot_w_pct", o.snapshot_w_pct, Closed(0.0, 1000.0), "%");
  k.List("output.crack_map_w_pct", o.crack_map_w_pct, Closed(0.0, 1000.0), "%");
  k.Range("output.checkpoint_every_s", o.checkpoint_every_s, Positive(1e7), "s");
}

void CheckStop(const CaseSpec& c, Checker& k) {
  const StopSpec& s = c.stop;
  const bool time_ok = k.Range("stop.end_time_h", s.end_time_h, Closed(0.0, 1e5), "h (0: off)");
  const bool w_ok = k.Range("stop.end_w_pct", s.end_w_pct, Closed(0.0, 1000.0), "% (0: off)");
  const bool wall_ok = k.Range("stop.max_wall_s", s.max_wall_s, Closed(0.0, 1e8), "s (0: off)");
  if (w_ok && s.end_w_pct > 0.0 && Finite(c.soil.w0_pct) && !(s.end_w_pct < c.soil.w0_pct))
    k.Add("stop.end_w_pct", "must be below soil.w0_pct = " + Number(c.soil.w0_pct) + " % or 0 (off) (got " +
                                Number(s.end_w_pct) + ")");
  // a drying run needs a physical end; a loading run also ends at loading.max_displacement_mm
  const bool loading_scene = !c.coupling.hydraulics;
  if (time_ok && w_ok && wall_ok && !loading_scene && s.end_time_h == 0.0 && s.end_w_pct == 0.0 &&
      s.max_wall_s == 0.0)
    k.Add("stop.end_time_h", "stop.end_time_h, stop.end_w_pct and stop.max_wall_s are all 0 (off): set at least one "
                             "so that the run ends");
}

}  // namespace

std::vector<FieldViolation> ValidateCase(const CaseSpec& c) {
  Checker k;
  CheckTop(c, k);
  CheckGeometry(c, k);
  CheckSoil(c, k);
  CheckHydraulics(c, k);
  CheckEvaporation(c, k);
  CheckBond(c, k);
  CheckContact(c, k);
  CheckMotion(c, k);
  CheckCoupling(c, k);
  CheckLoading(c, k);
  CheckOutput(c, k);
  CheckStop(c, k);
  return k.Take();
}

}  // namespace mudcrack
