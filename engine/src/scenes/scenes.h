// The scene builders registered in scene_registry.cpp, one per file in engine/src/scenes/.
#ifndef MUDCRACK_SCENES_SCENES_H_
#define MUDCRACK_SCENES_SCENES_H_

#include <string>

#include "mudcrack/case.h"
#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "mudcrack/status.h"

namespace mudcrack {

Status BuildDryingScene(const CaseSpec& c, Model* m, State* s);             // drying.cpp
Status BuildColumnScene(const CaseSpec& c, Model* m, State* s);             // column.cpp
Status BuildThreePointBendingScene(const CaseSpec& c, Model* m, State* s);  // three_point_bending.cpp
Status BuildBondedBarTensionScene(const CaseSpec& c, Model* m, State* s);   // bonded_bar_tension.cpp

// The SI parameters every scene shares, converted once from the case's lab units (scene_params.cpp):
// soil, hydraulics (law from the registry, α to 1/m), evaporation table (h, mm/h → s, m/s; the
// crack-opening gap in metres from the mean radius at the case's resolution), bond tables (w % →
// fraction, kPa → Pa, µm → m), friction, motion, coupling and stop criteria, run flags, and the source
// case, with the multipliers of FidelityKnobsOf(c.fidelity) (mudcrack/case.h) on the coupling and
// relaxation knobs. Leaves geometry, particles, bonds and
// top_area0 to the scene. Resolves the bond and contact laws and the hydraulic law in their registries.
// InvalidArgument naming the field for an unknown law, option or α unit.
Status ModelParamsFromCase(const CaseSpec& c, Model* m);
// The start every mechanics-only (loading) scene shares: an empty model and state, the case's SI
// parameters, the scene's name, mechanics without water; InvalidArgument unless all three bond tables
// are given.
Status StartLoadingScene(const CaseSpec& c, const char* scene, Model* m, State* s);
// Particle radius scale of a case: radii are the geometry's r_min/r_max divided by c.resolution, so
// resolution 2 halves the particle size (8× the particles) and 0.5 doubles it [-].
inline double RadiusScale(const CaseSpec& c) { return 1.0 / c.resolution; }

// Each scene file also defines its presets (registered in presets.cpp): named, complete cases.
CaseSpec ColumnPreset();             // column.cpp: "column"
CaseSpec Sr1Preset();                // drying.cpp: "sr1"
CaseSpec Sr2Preset();                // drying.cpp: "sr2"
CaseSpec Sc1Preset();                // drying.cpp: "sc1"
CaseSpec Sc2Preset();                // drying.cpp: "sc2"
CaseSpec FreeShrinkPreset();         // drying.cpp: "free-shrink"
CaseSpec DemoPreset();               // drying.cpp: "demo"
CaseSpec ThreePointBendingPreset();  // three_point_bending.cpp: "three-point-bending"
CaseSpec BondedBarTensionPreset();   // bonded_bar_tension.cpp: "bonded-bar-tension"
// werribee_clay.cpp: the Werribee clay bond tables into c->bond: the estimates of docs/parameters.md §3.3,
// and (SetWerribeeClayBonds, what the presets use) those with the factors calibrated on SR1 (docs/calibration.md)
void SetWerribeeClayBonds(CaseSpec* c);
void SetEstimatedWerribeeClayBonds(CaseSpec* c);  // the literature estimates, before calibration
// werribee_clay.cpp: a length × width × height mm specimen of that clay at w = 21.3 %, loaded
// mechanically (no water, no evaporation, no mould), into *c
void SetWerribeeClaySpecimen(double length_mm, double width_mm, double height_mm, CaseSpec* c);

}  // namespace mudcrack

#endif  // MUDCRACK_SCENES_SCENES_H_
