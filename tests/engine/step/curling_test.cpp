// Tests for engine/src/step/curling.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {


class CurlingTest : public testing::CrackLatticeTest {};

TEST_F(CurlingTest, CurlingIsTheEdgesRiseOverTheCentre) {
  Sample sample;
  // a rigid lift of the whole layer is no curling
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.x[i].z() += 0.3 * kH;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_NEAR(sample.curling, 0.0, 1e-15);
  // raise the ends (the outer 10 % of the half-length at either end) by 0.5 mm more
  for (int32_t i = 0; i < m_.n_soil; ++i)
    if (std::abs(m_.position0[i].x() - 20 * kH) >= 0.9 * 20 * kH) s_.particles.x[i].z() += 0.5e-3;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_NEAR(sample.curling, 0.5e-3, 1e-12);
}

}  // namespace
}  // namespace mudcrack
