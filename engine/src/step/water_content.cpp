// ParticleWaterContent and PairWaterContent: w per particle and per pair.
#include "step/water_content.h"

namespace mudcrack {

double ParticleWaterContent(const Model& m, const State& s, int32_t i) {
  if (HasWater(m, s) && i < m.n_soil) {
    const double vs = m.solid_volume[i];
    return vs > 0.0 ? s.hydraulics.water[i] / (vs * m.soil.specific_gravity) : 0.0;
  }
  return m.loading.water_content;
}

double PairWaterContent(const Model& m, const State& s, int32_t i, int32_t j) {
  const bool si = i < m.n_soil, sj = j < m.n_soil;
  if (si && sj) return 0.5 * (ParticleWaterContent(m, s, i) + ParticleWaterContent(m, s, j));
  if (si) return ParticleWaterContent(m, s, i);
  if (sj) return ParticleWaterContent(m, s, j);
  return m.loading.water_content;
}

}  // namespace mudcrack
