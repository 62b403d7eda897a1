// The preset registry: one row per named, complete case every front end offers (the CLI's --preset,
// the service's Case.preset), each built by a function defined beside its scene.
#include "mudcrack/scene.h"
#include "scenes/scenes.h"

namespace mudcrack {

const std::vector<PresetInfo>& Presets() {
  static const std::vector<PresetInfo> kPresets = {
      {"sr1", "rectangular 251 × 25 × 12.4 mm mould, w0 159.6 % (the paper's SR1); snapshots and crack maps at the "
              "paper's 133.9, 124.2, 117.6, 100.7, 96.5, 41.5 and 18.9 %", Sr1Preset},
      {"sr2", "rectangular 251 × 25 × 12.4 mm mould, w0 160.7 % (SR2); SR1's E(t) and snapshots (assumed: the paper "
              "gives w(t) for SR1 only; SR2's room was more humid, 35.6–64.3 % RH, not applied)", Sr2Preset},
      {"sc1", "circular Ø140 × 5 mm mould, w0 156.7 % (SC1); snapshots and crack maps at the paper's 128.2, 126.8, "
              "115.3, 71.6, 47 and 15.1 %", Sc1Preset},
      {"sc2", "circular Ø140 × 5 mm mould, w0 158.3 % (SC2); SC1's E(t) and snapshots (assumed: the paper gives w(t) "
              "for SC1 only; SC2's room was more humid, 34.8–47.9 % RH, not applied)", Sc2Preset},
      {"free-shrink", "greased circular Ø140 × 5 mm mould: no soil–mould bond or friction, w0 155.3 %",
       FreeShrinkPreset},
      {"column", "vertical 12.4 mm lattice column, hydraulics only: constant D and top flux (verification)",
       ColumnPreset},
      {"demo", "small fast-drying strip that shows soil–mould detachment and a macro-crack in under a minute",
       DemoPreset},
      {"three-point-bending", "notched beam 140 × 30 × 30 mm on a 100 mm span (Amarasiri et al. 2011)",
       ThreePointBendingPreset},
      {"bonded-bar-tension", "a bonded bar pulled apart by its end grips (mechanics check)", BondedBarTensionPreset},
  };
  return kPresets;
}

Status GetPreset(const std::string& name, CaseSpec* c) {
  for (const PresetInfo& p : Presets()) {
    if (name != p.name) continue;
    *c = p.build();
    return Status::Ok();
  }
  std::string names;
  for (const PresetInfo& p : Presets()) names += std::string(names.empty() ? "" : ", ") + p.name;
  return Status::NotFound("preset \"" + name + "\" not found (available: " + names + ")");
}

}  // namespace mudcrack
