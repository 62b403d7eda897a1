// MeasureVoidRatio: the soil's void ratio three ways — the saturation line Gs·w, the particles' own
// volumes, and the sample's measured volume from the top view (definitions in observables.h).
#include <algorithm>
#include <cmath>

#include "step/crack_analysis.h"
#include "step/observables.h"

namespace mudcrack {

void MeasureSampleExtent(const Model& m, const TopView& v, double* plan_area, double* thickness) {
  const size_t n = static_cast<size_t>(v.nx) * v.ny;
  const double base = m.box_hi.z() > m.box_lo.z() ? m.box_lo.z() : 0.0;
  int64_t seen = 0;
  double h_sum = 0.0;
  for (size_t c = 0; c < n && c < v.in_mould.size(); ++c) {
    if (!v.in_mould[c] || v.owner[c] < 0 || !std::isfinite(v.surface[c]) || v.height[c] < v.surface[c] - v.crack_depth)
      continue;
    ++seen;
    h_sum += v.surface[c] - base;
  }
  *plan_area = static_cast<double>(seen) * v.cell * (v.ny == 1 ? 1.0 : v.cell);
  *thickness = seen > 0 ? h_sum / static_cast<double>(seen) : 0.0;
}

void MeasureVoidRatio(const Model& m, const State& s, const TopView& v, double initial_volume, VoidRatio* out) {
  *out = VoidRatio();
  const size_t n = static_cast<size_t>(m.n_soil);
  double vs = 0.0, vol = 0.0, vol0 = 0.0, water = 0.0;
  const bool have = m.solid_volume.size() >= n && m.volume0.size() >= n;
  for (size_t i = 0; have && i < n; ++i) {
    const double strain = i < s.shrink.strain.size() ? s.shrink.strain[i] : 0.0;
    vs += m.solid_volume[i];
    vol0 += m.volume0[i];
    vol += m.volume0[i] * (1.0 - strain);
    water += i < s.hydraulics.water.size() ? s.hydraulics.water[i] : 0.0;
  }
  const double gs = m.soil.specific_gravity;
  const double w = vs > 0 && gs > 0 && s.hydraulics.water.size() >= n ? water / (gs * vs) : m.soil.w0;
  out->saturated = gs * w;
  out->particles = vs > 0 ? vol / vs - 1.0 : 0.0;
  MeasureSampleExtent(m, v, &out->plan_area, &out->thickness);
  const double e0 = vs > 0 ? vol0 / vs - 1.0 : 0.0;
  out->sample = initial_volume > 0 ? (1.0 + e0) * out->plan_area * out->thickness / initial_volume - 1.0 : 0.0;
}

}  // namespace mudcrack
