// SetWerribeeClayBonds: the Werribee clay bond tables every preset starts from
// (docs/parameters.md §3.3): w [%] → E* [kPa], σt0 = σs0 [kPa], u0 [µm].
#include "scenes/scenes.h"

namespace mudcrack {

void SetWerribeeClayBonds(CaseSpec* c) {
  const std::vector<double> w = {13, 21.3, 26, 40, 60, 80, 100, 120, 127, 140, 150, 160};
  c->bond.young_modulus_kpa = {w, {36200, 24800, 20000, 10600, 4250, 1710, 688, 277, 201, 111, 71, 45}};
  c->bond.tensile_strength_kpa = {w, {217, 149, 120, 63.4, 25.5, 10.3, 4.13, 1.66, 1.21, 0.67, 0.42, 0.27}};
  c->bond.softening_um = {w, {10, 10.7, 13, 20, 30, 40, 50, 60, 63.5, 70, 75, 80}};
}

}  // namespace mudcrack
