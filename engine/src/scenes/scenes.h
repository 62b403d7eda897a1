// The scene builders registered in scene_registry.cpp, one per file in engine/src/scenes/.
#ifndef MUDCRACK_SCENES_SCENES_H_
#define MUDCRACK_SCENES_SCENES_H_

#include "mudcrack/case.h"
#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

Status BuildDryingScene(const CaseSpec& c, Model* m, State* s);             // drying.cpp
Status BuildColumnScene(const CaseSpec& c, Model* m, State* s);             // column.cpp
Status BuildThreePointBendingScene(const CaseSpec& c, Model* m, State* s);  // three_point_bending.cpp
Status BuildBondedBarTensionScene(const CaseSpec& c, Model* m, State* s);   // bonded_bar_tension.cpp

// Each scene file also defines its presets (listed in presets.cpp): named, complete cases.
CaseSpec ThreePointBendingPreset();  // three_point_bending.cpp: "three-point-bending"
CaseSpec BondedBarTensionPreset();   // bonded_bar_tension.cpp: "bonded-bar-tension"

}  // namespace mudcrack

#endif  // MUDCRACK_SCENES_SCENES_H_
