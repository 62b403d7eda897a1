// Tests for engine/src/case_validation.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mudcrack/case.h"
#include "mudcrack/case_fields.h"
#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

class CaseValidationTest : public ::testing::Test {
 protected:
  // A complete, valid drying case (CaseSpec defaults plus the tables defaults leave empty).
  static CaseSpec Valid() {
    CaseSpec c;
    c.evaporation.rate_mm_per_h = {{0.0, 30.0, 60.0}, {0.18, 0.18, 0.05}};
    c.bond.young_modulus_kpa = {{13.0, 60.0, 160.0}, {36200.0, 4250.0, 45.0}};
    c.bond.tensile_strength_kpa = {{13.0, 60.0, 160.0}, {217.0, 25.5, 0.27}};
    c.bond.softening_um = {{13.0, 60.0, 160.0}, {10.0, 30.0, 80.0}};
    return c;
  }

  static std::string All(const std::vector<FieldViolation>& problems) {
    std::string s;
    for (const FieldViolation& v : problems) s += "  " + v.field + ": " + v.description + "\n";
    return s;
  }

  static const FieldViolation* Find(const std::vector<FieldViolation>& problems, const std::string& field) {
    for (const FieldViolation& v : problems)
      if (v.field == field) return &v;
    return nullptr;
  }

  // Expects `field` among the problems of c, with every one of `words` in its description.
  static void ExpectProblem(const CaseSpec& c, const std::string& field, const std::vector<std::string>& words = {}) {
    const auto problems = ValidateCase(c);
    const FieldViolation* v = Find(problems, field);
    ASSERT_NE(v, nullptr) << field << " not reported; got:\n" << All(problems);
    for (const std::string& w : words) EXPECT_NE(v->description.find(w), std::string::npos) << v->description;
  }

  // Every number of a valid case, by its proto JSON path: each number field of the field table, and the
  // second x and the first y of each table (Valid() gives every table three points).
  static std::vector<std::pair<std::string, std::function<double&(CaseSpec&)>>> DoubleFields() {
    std::vector<std::pair<std::string, std::function<double&(CaseSpec&)>>> out;
    for (const CaseField& f : CaseFields()) {
      const std::string path(f.path);
      CaseSpec probe;
      const FieldRef ref = FieldOf(probe, f);
      if (std::holds_alternative<double*>(ref)) {
        out.emplace_back(path, [&f](CaseSpec& c) -> double& { return *std::get<double*>(FieldOf(c, f)); });
      } else if (std::holds_alternative<CaseTable*>(ref)) {
        out.emplace_back(path + ".x[1]", [&f](CaseSpec& c) -> double& { return std::get<CaseTable*>(FieldOf(c, f))->x[1]; });
        out.emplace_back(path + ".y[0]", [&f](CaseSpec& c) -> double& { return std::get<CaseTable*>(FieldOf(c, f))->y[0]; });
      }
    }
    return out;
  }
};

TEST_F(CaseValidationTest, TheNumberFieldsUnderTestIncludeEveryKind) {
  std::vector<std::string> paths;
  for (const auto& [path, field] : DoubleFields()) paths.push_back(path);
  for (const char* p : {"resolution", "hydraulics.n", "bond.softening_um.x[1]", "evaporation.rate_mm_per_h.y[0]",
                        "stop.max_wall_s"})
    EXPECT_NE(std::find(paths.begin(), paths.end(), p), paths.end()) << p;
  EXPECT_GT(paths.size(), 60u);
}

TEST_F(CaseValidationTest, AValidCaseHasNoProblems) {
  const auto problems = ValidateCase(Valid());
  EXPECT_TRUE(problems.empty()) << All(problems);
}

TEST_F(CaseValidationTest, EveryPresetIsValid) {
  ASSERT_FALSE(Presets().empty());
  for (const PresetInfo& p : Presets()) {
    CaseSpec c;
    ASSERT_TRUE(GetPreset(p.name, &c).ok()) << p.name;
    const auto problems = ValidateCase(c);
    EXPECT_TRUE(problems.empty()) << "preset " << p.name << ":\n" << All(problems);
  }
}

TEST_F(CaseValidationTest, NotANumberIsRefusedInEveryDoubleField) {
  for (const auto& [path, field] : DoubleFields()) {
    CaseSpec c = Valid();
    field(c) = std::numeric_limits<double>::quiet_NaN();
    ExpectProblem(c, path, {"nan"});
  }
}

TEST_F(CaseValidationTest, InfinityIsRefusedInEveryDoubleField) {
  for (const auto& [path, field] : DoubleFields()) {
    CaseSpec c = Valid();
    field(c) = std::numeric_limits<double>::infinity();
    ExpectProblem(c, path);
  }
}

TEST_F(CaseValidationTest, EveryInvalidFieldIsReportedAtOnce) {
  CaseSpec c = Valid();
  c.scene = "melting";
  c.fidelity = "best";
  c.threads = -1;
  c.geometry.mould = "hexagonal";
  c.geometry.dimension = 4;
  c.soil.specific_gravity = 0.5;
  c.hydraulics.n = 0.9;
  c.hydraulics.alpha_unit = "1/Pa";
  c.hydraulics.law = "darcy";
  c.bond.law = "glue";
  c.bond.break_damage = 1.0;
  c.contact.law = "velcro";
  c.contact.friction = -0.1;
  c.motion.relaxation = "sleep";
  c.motion.relax_max_steps = 0;
  c.output.sample_every_h = 0.0;
  c.output.snapshot_w_pct = {100.0, -5.0};
  c.stop.max_wall_s = -1.0;
  const auto problems = ValidateCase(c);
  for (const char* f : {"scene", "fidelity", "threads", "geometry.mould", "geometry.dimension", "soil.specific_gravity",
                        "hydraulics.n", "hydraulics.alpha_unit", "hydraulics.law", "bond.law", "bond.break_damage",
                        "contact.law", "contact.friction", "motion.relaxation", "motion.relax_max_steps",
                        "output.sample_every_h", "output.snapshot_w_pct[1]", "stop.max_wall_s"})
    EXPECT_NE(Find(problems, f), nullptr) << f << " not reported; got:\n" << All(problems);
  EXPECT_EQ(problems.size(), 18u) << All(problems);
}

TEST_F(CaseValidationTest, DescriptionsGiveTheAllowedRangeAndTheValue) {
  CaseSpec c = Valid();
  c.hydraulics.n = 0.9;
  ExpectProblem(c, "hydraulics.n", {"(1, 20]", "0.9"});
  c = Valid();
  c.geometry.height_mm = -2.0;
  ExpectProblem(c, "geometry.height_mm", {"(0, 10000] mm", "-2"});
}

TEST_F(CaseValidationTest, NamesMustBeOneOfTheAllowedAndTheMessageListsThem) {
  CaseSpec c = Valid();
  c.scene = "melting";
  ExpectProblem(c, "scene", {"\"drying\"", "\"melting\""});
  c = Valid();
  c.hydraulics.alpha_unit = "1/Pa";
  ExpectProblem(c, "hydraulics.alpha_unit", {"\"1/m\"", "\"1/kPa\"", "\"1/cm\""});
  c = Valid();
  c.hydraulics.law = "darcy";
  ExpectProblem(c, "hydraulics.law", {"\"van-genuchten\"", "\"constant\""});
  c = Valid();
  c.geometry.mould = "hexagonal";
  ExpectProblem(c, "geometry.mould", {"\"rectangular\"", "\"circular\""});
  c = Valid();
  c.bond.law = "glue";
  ExpectProblem(c, "bond.law", {"\"cohesive-frictional\""});
  c = Valid();
  c.contact.law = "cohesive-frictional";  // a bond law is no law for unbonded pairs
  ExpectProblem(c, "contact.law", {"\"linear-coulomb\""});
  c = Valid();
  c.preset = "no-such-preset";
  ExpectProblem(c, "preset", {Presets().front().name});
}

TEST_F(CaseValidationTest, HydraulicSchemeMustBeExplicitOrImplicit) {
  CaseSpec c = Valid();
  EXPECT_EQ(c.hydraulics.scheme, "explicit");
  c.hydraulics.scheme = "implicit";
  EXPECT_TRUE(ValidateCase(c).empty()) << All(ValidateCase(c));
  c.hydraulics.scheme = "crank";
  ExpectProblem(c, "hydraulics.scheme", {"\"explicit\"", "\"implicit\"", "\"crank\""});
}

TEST_F(CaseValidationTest, DimensionMustBeTwoOrThree) {
  for (int d : {0, 1, 4, -3}) {
    CaseSpec c = Valid();
    c.geometry.dimension = d;
    ExpectProblem(c, "geometry.dimension");
  }
  CaseSpec c = Valid();
  c.geometry.dimension = 2;
  EXPECT_TRUE(ValidateCase(c).empty()) << All(ValidateCase(c));
}

TEST_F(CaseValidationTest, DefaultsWithoutTablesReportEachEmptyTable) {
  const auto problems = ValidateCase(CaseSpec{});
  for (const char* f : {"evaporation.rate_mm_per_h", "bond.young_modulus_kpa", "bond.tensile_strength_kpa",
                        "bond.softening_um"}) {
    const FieldViolation* v = Find(problems, f);
    ASSERT_NE(v, nullptr) << f << "\n" << All(problems);
    EXPECT_NE(v->description.find("empty"), std::string::npos);
  }
  EXPECT_EQ(problems.size(), 4u) << All(problems);
}

TEST_F(CaseValidationTest, TablesOnlyNeededByStagesThatRunMayBeEmpty) {
  CaseSpec c = Valid();
  c.coupling.mechanics = false;
  c.bond.young_modulus_kpa = {};
  c.bond.tensile_strength_kpa = {};
  c.bond.softening_um = {};
  EXPECT_TRUE(ValidateCase(c).empty()) << All(ValidateCase(c));
  c = Valid();
  c.coupling.hydraulics = false;
  c.evaporation.rate_mm_per_h = {};
  EXPECT_TRUE(ValidateCase(c).empty()) << All(ValidateCase(c));
}

TEST_F(CaseValidationTest, TableXMustBeStrictlyIncreasing) {
  CaseSpec c = Valid();
  c.bond.softening_um.x = {13.0, 13.0, 10.0};
  const auto problems = ValidateCase(c);
  EXPECT_NE(Find(problems, "bond.softening_um.x[1]"), nullptr) << All(problems);
  EXPECT_NE(Find(problems, "bond.softening_um.x[2]"), nullptr) << All(problems);
  EXPECT_NE(Find(problems, "bond.softening_um.x[1]")->description.find("strictly increasing"), std::string::npos);
}

TEST_F(CaseValidationTest, TableColumnsMustHaveTheSameLength) {
  CaseSpec c = Valid();
  c.bond.young_modulus_kpa.y.pop_back();
  ExpectProblem(c, "bond.young_modulus_kpa.y", {"3", "2"});
}

TEST_F(CaseValidationTest, TableValuesOutsideTheirRangeAreRefused) {
  CaseSpec c = Valid();
  c.bond.young_modulus_kpa.y[1] = 0.0;
  c.bond.tensile_strength_kpa.y[2] = -1.0;
  c.bond.softening_um.x[0] = -5.0;
  c.evaporation.rate_mm_per_h.y[0] = -0.1;
  c.evaporation.rate_mm_per_h.x[0] = -1.0;
  const auto problems = ValidateCase(c);
  for (const char* f : {"bond.young_modulus_kpa.y[1]", "bond.tensile_strength_kpa.y[2]", "bond.softening_um.x[0]",
                        "evaporation.rate_mm_per_h.y[0]", "evaporation.rate_mm_per_h.x[0]"})
    EXPECT_NE(Find(problems, f), nullptr) << f << "\n" << All(problems);
}

TEST_F(CaseValidationTest, RadiiMustBeOrderedAndWithinAFactorOfFive) {
  CaseSpec c = Valid();
  c.geometry.r_min_mm = 0.8;
  c.geometry.r_max_mm = 0.7;
  ExpectProblem(c, "geometry.r_max_mm", {"r_min_mm"});
  c = Valid();
  c.geometry.r_min_mm = 0.1;
  c.geometry.r_max_mm = 0.6;
  ExpectProblem(c, "geometry.r_max_mm", {"5"});
  c.geometry.r_max_mm = 0.5;
  EXPECT_TRUE(ValidateCase(c).empty()) << All(ValidateCase(c));
}

TEST_F(CaseValidationTest, AResolutionThatWouldNeedTooManyParticlesIsRefused) {
  CaseSpec c = Valid();
  c.resolution = 20.0;  // 8000× the paper's ~1e5 particles
  ExpectProblem(c, "resolution", {"particles"});
  c.resolution = 0.01;
  ExpectProblem(c, "resolution", {"[0.05, 100]"});
}

TEST_F(CaseValidationTest, ALayerThinnerThanOneParticleIsRefused) {
  CaseSpec c = Valid();
  c.geometry.height_mm = 1.0;  // the largest particle is 1.4 mm across
  ExpectProblem(c, "geometry.height_mm", {"1.4"});
  c.resolution = 2.0;  // half-size particles fit
  EXPECT_TRUE(ValidateCase(c).empty()) << All(ValidateCase(c));
}

TEST_F(CaseValidationTest, ShrinkageThatWouldMakeParticlesVanishIsRefused) {
  CaseSpec c = Valid();
  c.soil.shrinkage_coefficient = 0.01;  // 0.01 × (159.6 − 13) = 1.47
  ExpectProblem(c, "soil.shrinkage_coefficient", {"1.466"});
}

TEST_F(CaseValidationTest, ResidualWaterContentMustBeBelowSaturation) {
  CaseSpec c = Valid();
  c.hydraulics.theta_r = 0.85;
  ExpectProblem(c, "hydraulics.theta_r", {"theta_s"});
}

TEST_F(CaseValidationTest, TheConstantLawNeedsAPositiveDiffusivity) {
  CaseSpec c = Valid();
  c.hydraulics.law = "constant";
  ExpectProblem(c, "hydraulics.constant_diffusivity_mm2_per_h");
  c.hydraulics.constant_diffusivity_mm2_per_h = 0.5;
  EXPECT_TRUE(ValidateCase(c).empty()) << All(ValidateCase(c));
}

TEST_F(CaseValidationTest, ThreadsMustNotBeNegative) {
  CaseSpec c = Valid();
  c.threads = -2;
  ExpectProblem(c, "threads");
  c.threads = 0;
  EXPECT_TRUE(ValidateCase(c).empty());
}

TEST_F(CaseValidationTest, ADryingRunWithoutAStopCriterionIsRefused) {
  CaseSpec c = Valid();
  c.stop = {0.0, 0.0, 0.0};
  ExpectProblem(c, "stop.end_time_h", {"at least one"});
  c.stop.end_w_pct = 40.0;
  EXPECT_TRUE(ValidateCase(c).empty());
  c.stop.end_w_pct = 170.0;  // above w0: the run would end before it began
  ExpectProblem(c, "stop.end_w_pct", {"159.6"});
}

TEST_F(CaseValidationTest, ARadiusRampMustBeNonNegativeAndShorterThanTheRelaxationStepCapAsTheFidelityMakesThem) {
  CaseSpec c = Valid();
  c.coupling.radius_ramp_steps = -1;
  ExpectProblem(c, "coupling.radius_ramp_steps", {"[0, 1000000]", "-1"});
  c.motion.relax_max_steps = 500;
  c.coupling.radius_ramp_steps = 500;  // the relaxation could never end after its ramp
  ExpectProblem(c, "coupling.radius_ramp_steps", {"motion.relax_max_steps", "500"});
  c.coupling.radius_ramp_steps = 100;
  EXPECT_TRUE(ValidateCase(c).empty());
  // both as the fidelity makes them: quick's ramp is a quarter under half the cap, reference's cap 20×
  c.motion.relax_max_steps = 600;
  c.coupling.radius_ramp_steps = 800;
  c.fidelity = "quick";  // a ramp of 200 under 300
  EXPECT_TRUE(ValidateCase(c).empty());
  c.coupling.radius_ramp_steps = 1400;  // 350 under 300
  ExpectProblem(c, "coupling.radius_ramp_steps", {"fidelity quick", "350", "300"});
  c.fidelity = "reference";  // 350 under 12000
  EXPECT_TRUE(ValidateCase(c).empty());
}

TEST_F(CaseValidationTest, AFireRestartIsANonNegativeStepCount) {
  CaseSpec c = Valid();
  c.motion.fire_restart_steps = -3;
  ExpectProblem(c, "motion.fire_restart_steps", {"[0, 1000000]", "-3"});
  c.motion.fire_restart_steps = 20;
  EXPECT_TRUE(ValidateCase(c).empty());
}

TEST_F(CaseValidationTest, AtLeastOneOfHydraulicsAndMechanicsMustRun) {
  CaseSpec c = Valid();
  c.coupling.hydraulics = false;
  c.coupling.mechanics = false;
  ExpectProblem(c, "coupling.mechanics");
}

TEST_F(CaseValidationTest, TheYieldSurfaceLimitsTheFrictionCoefficient) {
  CaseSpec c = Valid();
  c.bond.tan_friction = 1.2;
  ExpectProblem(c, "bond.tan_friction", {"[0, 1]"});
}

}  // namespace
}  // namespace mudcrack
