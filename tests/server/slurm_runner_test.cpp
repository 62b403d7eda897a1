// Tests for server/slurm_runner.cpp: the state map and the narrowing check, then the Slurm executor
// against a real one-node Slurm cluster (deploy/slurm-test-cluster.sh, started here if it is not up;
// CTest runs these one at a time and stops the cluster after the last). Skipped, saying so, only where
// the Slurm and munge binaries are not installed.
#include "slurm_runner.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>

#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using testing::CommandResult;
using testing::Ctx;
using testing::Daemon;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;
using testing::WaitFor;

const std::string kBin = MUDCRACK_BIN_DIR;
const std::string kScript = std::string(MUDCRACK_SOURCE_DIR) + "/deploy/slurm-test-cluster.sh";
const std::string kClusterDir = MUDCRACK_SLURM_DIR;

TEST(SlurmStateClass, MapsEachSlurmStateToWhatTheJobDoes) {
  for (const char* s : {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "SUSPENDED"}) EXPECT_EQ(SlurmStateClass(s), "run") << s;
  EXPECT_EQ(SlurmStateClass("COMPLETED"), "succeeded");
  for (const char* s : {"FAILED", "TIMEOUT", "OUT_OF_MEMORY", "DEADLINE"}) EXPECT_EQ(SlurmStateClass(s), "failed") << s;
  EXPECT_EQ(SlurmStateClass("CANCELLED"), "cancelled");
  for (const char* s : {"NODE_FAIL", "PREEMPTED", "BOOT_FAIL"}) EXPECT_EQ(SlurmStateClass(s), "lost") << s;
  EXPECT_EQ(SlurmStateClass("SOMETHING_NEW"), "");
}

TEST(SlurmNarrowing, AStudyMayOnlyNarrowTheDaemonsSettings) {
  SlurmConfig c;
  c.partitions = {"short", "long"};
  c.accounts = {"lab"};
  c.time_limit_min = 60;
  c.cores_per_run = 4;
  EXPECT_TRUE(CheckSlurmNarrowing(c, {}).ok());
  EXPECT_TRUE(CheckSlurmNarrowing(c, {"long", "lab", 30, 2}).ok());
  ServiceStatus st = CheckSlurmNarrowing(c, {"gpu", "", 0, 0});
  ASSERT_EQ(st.violations.size(), 1u);
  EXPECT_EQ(st.violations[0].field, "slurm.partition");
  EXPECT_NE(st.message.find("short, long"), std::string::npos) << st.message;
  EXPECT_EQ(CheckSlurmNarrowing(c, {"", "other", 0, 0}).violations.at(0).field, "slurm.account");
  EXPECT_EQ(CheckSlurmNarrowing(c, {"", "", 61, 0}).violations.at(0).field, "slurm.time_limit_min");
  EXPECT_EQ(CheckSlurmNarrowing(c, {"", "", 0, 5}).violations.at(0).field, "slurm.cores_per_run");
}

class SlurmClusterTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    installed_ = RunCommand({"/bin/bash", kScript, "check"}, "/tmp").code == 0;
    if (!installed_) return;
    CommandResult r = RunCommand({"/bin/bash", kScript, "start", kClusterDir}, "/tmp", {}, 120s);
    started_ = r.code == 0;
    start_log_ = r.out + r.err;
  }

  void SetUp() override {
    if (!installed_)
      GTEST_SKIP() << "Slurm is not installed here (slurm-wlm and munge; deploy/install-deps.sh installs them): "
                      "the Slurm executor's integration tests did not run";
    ASSERT_TRUE(started_) << "the test cluster did not start: " << start_log_;
  }

  std::vector<std::string> Env() const { return {"SLURM_CONF=" + kClusterDir + "/slurm.conf"}; }

  // A daemon with the Slurm executor whose partitions are `partitions`.
  std::unique_ptr<Daemon> SlurmDaemon(const std::string& name, const std::string& partitions = "debug") {
    auto d = std::make_unique<Daemon>(kBin, dir_.path(), dir_ / name);
    std::vector<std::string> all = {"--executor", "slurm", "--workers", "4", "--slurm-mudcrack", kBin + "/mudcrack",
                                    "--slurm-poll-s", "0.3", "--slurm-partitions", partitions};
    token_[d.get()] = d->AddUser("alice");
    std::string why;
    EXPECT_TRUE(d->Start(all, Env(), &why)) << why;
    return d;
  }
  std::unique_ptr<Daemon> LocalDaemon(const std::string& name) {
    auto d = std::make_unique<Daemon>(kBin, dir_.path(), dir_ / name);
    token_[d.get()] = d->AddUser("alice");
    std::string why;
    EXPECT_TRUE(d->Start({"--workers", "2", "--cores", "2"}, {}, &why)) << why;
    return d;
  }

  v1::Study SubmitEnsemble(Daemon& d, int members, const std::vector<std::string>& overrides,
                           grpc::Status* status = nullptr) {
    v1::SubmitStudyRequest req;
    req.set_preset("demo");
    req.add_overrides("threads=1");
    for (const std::string& o : overrides) req.add_overrides(o);
    req.mutable_ensemble()->set_members(members);
    v1::Study s;
    auto ctx = Ctx(token_[&d]);
    grpc::Status st = d.stub().SubmitStudy(ctx.get(), req, &s);
    if (status != nullptr) {
      *status = st;
    } else {
      EXPECT_TRUE(st.ok()) << st.error_message();
    }
    return s;
  }
  v1::Study Get(Daemon& d, const std::string& id) {
    v1::GetStudyRequest req;
    req.set_study_id(id);
    v1::Study s;
    auto ctx = Ctx(token_[&d]);
    d.stub().GetStudy(ctx.get(), req, &s);
    return s;
  }
  bool WaitFinal(Daemon& d, const std::string& id, std::chrono::seconds timeout) {
    return WaitFor(
        [&] {
          v1::JobState s = Get(d, id).state();
          return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED || s == v1::JOB_STATE_CANCELLED;
        },
        timeout);
  }
  // The Slurm job ids the daemon submitted for job `job_id`, from its log, in order.
  std::vector<std::string> SlurmIds(Daemon& d, const std::string& job_id) {
    v1::GetResultsRequest req;
    req.set_job_id(job_id);
    req.set_max_points(1);
    v1::GetResultsResponse r;
    auto ctx = Ctx(token_[&d]);
    d.stub().GetResults(ctx.get(), req, &r);
    std::vector<std::string> ids;
    const std::string tag = "submitted as Slurm job ";
    for (const v1::JobLogEntry& e : r.log())
      if (e.message().rfind(tag, 0) == 0) ids.push_back(e.message().substr(tag.size(), e.message().find_first_of(", ", tag.size()) - tag.size()));
    return ids;
  }
  std::vector<std::string> Log(Daemon& d, const std::string& job_id) {
    v1::GetResultsRequest req;
    req.set_job_id(job_id);
    req.set_max_points(1);
    v1::GetResultsResponse r;
    auto ctx = Ctx(token_[&d]);
    d.stub().GetResults(ctx.get(), req, &r);
    std::vector<std::string> lines;
    for (const v1::JobLogEntry& e : r.log()) lines.push_back(e.kind() + ": " + e.message());
    return lines;
  }
  std::string Sh(const std::string& command) {
    return RunCommand({"/bin/sh", "-c", command}, dir_.path(), Env()).out;
  }
  std::string SlurmState(const std::string& slurm_id) {
    std::string s = Sh("squeue -h -j " + slurm_id + " --states=all -o %T");
    return s.substr(0, s.find('\n'));
  }
  std::string JobDir(Daemon& d, const std::string& job_id) const { return d.data() + "/jobs/" + job_id; }

  // A run's outputs with the wall-clock figures taken out: events.csv whole, timeseries.csv without its
  // wall_s column, summary.json without wall_seconds, stage_seconds, output_writer_seconds and performance
  // (timings, CPU seconds and the bytes held).
  static std::string Deterministic(const std::string& dir) {
    std::string out = ReadFile(dir + "/events.csv");
    std::istringstream ts(ReadFile(dir + "/timeseries.csv"));
    int wall_col = -1;
    for (std::string line; std::getline(ts, line);) {
      std::vector<std::string> cells;
      std::stringstream cs(line);
      for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
      if (wall_col < 0)
        for (size_t k = 0; k < cells.size(); ++k)
          if (cells[k] == "wall_s") wall_col = static_cast<int>(k);
      if (wall_col >= 0 && wall_col < static_cast<int>(cells.size())) cells.erase(cells.begin() + wall_col);
      for (const std::string& c : cells) out += c + ",";
      out += "\n";
    }
    nlohmann::json j = nlohmann::json::parse(ReadFile(dir + "/summary.json"), nullptr, false);
    if (j.is_object())
      for (const char* k : {"wall_seconds", "stage_seconds", "output_writer_seconds", "performance"}) j.erase(k);
    return out + j.dump();
  }

  static bool installed_;
  static bool started_;
  static std::string start_log_;
  TempDir dir_;
  std::map<const Daemon*, std::string> token_;
};

bool SlurmClusterTest::installed_ = false;
bool SlurmClusterTest::started_ = false;
std::string SlurmClusterTest::start_log_;

TEST_F(SlurmClusterTest, ADemoEnsembleThroughSlurmGivesTheLocalWorkersResultsBitForBit) {
  std::unique_ptr<Daemon> local = LocalDaemon("local");
  std::unique_ptr<Daemon> slurm = SlurmDaemon("slurm");
  const std::vector<std::string> shorter = {"stop.end_w_pct=150"};
  v1::Study a = SubmitEnsemble(*local, 3, shorter);
  v1::Study b = SubmitEnsemble(*slurm, 3, shorter);
  ASSERT_EQ(a.children_size(), 3);
  ASSERT_EQ(b.children_size(), 3);
  ASSERT_TRUE(WaitFinal(*local, a.id(), 300s));
  ASSERT_TRUE(WaitFinal(*slurm, b.id(), 300s)) << slurm->err();
  a = Get(*local, a.id());
  b = Get(*slurm, b.id());
  EXPECT_EQ(a.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(b.state(), v1::JOB_STATE_SUCCEEDED);
  std::set<std::string> seeds;
  for (int k = 0; k < 3; ++k) {
    const std::string ja = a.children(k).job().id(), jb = b.children(k).job().id();
    EXPECT_EQ(a.children(k).label(), b.children(k).label());
    seeds.insert(b.children(k).label());
    ASSERT_EQ(SlurmIds(*slurm, jb).size(), 1u) << "child " << k << " went through Slurm once";
    EXPECT_FALSE(ReadFile(JobDir(*slurm, jb) + "/events.csv").empty());
    EXPECT_EQ(Deterministic(JobDir(*local, ja)), Deterministic(JobDir(*slurm, jb))) << "child " << k;
  }
  EXPECT_EQ(seeds.size(), 3u) << "three different packings";
  // the aggregate table agrees too (the wall_s column aside)
  auto table = [&](Daemon& d, const std::string& id) {
    v1::GetStudyResultsRequest req;
    req.set_study_id(id);
    v1::GetStudyResultsResponse r;
    auto ctx = Ctx(token_[&d]);
    EXPECT_TRUE(d.stub().GetStudyResults(ctx.get(), req, &r).ok());
    return r;
  };
  v1::GetStudyResultsResponse ra = table(*local, a.id()), rb = table(*slurm, b.id());
  ASSERT_EQ(ra.rows_size(), 3);
  ASSERT_EQ(rb.rows_size(), 3);
  for (int k = 0; k < 3; ++k) {
    for (int m = 0; m < ra.metrics_size(); ++m) {
      if (ra.metrics(m) == "wall_s" || std::isnan(ra.rows(k).values(m))) continue;
      EXPECT_EQ(ra.rows(k).values(m), rb.rows(k).values(m)) << ra.metrics(m) << " of child " << k;
    }
  }
  EXPECT_EQ(local->Stop(), 0);
  EXPECT_EQ(slurm->Stop(), 0);
}

TEST_F(SlurmClusterTest, AChildScancelledFromOutsideIsCancelledSayingSo) {
  std::unique_ptr<Daemon> d = SlurmDaemon("data");
  v1::Study s = SubmitEnsemble(*d, 1, {});  // the whole demo: about 10 s of engine time
  const std::string job = s.children(0).job().id();
  std::vector<std::string> ids;
  ASSERT_TRUE(WaitFor([&] { return !(ids = SlurmIds(*d, job)).empty() && SlurmState(ids[0]) == "RUNNING"; }, 60s));
  Sh("scancel " + ids[0]);
  ASSERT_TRUE(WaitFinal(*d, s.id(), 60s));
  v1::Study after = Get(*d, s.id());
  EXPECT_EQ(after.children(0).job().state(), v1::JOB_STATE_CANCELLED);
  EXPECT_NE(after.children(0).job().error().message().find("cancelled outside mudcrackd"), std::string::npos)
      << after.children(0).job().error().message();
  EXPECT_EQ(after.state(), v1::JOB_STATE_FAILED) << "a study whose child was cancelled behind its back did not succeed";
  EXPECT_EQ(d->Stop(), 0);
}

TEST_F(SlurmClusterTest, CancellingTheStudyScancelsItsChildrenOnTheCluster) {
  std::unique_ptr<Daemon> d = SlurmDaemon("data");
  v1::Study s = SubmitEnsemble(*d, 2, {});
  std::vector<std::string> first, second;
  ASSERT_TRUE(WaitFor(
      [&] {
        return (first = SlurmIds(*d, s.children(0).job().id())).size() == 1 &&
               (second = SlurmIds(*d, s.children(1).job().id())).size() == 1 && SlurmState(first[0]) == "RUNNING";
      },
      60s));
  v1::CancelStudyRequest req;
  req.set_study_id(s.id());
  v1::Study c;
  auto ctx = Ctx(token_[d.get()]);
  ASSERT_TRUE(d->stub().CancelStudy(ctx.get(), req, &c).ok());
  ASSERT_TRUE(WaitFinal(*d, s.id(), 60s));
  v1::Study after = Get(*d, s.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(after.children_cancelled(), 2);
  EXPECT_TRUE(WaitFor([&] { return SlurmState(first[0]) == "CANCELLED" && SlurmState(second[0]) == "CANCELLED"; }, 30s))
      << SlurmState(first[0]) << " " << SlurmState(second[0]);
  EXPECT_EQ(d->Stop(), 0);
}

TEST_F(SlurmClusterTest, AfterKillNineTheDaemonReadoptsItsSlurmJobsAndRunsNoChildTwice) {
  std::unique_ptr<Daemon> d = SlurmDaemon("data");
  v1::Study s = SubmitEnsemble(*d, 3, {"stop.end_w_pct=140"});
  ASSERT_EQ(s.children_size(), 3);
  ASSERT_TRUE(WaitFor(
      [&] {
        for (const v1::StudyChild& c : s.children())
          if (SlurmIds(*d, c.job().id()).empty()) return false;
        return true;
      },
      60s));
  d->Kill9();
  std::string why;
  ASSERT_TRUE(d->Start({"--executor", "slurm", "--workers", "4", "--slurm-mudcrack", kBin + "/mudcrack", "--slurm-poll-s",
                        "0.3", "--slurm-partitions", "debug"},
                       Env(), &why))
      << why;
  ASSERT_TRUE(WaitFinal(*d, s.id(), 300s));
  v1::Study after = Get(*d, s.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(after.children_succeeded(), 3);
  // the daemon's job names on the cluster: exactly one Slurm job per child, each re-adopted
  const std::regex prefix(R"(job names (mudcrack-[0-9a-f]+)-<job id>)");
  std::smatch m;
  const std::string err = d->err();
  ASSERT_TRUE(std::regex_search(err, m, prefix)) << err;
  for (const v1::StudyChild& c : after.children()) {
    const std::string id = c.job().id();
    EXPECT_EQ(SlurmIds(*d, id).size(), 1u) << "child job " << id << " was submitted once";
    const std::string on_cluster = Sh("squeue -h --states=all -n " + m[1].str() + "-" + id + " -o %i");
    EXPECT_EQ(std::count(on_cluster.begin(), on_cluster.end(), '\n'), 1) << on_cluster;
    bool readopted = false;
    for (const std::string& l : Log(*d, id)) readopted = readopted || l.find("re-adopted Slurm job") != std::string::npos;
    EXPECT_TRUE(readopted) << "child job " << id;
    EXPECT_FALSE(ReadFile(JobDir(*d, id) + "/summary.json").empty());
  }
  EXPECT_EQ(d->Stop(), 0);
}

TEST_F(SlurmClusterTest, ARefusedSubmissionFailsTheChildWithSlurmsReason) {
  // the daemon's own partition list names one the cluster does not have
  std::unique_ptr<Daemon> d = SlurmDaemon("data", "nosuch");
  v1::Study s = SubmitEnsemble(*d, 1, {});
  ASSERT_TRUE(WaitFinal(*d, s.id(), 60s));
  v1::Study after = Get(*d, s.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_FAILED);
  const std::string why = after.children(0).job().error().message();
  EXPECT_NE(why.find("Slurm refused the submission"), std::string::npos) << why;
  EXPECT_NE(why.find("nvalid partition"), std::string::npos) << why;
  // and a study may not name a partition outside the daemon's list
  grpc::Status st;
  v1::SubmitStudyRequest req;
  req.set_preset("demo");
  req.mutable_ensemble()->set_members(1);
  req.mutable_slurm()->set_partition("debug");
  v1::Study refused;
  auto ctx = Ctx(token_[d.get()]);
  st = d->stub().SubmitStudy(ctx.get(), req, &refused);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("slurm.partition"), std::string::npos) << st.error_message();
  EXPECT_EQ(d->Stop(), 0);
}

}  // namespace
}  // namespace mudcrack::server
