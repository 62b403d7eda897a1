// StudyPlan: range checks and expansion of ensembles, sweeps and speed-vs-error studies into child
// overrides (see study_plan.h).
#include "study_plan.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "study_speed_error.h"

namespace mudcrack::server {

const char* StudyKindName(StudyPlan::Kind k) {
  switch (k) {
    case StudyPlan::Kind::kEnsemble: return "ensemble";
    case StudyPlan::Kind::kSweep: return "sweep";
    case StudyPlan::Kind::kSpeedVsError: return "speed_vs_error";
    case StudyPlan::Kind::kCalibration: return "calibration";
  }
  return "unknown";
}

namespace {

std::string Join(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

ServiceStatus ExpandEnsemble(const StudyPlan& plan, uint64_t base_seed, std::vector<PlannedChild>* out) {
  if (plan.members < 1 || plan.members > kMaxStudyChildren)
    return ServiceStatus::BadField("ensemble.members", "must be in 1 … " + std::to_string(kMaxStudyChildren) +
                                                           " (got " + std::to_string(plan.members) + ")");
  const uint64_t first = plan.has_first_seed ? plan.first_seed : base_seed;
  if (first > UINT64_MAX - static_cast<uint64_t>(plan.members))
    return ServiceStatus::BadField("ensemble.first_seed", "first_seed + members must fit in 64 bits");
  for (int k = 0; k < plan.members; ++k) {
    PlannedChild c;
    c.overrides.push_back("seed=" + std::to_string(first + static_cast<uint64_t>(k)));
    c.label = Join(c.overrides);
    out->push_back(std::move(c));
  }
  return ServiceStatus::Ok();
}

ServiceStatus ExpandSweep(const StudyPlan& plan, std::vector<PlannedChild>* out) {
  if (plan.axes.empty() || static_cast<int>(plan.axes.size()) > kMaxSweepAxes)
    return ServiceStatus::BadField("sweep.axes", "a sweep varies 1 … " + std::to_string(kMaxSweepAxes) +
                                                     " fields (got " + std::to_string(plan.axes.size()) + ")");
  int64_t total = 1;
  for (size_t a = 0; a < plan.axes.size(); ++a) {
    const SweepAxis& axis = plan.axes[a];
    const std::string where = "sweep.axes[" + std::to_string(a) + "]";
    if (axis.field.empty() || axis.field.find('=') != std::string::npos)
      return ServiceStatus::BadField(where + ".field", "a case-file path such as hydraulics.n (got \"" +
                                                          axis.field.substr(0, 80) + "\")");
    for (size_t b = 0; b < a; ++b)
      if (plan.axes[b].field == axis.field)
        return ServiceStatus::BadField(where + ".field", "\"" + axis.field + "\" is already swept by axes[" +
                                                            std::to_string(b) + "]");
    if (axis.values.empty())
      return ServiceStatus::BadField(where + ".values", "at least one value");
    total *= static_cast<int64_t>(axis.values.size());
    if (total > kMaxStudyChildren)
      return ServiceStatus::BadField("sweep.axes", "the grid has more than " + std::to_string(kMaxStudyChildren) +
                                                       " runs; sweep fewer values");
  }
  std::vector<size_t> at(plan.axes.size(), 0);
  for (int64_t n = 0; n < total; ++n) {
    PlannedChild c;
    for (size_t a = 0; a < plan.axes.size(); ++a) c.overrides.push_back(plan.axes[a].field + "=" + plan.axes[a].values[at[a]]);
    c.label = Join(c.overrides);
    out->push_back(std::move(c));
    for (size_t a = plan.axes.size(); a-- > 0;) {  // the last axis varies fastest
      if (++at[a] < plan.axes[a].values.size()) break;
      at[a] = 0;
    }
  }
  return ServiceStatus::Ok();
}

// "dotted.path=value" with a path; the field's name in *path.
bool Assignment(const std::string& text, std::string* path) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  *path = text.substr(0, eq);
  return path->find_first_of(" \t") == std::string::npos;
}

// Checks one setting's overrides (`where` is its field: speed_vs_error.reference or …variants[k].overrides).
ServiceStatus CheckOverrides(const std::vector<std::string>& overrides, const std::string& where, bool seeds_given) {
  if (overrides.size() > static_cast<size_t>(kMaxVariantOverrides))
    return ServiceStatus::BadField(where, "at most " + std::to_string(kMaxVariantOverrides) + " overrides (got " +
                                              std::to_string(overrides.size()) + ")");
  for (size_t j = 0; j < overrides.size(); ++j) {
    std::string path;
    const std::string at = where + "[" + std::to_string(j) + "]";
    if (!Assignment(overrides[j], &path))
      return ServiceStatus::BadField(at, "a case-file override dotted.path=value, e.g. coupling.radius_threshold=8e-3 "
                                         "(got \"" + overrides[j].substr(0, 80) + "\")");
    if (path == "seed" && seeds_given)
      return ServiceStatus::BadField(at, "the packing seed is set by speed_vs_error.seeds; leave seed out of the "
                                         "settings (or give no seeds and add a variant seed=N)");
  }
  return ServiceStatus::Ok();
}

// Per seed, the reference then each variant, each compared with that seed's reference.
ServiceStatus ExpandSpeedVsError(const StudyPlan& plan, std::vector<PlannedChild>* out) {
  const bool seeds_given = !plan.seeds.empty();
  if (plan.variants.empty())
    return ServiceStatus::BadField("speed_vs_error.variants", "at least one variant (the settings compared with the "
                                                              "reference, e.g. coupling.radius_threshold=8e-3)");
  const int64_t settings = 1 + static_cast<int64_t>(plan.variants.size());
  const int64_t seeds = seeds_given ? static_cast<int64_t>(plan.seeds.size()) : 1;
  if (settings * seeds > kMaxStudyChildren)
    return ServiceStatus::BadField(seeds_given && seeds > 1 ? "speed_vs_error.seeds" : "speed_vs_error.variants",
                                   "(1 reference + " + std::to_string(plan.variants.size()) + " variants) × " +
                                       std::to_string(seeds) + " seeds = " + std::to_string(settings * seeds) +
                                       " runs, more than " + std::to_string(kMaxStudyChildren) + " children");
  if (ServiceStatus st = CheckOverrides(plan.reference, "speed_vs_error.reference", seeds_given); !st.ok()) return st;
  std::vector<std::string> names = {"reference"};
  for (size_t v = 0; v < plan.variants.size(); ++v) {
    const SpeedVsErrorVariant& var = plan.variants[v];
    const std::string where = "speed_vs_error.variants[" + std::to_string(v) + "]";
    if (var.overrides.empty())
      return ServiceStatus::BadField(where + ".overrides", "at least one dotted.path=value: a variant is the base "
                                                           "case with some settings changed");
    if (ServiceStatus st = CheckOverrides(var.overrides, where + ".overrides", seeds_given); !st.ok()) return st;
    const std::string name = var.name.empty() ? Join(var.overrides) : var.name;
    if (name.size() > 200)
      return ServiceStatus::BadField(where + ".name", "at most 200 bytes (got " + std::to_string(name.size()) + ")");
    for (size_t u = 0; u < names.size(); ++u)
      if (names[u] == name)
        return ServiceStatus::BadField(where + ".name", "\"" + name + "\" is already the name of " +
                                                            (u == 0 ? std::string("the reference")
                                                                    : "speed_vs_error.variants[" + std::to_string(u - 1) + "]") +
                                                            "; each setting needs a name of its own");
    names.push_back(name);
  }
  for (size_t k = 0; k < plan.seeds.size(); ++k)
    for (size_t j = 0; j < k; ++j)
      if (plan.seeds[j] == plan.seeds[k])
        return ServiceStatus::BadField("speed_vs_error.seeds[" + std::to_string(k) + "]",
                                       "seed " + std::to_string(plan.seeds[k]) + " is already seeds[" + std::to_string(j) + "]");
  if (plan.has_at_w && !(std::isfinite(plan.at_w_pct) && plan.at_w_pct > 0.0))
    return ServiceStatus::BadField("speed_vs_error.at_w_pct", "a mean water content w* > 0 [%] below the initial one "
                                                              "(got " + std::to_string(plan.at_w_pct) + ")");
  for (size_t k = 0; k < plan.score_metrics.size(); ++k)
    if (SpeedErrorMetricIndex(plan.score_metrics[k]) < 0)
      return ServiceStatus::BadField("speed_vs_error.score_metrics[" + std::to_string(k) + "]",
                                     "one of " + SpeedErrorMetricNames() + " (got \"" + plan.score_metrics[k].substr(0, 80) + "\")");

  for (int64_t s = 0; s < seeds; ++s) {
    const int reference = static_cast<int>(out->size());
    for (int64_t v = 0; v < settings; ++v) {
      PlannedChild c;
      c.overrides = v == 0 ? plan.reference : plan.variants[v - 1].overrides;
      c.label = names[v];
      if (seeds_given) {
        const std::string seed = "seed=" + std::to_string(plan.seeds[s]);
        c.overrides.push_back(seed);
        c.label += " @ " + seed;
      }
      c.origin = v == 0 ? "speed_vs_error.reference" : "speed_vs_error.variants[" + std::to_string(v - 1) + "]";
      c.reference_index = reference;
      out->push_back(std::move(c));
    }
  }
  return ServiceStatus::Ok();
}

}  // namespace

ServiceStatus ExpandPlan(const StudyPlan& plan, uint64_t base_seed, std::vector<PlannedChild>* out) {
  out->clear();
  switch (plan.kind) {
    case StudyPlan::Kind::kEnsemble: return ExpandEnsemble(plan, base_seed, out);
    case StudyPlan::Kind::kSweep: return ExpandSweep(plan, out);
    case StudyPlan::Kind::kSpeedVsError: return ExpandSpeedVsError(plan, out);
    case StudyPlan::Kind::kCalibration: return ServiceStatus::Ok();  // its optimiser submits the children
  }
  return ServiceStatus::BadField("kind", "one of ensemble, sweep, speed_vs_error, calibration");
}

std::string PlanToJson(const StudyPlan& plan) {
  nlohmann::json j;
  j["kind"] = StudyKindName(plan.kind);
  if (plan.kind == StudyPlan::Kind::kEnsemble) {
    j["members"] = plan.members;
    if (plan.has_first_seed) j["first_seed"] = plan.first_seed;
  } else if (plan.kind == StudyPlan::Kind::kSweep) {
    j["axes"] = nlohmann::json::array();
    for (const SweepAxis& a : plan.axes) j["axes"].push_back({{"field", a.field}, {"values", a.values}});
  } else if (plan.kind == StudyPlan::Kind::kCalibration) {
    j["priority"] = plan.priority;
    j["spec"] = nlohmann::json::parse(plan.calibration_json, nullptr, false);
  } else if (plan.kind == StudyPlan::Kind::kSpeedVsError) {
    j["reference"] = plan.reference;
    j["variants"] = nlohmann::json::array();
    for (const SpeedVsErrorVariant& v : plan.variants) j["variants"].push_back({{"name", v.name}, {"overrides", v.overrides}});
    j["seeds"] = plan.seeds;
    if (plan.has_at_w) j["at_w_pct"] = plan.at_w_pct;
    j["score_metrics"] = plan.score_metrics;
  }
  return j.dump();
}

bool SpeedVsErrorPlanFromJson(const std::string& json, StudyPlan* plan) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  if (!j.is_object() || j.value("kind", "") != StudyKindName(StudyPlan::Kind::kSpeedVsError)) return false;
  try {
    StudyPlan p;
    p.kind = StudyPlan::Kind::kSpeedVsError;
    p.reference = j.at("reference").get<std::vector<std::string>>();
    for (const nlohmann::json& v : j.at("variants"))
      p.variants.push_back({v.at("name").get<std::string>(), v.at("overrides").get<std::vector<std::string>>()});
    p.seeds = j.at("seeds").get<std::vector<uint64_t>>();
    p.has_at_w = j.contains("at_w_pct");
    if (p.has_at_w) p.at_w_pct = j["at_w_pct"].get<double>();
    p.score_metrics = j.at("score_metrics").get<std::vector<std::string>>();
    *plan = std::move(p);
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

}  // namespace mudcrack::server
