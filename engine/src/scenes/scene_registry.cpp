// The scene registry: one row per scene. Add a scene by writing its builder and adding its row here.
#include "mudcrack/scene.h"
#include "scenes/scenes.h"

namespace mudcrack {

const std::vector<SceneInfo>& Scenes() {
  static const std::vector<SceneInfo> kScenes = {
      {"drying", "a clay layer drying in a rectangular or circular mould (hydraulics + mechanics)", BuildDryingScene,
       DriverKind::kDrying},
      {"column", "a vertical soil column, hydraulics only (verification against the series solution)", BuildColumnScene,
       DriverKind::kDrying},
      {"three-point-bending", "notched beam on two supports loaded by a plate at mid-span (mechanics only)",
       BuildThreePointBendingScene, DriverKind::kLoading},
      {"bonded-bar-tension", "a bonded prism pulled apart by its end grips (mechanics only)", BuildBondedBarTensionScene,
       DriverKind::kLoading},
  };
  return kScenes;
}

const SceneInfo* FindScene(const std::string& name) {
  for (const SceneInfo& s : Scenes())
    if (name == s.name) return &s;
  return nullptr;
}

}  // namespace mudcrack
