// StudyPlan: what a study varies over its base case, and its expansion into child runs. An ensemble
// repeats the base case with `members` packing seeds (first_seed, first_seed + 1, …); a sweep runs every
// combination of its axes' values (a grid; one axis is a list), the first axis varying slowest. Each
// child is the base case with its overrides ("dotted.path=value", the case-file paths of `--set`).
// A calibration has no children up front: its optimiser submits each evaluation's runs
// (study_calibration.h); its plan carries the spec. A speed-vs-error study runs a reference (the finest
// setting) and its variants at each packing seed, seed by seed with the reference first; each child
// knows the reference child it is compared with (study_speed_error.h computes the errors). Pure
// functions, no I/O.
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

struct SpeedVsErrorVariant {
  std::string name;                    // its label ("": its overrides joined by "; ")
  std::vector<std::string> overrides;  // "dotted.path=value" over the base case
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
  std::vector<std::string> reference;          // speed_vs_error: the reference's overrides (none: the base case)
  std::vector<SpeedVsErrorVariant> variants;   // speed_vs_error
  std::vector<uint64_t> seeds;                 // speed_vs_error: none: the base case's seed
  bool has_at_w = false;                       // speed_vs_error: false: compared at each run's end
  double at_w_pct = 0.0;                       // speed_vs_error: w* [%]
  std::vector<std::string> score_metrics;      // speed_vs_error: none: every error metric
};

struct PlannedChild {
  std::string label;                   // the overrides joined by "; "
  std::vector<std::string> overrides;  // applied over the base case
  std::string origin;                  // the request's field it comes from ("": the plan as a whole)
  int reference_index = -1;            // speed_vs_error: the child it is compared with (its own index: a reference)
};

constexpr int kMaxStudyChildren = 1000;
constexpr int kMaxSweepAxes = 4;
constexpr int kMaxVariantOverrides = 32;

// "ensemble", "sweep", "speed_vs_error", "calibration".
const char* StudyKindName(StudyPlan::Kind k);

// The children of `plan` over a base case whose seed is `base_seed`, in study order. kInvalidArgument
// naming the field (ensemble.members, sweep.axes[k].field, speed_vs_error.variants[k].overrides[j], …)
// for a plan out of range; none for a calibration. A speed-vs-error study's children are, per seed,
// the reference then each variant; that a variant differs from the reference is checked on the
// resolved cases (StudyService).
ServiceStatus ExpandPlan(const StudyPlan& plan, uint64_t base_seed, std::vector<PlannedChild>* out);

// The plan as JSON, for the study's record.
std::string PlanToJson(const StudyPlan& plan);
// A speed-vs-error plan back from its record (PlanToJson); false when the text is not one.
bool SpeedVsErrorPlanFromJson(const std::string& json, StudyPlan* plan);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_STUDY_PLAN_H_
