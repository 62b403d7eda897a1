// ScoreMeasurement: residuals over seeds, the explicit penalty for what a run did not produce.
#include <gtest/gtest.h>

#include <cmath>

#include "mudcrack/calibration.h"

namespace mudcrack {
namespace {

CalibrationSpec OneTarget(double value, double tolerance, double penalty = 10.0) {
  CalibrationSpec spec;
  CalibrationTarget t;
  t.name = "w";
  t.value = value;
  t.tolerance = tolerance;
  t.missing_penalty = penalty;
  spec.targets.push_back(t);
  return spec;
}

TEST(Objective, IsTheSquaredResidualOfTheMeanOverSeeds) {
  Measurement m;
  m.per_seed = {{122.0, 126.0}};
  const EvaluationRecord r = ScoreMeasurement(OneTarget(120.0, 2.0), 0, {1.0}, m);
  EXPECT_DOUBLE_EQ(r.mean[0], 124.0);
  EXPECT_DOUBLE_EQ(r.sd[0], std::sqrt(8.0));
  EXPECT_DOUBLE_EQ(r.residual[0], 2.0);
  EXPECT_DOUBLE_EQ(r.objective, 4.0);
  EXPECT_EQ(r.missing[0], 0);
}

TEST(Objective, WithOneSeedTheSpreadIsUnknownNotZero) {
  Measurement m;
  m.per_seed = {{122.0}};
  const EvaluationRecord r = ScoreMeasurement(OneTarget(120.0, 2.0), 0, {1.0}, m);
  EXPECT_DOUBLE_EQ(r.mean[0], 122.0);
  EXPECT_TRUE(std::isnan(r.sd[0])) << r.sd[0];
}

TEST(Objective, ASeedWithoutTheObservableIsChargedThePenaltyNeverZero) {
  Measurement m;
  m.per_seed = {{std::nullopt}};
  const EvaluationRecord r = ScoreMeasurement(OneTarget(120.0, 2.0, 10.0), 0, {1.0}, m);
  EXPECT_TRUE(std::isnan(r.mean[0]));
  EXPECT_EQ(r.missing[0], 1);
  EXPECT_DOUBLE_EQ(r.objective, 100.0);
}

TEST(Objective, APenaltyCannotCancelTheOtherSeedsError) {
  Measurement m;
  m.per_seed = {{116.0, std::nullopt}};  // one seed 2 tolerances low, one missing
  const EvaluationRecord r = ScoreMeasurement(OneTarget(120.0, 2.0, 10.0), 0, {1.0}, m);
  EXPECT_DOUBLE_EQ(r.residual[0], (-2.0 - 10.0) / 2.0);
  EXPECT_GT(r.objective, 4.0);
}

TEST(Objective, WeightsScaleEachTargetsShare) {
  CalibrationSpec spec = OneTarget(0.0, 1.0);
  spec.targets.push_back(spec.targets[0]);
  spec.targets[1].weight = 0.25;
  Measurement m;
  m.per_seed = {{2.0}, {2.0}};
  EXPECT_DOUBLE_EQ(ScoreMeasurement(spec, 0, {1.0}, m).objective, 4.0 + 1.0);
}

}  // namespace
}  // namespace mudcrack
