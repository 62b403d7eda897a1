// Tests for proto/convert/case_resolve.cpp (and the schema checks of proto/convert/case_json_schema.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "case_convert.h"
#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

using nlohmann::json;

class CaseResolveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(Presets().empty()) << "no presets registered";
    preset_name_ = Presets().front().name;
    ASSERT_TRUE(GetPreset(preset_name_, &preset_).ok());
    preset_.preset = preset_name_;
  }

  // Resolves and expects success.
  CaseSpec Resolve(const std::string& text, const std::vector<std::string>& overrides = {}) {
    CaseSpec c;
    std::vector<FieldViolation> problems;
    const Status s = ResolveCase(text, overrides, &c, &problems);
    EXPECT_TRUE(s.ok()) << s.ToString();
    EXPECT_TRUE(problems.empty());
    return c;
  }

  // Resolves and expects failure; returns the problems.
  std::vector<FieldViolation> Problems(const std::string& text, const std::vector<std::string>& overrides = {}) {
    CaseSpec c;
    std::vector<FieldViolation> problems;
    const Status s = ResolveCase(text, overrides, &c, &problems);
    EXPECT_FALSE(s.ok());
    EXPECT_FALSE(problems.empty());
    return problems;
  }

  static const FieldViolation* Find(const std::vector<FieldViolation>& problems, const std::string& field) {
    for (const FieldViolation& v : problems)
      if (v.field == field) return &v;
    return nullptr;
  }

  static std::string All(const std::vector<FieldViolation>& problems) { return FormatViolations(problems); }

  std::string WithPreset(const std::string& fields) const {
    return "{\"preset\": \"" + preset_name_ + "\"" + (fields.empty() ? "" : ", " + fields) + "}";
  }

  std::string preset_name_;
  CaseSpec preset_;
};

TEST_F(CaseResolveTest, AnEmptyObjectGivesTheDefaults) {
  EXPECT_EQ(CaseToJson(Resolve("{}")), CaseToJson(CaseSpec{}));
}

TEST_F(CaseResolveTest, APresetAloneGivesThePreset) {
  EXPECT_EQ(CaseToJson(Resolve(WithPreset(""))), CaseToJson(preset_));
}

TEST_F(CaseResolveTest, AbsentFieldsKeepThePresetsValues) {
  const CaseSpec c = Resolve(WithPreset(R"("soil": {"w0_pct": 121.5})"));
  CaseSpec expected = preset_;
  expected.soil.w0_pct = 121.5;
  EXPECT_EQ(CaseToJson(c), CaseToJson(expected));
}

TEST_F(CaseResolveTest, PresentFieldsWinOverThePresetEvenWhenZeroOrFalse) {
  const CaseSpec c = Resolve(WithPreset(
      R"("stop": {"end_time_h": 0, "end_w_pct": 0}, "coupling": {"hydraulics": false, "mechanics": false},
         "output": {"png": false, "hdf5": false, "snapshot_w_pct": []}, "contact": {"mould_friction": 0},
         "motion": {"gravity_m_per_s2": 0}, "scene": "", "evaporation": {"enabled": false})"));
  EXPECT_EQ(c.stop.end_time_h, 0.0);
  EXPECT_EQ(c.stop.end_w_pct, 0.0);
  EXPECT_FALSE(c.coupling.hydraulics);
  EXPECT_FALSE(c.coupling.mechanics);
  EXPECT_FALSE(c.output.png);
  EXPECT_FALSE(c.output.hdf5);
  EXPECT_TRUE(c.output.snapshot_w_pct.empty());
  EXPECT_EQ(c.contact.mould_friction, 0.0);
  EXPECT_EQ(c.motion.gravity_m_per_s2, 0.0);
  EXPECT_EQ(c.scene, "");
  EXPECT_FALSE(c.evaporation.enabled);
  EXPECT_EQ(c.preset, preset_name_);
}

TEST_F(CaseResolveTest, WithoutAPresetTheDefaultsAreTheBase) {
  const CaseSpec c = Resolve(R"({"hydraulics": {"n": 1.5}})");
  CaseSpec expected;
  expected.hydraulics.n = 1.5;
  EXPECT_EQ(CaseToJson(c), CaseToJson(expected));
}

TEST_F(CaseResolveTest, AListInTheCaseReplacesThePresetsListWhole) {
  const CaseSpec c = Resolve(WithPreset(R"("bond": {"softening_um": {"y": [1, 2, 3, 4, 5, 6, 7]}})"));
  EXPECT_EQ(c.bond.softening_um.y, (std::vector<double>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(c.bond.softening_um.x, preset_.bond.softening_um.x);
}

TEST_F(CaseResolveTest, LowerCamelCaseNamesAreAccepted) {
  const CaseSpec c = Resolve(R"({"soil": {"w0Pct": 99}, "geometry": {"rMinMm": 0.3}})");
  EXPECT_EQ(c.soil.w0_pct, 99.0);
  EXPECT_EQ(c.geometry.r_min_mm, 0.3);
}

TEST_F(CaseResolveTest, AFieldGivenUnderBothNamesIsRefused) {
  const auto problems = Problems(R"({"soil": {"w0_pct": 99, "w0Pct": 98}})");
  EXPECT_NE(Find(problems, "soil.w0_pct"), nullptr) << All(problems);
}

TEST_F(CaseResolveTest, SixtyFourBitIntegersAreReadFromNumbersAndStrings) {
  EXPECT_EQ(Resolve(R"({"seed": "18446744073709551615"})").seed, std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(Resolve(R"({"seed": 18446744073709551615})").seed, std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(Resolve(R"({"motion": {"relax_max_steps": "-5"}})").motion.relax_max_steps, -5);
  EXPECT_EQ(Resolve(R"({"threads": 3.0})").threads, 3);
}

TEST_F(CaseResolveTest, UnknownFieldsAreReportedWithTheirPathAndWhatIsAllowed) {
  const auto problems = Problems(R"({"hydraulics": {"nn": 1.3}, "colour": "red"})");
  const FieldViolation* nn = Find(problems, "hydraulics.nn");
  ASSERT_NE(nn, nullptr) << All(problems);
  EXPECT_NE(nn->description.find("unknown field"), std::string::npos);
  EXPECT_NE(nn->description.find("theta_s"), std::string::npos) << nn->description;
  EXPECT_NE(Find(problems, "colour"), nullptr) << All(problems);
}

TEST_F(CaseResolveTest, WrongTypesAreReportedWithTheirPaths) {
  const auto problems = Problems(WithPreset(
      R"("soil": {"w0_pct": "high"}, "coupling": {"hydraulics": 1}, "scene": 3, "geometry": [],
         "output": {"snapshot_w_pct": [100, "x"]}, "threads": 1.5, "seed": -1, "bond": {"softening_um": 7})"));
  for (const char* field : {"soil.w0_pct", "coupling.hydraulics", "scene", "geometry", "output.snapshot_w_pct[1]",
                            "threads", "seed", "bond.softening_um"})
    EXPECT_NE(Find(problems, field), nullptr) << field << " not in:\n" << All(problems);
  EXPECT_EQ(problems.size(), 8u) << All(problems);
  EXPECT_NE(Find(problems, "soil.w0_pct")->description.find("number"), std::string::npos);
  EXPECT_NE(Find(problems, "coupling.hydraulics")->description.find("true or false"), std::string::npos);
}

TEST_F(CaseResolveTest, NullIsRefusedRatherThanSilentlyZeroed) {
  const auto problems = Problems(R"({"stop": {"end_time_h": null}})");
  ASSERT_NE(Find(problems, "stop.end_time_h"), nullptr) << All(problems);
}

TEST_F(CaseResolveTest, NonFiniteNumbersAreRefusedWithTheirPath) {
  const auto problems = Problems(R"({"hydraulics": {"n": "NaN", "alpha": "Infinity"}})");
  EXPECT_NE(Find(problems, "hydraulics.n"), nullptr) << All(problems);
  EXPECT_NE(Find(problems, "hydraulics.alpha"), nullptr) << All(problems);
  const auto overflow = Problems("{\"soil\":\n {\"w0_pct\": 1e999}}");
  EXPECT_NE(All(overflow).find("line 2"), std::string::npos) << All(overflow);
}

TEST_F(CaseResolveTest, MalformedJsonGivesTheLineAndColumn) {
  const auto problems = Problems("{\n  \"soil\": {\"w0_pct\": 120,}\n}");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].field, "");
  EXPECT_NE(problems[0].description.find("line 2"), std::string::npos) << problems[0].description;
  EXPECT_NE(problems[0].description.find("column"), std::string::npos) << problems[0].description;
}

TEST_F(CaseResolveTest, ACaseThatIsNotAnObjectIsRefused) {
  for (const char* text : {"[]", "3", "\"drying\"", "null", ""}) Problems(text);
}

TEST_F(CaseResolveTest, AnUnknownPresetIsReportedWithThePresetNames) {
  const auto problems = Problems(R"({"preset": "no-such-preset"})");
  const FieldViolation* p = Find(problems, "preset");
  ASSERT_NE(p, nullptr) << All(problems);
  EXPECT_NE(p->description.find(preset_name_), std::string::npos) << p->description;

  CaseSpec c;
  const Status s = ResolvePreset("no-such-preset", {}, &c);
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_NE(s.message().find(preset_name_), std::string::npos) << s.message();
}

TEST_F(CaseResolveTest, EveryProblemIsReportedNotJustTheFirst) {
  const auto problems = Problems(R"({"preset": "nope", "soil": {"w0": 1}, "hydraulics": {"n": "x"}})",
                                 {"motion.damping=1", "threads=-1.5", "stop"});
  EXPECT_EQ(problems.size(), 6u) << All(problems);
}

TEST_F(CaseResolveTest, ProblemsOfTheReadablePartAreReportedToo) {
  const auto problems = Problems(WithPreset(R"("hydraulics": {"nn": 1, "n": 0.9}, "geometry": {"dimension": 4})"));
  EXPECT_NE(Find(problems, "hydraulics.nn"), nullptr) << All(problems);
  EXPECT_NE(Find(problems, "hydraulics.n"), nullptr) << All(problems);
  EXPECT_NE(Find(problems, "geometry.dimension"), nullptr) << All(problems);
  EXPECT_EQ(problems.size(), 3u) << All(problems);
}

TEST_F(CaseResolveTest, AFieldThatCouldNotBeReadIsNotAlsoReportedAsInvalid) {
  const auto problems = Problems(WithPreset(R"("bond": {"softening_um": {"x": "many"}}, "threads": -1.5)"));
  EXPECT_EQ(problems.size(), 2u) << All(problems);
}

TEST_F(CaseResolveTest, TheStatusMessageHasOneLinePerProblem) {
  CaseSpec c;
  std::vector<FieldViolation> problems;
  const Status s = ResolveCase(WithPreset(R"("soil": {"a": 1, "b": 2})"), {"x=1"}, &c, &problems);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(std::count(s.message().begin(), s.message().end(), '\n'), 2);
  EXPECT_NE(s.message().find("soil.a: unknown field"), std::string::npos) << s.message();
}

TEST_F(CaseResolveTest, TheOutputIsUntouchedWhenResolvingFails) {
  CaseSpec c;
  c.threads = 5;
  EXPECT_FALSE(ResolveCase(R"({"threads": "many"})", {}, &c).ok());
  EXPECT_EQ(c.threads, 5);
}

TEST_F(CaseResolveTest, OverridesApplyAfterTheCasesFields) {
  const CaseSpec c = Resolve(WithPreset(R"("hydraulics": {"n": 1.5})"), {"hydraulics.n=1.3"});
  EXPECT_EQ(c.hydraulics.n, 1.3);
}

TEST_F(CaseResolveTest, LaterOverridesWinOverEarlierOnes) {
  EXPECT_EQ(Resolve("{}", {"threads=2", "threads=3"}).threads, 3);
}

TEST_F(CaseResolveTest, OverridesSetEveryKindOfField) {
  const CaseSpec c = Resolve(
      "{}", {"scene=column", "hydraulics.alpha_unit=1/kPa", "fidelity=\"quick\"", "geometry.mould = circular",
             "soil.w0_pct=120.5", "coupling.mechanics=false", "output.snapshot_w_pct=[100, 80]",
             "output.crack_map_w_pct=90,70.5", "seed=18446744073709551615", "motion.relax_max_steps=123456789012",
             "bond.softening_um={\"x\": [20, 160], \"y\": [10, 80]}", "bond.softening_um.y[1]=70",
             "geometry.rMinMm=0.4", "stop.end_w_pct=0", "evaporation.rate_mm_per_h.x=", "bond.law=1"});
  EXPECT_EQ(c.scene, "column");
  EXPECT_EQ(c.hydraulics.alpha_unit, "1/kPa");
  EXPECT_EQ(c.fidelity, "quick");
  EXPECT_EQ(c.geometry.mould, "circular");
  EXPECT_EQ(c.soil.w0_pct, 120.5);
  EXPECT_FALSE(c.coupling.mechanics);
  EXPECT_EQ(c.output.snapshot_w_pct, (std::vector<double>{100, 80}));
  EXPECT_EQ(c.output.crack_map_w_pct, (std::vector<double>{90, 70.5}));
  EXPECT_EQ(c.seed, std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(c.motion.relax_max_steps, 123456789012);
  EXPECT_EQ(c.bond.softening_um.x, (std::vector<double>{20, 160}));
  EXPECT_EQ(c.bond.softening_um.y, (std::vector<double>{10, 70}));
  EXPECT_EQ(c.geometry.r_min_mm, 0.4);
  EXPECT_EQ(c.stop.end_w_pct, 0.0);
  EXPECT_TRUE(c.evaporation.rate_mm_per_h.x.empty());
  EXPECT_EQ(c.bond.law, "1");  // a string field takes the text as it is
}

TEST_F(CaseResolveTest, AMessageOverrideMergesIntoTheCurrentValue) {
  const CaseSpec c = Resolve("{}", {R"(stop={"end_w_pct": 20})"});
  EXPECT_EQ(c.stop.end_w_pct, 20.0);
  EXPECT_EQ(c.stop.end_time_h, CaseSpec{}.stop.end_time_h);
}

TEST_F(CaseResolveTest, BadOverridesAreReportedWithTheirPath) {
  const auto problems = Problems(WithPreset(""), {"hydraulics.nn=1", "hydraulics.n=abc", "threads=1.5", "soil.w0_pct.x=1",
                                        "soil.w0_pct[0]=1", "output.snapshot_w_pct[99]=1", "preset=other",
                                        "geometry.dimension=99999999999", "coupling.hydraulics=yes"});
  for (const char* field : {"hydraulics.nn", "hydraulics.n", "threads", "soil.w0_pct", "output.snapshot_w_pct[99]",
                            "preset", "geometry.dimension", "coupling.hydraulics"})
    EXPECT_NE(Find(problems, field), nullptr) << field << " not in:\n" << All(problems);
  EXPECT_EQ(problems.size(), 9u) << All(problems);
  EXPECT_NE(Find(problems, "hydraulics.n")->description.find("hydraulics.n=abc"), std::string::npos);
}

TEST_F(CaseResolveTest, AnOverrideWithoutAnEqualsSignIsRefused) {
  for (const char* o : {"hydraulics.n", "=3", "", "..=1", "a..b=1", "x[=1", "x]=1"}) {
    const auto problems = Problems(WithPreset(""), {o});
    EXPECT_EQ(problems.size(), 1u) << o << ": " << All(problems);
  }
}

TEST_F(CaseResolveTest, ResolvePresetAppliesTheOverrides) {
  CaseSpec c;
  ASSERT_TRUE(ResolvePreset(preset_name_, {"soil.w0_pct=111"}, &c).ok());
  CaseSpec expected = preset_;
  expected.soil.w0_pct = 111;
  EXPECT_EQ(CaseToJson(c), CaseToJson(expected));
}

TEST_F(CaseResolveTest, ResolveCaseProtoAppliesTheSetFieldsOverThePreset) {
  v1::Case p;
  p.set_preset(preset_name_);
  p.mutable_soil()->set_w0_pct(131.0);
  p.mutable_output()->add_snapshot_w_pct(90.0);
  CaseSpec c;
  const Status s = ResolveCaseProto(p, {"threads=2"}, &c);
  ASSERT_TRUE(s.ok()) << s.ToString();
  CaseSpec expected = preset_;
  expected.soil.w0_pct = 131.0;
  expected.output.snapshot_w_pct = {90.0};
  expected.threads = 2;
  EXPECT_EQ(CaseToJson(c), CaseToJson(expected));
}

TEST_F(CaseResolveTest, ResolveCaseProtoRefusesNonFiniteNumbersByPath) {
  v1::Case p;
  p.mutable_hydraulics()->set_n(std::numeric_limits<double>::quiet_NaN());
  p.mutable_output()->add_crack_map_w_pct(std::numeric_limits<double>::infinity());
  CaseSpec c;
  std::vector<FieldViolation> problems;
  EXPECT_FALSE(ResolveCaseProto(p, {}, &c, &problems).ok());
  EXPECT_NE(Find(problems, "hydraulics.n"), nullptr) << All(problems);
  EXPECT_NE(Find(problems, "output.crack_map_w_pct[0]"), nullptr) << All(problems);
}

// (a case with a problem in its fields is validated too, so the validator's messages, which quote the
// scene in full, come back from ResolveCase)
TEST(ResolveCase, AHugeValueIsEchoedCutShortWithItsLength) {
  CaseSpec c;
  std::vector<FieldViolation> problems;
  const std::string text = json{{"preset", "demo"}, {"scene", std::string(100000, 'x')}, {"bogus", 1}}.dump();
  const Status st = ResolveCase(text, {}, &c, &problems);
  ASSERT_FALSE(st.ok());
  EXPECT_LT(st.message().size(), 1000u) << st.message().substr(0, 200);
  EXPECT_NE(st.message().find("bytes)"), std::string::npos) << st.message();
  for (const FieldViolation& v : problems) EXPECT_LT(v.description.size(), 1000u);
}

TEST(ResolveCase, ControlCharactersInAValueAreEscapedInTheMessage) {
  CaseSpec c;
  std::vector<FieldViolation> problems;
  const std::string text = json{{"preset", "demo"}, {"scene", std::string("a\nb") + '\0' + "c\x1b[31m"}, {"bogus", 1}}.dump();
  const Status st = ResolveCase(text, {}, &c, &problems);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(std::count(st.message().begin(), st.message().end(), '\n'), 1) << "two problems, two lines";
  EXPECT_EQ(st.message().find('\0'), std::string::npos);
  EXPECT_EQ(st.message().find('\x1b'), std::string::npos);
  EXPECT_NE(st.message().find("a\\nb\\0c\\x1b[31m"), std::string::npos) << st.message();
}

TEST(ResolveCase, InfinityOrNanInTheJsonNamesTheFieldPath) {
  CaseSpec c;
  std::vector<FieldViolation> problems;
  for (const auto& [text, path] : std::vector<std::pair<std::string, std::string>>{
           {R"({"preset":"demo","soil":{"w0_pct": Infinity}})", "soil.w0_pct"},
           {R"({"preset":"demo","soil":{"w0_pct": -inf}})", "soil.w0_pct"},
           {R"({"preset":"demo","output":{"snapshot_w_pct":[140, NaN]}})", "output.snapshot_w_pct[1]"}}) {
    const Status st = ResolveCase(text, {}, &c, &problems);
    ASSERT_FALSE(st.ok()) << text;
    ASSERT_EQ(problems.size(), 1u) << st.message();
    EXPECT_EQ(problems[0].field, path) << st.message();
    EXPECT_NE(problems[0].description.find("JSON has no Infinity or NaN"), std::string::npos) << st.message();
  }
}

}  // namespace
}  // namespace mudcrack
