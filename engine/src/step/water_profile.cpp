// MeasureWaterProfile: the soil's mean water content, and that of the top and bottom halves of the
// initial layer (by initial centre height), solids-weighted (definitions in crack_analysis.h); and
// MeasureDepthProfile, the same in bins of depth (observables.h).
#include "step/crack_metrics.h"
#include "step/observables.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack::crack_metrics {

void MeasureWaterProfile(const Model& m, const State& s, Sample* out) {
  const int32_t n_soil = m.n_soil;
  const double gs = m.soil.specific_gravity;
  const bool have_water = s.hydraulics.water.size() >= static_cast<size_t>(n_soil) &&
                          m.solid_volume.size() >= static_cast<size_t>(n_soil) && gs > 0 && n_soil > 0;
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < n_soil && i < static_cast<int32_t>(m.position0.size()); ++i) {
    const double r = i < static_cast<int32_t>(m.radius0.size()) ? m.radius0[i] : 0.0;
    z_lo = std::min(z_lo, m.position0[i].z() - r);
    z_hi = std::max(z_hi, m.position0[i].z() + r);
  }
  const double z_mid = 0.5 * (z_lo + z_hi);
  if (have_water) {
    double w_all = 0, vs_all = 0, w_top = 0, vs_top = 0, w_bot = 0, vs_bot = 0;
    for (int32_t i = 0; i < n_soil; ++i) {
      const double wv = s.hydraulics.water[i], vs = m.solid_volume[i];
      w_all += wv;
      vs_all += vs;
      if (m.position0[i].z() >= z_mid) {
        w_top += wv;
        vs_top += vs;
      } else {
        w_bot += wv;
        vs_bot += vs;
      }
    }
    out->w_mean = vs_all > 0 ? w_all / (gs * vs_all) : 0.0;
    out->w_top = vs_top > 0 ? w_top / (gs * vs_top) : out->w_mean;
    out->w_bottom = vs_bot > 0 ? w_bot / (gs * vs_bot) : out->w_mean;
  } else {
    out->w_mean = out->w_top = out->w_bottom = m.soil.w0;
  }
}

}  // namespace mudcrack::crack_metrics

namespace mudcrack {

void MeasureDepthProfile(const Model& m, const State& s, int bins, DepthProfile* out) {
  bins = std::max(1, bins);
  out->z_mid.assign(bins, 0.0);
  out->w.assign(bins, std::numeric_limits<double>::quiet_NaN());
  out->thickness = 0.0;
  const int32_t n = std::min<int32_t>(m.n_soil, static_cast<int32_t>(std::min(m.position0.size(), m.radius0.size())));
  // the layer: z0 ± r0 of the soil; the bins: the range of the initial centres
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo, c_lo = z_lo, c_hi = -z_lo;
  for (int32_t i = 0; i < n; ++i) {
    const double z = m.position0[i].z();
    z_lo = std::min(z_lo, z - m.radius0[i]);
    z_hi = std::max(z_hi, z + m.radius0[i]);
    c_lo = std::min(c_lo, z);
    c_hi = std::max(c_hi, z);
  }
  if (!(z_hi > z_lo)) return;
  out->thickness = z_hi - z_lo;
  const double h = c_hi > c_lo ? (c_hi - c_lo) / bins : 0.0;
  for (int k = 0; k < bins; ++k) out->z_mid[k] = c_lo - z_lo + (k + 0.5) * h;
  const double gs = m.soil.specific_gravity;
  if (s.hydraulics.water.size() < static_cast<size_t>(n) || m.solid_volume.size() < static_cast<size_t>(n) ||
      !(gs > 0)) {
    for (double& w : out->w) w = m.soil.w0;
    return;
  }
  std::vector<double> water(bins, 0.0), solids(bins, 0.0);
  for (int32_t i = 0; i < n; ++i) {
    const int k = h > 0 ? std::clamp(static_cast<int>((m.position0[i].z() - c_lo) / h), 0, bins - 1) : 0;
    water[k] += s.hydraulics.water[i];
    solids[k] += m.solid_volume[i];
  }
  for (int k = 0; k < bins; ++k)
    if (solids[k] > 0) out->w[k] = water[k] / (gs * solids[k]);
}

}  // namespace mudcrack
