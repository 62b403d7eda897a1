// Tests for server/job_runner.cpp: SimulationRunner running a real (short) demo case into a real store
// and watch hub — the engine's crack history stored, on the job's progress, and streamed to watchers.
#include "job_runner.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "case_convert.h"
#include "mudcrack/scene.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using testing::TempDir;

class SimulationRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(MetadataStore::Open(dir_ / "store.db", &store_).ok()); }

  // A running job of the demo preset cut short after its first macro-cracks (about 0.05 h).
  JobRecord RunningDemoJob(double end_time_h) {
    CaseSpec c;
    EXPECT_TRUE(GetPreset("demo", &c).ok());
    c.stop.end_time_h = end_time_h;
    c.output.hdf5 = false;
    c.output.png = false;
    JobRecord j;
    j.owner = "alice";
    j.scene = c.scene;
    j.case_json = CaseToJson(c);
    j.threads = 1;
    bool existed = false, applied = false;
    EXPECT_TRUE(store_->InsertJob(&j, &existed).ok());
    EXPECT_TRUE(store_->MarkRunning(j.id, 1, &applied).ok());
    EXPECT_TRUE(applied);
    return j;
  }

  TempDir dir_;
  std::unique_ptr<MetadataStore> store_;
  WatchHub hub_{1};
};

TEST_F(SimulationRunnerTest, FirstMacroCrackIsStoredStreamedAndTheSameAsTheSummarys) {
  const JobRecord job = RunningDemoJob(0.07);
  auto watcher = hub_.Subscribe(job, 0, [] {});
  SimulationRunnerOptions o;
  o.jobs_dir = dir_ / "jobs";
  o.flush_interval_s = 0.0;
  SimulationRunner runner(o, store_.get(), &hub_);
  RunControl control;
  const RunOutcome out = runner.Run(job, control);
  ASSERT_EQ(out.kind, RunOutcome::Kind::kSucceeded) << out.message;

  // the writer's summary.json: the engine's history, written out
  std::ifstream in(JobDirectory(o.jobs_dir, job.id) + "/summary.json");
  const nlohmann::json sum = nlohmann::json::parse(in);
  const nlohmann::json& first = sum["first_macro_crack"];
  ASSERT_FALSE(first.is_null()) << "the demo splits its upper half by 0.05 h";

  // stored: the same rises, the first one the summary's
  CrackHistory h;
  ASSERT_TRUE(store_->GetCrackHistory(job.id, &h).ok());
  EXPECT_TRUE(h.started);
  EXPECT_EQ(h.initial_blocks, sum["blocks"]["initial"].get<int64_t>());
  EXPECT_EQ(h.max_blocks, sum["blocks"]["max"].get<int64_t>());
  ASSERT_EQ(h.rises.size(), sum["blocks"]["rises"].size());
  ASSERT_NE(h.FirstMacroCrack(), nullptr);
  EXPECT_EQ(h.FirstMacroCrack()->break_index, first["break_index"].get<int64_t>());
  EXPECT_DOUBLE_EQ(h.FirstMacroCrack()->time / 3600.0, first["time_h"].get<double>());
  EXPECT_DOUBLE_EQ(100.0 * h.FirstMacroCrack()->w_mean, first["w_mean_pct"].get<double>());
  // the break it names is the stored break
  std::vector<BreakEvent> breaks;
  int64_t total = 0;
  ASSERT_TRUE(store_->Breaks(job.id, 100000, &breaks, &total).ok());
  ASSERT_LT(h.FirstMacroCrack()->break_index, static_cast<int64_t>(breaks.size()));
  EXPECT_EQ(breaks[h.FirstMacroCrack()->break_index].bond, h.FirstMacroCrack()->bond);

  // on the job's progress row
  JobRecord back;
  ASSERT_TRUE(store_->GetJob(job.id, &back).ok());
  ASSERT_TRUE(back.progress.has_first_macro_crack);
  EXPECT_EQ(back.progress.first_macro_crack.break_index, h.FirstMacroCrack()->break_index);
  EXPECT_EQ(back.progress.max_blocks, h.max_blocks);

  // streamed: progress before the crack has none, the latest progress carries it
  JobUpdate u;
  bool streamed = false;
  while (watcher->Pop(&u)) {
    if (u.kind != JobUpdate::Kind::kProgress) continue;
    if (u.job.progress.time < h.FirstMacroCrack()->time) {
      EXPECT_FALSE(u.job.progress.has_first_macro_crack);
    }
    if (u.job.progress.has_first_macro_crack) {
      streamed = true;
      EXPECT_EQ(u.job.progress.first_macro_crack.break_index, h.FirstMacroCrack()->break_index);
    }
  }
  EXPECT_TRUE(streamed);
}

}  // namespace
}  // namespace mudcrack::server
