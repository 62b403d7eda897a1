// VanGenuchtenLaw: Eqs. 24–25 evaluated without overflow, cancellation or the Se = 1 singularity.
#include "hydraulics/van_genuchten.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack {

double VanGenuchtenLaw::Diffusivity(double theta, const HydraulicParams& p) const {
  const double m = 1.0 - 1.0 / p.n;
  const double se = std::min(EffectiveSaturation(theta, p), 1.0 - p.saturation_guard);
  if (se <= 0.0) return 0.0;
  const double prefactor = (1.0 - m) * p.ks / (p.alpha_per_m * m * (p.theta_s - p.theta_r));
  const double x = std::pow(se, 1.0 / m);  // Se^(1/m) ∈ (0, 1)
  const double a = -m * std::log1p(-x);    // (1 − x)^(−m) = e^a
  if (a <= 0.0) {
    // x underflowed: bracket → (m x)², so D → prefactor m² Se^(½ + 1/m), itself ≈ 0.
    return prefactor * m * m * std::pow(se, 0.5 + 1.0 / m);
  }
  // e^a + e^−a − 2 = 4 sinh²(a/2); combine the powers in logs so that neither factor overflows.
  const double log_bracket = 2.0 * std::log(2.0 * std::sinh(0.5 * a));
  return prefactor * std::exp((0.5 - 1.0 / m) * std::log(se) + log_bracket);
}

double VanGenuchtenLaw::Conductivity(double theta, const HydraulicParams& p) const {
  const double m = 1.0 - 1.0 / p.n;
  const double se = EffectiveSaturation(theta, p);
  if (se <= 0.0) return 0.0;
  // 1 − (1 − x)^m = −expm1(m ln(1 − x))
  const double one_minus = -std::expm1(m * std::log1p(-std::pow(se, 1.0 / m)));
  return p.ks * std::sqrt(se) * one_minus * one_minus;
}

double VanGenuchtenLaw::SuctionHead(double theta, const HydraulicParams& p) const {
  const double m = 1.0 - 1.0 / p.n;
  const double se = EffectiveSaturation(theta, p);
  if (se >= 1.0) return 0.0;
  if (se <= 0.0) return std::numeric_limits<double>::max();
  // (α|h|)^n = Se^(−1/m) − 1
  return std::pow(std::expm1(-std::log(se) / m), 1.0 / p.n) / p.alpha_per_m;
}

}  // namespace mudcrack
