// The optimiser adapter: unit-cube mapping (linear and log) and NLopt minimising known functions.
#include "calibration/optimizer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mudcrack {
namespace {

TEST(Optimizer, MapsTheUnitIntervalLinearlyOrLogarithmicallyAndBack) {
  CalibrationParameter lin{"a", "x", "", 2.0, 6.0, NAN, ParameterScale::kLinear};
  CalibrationParameter log{"b", "x", "", 0.1, 10.0, NAN, ParameterScale::kLog};
  EXPECT_DOUBLE_EQ(FromUnit(lin, 0.25), 3.0);
  EXPECT_DOUBLE_EQ(FromUnit(log, 0.5), 1.0);
  EXPECT_EQ(FromUnit(log, 0.0), 0.1);  // the bounds exactly
  EXPECT_EQ(FromUnit(log, 1.0), 10.0);
  EXPECT_NEAR(ToUnit(log, FromUnit(log, 0.3)), 0.3, 1e-15);
  EXPECT_NEAR(ToUnit(lin, FromUnit(lin, 0.7)), 0.7, 1e-15);
}

TEST(Optimizer, EveryAlgorithmFindsTheMinimumOfABoundedQuadratic) {
  for (const std::string& algorithm : CalibrationAlgorithms()) {
    std::vector<double> best;
    double best_f = INFINITY;
    int calls = 0;
    std::string message;
    Minimize(algorithm, {0.5, 0.5}, 0.25, 400,
             [&](const std::vector<double>& u, bool*) {
               ++calls;
               const double f = std::pow(u[0] - 0.3, 2) + 2 * std::pow(u[1] - 0.8, 2);
               if (f < best_f) best_f = f, best = u;
               return f;
             },
             &message);
    EXPECT_LE(calls, 400) << algorithm;
    EXPECT_NEAR(best[0], 0.3, 0.02) << algorithm;
    EXPECT_NEAR(best[1], 0.8, 0.02) << algorithm;
  }
}

TEST(Optimizer, StaysInsideTheBoundsWhenTheMinimumLiesOutside) {
  double lowest = INFINITY;
  std::vector<double> at;
  std::string message;
  Minimize("sbplx", {0.5}, 0.25, 100,
           [&](const std::vector<double>& u, bool*) {
             EXPECT_GE(u[0], 0.0);
             EXPECT_LE(u[0], 1.0);
             const double f = (u[0] - 3.0) * (u[0] - 3.0);
             if (f < lowest) lowest = f, at = u;
             return f;
           },
           &message);
  EXPECT_NEAR(at[0], 1.0, 1e-3);
}

TEST(Optimizer, StopsWhenTheObjectiveAsks) {
  int calls = 0;
  std::string message;
  const OptimizerStop stop = Minimize("sbplx", {0.5, 0.5}, 0.25, 100,
                                      [&](const std::vector<double>& u, bool* halt) {
                                        if (++calls == 3) *halt = true;
                                        return u[0] + u[1];
                                      },
                                      &message);
  EXPECT_EQ(stop, OptimizerStop::kStopped);
  EXPECT_EQ(calls, 3);
}

}  // namespace
}  // namespace mudcrack
