// Tests for engine/src/hydraulics/van_genuchten.cpp.
#include "hydraulics/van_genuchten.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mudcrack {
namespace {

class VanGenuchtenTest : public ::testing::Test {
 protected:
  // Werribee clay (docs/model.md §3), α in 1/m of water head, Ks = 7.92e-7 m/h.
  HydraulicParams p_;
  VanGenuchtenLaw law_;
  double ThetaAt(double se) const { return p_.theta_r + se * (p_.theta_s - p_.theta_r); }
  // Eq. 25 written out literally, for comparison away from the singular and underflowing ends.
  double LiteralD(double se) const {
    const double m = 1.0 - 1.0 / p_.n;
    const double x = std::pow(se, 1.0 / m);
    return (1.0 - m) * p_.ks / (p_.alpha_per_m * m * (p_.theta_s - p_.theta_r)) * std::pow(se, 0.5 - 1.0 / m) *
           (std::pow(1.0 - x, -m) + std::pow(1.0 - x, m) - 2.0);
  }
  // The law's previous evaluation (pow, log1p, sinh, log, exp; the bracket as 4 sinh²(a/2) and the
  // powers combined in logs), kept as the reference of the cheaper form.
  double LogFormD(double theta) const {
    const double m = 1.0 - 1.0 / p_.n;
    const double se = std::min(EffectiveSaturation(theta, p_), 1.0 - p_.saturation_guard);
    if (se <= 0.0) return 0.0;
    const double prefactor = (1.0 - m) * p_.ks / (p_.alpha_per_m * m * (p_.theta_s - p_.theta_r));
    const double x = std::pow(se, 1.0 / m);
    const double a = -m * std::log1p(-x);
    if (a <= 0.0) return prefactor * m * m * std::pow(se, 0.5 + 1.0 / m);
    return prefactor * std::exp((0.5 - 1.0 / m) * std::log(se) + 2.0 * std::log(2.0 * std::sinh(0.5 * a)));
  }
  // Se from 1e-300 to 1 − 1e-12 (log-spaced towards both ends), plus the guard, Se = 1 and beyond.
  std::vector<double> Thetas() const {
    std::vector<double> th;
    for (double e = -300.0; e < 0.0; e += 0.25) th.push_back(ThetaAt(std::pow(10.0, e)));
    for (double e = -12.0; e < -0.3; e += 0.05) th.push_back(ThetaAt(1.0 - std::pow(10.0, e)));
    for (double se : {1.0 - p_.saturation_guard, 1.0 - 0.5 * p_.saturation_guard, 1.0, 1.2}) th.push_back(ThetaAt(se));
    th.push_back(p_.theta_r - 0.01);
    th.push_back(p_.theta_r);
    return th;
  }
};

TEST_F(VanGenuchtenTest, DiffusivityMatchesThePreviousLogFormToRoundOffOverTheWholeRange) {
  double worst = 0.0;
  for (HydraulicParams p : {HydraulicParams{}, [] { HydraulicParams q; q.n = 1.05; return q; }(),
                            [] { HydraulicParams q; q.n = 3.0; q.saturation_guard = 1e-8; return q; }()}) {
    p_ = p;
    for (double theta : Thetas()) {
      const double d = law_.Diffusivity(theta, p_), ref = LogFormD(theta);
      if (ref < 1e-290) {  // near or in the subnormal range: both are ~0
        EXPECT_LE(std::abs(d - ref), 1e-300) << theta;
        continue;
      }
      worst = std::max(worst, std::abs(d / ref - 1.0));
      EXPECT_NEAR(d / ref, 1.0, 1e-12) << "n " << p_.n << " theta " << theta;
    }
  }
  EXPECT_GT(worst, 0.0);  // the forms differ (in the last bits), so the comparison is not vacuous
}

TEST_F(VanGenuchtenTest, BatchDiffusivitiesAreBitIdenticalToTheScalarCall) {
  const std::vector<double> th = Thetas();
  std::vector<double> d(th.size(), -1.0);
  law_.Diffusivities(th.data(), d.data(), static_cast<int32_t>(th.size()), p_);
  for (size_t k = 0; k < th.size(); ++k) EXPECT_EQ(d[k], law_.Diffusivity(th[k], p_)) << th[k];
}

TEST_F(VanGenuchtenTest, DiffusivityMatchesEquation25) {
  // 1e-8: the literal bracket loses ~1e-9 to cancellation at Se = 0.3; the law's form does not.
  for (double se : {0.3, 0.5, 0.7, 0.9, 0.97}) EXPECT_NEAR(law_.Diffusivity(ThetaAt(se), p_) / LiteralD(se), 1.0, 1e-8) << se;
}

TEST_F(VanGenuchtenTest, DiffusivityIsConductivityTimesSuctionSlope) {
  // D = K |dh/dθ|: checks Eqs. 24a, 24b and 25 against each other by a central difference of h(θ).
  for (double se : {0.4, 0.7, 0.9}) {
    const double theta = ThetaAt(se), dth = 1e-6;
    const double slope = (law_.SuctionHead(theta - dth, p_) - law_.SuctionHead(theta + dth, p_)) / (2.0 * dth);
    EXPECT_NEAR(law_.Diffusivity(theta, p_) / (law_.Conductivity(theta, p_) * slope), 1.0, 1e-6) << se;
  }
}

TEST_F(VanGenuchtenTest, ReproducesTheParameterNotesDiffusivityTable) {
  // docs/parameters.md §1.5, α in 1/m: D at Se = 0.85 / 0.95 / 0.99 ≈ 3.2e-9 / 1.3e-8 / 4.9e-8 m²/s.
  EXPECT_NEAR(law_.Diffusivity(ThetaAt(0.85), p_), 3.2e-9, 0.1e-9);
  EXPECT_NEAR(law_.Diffusivity(ThetaAt(0.95), p_), 1.3e-8, 0.1e-8);
  EXPECT_NEAR(law_.Diffusivity(ThetaAt(0.99), p_), 4.9e-8, 0.1e-8);
}

TEST_F(VanGenuchtenTest, SaturatedAndOversaturatedWaterGiveTheGuardedFiniteDiffusivity) {
  const double guarded = LiteralD(1.0 - p_.saturation_guard);
  for (double theta : {p_.theta_s, p_.theta_s + 0.05, 2.0}) {
    const double d = law_.Diffusivity(theta, p_);
    EXPECT_TRUE(std::isfinite(d));
    EXPECT_NEAR(d / guarded, 1.0, 1e-10);
  }
  EXPECT_EQ(law_.SuctionHead(p_.theta_s, p_), 0.0);
  EXPECT_NEAR(law_.Conductivity(p_.theta_s, p_), p_.ks, 1e-20);
}

TEST_F(VanGenuchtenTest, DryEndIsFiniteNonNegativeAndMonotone) {
  double previous = -1.0;
  for (double se : {0.0, 1e-300, 1e-80, 1e-20, 1e-6, 1e-3, 0.05, 0.2, 0.5, 0.8, 0.95, 0.999}) {
    const double d = law_.Diffusivity(ThetaAt(se), p_);
    EXPECT_TRUE(std::isfinite(d)) << se;
    EXPECT_GE(d, previous) << se;
    previous = d;
  }
  EXPECT_EQ(law_.Diffusivity(p_.theta_r - 0.01, p_), 0.0);
  EXPECT_EQ(law_.Conductivity(p_.theta_r, p_), 0.0);
}

TEST_F(VanGenuchtenTest, SuctionInvertsTheRetentionCurve) {
  const double m = 1.0 - 1.0 / p_.n;
  for (double se : {0.1, 0.5, 0.9, 0.999}) {
    const double h = law_.SuctionHead(ThetaAt(se), p_);
    EXPECT_NEAR(std::pow(1.0 + std::pow(p_.alpha_per_m * h, p_.n), -m), se, 1e-12);
  }
}

TEST_F(VanGenuchtenTest, DiffusivityScalesInverselyWithAlpha) {
  // the α unit matters through D ∝ 1/α: the 1/kPa reading is ~10× less diffusive than 1/m.
  HydraulicParams kpa = p_;
  ASSERT_TRUE(AlphaPerMetre(8.0772e-3, "1/kPa", &kpa.alpha_per_m).ok());
  EXPECT_NEAR(law_.Diffusivity(ThetaAt(0.9), p_) / law_.Diffusivity(ThetaAt(0.9), kpa), 1.0 / kMetresOfWaterPerKpa, 1e-9);
}

}  // namespace
}  // namespace mudcrack
