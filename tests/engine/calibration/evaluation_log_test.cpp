// calibration.csv: rows read back exactly (values, missing seeds, failures with commas and quotes).
#include "calibration/evaluation_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mudcrack {
namespace {

CalibrationSpec Spec() {
  CalibrationSpec spec;
  spec.parameters = {{"strength", "", "bond.tensile_strength_kpa", 0.1, 10, NAN, ParameterScale::kLog}};
  spec.targets = {{"macro_w", "sr1", "summary.first_macro_crack.w_mean_pct", 124.2, 5, 1, 10}};
  return spec;
}

TEST(EvaluationLog, RowsReadBackBitForBitWithTheirMissingSeedsAndFailures) {
  const CalibrationSpec spec = Spec();
  Measurement m;
  m.per_seed = {{0.1 + 0.2, std::nullopt, 1.0 / 3.0}};
  m.failures = {"sr1 seed 2: the run failed: unstable, \"particle 7\""};
  m.wall_s = 12.25;
  const EvaluationRecord r = ScoreMeasurement(spec, 0, {std::exp(0.3)}, m);
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "evaluation_log_test.csv").string();
  std::filesystem::remove(path);
  {
    std::unique_ptr<EvaluationLog> log;
    ASSERT_TRUE(EvaluationLog::Open(path, spec, {}, &log).ok());
    ASSERT_TRUE(log->Append(r).ok());
  }
  std::vector<EvaluationRecord> rows;
  ASSERT_TRUE(ReadEvaluationLog(path, spec, &rows).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].x, r.x);
  EXPECT_EQ(rows[0].objective, r.objective);
  EXPECT_EQ(rows[0].mean, r.mean);
  EXPECT_EQ(rows[0].sd, r.sd);
  EXPECT_EQ(rows[0].missing, r.missing);
  EXPECT_EQ(rows[0].measurement.per_seed, m.per_seed);
  EXPECT_EQ(rows[0].failures, r.failures);
  EXPECT_EQ(rows[0].wall_s, 12.25);
}

TEST(EvaluationLog, ALogOfAnotherSpecIsRefusedNamingTheColumn) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "evaluation_log_other.csv").string();
  std::filesystem::remove(path);
  std::unique_ptr<EvaluationLog> log;
  ASSERT_TRUE(EvaluationLog::Open(path, Spec(), {}, &log).ok());
  log.reset();
  CalibrationSpec other = Spec();
  other.parameters[0].name = "stiffness";
  std::vector<EvaluationRecord> rows;
  const Status s = ReadEvaluationLog(path, other, &rows);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("\"strength\" where this spec has \"stiffness\""), std::string::npos) << s.message();
}

// A calibration.csv as the logs before the shared CSV helper (io/csv.h) wrote it: a resume reads it and
// rewrites it byte for byte.
TEST(EvaluationLog, ALogWrittenBeforeTheSharedCsvHelperIsReplayedAndRewrittenByteForByte) {
  const std::string old_log =
      "evaluation,objective,wall_s,strength,macro_w,macro_w_sd,macro_w_missing,macro_w_residual,macro_w_seeds,failures\n"
      "0,1.25,12.25,1.3498588075760032,0.30000000000000004,0.5,1,-0.75,0.30000000000000004;na;0.33333333333333331,"
      "\"sr1 seed 2: the run failed: unstable, \"\"particle 7\"\"\"\n"
      "1,4,3.5,2,120,,0,-0.75,120,\"\"\n";
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "evaluation_log_old.csv").string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << old_log;
  std::vector<EvaluationRecord> rows;
  ASSERT_TRUE(ReadEvaluationLog(path, Spec(), &rows).ok());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].failures, "sr1 seed 2: the run failed: unstable, \"particle 7\"");
  EXPECT_EQ(rows[0].measurement.per_seed[0][2], 1.0 / 3.0);
  EXPECT_TRUE(std::isnan(rows[1].sd[0]));
  EXPECT_EQ(rows[1].failures, "");
  std::unique_ptr<EvaluationLog> log;
  ASSERT_TRUE(EvaluationLog::Open(path, Spec(), rows, &log).ok());  // what a resume does
  log.reset();
  std::ifstream in(path, std::ios::binary);
  std::stringstream rewritten;
  rewritten << in.rdbuf();
  EXPECT_EQ(rewritten.str(), old_log);
}

}  // namespace
}  // namespace mudcrack
