// DrawBondStrengthFactors and AssignBondStrengthDisorder: the per-bond Weibull strength factors of
// bond.strength_cov (sample/bond_disorder.h).
#include "sample/bond_disorder.h"

#include <cmath>

#include "mudcrack/case.h"
#include "mudcrack/model.h"
#include "sample/rng.h"

namespace mudcrack {

namespace {

// Mixed into the packing seed so that the strengths do not reuse the packing's random stream.
constexpr uint64_t kDisorderStream = 0x6a09e667f3bcc909ull;

}  // namespace

double WeibullCov(double shape) {
  // Γ(1+2/k)/Γ(1+1/k)² − 1 through lgamma and expm1: exact to round-off also for large k, where both
  // Γ are ≈ 1 and the plain difference would cancel.
  return std::sqrt(std::expm1(std::lgamma(1.0 + 2.0 / shape) - 2.0 * std::lgamma(1.0 + 1.0 / shape)));
}

double WeibullShapeForCov(double cov) {
  // WeibullCov falls monotonically with the shape; cov ≈ 1.28/k for large k, so [0.5, 1e7] brackets every
  // cov in (1e-7, 1]. Bisection in log k.
  double lo = std::log(0.5), hi = std::log(1e7);
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (WeibullCov(std::exp(mid)) > cov ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

std::vector<float> DrawBondStrengthFactors(double cov, uint64_t seed, int32_t n) {
  const double k = WeibullShapeForCov(cov);
  const double scale = 1.0 / std::tgamma(1.0 + 1.0 / k);  // mean 1: λ Γ(1 + 1/k) = 1
  SplitMix64 rng(seed ^ kDisorderStream);
  std::vector<float> f(n);
  for (float& x : f) x = static_cast<float>(scale * std::pow(-std::log1p(-rng.Uniform()), 1.0 / k));
  return f;
}

void AssignBondStrengthDisorder(const CaseSpec& c, Model* m) {
  m->bond_strength_factor.clear();
  if (c.bond.strength_cov > 0.0)
    m->bond_strength_factor = DrawBondStrengthFactors(c.bond.strength_cov, c.seed, m->n_bonds0());
}

}  // namespace mudcrack
