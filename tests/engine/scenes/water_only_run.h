// Shared by column_test.cpp and drying_test.cpp: the water stages alone (explicit steps of Eq. 40, the
// evaporation demand, shrinkage; no mechanics), from *t to `target`, landing on it exactly [s].
#ifndef MUDCRACK_TESTS_ENGINE_SCENES_WATER_ONLY_RUN_H_
#define MUDCRACK_TESTS_ENGINE_SCENES_WATER_ONLY_RUN_H_

#include <algorithm>

#include "step/hydraulics.h"
#include "step/shrinkage.h"
#include "step/surfaces.h"

namespace mudcrack {

inline void RunWaterOnlyUntil(const Model& m, State& s, double* t, double target) {
  while (*t < target) {
    const double dt = std::min({PrepareHydraulicStep(m, s), m.hydraulics.max_step, target - *t});
    ComputeEvaporationDemand(m, s, *t, dt);
    UpdateHydraulics(m, s, dt);
    ApplyShrinkage(m, s);
    *t = dt == target - *t ? target : *t + dt;
  }
}

}  // namespace mudcrack

#endif  // MUDCRACK_TESTS_ENGINE_SCENES_WATER_ONLY_RUN_H_
