// RunCalibration with an analytic evaluator: it converges, its log is its checkpoint (a resume replays
// and continues exactly as an uninterrupted run), it honours its budgets, cancel and spec errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mudcrack/calibration.h"
#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

namespace fs = std::filesystem;

// Observable a = 10 x0, b = 100 x1 (+ a per-seed offset of ±1 on b), c produced only when x0 > 0.3.
class AnalyticEvaluator : public Evaluator {
 public:
  Measurement Measure(const std::vector<double>& x, int) override {
    ++calls;
    points.push_back(x);
    Measurement m;
    m.per_seed = {{10 * x[0], 10 * x[0]}, {100 * x[1] - 1, 100 * x[1] + 1}, {}};
    for (int s = 0; s < 2; ++s) m.per_seed[2].push_back(x[0] > 0.3 ? std::optional<double>(x[0]) : std::nullopt);
    m.wall_s = wall_per_call;
    if (!spec_error.empty()) m.spec_error = spec_error;
    return m;
  }
  int calls = 0;
  double wall_per_call = 1.0;
  std::string spec_error;
  std::vector<std::vector<double>> points;
};

CalibrationSpec Spec(int max_evaluations) {
  CalibrationSpec spec;
  spec.name = "analytic";
  spec.source_json = R"({"name": "analytic"})";
  CalibrationParameter p0{"mould", "bond.mould_strength_factor", "", 0.2, 1.0, 0.25, ParameterScale::kLinear};
  CalibrationParameter p1{"strength", "", "bond.tensile_strength_kpa", 0.1, 2.0, 1.0, ParameterScale::kLog};
  spec.parameters = {p0, p1};
  CalibrationExperiment e;
  e.name = "demo";
  GetPreset("demo", &e.base);
  e.seeds = 2;
  spec.experiments = {e};
  spec.targets = {{"a", "demo", "summary.a", 6.0, 0.5, 1.0, 10.0},
                  {"b", "demo", "summary.b", 40.0, 2.0, 1.0, 10.0},
                  {"c", "demo", "summary.c", 0.6, 1.0, 0.1, 10.0}};
  spec.budget.max_evaluations = max_evaluations;
  return spec;
}

std::string FreshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("calibrate_test_" + name);
  fs::remove_all(d);
  return d.string();
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(Calibrate, ConvergesOnTheTargetsOfAnAnalyticModel) {
  AnalyticEvaluator ev;
  CalibrationOptions opt;
  opt.out_dir = FreshDir("converges");
  CalibrationOutcome out;
  ASSERT_TRUE(RunCalibration(Spec(80), &ev, opt, &out).ok());
  ASSERT_GE(out.best, 0);
  const EvaluationRecord& best = out.evaluations[out.best];
  EXPECT_NEAR(best.x[0], 0.6, 0.01);
  EXPECT_NEAR(best.x[1], 0.4, 0.01);
  EXPECT_NEAR(best.mean[1], 40.0, 1.0);
  EXPECT_DOUBLE_EQ(best.sd[1], std::sqrt(2.0));  // the seed scatter of b
  EXPECT_EQ(Lines(opt.out_dir + "/calibration.csv").size(), out.evaluations.size() + 1);
  for (const char* f : {"calibration.json", "calibration_objective.svg", "calibration_targets.svg"})
    EXPECT_TRUE(fs::exists(fs::path(opt.out_dir) / f)) << f;
}

TEST(Calibrate, TheFirstPointIsTheInitialOneAndAMissingObservableIsPenalised) {
  AnalyticEvaluator ev;
  CalibrationOptions opt;
  opt.out_dir = FreshDir("penalty");
  CalibrationOutcome out;
  ASSERT_TRUE(RunCalibration(Spec(1), &ev, opt, &out).ok());
  ASSERT_EQ(out.evaluations.size(), 1u);
  EXPECT_EQ(out.evaluations[0].x, (std::vector<double>{0.25, 1.0}));
  EXPECT_EQ(out.evaluations[0].missing[2], 2);           // x0 = 0.25: c not produced on either seed
  EXPECT_DOUBLE_EQ(out.evaluations[0].residual[2], 10.0);
}

TEST(Calibrate, AResumeReplaysTheLogAndContinuesAsAnUninterruptedRun) {
  AnalyticEvaluator whole;
  CalibrationOptions opt;
  opt.out_dir = FreshDir("whole");
  CalibrationOutcome all;
  ASSERT_TRUE(RunCalibration(Spec(14), &whole, opt, &all).ok());

  AnalyticEvaluator first, second;
  opt.out_dir = FreshDir("resumed");
  CalibrationOutcome part;
  ASSERT_TRUE(RunCalibration(Spec(6), &first, opt, &part).ok());
  ASSERT_TRUE(RunCalibration(Spec(14), &second, opt, &part).ok());  // a larger budget may be given
  EXPECT_EQ(part.replayed, 6);
  EXPECT_EQ(first.calls + second.calls, whole.calls);
  const std::string whole_log = (fs::path(::testing::TempDir()) / "calibrate_test_whole" / "calibration.csv").string();
  EXPECT_EQ(Lines(opt.out_dir + "/calibration.csv"), Lines(whole_log));  // the same points, the same values
}

TEST(Calibrate, ATornLastLineIsDroppedAndMeasuredAgain) {
  AnalyticEvaluator first, second;
  CalibrationOptions opt;
  opt.out_dir = FreshDir("torn");
  CalibrationOutcome out;
  ASSERT_TRUE(RunCalibration(Spec(4), &first, opt, &out).ok());
  std::vector<std::string> lines = Lines(opt.out_dir + "/calibration.csv");
  {
    std::ofstream f(opt.out_dir + "/calibration.csv", std::ios::trunc);
    for (size_t k = 0; k + 1 < lines.size(); ++k) f << lines[k] << "\n";
    f << lines.back().substr(0, lines.back().size() / 2);  // a kill mid-write
  }
  ASSERT_TRUE(RunCalibration(Spec(4), &second, opt, &out).ok());
  EXPECT_EQ(out.replayed, 3);
  EXPECT_EQ(second.calls, 1);
  EXPECT_EQ(Lines(opt.out_dir + "/calibration.csv"), lines);
}

TEST(Calibrate, RefusesToResumeAnotherSpecsDirectory) {
  AnalyticEvaluator ev;
  CalibrationOptions opt;
  opt.out_dir = FreshDir("other");
  CalibrationOutcome out;
  ASSERT_TRUE(RunCalibration(Spec(2), &ev, opt, &out).ok());
  CalibrationSpec other = Spec(2);
  other.source_json = R"({"name": "another"})";
  const Status s = RunCalibration(other, &ev, opt, &out);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("another spec"), std::string::npos) << s.message();
}

TEST(Calibrate, StopsAtTheWallTimeBudget) {
  AnalyticEvaluator ev;
  ev.wall_per_call = 10.0;
  CalibrationSpec spec = Spec(50);
  spec.budget.max_wall_s = 25.0;
  CalibrationOptions opt;
  opt.out_dir = FreshDir("wall");
  CalibrationOutcome out;
  ASSERT_TRUE(RunCalibration(spec, &ev, opt, &out).ok());
  EXPECT_EQ(ev.calls, 3);
  EXPECT_EQ(out.stop_reason, "max_wall_s");
}

TEST(Calibrate, AnObservableNoRunHasStopsWithTheSpecsError) {
  AnalyticEvaluator ev;
  ev.spec_error = "targets[0].observable: summary.json has no key \"a\"";
  CalibrationOptions opt;
  opt.out_dir = FreshDir("spec_error");
  CalibrationOutcome out;
  const Status s = RunCalibration(Spec(5), &ev, opt, &out);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(ev.calls, 1);
  EXPECT_EQ(Lines(opt.out_dir + "/calibration.csv").size(), 1u);  // nothing logged as measured
}

TEST(Calibrate, ACancelStopsBeforeTheNextEvaluation) {
  AnalyticEvaluator ev;
  std::atomic<bool> cancel{false};
  CalibrationOptions opt;
  opt.out_dir = FreshDir("cancel");
  opt.cancel = &cancel;
  opt.on_evaluation = [&](const EvaluationRecord& r, bool) {
    if (r.index == 1) cancel = true;
  };
  CalibrationOutcome out;
  ASSERT_TRUE(RunCalibration(Spec(20), &ev, opt, &out).ok());
  EXPECT_EQ(ev.calls, 2);
  EXPECT_EQ(out.stop_reason, "cancelled");
}

}  // namespace
}  // namespace mudcrack
