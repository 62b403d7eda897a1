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

TEST_F(CrackAnalysisTest, TheContinuumColumnsCountACutAcrossTheStripAsOneCrackAndTwoCells) {
  // (that pores between bonded grains are soil in the continuum view: continuum_view_test.cpp)
  Sample intact;
  AnalyzeCracks(m_, s_, &intact);
  EXPECT_EQ(intact.crack_intensity_continuum, 0.0);
  EXPECT_EQ(intact.strip_cracks_continuum, 0);
  EXPECT_EQ(intact.soil_cells_continuum, 1);
  // a cut across the strip at x = 20 h, opened by 2 h
  for (int32_t b : testing::BondsCrossingX(m_, 20 * kH)) testing::BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
  testing::ShiftBeyondX(m_, &s_, 20 * kH, 2 * kH);
  Sample cut;
  AnalyzeCracks(m_, s_, &cut);
  EXPECT_GT(cut.crack_intensity_continuum, 0.0);
  EXPECT_EQ(cut.strip_cracks_continuum, 1);
  EXPECT_EQ(cut.soil_cells_continuum, 2);
}

}  // namespace
}  // namespace mudcrack
