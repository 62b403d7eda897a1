// Tests for engine/src/step/crack_lines.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "step/observables.h"

namespace mudcrack {
namespace {

// A 100 × 40 view of 1 mm cells, all in the mould, and no broken bond yet.
class CrackLinesTest : public ::testing::Test {
 protected:
  static constexpr double kCell = 1e-3;
  void SetUp() override {
    v_.nx = 100;
    v_.ny = 40;
    v_.cell = kCell;
    v_.in_mould.assign(100 * 40, 1);
    cover_.broken.assign(100 * 40, 0);
  }
  void Mark(int ix, int iy) { cover_.broken[static_cast<size_t>(iy) * v_.nx + ix] = 1; }
  CrackLines Measure(int join_cells, double min_length) {
    CrackLines out;
    MeasureCrackLines(v_, cover_, join_cells, min_length, &out);
    return out;
  }
  TopView v_;
  BondCover cover_;
};

TEST_F(CrackLinesTest, NoBrokenBondIsNoLine) {
  const CrackLines l = Measure(2, 5e-3);
  EXPECT_EQ(l.lines, 0);
  EXPECT_EQ(l.longest, 0.0);
}

TEST_F(CrackLinesTest, AStraightLineIsAsLongAsItsCells) {
  for (int ix = 10; ix < 30; ++ix) Mark(ix, 20);
  const CrackLines l = Measure(2, 15e-3);
  EXPECT_NEAR(l.longest, 20e-3, 1e-12);
  EXPECT_EQ(l.lines, 1);
  EXPECT_EQ(Measure(2, 25e-3).lines, 0) << "shorter than the threshold";
}

TEST_F(CrackLinesTest, DashesAGrainApartAreOneLineAndFartherApartTwo) {
  for (int ix = 10; ix < 20; ++ix) Mark(ix, 20);
  for (int ix = 22; ix < 32; ++ix) Mark(ix, 20);  // a gap of 2 cells
  EXPECT_NEAR(Measure(2, 0).longest, 22e-3, 1e-12) << "joined across a gap of one grain (2 cells)";
  EXPECT_NEAR(Measure(1, 0).longest, 10e-3, 1e-12) << "not joined when the grain is 1 cell";
  EXPECT_EQ(Measure(1, 5e-3).lines, 2);
}

TEST_F(CrackLinesTest, ADiagonalLineIsMeasuredAlongTheDiagonal) {
  for (int k = 0; k < 30; ++k) Mark(10 + k, 5 + k);
  const double diagonal = 29 * kCell * std::sqrt(2.0) + kCell;
  EXPECT_NEAR(Measure(2, 0).longest, diagonal, 1e-9);
}

TEST_F(CrackLinesTest, BrokenBondsOutsideTheMouldDoNotCount) {
  for (int ix = 10; ix < 30; ++ix) {
    Mark(ix, 20);
    v_.in_mould[static_cast<size_t>(20) * v_.nx + ix] = ix < 15;
  }
  EXPECT_NEAR(Measure(2, 0).longest, 5e-3, 1e-12);
}

}  // namespace
}  // namespace mudcrack
