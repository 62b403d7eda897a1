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

TEST(StudyPlan, SpeedVsErrorStudiesAreRefusedAsNotBuiltYet) {
  StudyPlan p;
  p.kind = StudyPlan::Kind::kSpeedVsError;
  std::vector<PlannedChild> c;
  ServiceStatus st = ExpandPlan(p, 1, &c);
  EXPECT_EQ(st.code, ErrorCode::kUnimplemented);
  EXPECT_NE(st.message.find("not built yet"), std::string::npos) << st.message;
  EXPECT_TRUE(c.empty());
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
