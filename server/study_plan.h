// StudyPlan: what a study varies over its base case, and its expansion into child runs. An ensemble
// repeats the base case with `members` packing seeds (first_seed, first_seed + 1, …); a sweep runs every
// combination of its axes' values (a grid; one axis is a list), the first axis varying slowest. Each
// child is the base case with its overrides ("dotted.path=value", the case-file paths of `--set`).
// A calibration has no children up front: its optimiser submits each evaluation's runs
// (study_calibration.h); its plan carries the spec. The kind speed_vs_error is named so that a request
// for it is refused clearly: it is not built yet. Pure functions, no I/O.
#ifndef MUDCRACK_SERVER_STUDY_PLAN_H_
#define MUDCRACK_SERVER_STUDY_PLAN_H_

#include <cstdint>
#include <string>
#include <vector>

#include "service_status.h"

namespace mudcrack::server {

struct SweepAxis {
  std::string field;                // a case-file path, e.g. "hydraulics.n"
  std::vector<std::string> values;  // as `--set field=value` takes them
};

struct StudyPlan {
  enum class Kind { kEnsemble, kSweep, kSpeedVsError, kCalibration };
  Kind kind = Kind::kEnsemble;
  int members = 0;                  // ensemble: runs [count]
  bool has_first_seed = false;      // ensemble: false: the base case's seed
  uint64_t first_seed = 0;
  std::vector<SweepAxis> axes;      // sweep
  std::string calibration_json;     // calibration: the spec (mudcrack.v1.Calibration as JSON)
  int priority = 0;                 // calibration: every child's (recorded in the plan for its later children)
};

struct PlannedChild {
  std::string label;                   // the overrides joined by "; "
  std::vector<std::string> overrides;  // applied over the base case
};

constexpr int kMaxStudyChildren = 1000;
constexpr int kMaxSweepAxes = 4;

// "ensemble", "sweep", "speed_vs_error", "calibration".
const char* StudyKindName(StudyPlan::Kind k);

// The children of `plan` over a base case whose seed is `base_seed`, in study order. kInvalidArgument
// naming the field (members, axes[k].field, axes[k].values, …) for a plan out of range;
// kUnimplemented for speed_vs_error (not built yet); none for a calibration.
ServiceStatus ExpandPlan(const StudyPlan& plan, uint64_t base_seed, std::vector<PlannedChild>* out);

// The plan as JSON, for the study's record.
std::string PlanToJson(const StudyPlan& plan);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_STUDY_PLAN_H_
