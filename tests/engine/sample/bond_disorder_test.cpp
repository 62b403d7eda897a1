// Tests for engine/src/sample/bond_disorder.cpp.
#include "sample/bond_disorder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/model.h"

namespace mudcrack {
namespace {

TEST(WeibullCov, MatchesTheClosedFormsOfTheExponentialAndTheRayleighDistributions) {
  EXPECT_NEAR(WeibullCov(1.0), 1.0, 1e-12);                                 // exponential
  EXPECT_NEAR(WeibullCov(2.0), std::sqrt(4.0 / std::numbers::pi - 1.0), 1e-12);  // Rayleigh
}

TEST(WeibullCov, FallsAsOneOverTheShapeForLargeShapes) {
  // cov → π/(√6 k) as k → ∞ (the Gumbel limit of ln X)
  EXPECT_NEAR(WeibullCov(1e4) * 1e4, std::numbers::pi / std::sqrt(6.0), 1e-3);
}

TEST(WeibullShapeForCov, InvertsWeibullCovAcrossTheAllowedRange) {
  for (double cov : {1e-4, 0.01, 0.1, 0.3, 0.5, 0.8, 1.0}) {
    const double k = WeibullShapeForCov(cov);
    EXPECT_NEAR(WeibullCov(k), cov, 1e-9 * std::max(1.0, 1.0 / cov)) << cov;
  }
  EXPECT_NEAR(WeibullShapeForCov(1.0), 1.0, 1e-9);
  EXPECT_NEAR(WeibullShapeForCov(std::sqrt(4.0 / std::numbers::pi - 1.0)), 2.0, 1e-9);
}

TEST(DrawBondStrengthFactors, HaveMeanOneAndTheRequestedCoefficientOfVariation) {
  const int n = 200000;
  for (double cov : {0.1, 0.3, 0.6}) {
    const std::vector<float> f = DrawBondStrengthFactors(cov, 7, n);
    ASSERT_EQ(static_cast<int>(f.size()), n);
    double sum = 0.0, sum2 = 0.0;
    for (float x : f) sum += x, sum2 += static_cast<double>(x) * x;
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    // standard error of the mean cov/√n ≈ 0.0013 at cov 0.6: 4 of them
    EXPECT_NEAR(mean, 1.0, 4.0 * cov / std::sqrt(n)) << cov;
    EXPECT_NEAR(sd / mean, cov, 0.02 * cov) << cov;
    EXPECT_GT(*std::min_element(f.begin(), f.end()), 0.0f);
  }
}

TEST(DrawBondStrengthFactors, FollowTheWeibullDistributionByAKolmogorovSmirnovTest) {
  const int n = 50000;
  const double cov = 0.4, k = WeibullShapeForCov(cov), lambda = 1.0 / std::tgamma(1.0 + 1.0 / k);
  std::vector<float> f = DrawBondStrengthFactors(cov, 11, n);
  std::sort(f.begin(), f.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = -std::expm1(-std::pow(f[i] / lambda, k));
    d = std::max({d, std::abs(cdf - static_cast<double>(i) / n), std::abs(cdf - static_cast<double>(i + 1) / n)});
  }
  // the 1 % critical value of the KS statistic is 1.63/√n
  EXPECT_LT(d, 1.63 / std::sqrt(n));
}

TEST(DrawBondStrengthFactors, AreTheSameForOneSeedAndDifferForAnother) {
  const std::vector<float> a = DrawBondStrengthFactors(0.3, 1, 1000), b = DrawBondStrengthFactors(0.3, 1, 1000),
                           c = DrawBondStrengthFactors(0.3, 2, 1000);
  EXPECT_EQ(a, b);
  int same = 0;
  for (int i = 0; i < 1000; ++i) same += a[i] == c[i];
  EXPECT_LT(same, 5);
}

TEST(AssignBondStrengthDisorder, LeavesTheFactorsEmptyWithoutDisorderAndSizesThemToTheBondsWithIt) {
  CaseSpec c;
  Model m;
  m.bond_i.assign(123, 0);
  m.bond_j.assign(123, 1);
  AssignBondStrengthDisorder(c, &m);
  EXPECT_TRUE(m.bond_strength_factor.empty());
  c.bond.strength_cov = 0.25;
  AssignBondStrengthDisorder(c, &m);
  EXPECT_EQ(m.bond_strength_factor.size(), 123u);
  c.bond.strength_cov = 0.0;
  AssignBondStrengthDisorder(c, &m);
  EXPECT_TRUE(m.bond_strength_factor.empty());
}

}  // namespace
}  // namespace mudcrack
