// Tests for engine/src/step/water_profile.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"
#include "step/observables.h"

namespace mudcrack {
namespace {

using testing::MakeLattice;

class WaterProfileTest : public testing::CrackLatticeTest {};

TEST_F(WaterProfileTest, WaterContentOfTopAndBottomHalvesByInitialHeight) {
  // dry the top two layers (initial z above mid-height) to half their water
  const double gs = m_.soil.specific_gravity;
  const double w0 = s_.hydraulics.water[0] / (gs * m_.solid_volume[0]);
  for (int32_t i = 0; i < m_.n_soil; ++i)
    if (m_.position0[i].z() > 3 * kH) s_.hydraulics.water[i] *= 0.5;
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_NEAR(w0, 1.6, 1e-12);
  EXPECT_NEAR(sample.w_top, 0.8, 1e-12);
  EXPECT_NEAR(sample.w_bottom, 1.6, 1e-12);
  EXPECT_NEAR(sample.w_mean, 1.2, 1e-12);
}

TEST(WaterDepthProfile, TenBinsOfALinearGradientGiveItsValueAtEachLayer) {
  // ten layers at z0 = (iz + 1.5) h, radius 0.75 h: the layer spans [0.75 h, 11.25 h], the centres
  // [1.5 h, 10.5 h] in bins of 0.9 h, one layer each; w = 0.2 + 1.4 (z0 − 1.5 h)/(9 h), from 20 % at
  // the base to 160 % at the top
  constexpr double h = 1e-3;
  Model m;
  State s;
  MakeLattice(8, 4, 10, h, 0.75 * h, &m, &s);
  auto w_of = [&](double z0) { return 0.2 + 1.4 * (z0 - 1.5 * h) / (9 * h); };
  for (int32_t i = 0; i < m.n_soil; ++i)
    s.hydraulics.water[i] = w_of(m.position0[i].z()) * m.soil.specific_gravity * m.solid_volume[i];
  DepthProfile p;
  MeasureDepthProfile(m, s, 10, &p);
  ASSERT_EQ(p.w.size(), 10u);
  EXPECT_NEAR(p.thickness, 10.5 * h, 1e-15);
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(p.z_mid[k], 0.75 * h + (k + 0.5) * 0.9 * h, 1e-15);
    EXPECT_NEAR(p.w[k], w_of((k + 1.5) * h), 1e-12) << "bin " << k;
  }
  // twenty bins: every other one is empty (NaN), the others hold one layer
  MeasureDepthProfile(m, s, 20, &p);
  int empty = 0;
  for (double w : p.w) empty += std::isnan(w);
  EXPECT_EQ(empty, 10);
}

}  // namespace
}  // namespace mudcrack
