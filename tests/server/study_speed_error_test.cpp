// Tests for server/study_speed_error.cpp: a run's figures at w* from hand-written outputs, the errors
// and score against a reference, the Pareto front of a hand-made table, and the filled results rows.
#include "study_speed_error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mudcrack::server {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

size_t Metric(const char* name) {
  const int k = SpeedErrorMetricIndex(name);
  EXPECT_GE(k, 0) << name;
  return static_cast<size_t>(k);
}

// A run's outputs: 100 soil–soil and 50 soil–boundary bonds; w falls 160 → 155 → 145 → 140 over 3 h.
RunOutputText Outputs(const char* status = "ok") {
  RunOutputText r;
  r.summary = std::string(R"({"format": "mudcrack-summary-1", "status": {"code": ")") + status +
              R"("}, "wall_seconds": 12.5, "bonds": {"soil_soil": 100, "soil_boundary": 50},
                  "blocks": {"final": 4}, "first_macro_crack": {"w_mean_pct": 152.5},
                  "microcracks": {"soil_soil": 9, "soil_boundary": 6}})";
  r.timeseries =
      "time_h,w_mean_pct,w_top_pct,w_bottom_pct,cif\n"
      "0,160,160,160,0\n"
      "1,155,150,158,0.01\n"
      "2,145,140,150,0.03\n"
      "3,140,135,146,0.05\n";
  r.events =
      "time_h,w_pct,w_mean_pct,x_mm,y_mm,z_mm,type,mode,bond,i,j\n"
      "0.5,150,157,1,1,1,soil-boundary,tension,1,1,2\n"
      "1.2,150,154,1,1,1,soil-soil,tension,2,1,2\n"
      "1.4,150,152,1,1,1,soil-soil,tension,3,1,2\n"
      "1.5,150,150,1,1,1,soil-soil,shear,4,1,2\n"
      "2.5,150,143,1,1,1,soil-soil,tension,5,1,2\n";
  return r;
}

TEST(SpeedRunFigures, AtWStarTheyAreInterpolatedInTheTimeSeriesAndCountedInTheEvents) {
  const SpeedRunFigures f = ReadSpeedRunFigures(Outputs(), true, 150.0);  // halfway between rows 1 and 2
  EXPECT_TRUE(f.ok);
  EXPECT_EQ(f.cost_s, 12.5);
  EXPECT_EQ(f.w_fmc_pct, 152.5);
  EXPECT_EQ(f.blocks, 4.0);
  EXPECT_DOUBLE_EQ(f.cif, 0.02);
  EXPECT_DOUBLE_EQ(f.w_top_pct, 145.0);
  EXPECT_DOUBLE_EQ(f.w_bottom_pct, 154.0);
  EXPECT_DOUBLE_EQ(f.mc_ss_frac, 3.0 / 100.0);  // the breaks while w ≥ 150: three soil–soil, one soil–boundary
  EXPECT_DOUBLE_EQ(f.mc_sb_frac, 1.0 / 50.0);
  ASSERT_EQ(f.time_h.size(), 4u);
  EXPECT_EQ(f.w_mean_pct[2], 145.0);
}

TEST(SpeedRunFigures, WithoutWStarTheyAreTheRunsEndAndAWStarNeverReachedIsNotOk) {
  const SpeedRunFigures end = ReadSpeedRunFigures(Outputs(), false, 0.0);
  EXPECT_TRUE(end.ok);
  EXPECT_EQ(end.cif, 0.05);
  EXPECT_EQ(end.w_top_pct, 135.0);
  EXPECT_DOUBLE_EQ(end.mc_ss_frac, 9.0 / 100.0);  // summary.json's counts
  EXPECT_DOUBLE_EQ(end.mc_sb_frac, 6.0 / 50.0);
  const SpeedRunFigures dry = ReadSpeedRunFigures(Outputs(), true, 100.0);
  EXPECT_FALSE(dry.ok);
  EXPECT_TRUE(std::isnan(dry.cif));
  EXPECT_TRUE(std::isnan(dry.mc_ss_frac));
  EXPECT_FALSE(ReadSpeedRunFigures(Outputs("failed"), false, 0.0).ok);
}

SpeedRunFigures Figures(double w_fmc, double blocks, double ss, std::vector<double> t, std::vector<double> w) {
  SpeedRunFigures f;
  f.ok = true;
  f.w_fmc_pct = w_fmc;
  f.blocks = blocks;
  f.cif = 0.1;
  f.mc_ss_frac = ss;
  f.mc_sb_frac = 0.0;
  f.w_top_pct = 120;
  f.w_bottom_pct = 130;
  f.time_h = std::move(t);
  f.w_mean_pct = std::move(w);
  return f;
}

TEST(ChildCost, ARunThatRanMoreThanOnceCostsItsWallTimeOverEveryAttempt) {
  EXPECT_EQ(ChildCost(12.5, 1, 30.0), 12.5);  // one attempt: the summary's
  EXPECT_EQ(ChildCost(12.5, 2, 30.0), 30.0);  // resumed: the attempts' total
  EXPECT_EQ(ChildCost(12.5, 2, 0.0), 12.5);   // none recorded
  EXPECT_TRUE(std::isnan(ChildCost(kNaN, 2, 0.0)));
  EXPECT_EQ(ChildCost(kNaN, 2, 8.0), 8.0);
}

TEST(SpeedErrors, EachErrorIsStudyPysDefinitionAgainstTheReference) {
  const SpeedRunFigures ref = Figures(150, 3, 0.10, {0, 0.5, 1, 3}, {100, 97, 91, 70});
  SpeedRunFigures run = Figures(147.5, 4, 0.12, {0, 1, 2}, {100, 90, 80});
  run.w_bottom_pct = 133;
  run.mc_sb_frac = 0.01;
  const std::vector<double> e = SpeedErrors(run, ref);
  ASSERT_EQ(e.size(), SpeedErrorMetrics().size());
  EXPECT_DOUBLE_EQ(e[Metric("e_w_fmc_pp")], 2.5);
  EXPECT_EQ(e[Metric("e_blocks")], 1.0);
  EXPECT_EQ(e[Metric("e_cif")], 0.0);
  EXPECT_DOUBLE_EQ(e[Metric("e_mc_ss_rel")], 0.2);
  EXPECT_EQ(e[Metric("e_mc_sb_rel")], kInf);  // against a reference with none broken
  // at the reference's samples up to 2 h (the shorter run): |95 − 97| at 0.5 h is the largest
  EXPECT_DOUBLE_EQ(e[Metric("e_wt_pp")], 2.0);
  EXPECT_DOUBLE_EQ(e[Metric("e_topbot_pp")], 3.0);
  for (double x : SpeedErrors(ref, ref)) EXPECT_EQ(x, 0.0);
  // a macro-crack in only one of the two is an infinite error; in neither, none
  run.w_fmc_pct = kNaN;
  EXPECT_EQ(SpeedErrors(run, ref)[Metric("e_w_fmc_pp")], kInf);
  SpeedRunFigures ref_none = ref;
  ref_none.w_fmc_pct = kNaN;
  EXPECT_EQ(SpeedErrors(run, ref_none)[Metric("e_w_fmc_pp")], 0.0);
}

TEST(SpeedScore, TheScoreIsTheLargestScoredErrorOverItsToleranceAndAFailedRunsIsInfinite) {
  std::vector<double> e(SpeedErrorMetrics().size(), kNaN);
  e[Metric("e_w_fmc_pp")] = 1.5;  // ÷ 3 = 0.5
  e[Metric("e_blocks")] = 2.0;    // ÷ 1 = 2
  e[Metric("e_cif")] = 0.01;      // ÷ 0.02 = 0.5
  const std::vector<bool> all(e.size(), true);
  EXPECT_DOUBLE_EQ(SpeedScore(true, e, all), 2.0);
  std::vector<bool> no_blocks = all;
  no_blocks[Metric("e_blocks")] = false;
  EXPECT_DOUBLE_EQ(SpeedScore(true, e, no_blocks), 0.5);
  EXPECT_EQ(SpeedScore(false, e, all), kInf);
  EXPECT_TRUE(std::isnan(SpeedScore(true, std::vector<double>(e.size(), kNaN), all)));
}

TEST(ParetoFront, ARunIsOnItWhenNoOtherIsAtLeastAsFastAndAsAccurateAndBetterInOne) {
  //                              A    B    C    D    E    F    G     H     I
  const std::vector<double> cost = {1, 2, 3, 4, 2, 5, 0.5, kNaN, 6};
  const std::vector<double> score = {5, 3, 4, 1, 3, 1, kInf, 0, 0};
  // C is beaten by B (faster and better), F by D (as good, faster); B and E tie (neither better in
  // one): both stay; G (failed) and H (no wall time) are never on it and dominate nothing, so A, the
  // fastest usable, and I, the most accurate, are
  const std::vector<bool> expected = {true, true, false, true, true, false, false, false, true};
  EXPECT_EQ(ParetoFront(cost, score), expected);
}

TEST(FillSpeedErrors, EachRowIsComparedWithItsSeedsReferenceAndAFailedRowScoresInfinite) {
  StudyTable t;
  t.rows.resize(4);
  const SpeedRunFigures ref = Figures(150, 3, 0.10, {0, 1}, {100, 90});
  const SpeedRunFigures fast = Figures(150, 5, 0.10, {0, 1}, {100, 90});  // 2 blocks off: score 2
  std::vector<SpeedRunFigures> f = {ref, fast, ref, ref};
  f[0].cost_s = 10;
  f[1].cost_s = 4;
  f[2].cost_s = 9;
  f[3].cost_s = 1;
  FillSpeedErrors({0, 0, 2, 2}, f, {true, true, true, false}, std::vector<bool>(SpeedErrorMetrics().size(), true), &t);
  EXPECT_TRUE(t.speed_vs_error);
  EXPECT_TRUE(t.rows[0].is_reference);
  EXPECT_FALSE(t.rows[1].is_reference);
  EXPECT_EQ(t.rows[1].reference_index, 0);
  EXPECT_EQ(t.rows[0].score, 0.0);
  EXPECT_DOUBLE_EQ(t.rows[1].score, 2.0);
  EXPECT_EQ(t.rows[1].errors[Metric("e_blocks")], 2.0);
  EXPECT_EQ(t.rows[3].score, kInf);  // no outputs
  EXPECT_TRUE(std::isnan(t.rows[3].cost_s));
  // the front: the second reference (9 s, 0) beats the first (10 s, 0); the variant (4 s, 2) is faster
  EXPECT_FALSE(t.rows[0].pareto);
  EXPECT_TRUE(t.rows[1].pareto);
  EXPECT_TRUE(t.rows[2].pareto);
  EXPECT_FALSE(t.rows[3].pareto);
}

}  // namespace
}  // namespace mudcrack::server
