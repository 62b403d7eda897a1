// ValidateCase: every problem in a CaseSpec, each named by its proto JSON path with the allowed range
// and the value found. Each field is checked against its row of the field table (case_fields.cpp: its
// range, names or table shape); the rules here relate fields to each other (r_max against r_min, the
// particle count a resolution implies, a ramp under the step cap, ...). All comparisons are written so
// that NaN fails them.
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/case_fields.h"
#include "util/text.h"

namespace mudcrack {
namespace {

constexpr double kMaxParticles = 2e7;    // estimated soil particles a case may ask for [-]
constexpr double kMaxRadiusRatio = 5.0;  // r_max / r_min [-]
constexpr double kMaxShrinkage = 0.95;   // largest volumetric shrinkage strain α_sh·(w0 − w_SL) [-]
constexpr size_t kMaxTablePoints = 10000;
constexpr size_t kMaxListEntries = 1000;

class Checker {
 public:
  void Add(const std::string& field, const std::string& description) { problems_.push_back({field, description}); }

  // v within `range` (unit appended to the message when given). True when it is.
  bool Range(const std::string& field, double v, const Interval& range, const std::string& unit = "") {
    if (range.Contains(v)) return true;
    Add(field, "must be in " + range.ToString() + (unit.empty() ? "" : " " + unit) + " (got " + FormatNumber(v) + ")");
    return false;
  }

  bool Integer(const std::string& field, long long v, const Interval& range) {
    const long long lo = std::llround(range.lo), hi = std::llround(range.hi);
    if (v >= lo && v <= hi) return true;
    Add(field, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                   std::to_string(v) + ")");
    return false;
  }

  bool OneOf(const std::string& field, const std::string& v, const std::vector<std::string>& allowed,
             std::string_view what = "one of") {
    for (const std::string& a : allowed)
      if (v == a) return true;
    Add(field, "must be " + std::string(what) + " " + QuotedList(allowed) + " (got \"" + v + "\")");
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
      Add(field + ".x",
          "must have at most " + std::to_string(kMaxTablePoints) + " points (got " + std::to_string(t.x.size()) + ")");
    for (size_t k = 0; k < t.x.size() && k < kMaxTablePoints; ++k) {
      const std::string at = Index(field + ".x", k);
      if (!Range(at, t.x[k], x_range, x_unit)) continue;
      if (k > 0 && !(t.x[k] > t.x[k - 1]))
        Add(at, "must be greater than x[" + std::to_string(k - 1) + "] = " + FormatNumber(t.x[k - 1]) +
                    " (x must be strictly increasing; got " + FormatNumber(t.x[k]) + ")");
    }
    for (size_t k = 0; k < t.y.size() && k < kMaxTablePoints; ++k)
      Range(Index(field + ".y", k), t.y[k], y_range, y_unit);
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

// The range a row allows in this case.
Interval RangeOf(const CaseSpec& c, const CaseField& f) { return f.range_for ? f.range_for(c) : f.range; }

// One field against its row: a number in its range, an integer in its range, a name from its list, a
// table's shape and values, a list's entries.
void CheckField(const CaseSpec& c, const CaseField& f, Checker& k) {
  if (!f.checked) return;
  const std::string path(f.path);
  const Interval range = RangeOf(c, f);
  const std::string unit = UnitAndHint(f);
  std::visit(
      [&](const auto* v) {
        using T = std::remove_cvref_t<decltype(*v)>;
        if constexpr (std::is_same_v<T, double>) {
          k.Range(path, *v, range, unit);
        } else if constexpr (std::is_same_v<T, int32_t> || std::is_same_v<T, int64_t>) {
          k.Integer(path, *v, range);
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (f.names != nullptr && !(f.empty_allowed && v->empty())) k.OneOf(path, *v, f.names(), f.names_intro);
        } else if constexpr (std::is_same_v<T, CaseTable>) {
          k.Table(path, *v, f.required != nullptr && f.required(c), f.x_range, std::string(f.x_unit), range, unit);
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          k.List(path, *v, range, unit);
        }
      },
      FieldOf(c, f));
}

// True when the field holds a value its row allows (for rules that build on a field being valid).
bool Allowed(const CaseSpec& c, std::string_view path) {
  const CaseField* f = FindCaseField(path);
  Checker k;
  CheckField(c, *f, k);
  return k.Take().empty();
}

// r_max against r_min, and the sample must hold a particle across every size without asking for more
// particles than fit in memory.
void CheckGeometry(const CaseSpec& c, Checker& k) {
  const GeometrySpec& g = c.geometry;
  const bool rmin_ok = Allowed(c, "geometry.r_min_mm"), rmax_ok = Allowed(c, "geometry.r_max_mm");
  if (rmin_ok && rmax_ok) {
    if (!(g.r_max_mm >= g.r_min_mm))
      k.Add("geometry.r_max_mm", "must be at least geometry.r_min_mm = " + FormatNumber(g.r_min_mm) + " mm (got " +
                                     FormatNumber(g.r_max_mm) + ")");
    else if (!(g.r_max_mm <= kMaxRadiusRatio * g.r_min_mm))
      k.Add("geometry.r_max_mm", "must be at most " + FormatNumber(kMaxRadiusRatio) +
                                     " × geometry.r_min_mm = " + FormatNumber(kMaxRadiusRatio * g.r_min_mm) +
                                     " mm (got " + FormatNumber(g.r_max_mm) + ")");
  }
  Mould mould{};
  const bool mould_ok = ParseOption(kMouldNames, g.mould, &mould);
  const bool rectangular = mould_ok && mould == Mould::kRectangular;
  const bool circular = mould_ok && mould == Mould::kCircular;
  if (!(rmin_ok && rmax_ok && Allowed(c, "resolution") && Allowed(c, "geometry.dimension") && mould_ok)) return;
  const double scale = 1.0 / c.resolution;        // radii = geometry radii ÷ resolution (case.h)
  const double d_max = 2.0 * g.r_max_mm * scale;  // largest particle diameter [mm]
  const std::string needs =
      "must hold at least one particle: at least 2 × r_max_mm ÷ resolution = " + FormatNumber(d_max) + " mm";
  const bool height_ok = Allowed(c, "geometry.height_mm");
  const bool length_ok = Allowed(c, "geometry.length_mm"), width_ok = Allowed(c, "geometry.width_mm");
  const bool diameter_ok = Allowed(c, "geometry.diameter_mm");
  if (height_ok && g.height_mm < d_max) k.Add("geometry.height_mm", needs + " (got " + FormatNumber(g.height_mm) + ")");
  if (rectangular && length_ok && g.length_mm < d_max)
    k.Add("geometry.length_mm", needs + " (got " + FormatNumber(g.length_mm) + ")");
  if (rectangular && g.dimension == 3 && width_ok && g.width_mm < d_max)
    k.Add("geometry.width_mm", needs + " (got " + FormatNumber(g.width_mm) + ")");
  if (circular && diameter_ok && g.diameter_mm < d_max)
    k.Add("geometry.diameter_mm", needs + " (got " + FormatNumber(g.diameter_mm) + ")");
  if (!(height_ok && (rectangular ? length_ok && width_ok : diameter_ok))) return;
  const double r_mean = 0.5 * (g.r_min_mm + g.r_max_mm) * scale;  // [mm]
  const double span = rectangular ? g.length_mm : g.diameter_mm;  // [mm]
  double estimate = 0.0;
  if (g.dimension == 3) {
    const double area =
        rectangular ? g.length_mm * g.width_mm : std::numbers::pi * 0.25 * g.diameter_mm * g.diameter_mm;
    estimate = 0.6 * area * g.height_mm / (4.0 / 3.0 * std::numbers::pi * r_mean * r_mean * r_mean);
  } else {
    estimate = 0.8 * span * g.height_mm / (std::numbers::pi * r_mean * r_mean);
  }
  if (!(estimate <= kMaxParticles))
    k.Add("resolution", "gives about " + FormatNumber(std::round(estimate)) +
                            " soil particles for this geometry; at most " + FormatNumber(kMaxParticles) +
                            " are allowed (lower resolution or shrink the sample) (got " + FormatNumber(c.resolution) +
                            ")");
}

// The shrinkage limit under w0, and a largest shrinkage strain the particles can take.
void CheckSoil(const CaseSpec& c, Checker& k) {
  const SoilSpec& s = c.soil;
  const bool w0_ok = Allowed(c, "soil.w0_pct");
  bool limit_ok = Allowed(c, "soil.shrinkage_limit_pct");
  if (w0_ok && limit_ok && !(s.shrinkage_limit_pct <= s.w0_pct)) {
    k.Add("soil.shrinkage_limit_pct", "must not exceed soil.w0_pct = " + FormatNumber(s.w0_pct) + " % (got " +
                                          FormatNumber(s.shrinkage_limit_pct) + ")");
    limit_ok = false;
  }
  if (w0_ok && limit_ok && Allowed(c, "soil.shrinkage_coefficient")) {
    const double strain = s.shrinkage_coefficient * (s.w0_pct - s.shrinkage_limit_pct);
    if (!(strain < kMaxShrinkage))
      k.Add("soil.shrinkage_coefficient",
            "gives a largest volumetric shrinkage α_sh·(w0_pct − shrinkage_limit_pct) = " + FormatNumber(strain) +
                "; it must stay below " + FormatNumber(kMaxShrinkage) + " (at most " +
                FormatNumber(kMaxShrinkage / (s.w0_pct - s.shrinkage_limit_pct)) + " 1/% here) (got " +
                FormatNumber(s.shrinkage_coefficient) + ")");
  }
}

void CheckHydraulics(const CaseSpec& c, Checker& k) {
  const HydraulicsSpec& h = c.hydraulics;
  if (Allowed(c, "hydraulics.theta_s") && Allowed(c, "hydraulics.theta_r") && !(h.theta_r < h.theta_s))
    k.Add("hydraulics.theta_r",
          "must be below hydraulics.theta_s = " + FormatNumber(h.theta_s) + " (got " + FormatNumber(h.theta_r) + ")");
}

// A relaxation cannot end before its ramp does, so the ramp must fit under the step cap, both as the
// fidelity makes them (quick shortens the ramp 4×, reference also lifts the cap 20×); and something
// must run.
void CheckCoupling(const CaseSpec& c, Checker& k) {
  const FidelityKnobs fk = FidelityKnobsOf(c.fidelity);
  const int64_t ramp = std::llround(static_cast<double>(c.coupling.radius_ramp_steps) * fk.radius_ramp_steps);
  const int64_t cap = ScaledRelaxMaxSteps(c.motion.relax_max_steps, fk);
  if (Allowed(c, "coupling.radius_ramp_steps") && ramp >= cap && c.motion.relax_max_steps >= 1) {
    const bool scaled = fk.radius_ramp_steps != 1.0 || fk.relax_max_steps != 1.0;
    k.Add("coupling.radius_ramp_steps",
          "must be below motion.relax_max_steps (" + std::to_string(c.motion.relax_max_steps) + "), got " +
              std::to_string(c.coupling.radius_ramp_steps) +
              (scaled ? " (with fidelity " + c.fidelity + ": a ramp of " + std::to_string(ramp) +
                            " steps under a cap of " + std::to_string(cap) + ")"
                      : ""));
  }
  if (!c.coupling.hydraulics && !c.coupling.mechanics)
    k.Add("coupling.mechanics", "coupling.hydraulics and coupling.mechanics are both false: at least one must run");
}

// A three-point-bending beam's notch and span must fit the beam.
void CheckLoading(const CaseSpec& c, Checker& k) {
  const LoadingSpec& l = c.loading;
  if (c.scene != "three-point-bending") return;
  const GeometrySpec& g = c.geometry;
  if (Allowed(c, "loading.notch_mm") && Finite(g.height_mm) && !(l.notch_mm < g.height_mm))
    k.Add("loading.notch_mm", "must be less than the beam depth geometry.height_mm = " + FormatNumber(g.height_mm) +
                                  " mm (got " + FormatNumber(l.notch_mm) + ")");
  if (Allowed(c, "loading.span_mm") && Finite(g.length_mm) && !(l.span_mm <= g.length_mm))
    k.Add("loading.span_mm", "must not exceed the beam length geometry.length_mm = " + FormatNumber(g.length_mm) +
                                 " mm (got " + FormatNumber(l.span_mm) + ")");
}

// The end w below the start, and a drying run must end somewhere (a loading run also ends at
// loading.max_displacement_mm).
void CheckStop(const CaseSpec& c, Checker& k) {
  const StopSpec& s = c.stop;
  const bool w_ok = Allowed(c, "stop.end_w_pct");
  if (w_ok && s.end_w_pct > 0.0 && Finite(c.soil.w0_pct) && !(s.end_w_pct < c.soil.w0_pct))
    k.Add("stop.end_w_pct", "must be below soil.w0_pct = " + FormatNumber(c.soil.w0_pct) + " % or 0 (off) (got " +
                                FormatNumber(s.end_w_pct) + ")");
  const bool loading_scene = !c.coupling.hydraulics;
  if (Allowed(c, "stop.end_time_h") && w_ok && Allowed(c, "stop.max_wall_s") && !loading_scene && s.end_time_h == 0.0 &&
      s.end_w_pct == 0.0 && s.max_wall_s == 0.0)
    k.Add("stop.end_time_h",
          "stop.end_time_h, stop.end_w_pct and stop.max_wall_s are all 0 (off): set at least one "
          "so that the run ends");
}

}  // namespace

std::vector<FieldViolation> ValidateCase(const CaseSpec& c) {
  Checker k;
  for (const CaseField& f : CaseFields()) CheckField(c, f, k);
  CheckGeometry(c, k);
  CheckSoil(c, k);
  CheckHydraulics(c, k);
  CheckCoupling(c, k);
  CheckLoading(c, k);
  CheckStop(c, k);
  return k.Take();
}

}  // namespace mudcrack
