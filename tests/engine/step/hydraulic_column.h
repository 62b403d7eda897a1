// Shared by the hydraulic tests: the lattice column case (scenes/column.cpp) and the series solution of
// one-dimensional diffusion from a uniform start with an outflow at the top, the analytic reference the
// column and both hydraulic schemes are checked against.
#ifndef MUDCRACK_TESTS_ENGINE_STEP_HYDRAULIC_COLUMN_H_
#define MUDCRACK_TESTS_ENGINE_STEP_HYDRAULIC_COLUMN_H_

#include <cmath>
#include <numbers>

#include "mudcrack/case.h"
#include "mudcrack/vec3.h"

namespace mudcrack {

// θ(z, t) of ∂θ/∂t = D ∂²θ/∂z² on 0 ≤ z ≤ L from θ0, no flux at z = 0 and outflow q at z = L:
// θ = θ0 − qt/L − (qL/D) [ (3z²/L² − 1)/6 − (2/π²) Σ (−1)^k/k² e^(−k²π²Dt/L²) cos(kπz/L) ].
inline double ColumnSeriesSolution(double z, double t, double theta0, double q, double d, double l) {
  const double pi = std::numbers::pi;
  double sum = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    const double decay = std::exp(-k * k * pi * pi * d * t / (l * l));
    if (decay < 1e-300) break;
    sum += (k % 2 == 0 ? 1.0 : -1.0) / (k * k) * decay * std::cos(k * pi * z / l);
  }
  return theta0 - q * t / l - q * l / d * ((3.0 * z * z / (l * l) - 1.0) / 6.0 - 2.0 / (pi * pi) * sum);
}

// A lattice column: `across` particles a side, `high` tall, spacing 1 mm, no shrinkage, 0.18 mm/h from
// the top; law "constant" has D = 36 mm²/h = 1e-8 m²/s.
inline CaseSpec LatticeColumnCase(int across, int high, const char* law = "constant") {
  CaseSpec c;
  c.scene = "column";
  c.geometry.r_min_mm = c.geometry.r_max_mm = 0.5;
  c.geometry.height_mm = high * 1.0;
  c.geometry.width_mm = across * 1.0;
  c.hydraulics.law = law;
  c.hydraulics.constant_diffusivity_mm2_per_h = 36.0;
  c.evaporation.rate_mm_per_h = {{0.0}, {0.18}};
  c.soil.shrinkage_coefficient = 0.0;
  return c;
}

// θ of an odd–even checkerboard on the 1 mm lattice (0.7 and 0.5), the mode an explicit step amplifies
// first.
inline double CheckerboardTheta(const Vec3& x) {
  const long k = std::lround(x.x() * 1e3 - 0.5) + std::lround(x.y() * 1e3 - 0.5) + std::lround(x.z() * 1e3 - 0.5);
  return k % 2 == 0 ? 0.7 : 0.5;
}

}  // namespace mudcrack

#endif  // MUDCRACK_TESTS_ENGINE_STEP_HYDRAULIC_COLUMN_H_
