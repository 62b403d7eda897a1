// The named stages of a step, in order (Box2D's b2SolverStageType), and the per-stage wall-clock
// profile that every run reports. A scene runs only the stages it needs.
#ifndef MUDCRACK_STAGES_H_
#define MUDCRACK_STAGES_H_

#include <array>

namespace mudcrack {

enum class StageType : int {
  kBuildNeighborList = 0,
  kComputeBondForces,
  kComputeContactForces,
  kIntegrateMotion,
  kUpdateHydraulics,
  kApplyShrinkage,
  kFindSurfaces,
  kAnalyzeCracks,
  kWriteOutput,
  kCount
};

const char* StageName(StageType s);

struct StageProfile {
  std::array<double, static_cast<int>(StageType::kCount)> seconds{};  // wall seconds per stage
  std::array<long long, static_cast<int>(StageType::kCount)> calls{};
  void Add(StageType s, double sec) {
    seconds[static_cast<int>(s)] += sec;
    calls[static_cast<int>(s)] += 1;
  }
};

}  // namespace mudcrack

#endif  // MUDCRACK_STAGES_H_
