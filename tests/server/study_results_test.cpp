// Tests for server/study_results.cpp.
#include "study_results.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack::server {
namespace {

JobRecord Child(int index, JobState state) {
  JobRecord j;
  j.id = 10 + index;
  j.study_index = index;
  j.study_label = "seed=" + std::to_string(index + 1);
  j.state = state;
  return j;
}

// A summary.json with the figures the table reads (others absent).
std::string Summary(double time_h, int blocks, bool macro) {
  return std::string(R"({"format": "mudcrack-summary-1", "final": {"time_h": )") + std::to_string(time_h) +
         R"(, "w_mean_pct": 120.5, "blocks": )" + std::to_string(blocks) +
         R"(, "cif": 0.25}, "microcracks": {"soil_soil": 10, "soil_boundary": 2}, "first_macro_crack": )" +
         (macro ? R"({"time_h": 0.5, "w_mean_pct": 150.0})" : "null") + R"(, "wall_seconds": 3.5})";
}

size_t Column(const char* name) {
  for (size_t k = 0; k < StudyMetrics().size(); ++k)
    if (std::string(StudyMetrics()[k].column) == name) return k;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(StudyCounts, AStudyRunsUntilEveryChildEndedThenTakesTheWorstOutcome) {
  std::vector<JobRecord> c = {Child(0, JobState::kQueued), Child(1, JobState::kQueued)};
  EXPECT_EQ(CountChildren(c, false).state, JobState::kQueued);
  c[0].state = JobState::kSucceeded;
  EXPECT_EQ(CountChildren(c, false).state, JobState::kRunning);  // one done, one waiting
  c[1].state = JobState::kSucceeded;
  EXPECT_EQ(CountChildren(c, false).state, JobState::kSucceeded);
  c[1].state = JobState::kFailed;
  StudyCounts k = CountChildren(c, false);
  EXPECT_EQ(k.state, JobState::kFailed);
  EXPECT_EQ(k.succeeded, 1);
  EXPECT_EQ(k.failed, 1);
  c[1].state = JobState::kCancelled;
  EXPECT_EQ(CountChildren(c, true).state, JobState::kCancelled);
}

TEST(StudyResults, TheFiguresAreReadFromSummaryJsonAndAMissingOneIsNaN) {
  std::vector<double> v;
  ASSERT_TRUE(ReadSummaryFigures(Summary(2.0, 3, false), &v));
  ASSERT_EQ(v.size(), StudyMetrics().size());
  EXPECT_EQ(v[Column("time_h")], 2.0);
  EXPECT_EQ(v[Column("blocks")], 3.0);
  EXPECT_EQ(v[Column("microcracks_soil_soil")], 10.0);
  EXPECT_EQ(v[Column("wall_s")], 3.5);
  EXPECT_TRUE(std::isnan(v[Column("first_macro_crack_time_h")]));  // null: no macro-crack
  EXPECT_FALSE(ReadSummaryFigures("not json", &v));
  EXPECT_FALSE(ReadSummaryFigures("{}", &v));
}

TEST(StudyResults, MeanAndSampleSpreadAreOverTheSucceededChildrenOnly) {
  StudyTable t;
  const double times[] = {1.0, 2.0, 4.0};
  for (int k = 0; k < 3; ++k) {
    StudyRow r;
    r.job = Child(k, JobState::kSucceeded);
    r.has_summary = ReadSummaryFigures(Summary(times[k], k, k != 1), &r.values);
    t.rows.push_back(r);
  }
  StudyRow failed;
  failed.job = Child(3, JobState::kFailed);
  failed.values.assign(StudyMetrics().size(), 1000.0);
  failed.has_summary = true;  // a failed child's partial figures stay out of the statistics
  t.rows.push_back(failed);
  AggregateStudy(&t);
  const MetricStats& s = t.stats[Column("time_h")];
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 7.0 / 3.0);
  // sample variance: ((1 − 7/3)² + (2 − 7/3)² + (4 − 7/3)²) / 2 = 7/3
  EXPECT_DOUBLE_EQ(s.stddev, std::sqrt(7.0 / 3.0));
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_EQ(t.stats[Column("first_macro_crack_time_h")].n, 2);  // the child without one is left out
}

TEST(StudyResults, TheCsvHasOneRowPerChildThenTheStatistics) {
  StudyTable t;
  StudyRow r;
  r.job = Child(0, JobState::kSucceeded);
  r.job.study_label = "hydraulics.n=2; soil.name=\"a,b\"";
  r.has_summary = ReadSummaryFigures(Summary(0.25, 1, true), &r.values);
  t.rows.push_back(r);
  AggregateStudy(&t);
  const std::string csv = StudyCsv(t);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).rfind("index,job_id,label,state,time_h,w_mean_pct,blocks", 0), 0u) << csv;
  EXPECT_NE(csv.find("\n0,10,\"hydraulics.n=2; soil.name=\"\"a,b\"\"\",SUCCEEDED,0.25,120.5,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n,,,mean,0.25,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n,,,n,1,"), std::string::npos) << csv;
  int lines = 0;
  for (char ch : csv) lines += ch == '\n';
  EXPECT_EQ(lines, 1 + 1 + 5);
}

TEST(StudyResults, ASpeedVsErrorTablesCsvCarriesTheErrorsScoreAndFrontAfterTheFigures) {
  StudyTable t;
  t.speed_vs_error = true;
  for (int k = 0; k < 2; ++k) {
    StudyRow r;
    r.job = Child(k, JobState::kSucceeded);
    r.values.assign(StudyMetrics().size(), 1.0);
    r.has_summary = true;
    r.reference_index = 0;
    r.is_reference = k == 0;
    r.cost_s = k == 0 ? 5.0 : 2.0;
    r.errors.assign(7, 0.0);
    r.score = 0.0;
    r.pareto = k == 0;
    t.rows.push_back(r);
  }
  t.rows[1].errors[0] = std::numeric_limits<double>::infinity();  // a macro-crack in one run only
  t.rows[1].errors[2] = 0.5;
  t.rows[1].score = std::numeric_limits<double>::infinity();
  AggregateStudy(&t);
  const std::string csv = StudyCsv(t);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",wall_s,reference_index,is_reference,cost_s,e_w_fmc_pp,e_blocks,e_cif,"), std::string::npos)
      << header;
  EXPECT_EQ(header.substr(header.size() - 13), ",score,pareto");
  EXPECT_NE(csv.find(",1,0,1,5,0,0,0,0,0,0,0,0,1\n"), std::string::npos) << csv;      // the reference
  EXPECT_NE(csv.find(",1,0,0,2,inf,0,0.5,0,0,0,0,inf,0\n"), std::string::npos) << csv;  // the variant
  // the statistics rows keep every column, the speed-vs-error ones empty
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_EQ(std::count(last.begin(), last.end(), ','), std::count(header.begin(), header.end(), ',')) << last;
}

}  // namespace
}  // namespace mudcrack::server
