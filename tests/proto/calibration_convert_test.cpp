// ResolveCalibration: a spec file's JSON checked against mudcrack.v1.Calibration, defaults, the
// experiments' cases resolved, every problem with its path in one pass.
#include "calibration_convert.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mudcrack {
namespace {

const char* kSpec = R"({
  "name": "sr1-milestones",
  "parameters": [{"name": "strength", "table_scale": "bond.tensile_strength_kpa", "lower": 0.5, "upper": 4, "scale": "log"}],
  "experiments": [{"name": "sr1", "case": {"preset": "sr1", "fidelity": "quick"}, "set": ["resolution=0.5"], "seeds": 3}],
  "targets": [{"name": "macro_w", "experiment": "sr1", "observable": "summary.first_macro_crack.w_mean_pct",
               "value": 124.2, "tolerance": 5}]
})";

bool Has(const std::vector<FieldViolation>& p, const std::string& field, const std::string& text) {
  for (const FieldViolation& v : p)
    if (v.field == field && v.description.find(text) != std::string::npos) return true;
  return false;
}

TEST(CalibrationConvert, ResolvesASpecWithItsDefaultsAndItsExperimentsCase) {
  CalibrationSpec spec;
  std::vector<FieldViolation> problems;
  ASSERT_TRUE(ResolveCalibration(kSpec, ".", &spec, &problems).ok()) << (problems.empty() ? "" : problems[0].description);
  EXPECT_EQ(spec.algorithm, "sbplx");
  EXPECT_EQ(spec.budget.max_evaluations, 20);
  EXPECT_EQ(spec.initial_step, 0.25);
  EXPECT_EQ(spec.parameters[0].scale, ParameterScale::kLog);
  EXPECT_TRUE(std::isnan(spec.parameters[0].initial));
  EXPECT_EQ(spec.experiments[0].seeds, 3);
  EXPECT_EQ(spec.experiments[0].base.preset, "sr1");
  EXPECT_EQ(spec.experiments[0].base.fidelity, "quick");
  EXPECT_EQ(spec.experiments[0].base.resolution, 0.5);
  EXPECT_EQ(spec.targets[0].weight, 1.0);
  EXPECT_EQ(spec.targets[0].missing_penalty, 10.0);
  EXPECT_NE(spec.source_json.find("sr1-milestones"), std::string::npos);
}

TEST(CalibrationConvert, ReportsSchemaCaseAndSpecProblemsInOnePass) {
  const char* bad = R"({
    "parameters": [{"name": "strength", "table_scale": "bond.tensile_strength_kpa", "lower": 0.5, "upper": 4, "scale": "cubic"}],
    "experiments": [{"name": "sr1", "case": {"preset": "sr1", "hydraulics": {"n": 0.5}}, "seeds": 1}],
    "targets": [{"name": "macro_w", "experiment": "sr2", "observable": "summary.first_macro_crack.w_mean_pct", "value": 124.2, "tolerance": 5}]
  })";
  CalibrationSpec spec;
  std::vector<FieldViolation> problems;
  EXPECT_FALSE(ResolveCalibration(bad, ".", &spec, &problems).ok());
  EXPECT_TRUE(Has(problems, "parameters[0].scale", "\"linear\", \"log\""));
  EXPECT_TRUE(Has(problems, "experiments[0].case.hydraulics.n", "(1, 20]")) << problems.size();
  EXPECT_TRUE(Has(problems, "targets[0].experiment", "no experiment \"sr2\""));
}

TEST(CalibrationConvert, UnknownFieldsAndMalformedJsonAreNamed) {
  CalibrationSpec spec;
  std::vector<FieldViolation> problems;
  EXPECT_FALSE(ResolveCalibration(R"({"paramters": []})", ".", &spec, &problems).ok());
  EXPECT_TRUE(Has(problems, "paramters", "unknown field"));
  EXPECT_FALSE(ResolveCalibration("{\"name\": ", ".", &spec, &problems).ok());
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].description.find("line"), std::string::npos) << problems[0].description;
}

TEST(CalibrationConvert, AnExperimentNeedsExactlyOneOfCaseAndCaseFile) {
  const char* both = R"({"parameters": [{"name": "m", "field": "bond.mould_strength_factor", "lower": 0.1, "upper": 1}],
    "experiments": [{"name": "e", "case": {"preset": "demo"}, "case_file": "x.json"}],
    "targets": [{"name": "t", "experiment": "e", "observable": "summary.final.blocks", "value": 2, "tolerance": 1}]})";
  CalibrationSpec spec;
  std::vector<FieldViolation> problems;
  EXPECT_FALSE(ResolveCalibration(both, ".", &spec, &problems).ok());
  EXPECT_TRUE(Has(problems, "experiments[0].case", "exactly one of case"));
}

}  // namespace
}  // namespace mudcrack
