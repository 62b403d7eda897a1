// Tests for engine/src/util/table.cpp.
#include "mudcrack/table.h"

#include <gtest/gtest.h>

namespace mudcrack {
namespace {

class TableTest : public ::testing::Test {
 protected:
  Table t_{{0.0, 1.0, 3.0}, {2.0, 4.0, 0.0}};
};

TEST_F(TableTest, InterpolatesLinearlyBetweenPoints) {
  EXPECT_DOUBLE_EQ(t_.At(0.5), 3.0);
  EXPECT_DOUBLE_EQ(t_.At(2.0), 2.0);
}

TEST_F(TableTest, HoldsEndValuesOutsideItsRange) {
  EXPECT_DOUBLE_EQ(t_.At(-5.0), 2.0);
  EXPECT_DOUBLE_EQ(t_.At(10.0), 0.0);
}

TEST_F(TableTest, IntegralIsExactForPiecewiseLinearData) {
  // ∫0^3 = trapezoid (0..1) 3 + (1..3) 4 = 7; beyond the end the value is held at 0.
  EXPECT_NEAR(t_.Integral(0.0, 3.0), 7.0, 1e-14);
  EXPECT_NEAR(t_.Integral(-1.0, 0.0), 2.0, 1e-14);
  EXPECT_NEAR(t_.Integral(0.5, 2.0), 0.5 * (3.0 + 4.0) * 0.5 + 0.5 * (4.0 + 2.0) * 1.0, 1e-14);
}

}  // namespace
}  // namespace mudcrack
