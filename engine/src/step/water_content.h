// The water content the mechanical stages see: of a soil particle from its water volume in hydraulic
// scenes, else the model's loading water content; of a pair from its particles.
#ifndef MUDCRACK_STEP_WATER_CONTENT_H_
#define MUDCRACK_STEP_WATER_CONTENT_H_

#include <cstdint>

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// The state carries a water model: the scene runs hydraulics and every soil particle has its water
// volume and solids.
inline bool HasWater(const Model& m, const State& s) {
  return m.run_hydraulics && m.n_soil > 0 && static_cast<int32_t>(s.hydraulics.water.size()) == m.n_soil &&
         static_cast<int32_t>(m.solid_volume.size()) == m.n_soil;
}

// Gravimetric water content [-] of soil particle i: W ρw / (Vs ρs) = W / (Vs Gs) with a water model,
// else Model::loading.water_content.
double ParticleWaterContent(const Model& m, const State& s, int32_t i);
// A pair's w: the mean of its two soil particles, or the soil particle's for a soil–boundary pair.
double PairWaterContent(const Model& m, const State& s, int32_t i, int32_t j);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_WATER_CONTENT_H_
