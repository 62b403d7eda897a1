// Scenes and presets. A scene turns a CaseSpec into a Model and an initial State (geometry, packing,
// bonds, boundary conditions) and names the driver that runs it; scenes are registered by name, one row
// in engine/src/scenes/scene_registry.cpp. A preset is a named CaseSpec, one row in
// engine/src/scenes/presets.cpp.
#ifndef MUDCRACK_SCENE_H_
#define MUDCRACK_SCENE_H_

#include <string>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

// Builds model and initial state from a validated case. Deterministic for a given case (seed included).
using SceneBuilder = Status (*)(const CaseSpec& c, Model* model, State* state);

struct SceneInfo {
  const char* name;
  const char* description;
  SceneBuilder build;
  DriverKind driver;  // the driver that runs its models (Simulation sets Model::driver from it)
};

// All registered scenes, in registry order.
const std::vector<SceneInfo>& Scenes();
// nullptr when no scene has that name.
const SceneInfo* FindScene(const std::string& name);

struct PresetInfo {
  const char* name;
  const char* description;
  CaseSpec (*build)();  // the complete case
};
const std::vector<PresetInfo>& Presets();
// Fills *c with the named preset; NotFound (listing the names) when there is none.
Status GetPreset(const std::string& name, CaseSpec* c);

}  // namespace mudcrack

#endif  // MUDCRACK_SCENE_H_
