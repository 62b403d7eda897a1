// Tests for server/job_runner.cpp: SimulationRunner running a real (short) demo case into a real store
// and watch hub — the engine's crack history stored, on the job's progress, and streamed to watchers.
#include "job_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <thread>

#include "case_convert.h"
#include "mudcrack/scene.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using testing::TempDir;

class SimulationRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(MetadataStore::Open(dir_ / "store.db", &store_).ok()); }

  // A running job of the demo preset cut short after its first macro-cracks (about 0.05 h); end_time_h
  // 0 keeps the preset's end (the whole demo, about 10 s), hdf5 writes result.h5 (its snapshots).
  JobRecord RunningDemoJob(double end_time_h, bool hdf5 = false, double checkpoint_every_s = 0.0) {
    CaseSpec c;
    EXPECT_TRUE(GetPreset("demo", &c).ok());
    if (end_time_h > 0) c.stop.end_time_h = end_time_h;
    c.output.hdf5 = hdf5;
    if (checkpoint_every_s > 0) c.output.checkpoint_every_s = checkpoint_every_s;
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

  SimulationRunnerOptions Options() const {
    SimulationRunnerOptions o;
    o.jobs_dir = dir_ / "jobs";
    o.flush_interval_s = 0.0;
    o.min_checkpoint_interval_s = 0.0;
    return o;
  }
  // Runs job to its end in one attempt.
  RunOutcome RunToTheEnd(const JobRecord& job) {
    SimulationRunner runner(Options(), store_.get(), &hub_);
    RunControl control;
    return runner.Run(job, control);
  }
  enum class Stop { kCrash, kShutdown };
  // Runs job until its stored checkpoint passes `stop_h` and stops it: kShutdown as a daemon's SIGTERM
  // does (a checkpoint of where it stopped when that is between steps, the job back to the queue),
  // kCrash as a kill -9 leaves it (files written past the checkpoint, the job still RUNNING); then
  // `between` (e.g. damaging the checkpoint), and the job runs again to its end, as the next daemon would.
  RunOutcome RunInterruptedAt(const JobRecord& job, double stop_h, Stop how, const std::function<void()>& between) {
    SimulationRunner runner(Options(), store_.get(), &hub_);
    RunControl control;
    std::atomic<bool> done{false};
    std::thread stopper([&] {
      JobRecord j;
      while (!done) {
        if (store_->GetJob(job.id, &j).ok() && !j.checkpoint.empty() && j.checkpoint_time >= stop_h * 3600.0) {
          control.Cancel(how == Stop::kShutdown ? RunControl::Reason::kShutdown : RunControl::Reason::kUserCancel);
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
    const RunOutcome first = runner.Run(job, control);
    done = true;
    stopper.join();
    EXPECT_EQ(first.kind, how == Stop::kShutdown ? RunOutcome::Kind::kInterrupted : RunOutcome::Kind::kCancelled)
        << first.message;
    if (how == Stop::kShutdown) {
      EXPECT_TRUE(store_->RequeueJob(job.id, first.wall_total_s).ok());
      bool applied = false;
      EXPECT_TRUE(store_->MarkRunning(job.id, 2, &applied).ok());
    }
    between();
    JobRecord again;
    EXPECT_TRUE(store_->GetJob(job.id, &again).ok());
    RunControl control2;
    return runner.Run(again, control2);
  }
  std::string JobFile(const JobRecord& job, const std::string& name) const {
    return testing::ReadFile(JobDirectory(dir_ / "jobs", job.id) + "/" + name);
  }
  // summary.json without what legitimately differs between attempts: wall times, the job's directory,
  // the performance section (timings, CPU seconds, the bytes held)
  static nlohmann::json Comparable(nlohmann::json j) {
    if (j.is_object()) {
      nlohmann::json out = nlohmann::json::object();
      for (auto& [k, v] : j.items())
        if (!std::regex_search(k, std::regex("wall|seconds|stage|profile|elapsed|_s_per|rate_per_s|per_second|^performance$")))
          out[k] = Comparable(v);
      return out;
    }
    if (j.is_array())
      for (auto& v : j) v = Comparable(v);
    return j;
  }
  // a table without its last column, wall_s (the wall time each row was written at)
  static std::string WithoutWallTime(const std::string& csv) {
    EXPECT_NE(csv.find(",wall_s\n"), std::string::npos) << "wall_s is the time series' last column";
    return std::regex_replace(csv, std::regex(",[^,\n]*\n"), "\n");
  }
  nlohmann::json Summary(const JobRecord& job) const { return Comparable(nlohmann::json::parse(JobFile(job, "summary.json"))); }
  void ExpectSameRecord(const JobRecord& a, const JobRecord& b) const {
    EXPECT_EQ(JobFile(a, "events.csv"), JobFile(b, "events.csv"));
    EXPECT_EQ(WithoutWallTime(JobFile(a, "timeseries.csv")), WithoutWallTime(JobFile(b, "timeseries.csv")));
    const nlohmann::json sa = Summary(a), sb = Summary(b);
    EXPECT_EQ(sa, sb) << nlohmann::json::diff(sa, sb).dump(1);
  }
  bool LogHas(const JobRecord& job, const std::string& kind, const std::string& text) {
    std::vector<LogEntry> log;
    EXPECT_TRUE(store_->Log(job.id, &log).ok());
    for (const LogEntry& e : log)
      if (e.kind == kind && e.message.find(text) != std::string::npos) return true;
    return false;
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

TEST_F(SimulationRunnerTest, AfterACrashOrAShutdownTheResumedRecordEqualsTheUninterruptedOne) {
  // to 0.2 h: the snapshot at w = 140 % (about 0.14 h) is taken before the stop, events on both sides
  const JobRecord whole = RunningDemoJob(0.2, true, 0.05);
  ASSERT_EQ(RunToTheEnd(whole).kind, RunOutcome::Kind::kSucceeded);
  for (Stop how : {Stop::kCrash, Stop::kShutdown}) {
    const JobRecord cut = RunningDemoJob(0.2, true, 0.05);
    const RunOutcome out = RunInterruptedAt(cut, 0.15, how, [] {});
    ASSERT_EQ(out.kind, RunOutcome::Kind::kSucceeded) << out.message;
    EXPECT_TRUE(LogHas(cut, "resumed", "from the checkpoint")) << (how == Stop::kCrash ? "crash" : "shutdown");
    ExpectSameRecord(whole, cut);
  }
}

TEST_F(SimulationRunnerTest, ADamagedCheckpointIsRefusedAndTheJobRerunsToTheUninterruptedResult) {
  // the probe of issue 25: 8 KB of random bytes a third of the way into the checkpoint
  const JobRecord whole = RunningDemoJob(0.2, false, 0.05);
  ASSERT_EQ(RunToTheEnd(whole).kind, RunOutcome::Kind::kSucceeded);
  const JobRecord cut = RunningDemoJob(0.2, false, 0.05);
  const std::string checkpoint = JobDirectory(dir_ / "jobs", cut.id) + "/" + SimulationRunner::kCheckpointFile;
  const RunOutcome out = RunInterruptedAt(cut, 0.1, Stop::kCrash, [&] {
    std::fstream f(checkpoint, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(0, std::ios::end);
    const std::streamoff size = f.tellg();
    ASSERT_GT(size, 3 * 8192);
    std::mt19937 rng(3);
    std::string junk(8192, '\0');
    for (char& c : junk) c = static_cast<char>(rng());
    f.seekp(size / 3);
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  });
  ASSERT_EQ(out.kind, RunOutcome::Kind::kSucceeded) << out.message;
  EXPECT_TRUE(LogHas(cut, "rerun", "checkpoint is damaged")) << "the refusal is in the job's log";
  EXPECT_FALSE(LogHas(cut, "resumed", "from the checkpoint"));
  ExpectSameRecord(whole, cut);
}

TEST_F(SimulationRunnerTest, ADeletedCheckpointIsLoggedAndTheJobRerunsToTheUninterruptedResult) {
  const JobRecord whole = RunningDemoJob(0.2, false, 0.05);
  ASSERT_EQ(RunToTheEnd(whole).kind, RunOutcome::Kind::kSucceeded);
  const JobRecord cut = RunningDemoJob(0.2, false, 0.05);
  const std::string checkpoint = JobDirectory(dir_ / "jobs", cut.id) + "/" + SimulationRunner::kCheckpointFile;
  const RunOutcome out = RunInterruptedAt(cut, 0.1, Stop::kCrash, [&] { ASSERT_TRUE(std::filesystem::remove(checkpoint)); });
  ASSERT_EQ(out.kind, RunOutcome::Kind::kSucceeded) << out.message;
  EXPECT_TRUE(LogHas(cut, "rerun", "checkpoint missing")) << "the missing file is in the job's log";
  EXPECT_FALSE(LogHas(cut, "resumed", "from the checkpoint"));
  ExpectSameRecord(whole, cut);
}

}  // namespace
}  // namespace mudcrack::server
