// StudyPlan: range checks and expansion of ensembles and sweeps into child overrides (see study_plan.h).
#include "study_plan.h"

#include <nlohmann/json.hpp>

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

}  // namespace

ServiceStatus ExpandPlan(const StudyPlan& plan, uint64_t base_seed, std::vector<PlannedChild>* out) {
  out->clear();
  switch (plan.kind) {
    case StudyPlan::Kind::kEnsemble: return ExpandEnsemble(plan, base_seed, out);
    case StudyPlan::Kind::kSweep: return ExpandSweep(plan, out);
    case StudyPlan::Kind::kSpeedVsError:
      return ServiceStatus::Error(ErrorCode::kUnimplemented,
                                  "speed-vs-error studies are not built yet in mudcrackd (run tests/benchmark/study.py "
                                  "instead); the study kinds built are ensemble, sweep and calibration");
    case StudyPlan::Kind::kCalibration: return ServiceStatus::Ok();  // its optimiser submits the children
  }
  return ServiceStatus::BadField("kind", "one of ensemble, sweep, calibration");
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
  }
  return j.dump();
}

}  // namespace mudcrack::server
