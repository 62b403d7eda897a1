// Tests for server/study_calibration.cpp: a calibration study's progress — the best evaluation kept,
// stored as JSON and read back (NaN included), and the study's state from it.
#include "study_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mudcrack::server {
namespace {

CalibrationSpec Spec() {
  CalibrationSpec spec;
  spec.budget.max_evaluations = 5;
  spec.parameters = {{"strength", "", "bond.tensile_strength_kpa", 0.1, 10, NAN, ParameterScale::kLog}};
  spec.targets = {{"macro_w", "sr1", "summary.first_macro_crack.w_mean_pct", 124.2, 5, 1, 10}};
  return spec;
}

EvaluationRecord Evaluation(int index, double x, double objective, std::vector<std::optional<double>> seeds) {
  EvaluationRecord r;
  r.index = index;
  r.x = {x};
  r.objective = objective;
  r.mean = {seeds[0] ? *seeds[0] : NAN};
  r.sd = {NAN};
  r.missing = {seeds[0] ? 0 : 1};
  r.residual = {0.5};
  r.measurement.per_seed = {seeds};
  return r;
}

TEST(CalibrationState, TheBestEvaluationIsKeptWithItsPointAndSeeds) {
  CalibrationState s = InitialCalibrationState(Spec());
  EXPECT_EQ(s.best, -1);
  EXPECT_EQ(s.max_evaluations, 5);
  RecordEvaluation(Evaluation(0, 1.0, 4.0, {120.0}), &s);
  RecordEvaluation(Evaluation(1, 2.0, 1.5, {123.0, std::nullopt}), &s);
  RecordEvaluation(Evaluation(2, 3.0, 2.0, {125.0}), &s);
  EXPECT_EQ(s.evaluations, 3);
  EXPECT_EQ(s.best, 1);
  EXPECT_EQ(s.best_objective, 1.5);
  EXPECT_EQ(s.best_x, std::vector<double>{2.0});
  ASSERT_EQ(s.targets.size(), 1u);
  EXPECT_EQ(s.targets[0].name, "macro_w");
  EXPECT_EQ(s.targets[0].value, 124.2);
  ASSERT_EQ(s.targets[0].seeds.size(), 2u);
  EXPECT_EQ(s.targets[0].seeds[0], 123.0);
  EXPECT_TRUE(std::isnan(s.targets[0].seeds[1]));
}

TEST(CalibrationState, ItReadsBackFromItsJsonWithNaNKept) {
  CalibrationState s = InitialCalibrationState(Spec());
  RecordEvaluation(Evaluation(0, 0.1 + 0.2, 1.0 / 3.0, {std::nullopt}), &s);
  s.finished = true;
  s.stop_reason = "max_evaluations";
  CalibrationState back;
  ASSERT_TRUE(CalibrationStateFromJson(CalibrationStateToJson(s), &back));
  EXPECT_EQ(back.evaluations, 1);
  EXPECT_EQ(back.best, 0);
  EXPECT_EQ(back.best_objective, 1.0 / 3.0);
  EXPECT_EQ(back.best_x, std::vector<double>{0.1 + 0.2});
  EXPECT_TRUE(std::isnan(back.targets[0].mean));
  EXPECT_TRUE(std::isnan(back.targets[0].sd));
  EXPECT_EQ(back.targets[0].missing, 1);
  ASSERT_EQ(back.targets[0].seeds.size(), 1u);
  EXPECT_TRUE(std::isnan(back.targets[0].seeds[0]));
  EXPECT_TRUE(back.finished);
  EXPECT_EQ(back.stop_reason, "max_evaluations");
  EXPECT_FALSE(CalibrationStateFromJson("", &back));
}

TEST(CalibrationState, TheStudyRunsUntilTheOptimiserStoppedThenTakesHowItStopped) {
  CalibrationState s;
  EXPECT_EQ(CalibrationStudyState(s), JobState::kRunning);
  s.finished = true;
  s.stop_reason = "converged (xtol)";
  EXPECT_EQ(CalibrationStudyState(s), JobState::kSucceeded);
  s.stop_reason = "cancelled";
  EXPECT_EQ(CalibrationStudyState(s), JobState::kCancelled);
  s.error = "the stored spec no longer resolves";
  EXPECT_EQ(CalibrationStudyState(s), JobState::kFailed);
}

}  // namespace
}  // namespace mudcrack::server
