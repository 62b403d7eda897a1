// Tests for engine/src/step/void_ratio.cpp.
#include "step/observables.h"

#include <gtest/gtest.h>

#include <cmath>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {

// A 40 × 40 × 4 lattice (wide, so that the raster's edge cells weigh little).
class VoidRatioTest : public testing::CrackLatticeTest {
 protected:
  void SetUp() override { lat_ = testing::MakeLattice(40, 40, 4, kH, 0.75 * kH, &m_, &s_); }
};

TEST_F(VoidRatioTest, AnUntouchedSaturatedLatticeHasItsInitialVoidRatioEveryWay) {
  CrackAnalyzer a;
  const double v0 = a.InitialSampleVolume(m_);
  // the top view of the lattice: plan 40 × 40 h², surface at the top spheres' tops 5.25 h, base at h
  // (to the raster: 40 h is 106.7 cells of 0.375 h, 106 of them inside)
  EXPECT_NEAR(v0, 40 * 40 * 4.25 * kH * kH * kH, 0.02 * v0);
  VoidRatio e;
  MeasureVoidRatio(m_, s_, a.RasterizeTopView(m_, s_), v0, &e);
  const double e0 = m_.soil.w0 * m_.soil.specific_gravity;
  EXPECT_NEAR(e.saturated, e0, 1e-12);
  EXPECT_NEAR(e.particles, e0, 1e-12);
  EXPECT_NEAR(e.sample, e0, 1e-12);
}

TEST_F(VoidRatioTest, AUniformShrinkageTowardsTheBaseCentreScalesTheSampleVolume) {
  // dry to w = 1.0 with the particles' volumetric strain of a saturated soil, and shrink the lattice's
  // geometry by λ = 0.8 about its base centre: V = λ³ V0
  const double lambda = 0.8, w = 1.0;
  const Vec3 centre(20 * kH, 20 * kH, kH);
  const double e0 = m_.soil.w0 * m_.soil.specific_gravity, e1 = w * m_.soil.specific_gravity;
  s_.shrink.strain.assign(m_.n_soil, (e0 - e1) / (1.0 + e0));
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    s_.hydraulics.water[i] = w * m_.soil.specific_gravity * m_.solid_volume[i];
    s_.particles.x[i] = centre + lambda * (m_.position0[i] - centre);
    s_.particles.radius[i] = lambda * m_.radius0[i];
  }
  CrackAnalyzer a;
  const double v0 = a.InitialSampleVolume(m_);
  VoidRatio e;
  MeasureVoidRatio(m_, s_, a.RasterizeTopView(m_, s_), v0, &e);
  EXPECT_NEAR(e.saturated, e1, 1e-12);
  EXPECT_NEAR(e.particles, e1, 1e-12);
  // the stamped discs (1.15 r) reach 0.29 h beyond the shrunken edge grains: ~4 % more plan area
  const double expected = (1.0 + e0) * lambda * lambda * lambda - 1.0;
  EXPECT_NEAR(e.sample, expected, 0.05 * (1.0 + expected));
  EXPECT_LT(e.sample, e0 - 2.0);
  // and the time series says the same
  Sample sample;
  a.Analyze(m_, s_, &sample);
  EXPECT_DOUBLE_EQ(sample.void_ratio_sample, e.sample);
  EXPECT_DOUBLE_EQ(sample.void_ratio_particles, e.particles);
}

}  // namespace
}  // namespace mudcrack
