// ApplyShrinkage: εsk from w with the shrinkage limit, radii by Eq. 23, and the radius-change measure
// the drying driver uses to decide when to relax the mechanics.
#include "step/shrinkage.h"

#include <algorithm>
#include <cmath>

#include "step/hydraulics.h"

namespace mudcrack {

namespace {

// Below this many soil particles the loops run on one thread (as in step/hydraulics.cpp).
constexpr int32_t kParallelMin = 4096;

}  // namespace

double ShrinkageStrain(const Model& m, int32_t i, double w) {
  const SoilParams& p = m.soil;
  const double cap = 1.0 - m.solid_volume[i] * (1.0 + p.shrinkage_limit * p.specific_gravity) / m.volume0[i];
  return std::min(p.shrinkage_coefficient * (p.w0 - std::max(w, p.shrinkage_limit)), cap);
}

void ApplyShrinkage(const Model& m, State& s) {
  const int32_t n = m.n_soil;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int32_t i = 0; i < n; ++i) {
    const double eps = ShrinkageStrain(m, i, WaterContent(m, s, i));
    s.shrink.strain[i] = eps;
    s.particles.radius[i] = m.radius0[i] * std::cbrt(1.0 - eps);
  }
}

double ApplyShrinkageAndMeasureChange(const Model& m, State& s) {
  const int32_t n = m.n_soil;
  const double* r0 = m.radius0.data();
  const double* at_update = s.shrink.radius_at_update.data();
  double* strain = s.shrink.strain.data();
  double* radius = s.particles.radius.data();
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n > kParallelMin)
  for (int32_t i = 0; i < n; ++i) {
    const double eps = ShrinkageStrain(m, i, WaterContent(m, s, i));
    strain[i] = eps;
    const double r = r0[i] * std::cbrt(1.0 - eps);
    radius[i] = r;
    worst = std::max(worst, std::abs(r - at_update[i]) / at_update[i]);
  }
  return worst;
}

double MaxRadiusChangeSinceUpdate(const Model& m, const State& s) {
  double worst = 0.0;
  const int32_t n = m.n_soil;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n > kParallelMin)
  for (int32_t i = 0; i < n; ++i) {
    const double r0 = s.shrink.radius_at_update[i];
    worst = std::max(worst, std::abs(s.particles.radius[i] - r0) / r0);
  }
  return worst;
}

void MarkRadiusUpdate(const Model& m, State& s) {
  std::copy(s.particles.radius.begin(), s.particles.radius.begin() + m.n_soil, s.shrink.radius_at_update.begin());
  const auto& water = s.hydraulics.water;
  if (water.size() >= static_cast<size_t>(m.n_soil))
    s.shrink.water_at_update.assign(water.begin(), water.begin() + m.n_soil);
  s.shrink.time_at_update = s.time;
}

}  // namespace mudcrack
