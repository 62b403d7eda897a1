// ValidateCalibration and CaseAtPoint: every problem of a spec by its JSON path; the case a run measures.
#include <gtest/gtest.h>

#include <cmath>

#include "mudcrack/calibration.h"
#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

CalibrationSpec DemoSpec() {
  CalibrationSpec spec;
  CalibrationParameter strength;
  strength.name = "strength";
  strength.table_scale = "bond.tensile_strength_kpa";
  strength.lower = 0.5, strength.upper = 4.0, strength.initial = 1.0;
  strength.scale = ParameterScale::kLog;
  CalibrationParameter mould;
  mould.name = "mould";
  mould.field = "bond.mould_strength_factor";
  mould.lower = 0.2, mould.upper = 1.0, mould.initial = std::nan("");
  spec.parameters = {strength, mould};
  CalibrationExperiment e;
  e.name = "demo";
  EXPECT_TRUE(GetPreset("demo", &e.base).ok());
  e.seeds = 2;
  spec.experiments = {e};
  CalibrationTarget t;
  t.name = "macro_w";
  t.experiment = "demo";
  t.observable = "summary.first_macro_crack.w_mean_pct";
  t.value = 145, t.tolerance = 2;
  spec.targets = {t};
  return spec;
}

bool HasProblem(const std::vector<FieldViolation>& problems, const std::string& field, const std::string& text = "") {
  for (const FieldViolation& v : problems)
    if (v.field == field && v.description.find(text) != std::string::npos) return true;
  return false;
}

TEST(CalibrationSpec, ADemoSpecIsValid) { EXPECT_TRUE(ValidateCalibration(DemoSpec()).empty()); }

TEST(CalibrationSpec, ReportsEveryProblemByItsPath) {
  CalibrationSpec spec = DemoSpec();
  spec.parameters[0].table_scale = "bond.stiffness_ratio";  // a number, not a table
  spec.parameters[1].field = "bond.no_such_field";
  spec.parameters.push_back(spec.parameters[0]);             // same name twice
  spec.parameters[2].lower = 5.0;                            // above upper
  spec.experiments[0].seeds = 0;
  spec.targets[0].experiment = "sr1";
  spec.targets[0].tolerance = 0;
  spec.targets[0].observable = "first_macro_crack";
  spec.algorithm = "gradient-descent";
  spec.budget.max_evaluations = 0;
  const std::vector<FieldViolation> p = ValidateCalibration(spec);
  EXPECT_TRUE(HasProblem(p, "parameters[0].table_scale", "not a case table")) << p.size();
  EXPECT_TRUE(HasProblem(p, "parameters[1].field", "no case field \"bond.no_such_field\""));
  EXPECT_TRUE(HasProblem(p, "parameters[2].name", "names another parameter"));
  EXPECT_TRUE(HasProblem(p, "parameters[2].upper", "greater than lower"));
  EXPECT_TRUE(HasProblem(p, "experiments[0].seeds", "[1, 100]"));
  EXPECT_TRUE(HasProblem(p, "targets[0].experiment", "no experiment \"sr1\""));
  EXPECT_TRUE(HasProblem(p, "targets[0].tolerance", "> 0"));
  EXPECT_TRUE(HasProblem(p, "targets[0].observable", "allowed:"));
  EXPECT_TRUE(HasProblem(p, "algorithm", "\"sbplx\""));
  EXPECT_TRUE(HasProblem(p, "budget.max_evaluations"));
}

TEST(CalibrationSpec, ABoundThatTakesAFieldOutOfItsRangeIsNamedOnTheBound) {
  CalibrationSpec spec = DemoSpec();
  spec.parameters[1].field = "bond.break_damage";  // allowed (0, 1)
  spec.parameters[1].lower = 0.5, spec.parameters[1].upper = 1.5;
  const std::vector<FieldViolation> p = ValidateCalibration(spec);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].field, "parameters[1].upper");
  EXPECT_NE(p[0].description.find("bond.break_damage"), std::string::npos) << p[0].description;
}

TEST(CalibrationSpec, TheSeedIsNotAFreeParameter) {
  CalibrationSpec spec = DemoSpec();
  spec.parameters[1].field = "seed";
  EXPECT_TRUE(HasProblem(ValidateCalibration(spec), "parameters[1].field", "seed"));
}

TEST(CalibrationSpec, CaseAtPointSetsFieldsScalesTablesAndTheSeed) {
  const CalibrationSpec spec = DemoSpec();
  const CaseSpec base = spec.experiments[0].base;
  const CaseSpec c = CaseAtPoint(spec, spec.experiments[0], {2.0, 0.8}, 7);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.bond.mould_strength_factor, 0.8);
  ASSERT_EQ(c.bond.tensile_strength_kpa.y.size(), base.bond.tensile_strength_kpa.y.size());
  for (size_t k = 0; k < c.bond.tensile_strength_kpa.y.size(); ++k)
    EXPECT_EQ(c.bond.tensile_strength_kpa.y[k], 2.0 * base.bond.tensile_strength_kpa.y[k]);
  EXPECT_EQ(c.bond.tensile_strength_kpa.x, base.bond.tensile_strength_kpa.x);
  EXPECT_EQ(c.bond.young_modulus_kpa, base.bond.young_modulus_kpa);  // other tables untouched
}

}  // namespace
}  // namespace mudcrack
