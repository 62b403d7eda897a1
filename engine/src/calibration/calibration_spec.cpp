// ValidateCalibration and CaseAtPoint: what a resolved calibration spec must satisfy (every problem with
// its JSON path), and the case one run of an evaluation measures.
#include <cmath>
#include <set>
#include <variant>

#include "calibration/observables.h"
#include "mudcrack/calibration.h"
#include "mudcrack/case_fields.h"
#include "util/text.h"

namespace mudcrack {
namespace {

constexpr int kMaxSeeds = 100;
constexpr int kMaxEvaluations = 100000;

bool IsName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

bool IsNumericField(const CaseField& f) {
  CaseSpec c;
  const FieldRef r = FieldOf(c, f);
  return std::holds_alternative<double*>(r) || std::holds_alternative<int32_t*>(r) ||
         std::holds_alternative<int64_t*>(r);
}

bool IsTableField(const CaseField& f) {
  CaseSpec c;
  return std::holds_alternative<CaseTable*>(FieldOf(c, f));
}

// The path a parameter moves ("" when it names none).
const std::string& MovedPath(const CalibrationParameter& p) { return p.field.empty() ? p.table_scale : p.field; }

double InitialOf(const CalibrationParameter& p) {
  if (std::isfinite(p.initial)) return p.initial;
  return p.scale == ParameterScale::kLog ? std::sqrt(p.lower * p.upper) : 0.5 * (p.lower + p.upper);
}

void CheckParameter(const CalibrationParameter& p, const std::string& at, std::set<std::string>* names,
                    std::set<std::string>* paths, std::vector<FieldViolation>* out) {
  auto bad = [&](const std::string& field, const std::string& why) { out->push_back({at + "." + field, why}); };
  if (!IsName(p.name)) bad("name", "must be 1–64 letters, digits, '_' or '-' (got \"" + p.name + "\")");
  else if (!names->insert(p.name).second) bad("name", "\"" + p.name + "\" names another parameter too");
  if (p.field.empty() == p.table_scale.empty()) {
    bad("field", "give exactly one of field (a numeric case field) and table_scale (a case table)");
  } else if (!p.field.empty()) {
    const CaseField* f = FindCaseField(p.field);
    if (f == nullptr) bad("field", "no case field \"" + p.field + "\" (docs/case-file.md lists them)");
    else if (p.field == "seed") bad("field", "the seed is set per run by the experiment's seeds");
    else if (!IsNumericField(*f)) bad("field", "\"" + p.field + "\" is not a number (a table takes table_scale)");
  } else {
    const CaseField* f = FindCaseField(p.table_scale);
    if (f == nullptr || !IsTableField(*f))
      bad("table_scale", "\"" + p.table_scale + "\" is not a case table (bond.young_modulus_kpa, "
                         "bond.tensile_strength_kpa, bond.softening_um, evaporation.rate_mm_per_h)");
  }
  if (!MovedPath(p).empty() && !paths->insert(MovedPath(p)).second)
    bad(p.field.empty() ? "table_scale" : "field", "\"" + MovedPath(p) + "\" is moved by another parameter too");
  if (!std::isfinite(p.lower)) bad("lower", "must be a finite number");
  if (!std::isfinite(p.upper)) bad("upper", "must be a finite number");
  if (std::isfinite(p.lower) && std::isfinite(p.upper) && !(p.lower < p.upper))
    bad("upper", "must be greater than lower (" + FormatNumber(p.lower) + ")");
  if (p.scale == ParameterScale::kLog && !(p.lower > 0)) bad("lower", "must be > 0 on a log scale");
  if (!p.table_scale.empty() && !(p.lower > 0)) bad("lower", "a table's scale factor must be > 0");
  if (std::isfinite(p.initial) && !(p.initial >= p.lower && p.initial <= p.upper))
    bad("initial", "must lie in [lower, upper] = [" + FormatNumber(p.lower) + ", " + FormatNumber(p.upper) + "]");
}

void CheckTarget(const CalibrationTarget& t, const std::string& at, const std::set<std::string>& experiments,
                 std::set<std::string>* names, std::vector<FieldViolation>* out) {
  auto bad = [&](const std::string& field, const std::string& why) { out->push_back({at + "." + field, why}); };
  if (!IsName(t.name)) bad("name", "must be 1–64 letters, digits, '_' or '-' (got \"" + t.name + "\")");
  else if (!names->insert(t.name).second) bad("name", "\"" + t.name + "\" names another target too");
  if (!experiments.count(t.experiment))
    bad("experiment", "no experiment \"" + t.experiment + "\" (experiments: " +
                          QuotedList({experiments.begin(), experiments.end()}) + ")");
  Observable o;
  if (Status s = ParseObservable(t.observable, &o); !s.ok()) bad("observable", s.message());
  if (!std::isfinite(t.value)) bad("value", "must be a finite number");
  if (!(t.tolerance > 0) || !std::isfinite(t.tolerance)) bad("tolerance", "must be a finite number > 0");
  if (!(t.weight >= 0) || !std::isfinite(t.weight)) bad("weight", "must be a finite number ≥ 0");
  if (!(t.missing_penalty > 0) || !std::isfinite(t.missing_penalty))
    bad("missing_penalty", "must be a finite number > 0 (a residual, in tolerances)");
}

// A bound that takes its field outside the field's own range is named on the bound.
void CheckBoundsAgainstCase(const CalibrationSpec& spec, std::vector<FieldViolation>* out) {
  std::vector<double> x;
  for (const CalibrationParameter& p : spec.parameters) x.push_back(InitialOf(p));
  for (size_t k = 0; k < spec.parameters.size(); ++k) {
    const CalibrationParameter& p = spec.parameters[k];
    for (const char* end : {"lower", "upper"}) {
      std::vector<double> corner = x;
      corner[k] = end[0] == 'l' ? p.lower : p.upper;
      for (const CalibrationExperiment& e : spec.experiments)
        for (const FieldViolation& v : ValidateCase(CaseAtPoint(spec, e, corner, e.first_seed)))
          if (v.field == MovedPath(p)) {
            out->push_back({"parameters[" + std::to_string(k) + "]." + end,
                            FormatNumber(corner[k]) + " puts " + v.field + " out of its range: " + v.description});
            break;
          }
    }
  }
}

}  // namespace

std::vector<FieldViolation> ValidateCalibration(const CalibrationSpec& spec) {
  std::vector<FieldViolation> out;
  if (spec.parameters.empty()) out.push_back({"parameters", "a calibration needs at least one free parameter"});
  std::set<std::string> names, paths;
  for (size_t k = 0; k < spec.parameters.size(); ++k)
    CheckParameter(spec.parameters[k], "parameters[" + std::to_string(k) + "]", &names, &paths, &out);

  if (spec.experiments.empty()) out.push_back({"experiments", "a calibration needs at least one experiment"});
  std::set<std::string> experiments;
  for (size_t k = 0; k < spec.experiments.size(); ++k) {
    const CalibrationExperiment& e = spec.experiments[k];
    const std::string at = "experiments[" + std::to_string(k) + "]";
    if (!IsName(e.name)) out.push_back({at + ".name", "must be 1–64 letters, digits, '_' or '-' (got \"" + e.name + "\")"});
    else if (!experiments.insert(e.name).second) out.push_back({at + ".name", "\"" + e.name + "\" names another experiment too"});
    if (e.seeds < 1 || e.seeds > kMaxSeeds)
      out.push_back({at + ".seeds", "must be in [1, " + std::to_string(kMaxSeeds) + "] (got " + std::to_string(e.seeds) + ")"});
    for (const FieldViolation& v : ValidateCase(e.base)) out.push_back({at + ".case." + v.field, v.description});
  }

  if (spec.targets.empty()) out.push_back({"targets", "a calibration needs at least one target"});
  std::set<std::string> target_names;
  for (size_t k = 0; k < spec.targets.size(); ++k)
    CheckTarget(spec.targets[k], "targets[" + std::to_string(k) + "]", experiments, &target_names, &out);

  const std::vector<std::string> algorithms = CalibrationAlgorithms();
  if (std::find(algorithms.begin(), algorithms.end(), spec.algorithm) == algorithms.end())
    out.push_back({"algorithm", "must be one of " + QuotedList(algorithms) + " (got \"" + spec.algorithm + "\")"});
  if (!(spec.initial_step > 0 && spec.initial_step <= 1))
    out.push_back({"initial_step", "must be in (0, 1], a fraction of each range (got " + FormatNumber(spec.initial_step) + ")"});
  const CalibrationBudget& b = spec.budget;
  if (b.max_evaluations < 1 || b.max_evaluations > kMaxEvaluations)
    out.push_back({"budget.max_evaluations", "must be in [1, " + std::to_string(kMaxEvaluations) + "] (got " +
                                                 std::to_string(b.max_evaluations) + ")"});
  if (!(b.max_wall_s >= 0) || !std::isfinite(b.max_wall_s))
    out.push_back({"budget.max_wall_s", "must be a finite number ≥ 0 (0: off)"});
  if (b.threads < 0 || b.threads > 1024) out.push_back({"budget.threads", "must be in [0, 1024] (0: all cores)"});
  if (!(b.run_max_wall_s >= 0) || !std::isfinite(b.run_max_wall_s))
    out.push_back({"budget.run_max_wall_s", "must be a finite number ≥ 0 (0: the case's stop.max_wall_s)"});
  if (out.empty()) CheckBoundsAgainstCase(spec, &out);
  return out;
}

CaseSpec CaseAtPoint(const CalibrationSpec& spec, const CalibrationExperiment& experiment,
                     const std::vector<double>& x, uint64_t seed) {
  CaseSpec c = experiment.base;
  c.seed = seed;
  if (spec.budget.run_max_wall_s > 0) c.stop.max_wall_s = spec.budget.run_max_wall_s;
  for (size_t k = 0; k < spec.parameters.size() && k < x.size(); ++k) {
    const CalibrationParameter& p = spec.parameters[k];
    const CaseField* f = FindCaseField(MovedPath(p));
    if (f == nullptr) continue;
    const CaseField& field = *f;
    std::visit(
        [&](auto* v) {
          using T = std::remove_pointer_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            *v = x[k];
          } else if constexpr (std::is_same_v<T, int32_t> || std::is_same_v<T, int64_t>) {
            *v = static_cast<T>(std::llround(x[k]));
          } else if constexpr (std::is_same_v<T, CaseTable>) {
            for (double& y : v->y) y *= x[k];
          }
        },
        FieldOf(c, field));
  }
  return c;
}

}  // namespace mudcrack
