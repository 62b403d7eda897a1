// Tests for server/study_plan.cpp.
#include "study_plan.h"

#include <gtest/gtest.h>

namespace mudcrack::server {
namespace {

std::vector<std::string> Labels(const std::vector<PlannedChild>& c) {
  std::vector<std::string> out;
  for (const PlannedChild& p : c) out.push_back(p.label);
  return out;
}

TEST(StudyPlan, AnEnsembleRunsConsecutiveSeedsFromTheBaseCasesSeed) {
  StudyPlan p;
  p.members = 3;
  std::vector<PlannedChild> c;
  ASSERT_TRUE(ExpandPlan(p, 7, &c).ok());
  EXPECT_EQ(Labels(c), (std::vector<std::string>{"seed=7", "seed=8", "seed=9"}));
  EXPECT_EQ(c[1].overrides, std::vector<std::string>{"seed=8"});
}

TEST(StudyPlan, AnEnsembleMayStartFromItsOwnFirstSeed) {
  StudyPlan p;
  p.members = 2;
  p.has_first_seed = true;
  p.first_seed = 100;
  std::vector<PlannedChild> c;
  ASSERT_TRUE(ExpandPlan(p, 7, &c).ok());
  EXPECT_EQ(Labels(c), (std::vector<std::string>{"seed=100", "seed=101"}));
}

TEST(StudyPlan, AnEnsembleOfNoneOrTooManyMembersIsRefusedNamingTheField) {
  StudyPlan p;
  std::vector<PlannedChild> c;
  for (int members : {0, -1, kMaxStudyChildren + 1}) {
    p.members = members;
    ServiceStatus st = ExpandPlan(p, 1, &c);
    EXPECT_EQ(st.code, ErrorCode::kInvalidArgument);
    ASSERT_EQ(st.violations.size(), 1u);
    EXPECT_EQ(st.violations[0].field, "ensemble.members");
  }
}

TEST(StudyPlan, ASweepRunsEveryCombinationWithTheLastAxisFastest) {
  StudyPlan p;
  p.kind = StudyPlan::Kind::kSweep;
  p.axes = {{"hydraulics.n", {"1.5", "2"}}, {"seed", {"1", "2", "3"}}};
  std::vector<PlannedChild> c;
  ASSERT_TRUE(ExpandPlan(p, 1, &c).ok());
  EXPECT_EQ(Labels(c), (std::vector<std::string>{"hydraulics.n=1.5; seed=1", "hydraulics.n=1.5; seed=2",
                                                 "hydraulics.n=1.5; seed=3", "hydraulics.n=2; seed=1",
                                                 "hydraulics.n=2; seed=2", "hydraulics.n=2; seed=3"}));
  EXPECT_EQ(c[4].overrides, (std::vector<std::string>{"hydraulics.n=2", "seed=2"}));
}

TEST(StudyPlan, ASweepWithARepeatedFieldNoValuesOrAnOversizedGridIsRefused) {
  StudyPlan p;
  p.kind = StudyPlan::Kind::kSweep;
  std::vector<PlannedChild> c;
  EXPECT_EQ(ExpandPlan(p, 1, &c).violations.at(0).field, "sweep.axes");
  p.axes = {{"seed", {"1"}}, {"seed", {"2"}}};
  EXPECT_EQ(ExpandPlan(p, 1, &c).violations.at(0).field, "sweep.axes[1].field");
  p.axes = {{"seed", {}}};
  EXPECT_EQ(ExpandPlan(p, 1, &c).violations.at(0).field, "sweep.axes[0].values");
  p.axes = {{"a", std::vector<std::string>(40, "1")}, {"b", std::vector<std::string>(40, "1")}};
  ServiceStatus st = ExpandPlan(p, 1, &c);
  EXPECT_EQ(st.violations.at(0).field, "sweep.axes");
  EXPECT_NE(st.message.find("more than 1000 runs"), std::string::npos) << st.message;
}

StudyPlan SpeedPlan() {
  StudyPlan p;
  p.kind = StudyPlan::Kind::kSpeedVsError;
  p.reference = {"coupling.radius_threshold=2e-3"};
  p.variants = {{"", {"coupling.radius_threshold=8e-3"}}, {"fire", {"motion.relaxation=fire", "motion.relax_tolerance=3e-2"}}};
  return p;
}

TEST(StudyPlan, ASpeedVsErrorStudyRunsTheReferenceFirstThenEachVariantComparedWithIt) {
  std::vector<PlannedChild> c;
  ASSERT_TRUE(ExpandPlan(SpeedPlan(), 7, &c).ok());
  EXPECT_EQ(Labels(c), (std::vector<std::string>{"reference", "coupling.radius_threshold=8e-3", "fire"}));
  EXPECT_EQ(c[0].overrides, std::vector<std::string>{"coupling.radius_threshold=2e-3"});
  EXPECT_EQ(c[2].overrides, (std::vector<std::string>{"motion.relaxation=fire", "motion.relax_tolerance=3e-2"}));
  for (const PlannedChild& k : c) EXPECT_EQ(k.reference_index, 0);
  EXPECT_EQ(c[2].origin, "speed_vs_error.variants[1]");
}

TEST(StudyPlan, WithSeedsEverySettingRunsAtEachSeedAgainstThatSeedsReference) {
  StudyPlan p = SpeedPlan();
  p.seeds = {3, 5};
  std::vector<PlannedChild> c;
  ASSERT_TRUE(ExpandPlan(p, 7, &c).ok());
  ASSERT_EQ(c.size(), 6u);
  EXPECT_EQ(c[3].label, "reference @ seed=5");
  EXPECT_EQ(c[3].overrides, (std::vector<std::string>{"coupling.radius_threshold=2e-3", "seed=5"}));
  EXPECT_EQ(c[5].label, "fire @ seed=5");
  const int refs[] = {0, 0, 0, 3, 3, 3};
  for (size_t k = 0; k < c.size(); ++k) EXPECT_EQ(c[k].reference_index, refs[k]) << k;
}

// The field path of the refusal of `p`.
std::string Refused(const StudyPlan& p) {
  std::vector<PlannedChild> c;
  ServiceStatus st = ExpandPlan(p, 1, &c);
  EXPECT_EQ(st.code, ErrorCode::kInvalidArgument) << st.message;
  return st.violations.empty() ? "" : st.violations[0].field;
}

TEST(StudyPlan, ASpeedVsErrorPlanOutOfRangeIsRefusedNamingTheFieldPath) {
  StudyPlan p = SpeedPlan();
  p.variants.clear();
  EXPECT_EQ(Refused(p), "speed_vs_error.variants");
  p = SpeedPlan();
  p.variants[1].overrides.clear();
  EXPECT_EQ(Refused(p), "speed_vs_error.variants[1].overrides");
  p = SpeedPlan();
  p.variants[1].overrides[1] = "motion.relax_tolerance";
  EXPECT_EQ(Refused(p), "speed_vs_error.variants[1].overrides[1]");
  p = SpeedPlan();
  p.reference = {"=3"};
  EXPECT_EQ(Refused(p), "speed_vs_error.reference[0]");
  p = SpeedPlan();
  p.variants[1].name = "reference";
  EXPECT_EQ(Refused(p), "speed_vs_error.variants[1].name");
  p = SpeedPlan();
  p.variants[1].name = "coupling.radius_threshold=8e-3";  // the first one's default name
  EXPECT_EQ(Refused(p), "speed_vs_error.variants[1].name");
  p = SpeedPlan();
  p.seeds = {2, 4, 2};
  EXPECT_EQ(Refused(p), "speed_vs_error.seeds[2]");
  p = SpeedPlan();
  p.seeds = {2};
  p.variants[0].overrides.push_back("seed=9");  // the seeds set it
  EXPECT_EQ(Refused(p), "speed_vs_error.variants[0].overrides[1]");
  p = SpeedPlan();
  p.has_at_w = true;
  p.at_w_pct = -5;
  EXPECT_EQ(Refused(p), "speed_vs_error.at_w_pct");
  p = SpeedPlan();
  p.score_metrics = {"e_cif", "e_speed"};
  EXPECT_EQ(Refused(p), "speed_vs_error.score_metrics[1]");
}

TEST(StudyPlan, ASpeedVsErrorStudyOfMoreThanTheChildLimitIsRefused) {
  StudyPlan p = SpeedPlan();
  for (int k = 0; k < 334; ++k) p.seeds.push_back(static_cast<uint64_t>(k));  // 3 settings × 334 = 1002
  std::vector<PlannedChild> c;
  ServiceStatus st = ExpandPlan(p, 1, &c);
  ASSERT_EQ(st.violations.size(), 1u);
  EXPECT_EQ(st.violations[0].field, "speed_vs_error.seeds");
  EXPECT_NE(st.message.find("1002 runs"), std::string::npos) << st.message;
  p.seeds.resize(333);  // 999
  EXPECT_TRUE(ExpandPlan(p, 1, &c).ok());
}

TEST(StudyPlan, ASpeedVsErrorPlanReadsBackFromItsRecord) {
  StudyPlan p = SpeedPlan();
  p.seeds = {4};
  p.has_at_w = true;
  p.at_w_pct = 110.5;
  p.score_metrics = {"e_cif"};
  StudyPlan q;
  ASSERT_TRUE(SpeedVsErrorPlanFromJson(PlanToJson(p), &q));
  EXPECT_EQ(q.reference, p.reference);
  ASSERT_EQ(q.variants.size(), 2u);
  EXPECT_EQ(q.variants[1].name, "fire");
  EXPECT_EQ(q.variants[1].overrides, p.variants[1].overrides);
  EXPECT_EQ(q.seeds, p.seeds);
  EXPECT_TRUE(q.has_at_w);
  EXPECT_EQ(q.at_w_pct, 110.5);
  EXPECT_EQ(q.score_metrics, p.score_metrics);
  EXPECT_FALSE(SpeedVsErrorPlanFromJson(R"({"kind":"sweep","axes":[]})", &q));
}

TEST(StudyPlan, ACalibrationHasNoChildrenUpFrontAndItsPlanCarriesTheSpecAndPriority) {
  StudyPlan p;
  p.kind = StudyPlan::Kind::kCalibration;
  p.calibration_json = R"({"name":"fit"})";
  p.priority = 3;
  std::vector<PlannedChild> c = {PlannedChild{}};
  EXPECT_TRUE(ExpandPlan(p, 1, &c).ok());
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(PlanToJson(p), R"({"kind":"calibration","priority":3,"spec":{"name":"fit"}})");
}

TEST(StudyPlan, ThePlanIsRecordedAsJson) {
  StudyPlan p;
  p.kind = StudyPlan::Kind::kSweep;
  p.axes = {{"seed", {"1", "2"}}};
  EXPECT_EQ(PlanToJson(p), R"({"axes":[{"field":"seed","values":["1","2"]}],"kind":"sweep"})");
}

}  // namespace
}  // namespace mudcrack::server
