// Observables: parsing target expressions and reading them from a run's summary.json and timeseries.csv.
#include "calibration/observables.h"

#include <gtest/gtest.h>

namespace mudcrack {
namespace {

const char* kSummary = R"({"first_macro_crack": {"w_mean_pct": 124.5},
  "first_break": {"soil_soil": null, "soil_boundary": {"time_h": 3.5}},
  "blocks": {"rises": [{"w_mean_pct": 124.5}, {"w_mean_pct": 120.0}]}, "status": {"code": "ok"}})";
const char* kSeries =
    "time_h,w_mean_pct,blocks,microcracks_soil_soil,microcracks_soil_boundary\n"
    "0,160,1,0,0\n"
    "10,130,1,10,40\n"
    "20,100,3,20,60\n";

std::optional<double> Read(const std::string& expr, Status* status = nullptr) {
  Observable o;
  EXPECT_TRUE(ParseObservable(expr, &o).ok()) << expr;
  std::optional<double> v;
  const Status s = ReadObservable(o, kSummary, kSeries, &v);
  if (status != nullptr) *status = s;
  else EXPECT_TRUE(s.ok()) << s.message();
  return v;
}

TEST(Observables, ReadsANumberFromTheSummaryByItsDottedPath) {
  EXPECT_EQ(Read("summary.first_macro_crack.w_mean_pct"), 124.5);
  EXPECT_EQ(Read("summary.first_break.soil_boundary.time_h"), 3.5);
  EXPECT_EQ(Read("summary.blocks.rises[1].w_mean_pct"), 120.0);
}

TEST(Observables, ANullSectionOrAnIndexPastTheEndIsNotProduced) {
  EXPECT_EQ(Read("summary.first_break.soil_soil.time_h"), std::nullopt);
  EXPECT_EQ(Read("summary.blocks.rises[2].w_mean_pct"), std::nullopt);
}

TEST(Observables, AnUnknownSummaryKeyIsAnErrorThatListsTheKeys) {
  Status s;
  Read("summary.first_macro_crak.w_mean_pct", &s);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no key \"first_macro_crak\""), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("\"first_macro_crack\""), std::string::npos) << s.message();
}

TEST(Observables, InterpolatesAColumnWhereAFallingKeyReachesTheValue) {
  EXPECT_DOUBLE_EQ(*Read("timeseries.time_h@w_mean_pct=115"), 15.0);
  EXPECT_DOUBLE_EQ(*Read("timeseries.blocks@w_mean_pct=115"), 2.0);
  EXPECT_DOUBLE_EQ(*Read("timeseries.blocks@w_mean_pct=100"), 3.0);  // exactly on a row
}

TEST(Observables, ReadsARatioOfTwoColumnsAtATime) {
  EXPECT_DOUBLE_EQ(*Read("timeseries.microcracks_soil_boundary/microcracks_soil_soil@time_h=20"), 3.0);
  EXPECT_DOUBLE_EQ(*Read("timeseries.microcracks_soil_boundary/microcracks_soil_soil@time_h=15"), 50.0 / 15.0);
}

TEST(Observables, AKeyValueNeverReachedOrAZeroDenominatorIsNotProduced) {
  EXPECT_EQ(Read("timeseries.blocks@w_mean_pct=90"), std::nullopt);
  EXPECT_EQ(Read("timeseries.microcracks_soil_boundary/microcracks_soil_soil@time_h=0"), std::nullopt);
}

TEST(Observables, ReadsTheLastRowAtEnd) { EXPECT_EQ(Read("timeseries.blocks@end"), 3.0); }

TEST(Observables, AnUnknownColumnIsAnErrorThatListsTheColumns) {
  Status s;
  Read("timeseries.block@end", &s);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("\"blocks\""), std::string::npos) << s.message();
}

TEST(Observables, MalformedExpressionsSayWhatIsAllowed) {
  Observable o;
  for (const char* bad : {"first_macro_crack", "summary.", "summary.a..b", "summary.rises[x]", "timeseries.blocks",
                          "timeseries.blocks@w=abc", "timeseries.a/b/c@end", "events.count"}) {
    const Status s = ParseObservable(bad, &o);
    EXPECT_EQ(s.code(), Status::Code::kInvalidArgument) << bad;
    EXPECT_NE(s.message().find("allowed:"), std::string::npos) << bad << ": " << s.message();
  }
}

}  // namespace
}  // namespace mudcrack
