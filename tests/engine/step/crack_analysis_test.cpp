// Tests for engine/src/step/crack_analysis.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {


class CrackAnalysisTest : public testing::CrackLatticeTest {};

TEST_F(CrackAnalysisTest, EvaporationTotalsAreCopiedFromTheState) {
  s_.hydraulics.evaporated = 1.25e-6;
  s_.hydraulics.shortfall = 2.5e-8;
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_EQ(sample.evaporated, 1.25e-6);
  EXPECT_EQ(sample.evaporation_shortfall, 2.5e-8);
}

}  // namespace
}  // namespace mudcrack
