// Tests for engine/src/hydraulics/van_genuchten.cpp.
#include "hydraulics/van_genuchten.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mudcrack {
namespace {

class VanGenuchtenTest : public ::testing::Test {
 protected:
  // Werribee clay (physics.md §3), α in 1/m of water head, Ks = 7.92e-7 m/h.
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
};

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
  // werribee-clay-parameters.md §1.5, α in 1/m: D at Se = 0.85 / 0.95 / 0.99 ≈ 3.2e-9 / 1.3e-8 / 4.9e-8 m²/s.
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
