// StageName: the stage names used in profiles and summary.json.
#include "mudcrack/stages.h"

namespace mudcrack {

const char* StageName(StageType s) {
  switch (s) {
    case StageType::kBuildNeighborList: return "neighbor_search";
    case StageType::kComputeBondForces: return "bond_forces";
    case StageType::kComputeContactForces: return "contact_forces";
    case StageType::kIntegrateMotion: return "integration";
    case StageType::kUpdateHydraulics: return "hydraulics";
    case StageType::kApplyShrinkage: return "shrinkage";
    case StageType::kFindSurfaces: return "surfaces";
    case StageType::kAnalyzeCracks: return "crack_analysis";
    case StageType::kWriteOutput: return "output";
    case StageType::kCount: break;
  }
  return "unknown";
}

}  // namespace mudcrack
