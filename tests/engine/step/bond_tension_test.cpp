// Tests for engine/src/step/bond_tension.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {

using testing::BreakBond;

class BondTensionTest : public testing::CrackLatticeTest {};

TEST_F(BondTensionTest, TensionStatisticsCountIntactBondsOnly) {
  // four bonds: two in tension (1 N, 3 N), one in compression (2 N), one broken in tension
  for (int32_t b = 0; b < 4; ++b) s_.bonds.normal_stress[b] = (b == 2) ? -1e3 : 1e3;
  const double fn[4] = {1.0, 3.0, 2.0, 10.0};
  for (int32_t b = 0; b < 4; ++b)
    s_.bonds.force[b] = (b == 2 ? -fn[b] : fn[b]) * s_.bonds.normal[b];
  BreakBond(m_, &s_, 3, 1.0, BreakMode::kTensile);
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  const double intact = m_.n_bonds0() - 1;
  EXPECT_NEAR(sample.tension_fraction, 2.0 / intact, 1e-15);
  EXPECT_NEAR(sample.mean_tensile_force, 2.0, 1e-12);
  EXPECT_NEAR(sample.mean_compressive_force, 2.0, 1e-12);
}

}  // namespace
}  // namespace mudcrack
