// Tests for engine/src/step/water_profile.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {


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

}  // namespace
}  // namespace mudcrack
