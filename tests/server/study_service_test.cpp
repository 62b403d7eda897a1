// Tests for server/study_service.cpp: studies through the in-process daemon with the FakeRunner (no
// engine), then the real daemon (a fixture) killed with -9 in the middle of a demo ensemble, of a demo
// speed-vs-error study and of a demo calibration.
#include "study_service.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using testing::Ctx;
using testing::TempDir;
using testing::WaitFor;

// The lines of a text file (0 when there is none).
int Lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

class StudyServiceTest : public ::testing::Test {
 protected:
  void Start(testing::FakeRunner::Options fake, int max_queued = 100) {
    ServerOptions o = testing::FakeServerOptions(dir_.path(), fake, 2);
    o.max_queued_per_user = max_queued;
    ASSERT_TRUE(Server::BuildAndStart(o, &server_).ok());
    alice_ = testing::NewUser(server_->store(), "alice");
    bob_ = testing::NewUser(server_->store(), "bob");
    stub_ = testing::Stub(server_->port());
  }
  grpc::Status Submit(const std::string& token, int members, v1::Study* out, const std::string& request_id = "") {
    v1::SubmitStudyRequest req;
    req.set_preset("column");
    req.mutable_ensemble()->set_members(members);
    req.set_request_id(request_id);
    auto ctx = Ctx(token);
    return stub_->SubmitStudy(ctx.get(), req, out);
  }
  v1::Study Get(const std::string& token, const std::string& id, grpc::Status* st = nullptr) {
    v1::GetStudyRequest req;
    req.set_study_id(id);
    v1::Study s;
    auto ctx = Ctx(token);
    grpc::Status r = stub_->GetStudy(ctx.get(), req, &s);
    if (st != nullptr) *st = r;
    return s;
  }
  bool Final(const v1::Study& s) {
    return s.state() == v1::JOB_STATE_SUCCEEDED || s.state() == v1::JOB_STATE_FAILED || s.state() == v1::JOB_STATE_CANCELLED;
  }
  grpc::Status SubmitCalibration(const std::string& token, const std::string& spec_json, v1::Study* out) {
    v1::SubmitStudyRequest req;
    req.mutable_calibration()->set_spec_json(spec_json);
    auto ctx = Ctx(token);
    return stub_->SubmitStudy(ctx.get(), req, out);
  }

  TempDir dir_;
  std::unique_ptr<Server> server_;
  std::string alice_, bob_;
  std::unique_ptr<v1::SimulationService::Stub> stub_;
};

TEST_F(StudyServiceTest, AnEnsembleRunsAllItsChildrenAsTheOwnersJobsAndEnds) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  v1::Study s;
  ASSERT_TRUE(Submit(alice_, 4, &s).ok());
  ASSERT_EQ(s.children_size(), 4);
  EXPECT_EQ(s.kind(), "ensemble");
  std::set<std::string> labels;
  for (const v1::StudyChild& c : s.children()) {
    labels.insert(c.label());
    EXPECT_EQ(c.job().owner(), "alice");
    EXPECT_EQ(c.job().study_id(), s.id());
  }
  EXPECT_EQ(labels, (std::set<std::string>{"seed=1", "seed=2", "seed=3", "seed=4"}));
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice_, s.id())); }, 30s));
  v1::Study done = Get(alice_, s.id());
  EXPECT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(done.children_succeeded(), 4);
  // the children are listed among the owner's jobs, and each child is a job that can be fetched
  v1::ListJobsRequest lr;
  v1::ListJobsResponse list;
  auto ctx = Ctx(alice_);
  ASSERT_TRUE(stub_->ListJobs(ctx.get(), lr, &list).ok());
  EXPECT_EQ(list.total_size(), 4);
}

TEST_F(StudyServiceTest, AStudyOverTheQueueQuotaIsRefusedWholeAndStoresNothing) {
  ASSERT_NO_FATAL_FAILURE(Start({}, 5));
  v1::Study s;
  grpc::Status st = Submit(alice_, 6, &s);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(st.error_message().find("asks for 6 more"), std::string::npos) << st.error_message();
  std::vector<StudyRecord> studies;
  ASSERT_TRUE(server_->store()->ListStudies("", 10, &studies).ok());
  EXPECT_TRUE(studies.empty());
  int64_t queued = 0;
  ASSERT_TRUE(server_->store()->CountJobs("alice", JobState::kQueued, &queued).ok());
  EXPECT_EQ(queued, 0);
}

TEST_F(StudyServiceTest, AChildWithABadFieldIsRefusedNamingTheChildAndTheField) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  v1::SubmitStudyRequest req;
  req.set_preset("column");
  v1::SweepAxis* axis = req.mutable_sweep()->add_axes();
  axis->set_field("stop.end_time_h");
  axis->add_values("2");
  axis->add_values("-1");
  v1::Study s;
  auto ctx = Ctx(alice_);
  grpc::Status st = stub_->SubmitStudy(ctx.get(), req, &s);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("children[1] (stop.end_time_h=-1)"), std::string::npos) << st.error_message();
  EXPECT_NE(st.error_message().find("stop.end_time_h"), std::string::npos) << st.error_message();
}

// A calibration over the column preset: one parameter, two seeds, three evaluations at most. The
// FakeRunner writes no summary.json, so every run is a failed one (the missing penalty): the objective
// is flat, but the plumbing — children per evaluation, labels, progress, the outputs — is the real one.
std::string ColumnSpec(int max_evaluations, const std::string& tolerance = "1") {
  return R"({"name": "column-fit", "parameters": [{"name": "end_h", "field": "stop.end_time_h", "lower": 1, "upper": 3}],
    "experiments": [{"name": "col", "case": {"preset": "column"}, "seeds": 2, "first_seed": 5}],
    "targets": [{"name": "w_end", "experiment": "col", "observable": "summary.final.w_mean_pct", "value": 50,
                 "tolerance": )" + tolerance + R"(}],
    "budget": {"max_evaluations": )" + std::to_string(max_evaluations) + "}}";
}

TEST_F(StudyServiceTest, ACalibrationRunsEachEvaluationAsChildJobsAndEndsWithItsProgress) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  v1::Study s;
  grpc::Status st = SubmitCalibration(alice_, ColumnSpec(3), &s);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(s.kind(), "calibration");
  EXPECT_EQ(s.name(), "column-fit");
  EXPECT_EQ(s.calibration().max_evaluations(), 3);
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice_, s.id())); }, 30s));
  const v1::Study after = Get(alice_, s.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_SUCCEEDED) << after.calibration().error();
  const v1::CalibrationProgress& c = after.calibration();
  EXPECT_TRUE(c.finished());
  EXPECT_GE(c.evaluations(), 1);
  EXPECT_LE(c.evaluations(), 3);
  EXPECT_FALSE(c.stop_reason().empty());
  EXPECT_EQ(c.best_evaluation(), 0);  // a flat objective: the first stays the best
  // the outputs of `mudcrack calibrate`, in the study's directory; one logged row per point measured
  const std::filesystem::path out = std::filesystem::path(dir_.path()) / "studies" / s.id();
  EXPECT_TRUE(std::filesystem::exists(out / "calibration.json"));
  EXPECT_TRUE(std::filesystem::exists(out / "calibration_objective.svg"));
  const int lines = Lines(out / "calibration.csv");
  EXPECT_GE(lines - 1, 1);
  EXPECT_LE(lines - 1, c.evaluations());  // a point the optimiser asks for again is replayed, not measured
  // two children per point measured, in study order, labelled with their evaluation, seed and point
  ASSERT_EQ(after.children_total(), 2 * (lines - 1));
  for (const v1::StudyChild& child : after.children()) {
    const int k = child.index();
    EXPECT_EQ(child.job().state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_EQ(child.job().owner(), "alice");
    EXPECT_EQ(child.label().rfind("e" + std::to_string(k / 2) + " col seed=" + std::to_string(5 + k % 2) + " end_h=", 0), 0u)
        << child.label();
  }
  // the fit: the best point with each target's seeds (none produced: the FakeRunner writes no summary)
  v1::GetStudyResultsRequest rr;
  rr.set_study_id(s.id());
  v1::GetStudyResultsResponse r;
  auto ctx = Ctx(alice_);
  ASSERT_TRUE(stub_->GetStudyResults(ctx.get(), rr, &r).ok());
  ASSERT_EQ(r.fit().parameters_size(), 1);
  EXPECT_EQ(r.fit().parameters(0).name(), "end_h");
  EXPECT_EQ(r.fit().parameters(0).value(), 2.0);  // the middle of the range: the initial point
  ASSERT_EQ(r.fit().targets_size(), 1);
  EXPECT_EQ(r.fit().targets(0).missing(), 2);
  EXPECT_EQ(r.fit().targets(0).seeds_size(), 2);
  EXPECT_EQ(r.rows_size(), after.children_total());
}

TEST_F(StudyServiceTest, ACalibrationSpecWithAProblemIsRefusedNamingItsFieldPath) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  v1::Study s;
  grpc::Status st = SubmitCalibration(alice_, ColumnSpec(3, "0"), &s);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("calibration.targets[0].tolerance"), std::string::npos) << st.error_message();
  // a case file would be a path on the daemon's machine
  std::string with_file = ColumnSpec(3);
  const std::string inline_case = R"("case": {"preset": "column"})";
  with_file.replace(with_file.find(inline_case), inline_case.size(), R"("case_file": "column.json")");
  st = SubmitCalibration(alice_, with_file, &s);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("calibration.experiments[0].case_file"), std::string::npos) << st.error_message();
  // more children than a study may have
  st = SubmitCalibration(alice_, ColumnSpec(600), &s);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("calibration.budget.max_evaluations"), std::string::npos) << st.error_message();
  v1::ListStudiesRequest lr;
  v1::ListStudiesResponse list;
  auto ctx = Ctx(alice_);
  ASSERT_TRUE(stub_->ListStudies(ctx.get(), lr, &list).ok());
  EXPECT_EQ(list.studies_size(), 0);
}

TEST_F(StudyServiceTest, CancellingACalibrationStopsItsOptimiserAndCancelsItsChildren) {
  testing::FakeRunner::Options slow;
  slow.steps = 2000;  // 10 s per child: still running when cancelled
  ASSERT_NO_FATAL_FAILURE(Start(slow));
  v1::Study s;
  ASSERT_TRUE(SubmitCalibration(alice_, ColumnSpec(5), &s).ok());
  ASSERT_TRUE(WaitFor([&] { return Get(alice_, s.id()).children_running() == 2; }, 10s));
  v1::CancelStudyRequest req;
  req.set_study_id(s.id());
  v1::Study c;
  {
    auto ctx = Ctx(alice_);
    ASSERT_TRUE(stub_->CancelStudy(ctx.get(), req, &c).ok());
  }
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice_, s.id())); }, 10s));
  const v1::Study after = Get(alice_, s.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_TRUE(after.calibration().finished());
  EXPECT_EQ(after.calibration().stop_reason(), "cancelled");
  EXPECT_EQ(after.calibration().evaluations(), 0);  // the one in flight is not logged
  EXPECT_EQ(after.children_total(), 2);             // and no evaluation followed it
  EXPECT_EQ(after.children_cancelled(), 2);
}

TEST_F(StudyServiceTest, ASpeedVsErrorStudyRunsEachSettingAsAChildComparedWithTheReference) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  v1::SubmitStudyRequest req;
  req.set_preset("column");
  v1::SpeedVsErrorPlan* p = req.mutable_speed_vs_error();
  p->add_reference("hydraulics.max_step_s=30");
  p->add_variants()->add_overrides("hydraulics.max_step_s=120");
  p->add_seeds(4);
  p->add_seeds(5);
  v1::Study s;
  {
    auto ctx = Ctx(alice_);
    grpc::Status st = stub_->SubmitStudy(ctx.get(), req, &s);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  EXPECT_EQ(s.kind(), "speed_vs_error");
  ASSERT_EQ(s.children_size(), 4);
  EXPECT_EQ(s.children(2).label(), "reference @ seed=5");
  EXPECT_EQ(s.children(3).label(), "hydraulics.max_step_s=120 @ seed=5");
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice_, s.id())); }, 30s));
  EXPECT_EQ(Get(alice_, s.id()).state(), v1::JOB_STATE_SUCCEEDED);
  v1::GetStudyResultsRequest rr;
  rr.set_study_id(s.id());
  v1::GetStudyResultsResponse r;
  auto ctx = Ctx(alice_);
  ASSERT_TRUE(stub_->GetStudyResults(ctx.get(), rr, &r).ok());
  ASSERT_EQ(r.error_metrics_size(), 7);
  EXPECT_EQ(r.error_metrics(0).name(), "e_w_fmc_pp");
  EXPECT_EQ(r.error_metrics(0).tolerance(), 3.0);
  ASSERT_EQ(r.rows_size(), 4);
  const int refs[] = {0, 0, 2, 2};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(r.rows(k).reference_index(), refs[k]);
    EXPECT_EQ(r.rows(k).is_reference(), k % 2 == 0);
    EXPECT_EQ(r.rows(k).score(), std::numeric_limits<double>::infinity());  // the FakeRunner writes no summary
    EXPECT_FALSE(r.rows(k).pareto());
  }
}

TEST_F(StudyServiceTest, ASpeedVsErrorVariantThatChangesNothingOrABadPlanIsRefusedNamingTheField) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  auto submit = [&](const v1::SpeedVsErrorPlan& plan) {
    v1::SubmitStudyRequest req;
    req.set_preset("column");
    *req.mutable_speed_vs_error() = plan;
    v1::Study s;
    auto ctx = Ctx(alice_);
    return stub_->SubmitStudy(ctx.get(), req, &s);
  };
  v1::SpeedVsErrorPlan p;
  grpc::Status st = submit(p);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("speed_vs_error.variants"), std::string::npos) << st.error_message();
  // the same case as the reference, written another way
  p.add_reference("hydraulics.max_step_s=30");
  p.add_variants()->add_overrides("hydraulics.max_step_s=60");
  p.add_variants()->add_overrides("hydraulics.max_step_s=30.0");
  st = submit(p);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("speed_vs_error.variants[1]"), std::string::npos) << st.error_message();
  EXPECT_NE(st.error_message().find("same case as speed_vs_error.reference"), std::string::npos) << st.error_message();
  // a variant whose value the case refuses names the variant and the case's field
  p.mutable_variants(1)->set_overrides(0, "hydraulics.max_step_s=-1");
  st = submit(p);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("speed_vs_error.variants[1] (hydraulics.max_step_s=-1)"), std::string::npos)
      << st.error_message();
  v1::ListStudiesRequest lr;
  v1::ListStudiesResponse list;
  auto ctx = Ctx(alice_);
  ASSERT_TRUE(stub_->ListStudies(ctx.get(), lr, &list).ok());
  EXPECT_EQ(list.studies_size(), 0);
}

TEST_F(StudyServiceTest, CancellingTheStudyCancelsEveryChildThatHadNotEnded) {
  testing::FakeRunner::Options slow;
  slow.steps = 2000;  // 10 s per child: still running when cancelled
  ASSERT_NO_FATAL_FAILURE(Start(slow));
  v1::Study s;
  ASSERT_TRUE(Submit(alice_, 5, &s).ok());
  ASSERT_TRUE(WaitFor([&] { return Get(alice_, s.id()).children_running() == 2; }, 10s));
  v1::CancelStudyRequest req;
  req.set_study_id(s.id());
  v1::Study c;
  {
    auto ctx = Ctx(alice_);
    ASSERT_TRUE(stub_->CancelStudy(ctx.get(), req, &c).ok());
  }
  EXPECT_TRUE(c.cancel_requested());
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice_, s.id())); }, 10s));
  v1::Study after = Get(alice_, s.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(after.children_cancelled(), 5);
  // a second cancel has nothing left to cancel
  auto ctx = Ctx(alice_);
  EXPECT_EQ(stub_->CancelStudy(ctx.get(), req, &c).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
}

TEST_F(StudyServiceTest, AnotherUsersStudyIsNotFound) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  v1::Study s;
  ASSERT_TRUE(Submit(alice_, 1, &s).ok());
  grpc::Status st;
  Get(bob_, s.id(), &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(StudyServiceTest, TheSameRequestIdReturnsTheFirstStudy) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  v1::Study a, b;
  ASSERT_TRUE(Submit(alice_, 2, &a, "once").ok());
  ASSERT_TRUE(Submit(alice_, 2, &b, "once").ok());
  EXPECT_EQ(a.id(), b.id());
  EXPECT_EQ(b.children_size(), 2);
}

// The real daemon's flags in the kill -9 tests: two workers, frequent checkpoints.
const std::vector<std::string> kDaemonFlags = {"--workers", "2", "--cores", "2", "--checkpoint-min-interval-s", "0.2"};

void DaemonSubmit(testing::Daemon& d, const std::string& token, const v1::SubmitStudyRequest& req, v1::Study* s) {
  auto ctx = Ctx(token);
  grpc::Status st = d.stub().SubmitStudy(ctx.get(), req, s);
  ASSERT_TRUE(st.ok()) << st.error_message();
}

v1::Study DaemonStudy(testing::Daemon& d, const std::string& token, const std::string& id) {
  v1::GetStudyRequest g;
  g.set_study_id(id);
  v1::Study out;
  auto ctx = Ctx(token);
  d.stub().GetStudy(ctx.get(), g, &out);
  return out;
}

// The real daemon (the engine runs the children) with alice as its user, started with kDaemonFlags.
class StudyServiceDaemon : public ::testing::Test {
 protected:
  void SetUp() override {
    token_ = daemon_.AddUser("alice");
    std::string why;
    ASSERT_TRUE(daemon_.Start(kDaemonFlags, {}, &why)) << why;
  }

  // The demo to a third of its drying (a few seconds per child), checkpointing every 0.5 s.
  static v1::SubmitStudyRequest DemoThird() {
    v1::SubmitStudyRequest req;
    req.set_preset("demo");
    for (const char* o : {"threads=1", "output.checkpoint_every_s=0.5", "stop.end_w_pct=140"}) req.add_overrides(o);
    return req;
  }
  // Submits `req`, kills the daemon with -9 a second after two children started, starts it again and
  // waits until the study succeeded or failed.
  void KillMidStudyThenFinish(const v1::SubmitStudyRequest& req, v1::Study* s) {
    ASSERT_NO_FATAL_FAILURE(DaemonSubmit(daemon_, token_, req, s));
    auto get = [&] { return DaemonStudy(daemon_, token_, s->id()); };
    ASSERT_TRUE(WaitFor([&] { return get().children_running() == 2; }, 60s));
    std::this_thread::sleep_for(1000ms);  // into the runs, past a checkpoint
    daemon_.Kill9();
    std::string why;
    ASSERT_TRUE(daemon_.Start(kDaemonFlags, {}, &why)) << why;
    ASSERT_TRUE(WaitFor([&] { return get().state() == v1::JOB_STATE_SUCCEEDED || get().state() == v1::JOB_STATE_FAILED; }, 600s));
  }

  TempDir dir_;
  testing::Daemon daemon_{MUDCRACK_BIN_DIR, dir_.path(), dir_ / "data"};
  std::string token_;
};

TEST_F(StudyServiceDaemon, KilledWithMinusNineMidStudyItResumesLosingAndDuplicatingNoChild) {
  testing::Daemon& d = daemon_;
  const std::string& token = token_;
  v1::SubmitStudyRequest req = DemoThird();
  req.mutable_ensemble()->set_members(4);
  v1::Study s;
  ASSERT_NO_FATAL_FAILURE(KillMidStudyThenFinish(req, &s));
  auto get = [&] { return DaemonStudy(d, token, s.id()); };
  v1::Study after = get();
  EXPECT_EQ(after.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(after.children_total(), 4);
  EXPECT_EQ(after.children_succeeded(), 4);
  // exactly the four children exist (no child lost, none added), each with one result
  v1::ListJobsRequest lr;
  v1::ListJobsResponse list;
  auto ctx = Ctx(token);
  ASSERT_TRUE(d.stub().ListJobs(ctx.get(), lr, &list).ok());
  EXPECT_EQ(list.total_size(), 4);
  int resumed_or_reran = 0;
  for (const v1::StudyChild& c : after.children()) resumed_or_reran += c.job().attempts() == 2;
  EXPECT_GE(resumed_or_reran, 1) << "a child was running at the kill and ran again after it";
  EXPECT_EQ(d.Stop(), 0);
}

TEST_F(StudyServiceDaemon, KilledWithMinusNineMidSpeedVsErrorStudyItsTableComesWholeAfterTheRestart) {
  testing::Daemon& d = daemon_;
  const std::string& token = token_;
  v1::SubmitStudyRequest req = DemoThird();
  v1::SpeedVsErrorPlan* p = req.mutable_speed_vs_error();
  p->add_reference("coupling.radius_threshold=2e-3");
  p->add_variants()->add_overrides("coupling.radius_threshold=8e-3");
  p->add_variants()->add_overrides("motion.relax_tolerance=3e-2");
  v1::Study s;
  ASSERT_NO_FATAL_FAILURE(KillMidStudyThenFinish(req, &s));
  auto get = [&] { return DaemonStudy(d, token, s.id()); };
  EXPECT_EQ(get().state(), v1::JOB_STATE_SUCCEEDED);
  v1::GetStudyResultsRequest rr;
  rr.set_study_id(s.id());
  v1::GetStudyResultsResponse r;
  auto ctx = Ctx(token);
  ASSERT_TRUE(d.stub().GetStudyResults(ctx.get(), rr, &r).ok());
  ASSERT_EQ(r.rows_size(), 3);  // none lost, none added
  int resumed = 0;
  for (const v1::StudyResultRow& row : r.rows()) {
    EXPECT_EQ(row.state(), v1::JOB_STATE_SUCCEEDED) << row.label();
    EXPECT_GT(row.cost_s(), 0.0) << row.label();
    EXPECT_FALSE(std::isinf(row.score())) << row.label();
    ASSERT_EQ(row.errors_size(), 7);
  }
  const v1::Study after = get();
  for (const v1::StudyChild& c : after.children()) resumed += c.job().attempts() == 2;
  EXPECT_GE(resumed, 1) << "a child was running at the kill and ran again after it";
  EXPECT_TRUE(r.rows(0).is_reference());
  for (double e : r.rows(0).errors()) EXPECT_EQ(e, 0.0);
  EXPECT_EQ(d.Stop(), 0);
}

// The demo at a third of its drying (a few seconds a run), one parameter (the end moisture itself: the
// objective then depends on it for sure), two seeds, four evaluations at most.
constexpr const char* kDemoSpec = R"({"name": "demo-fit",
  "parameters": [{"name": "end_w", "field": "stop.end_w_pct", "lower": 138, "upper": 144}],
  "experiments": [{"name": "demo", "case": {"preset": "demo"}, "seeds": 2,
                   "set": ["threads=1", "output.checkpoint_every_s=0.5"]}],
  "targets": [{"name": "w_end", "experiment": "demo", "observable": "summary.final.w_mean_pct", "value": 139, "tolerance": 1}],
  "budget": {"max_evaluations": 4}})";

TEST_F(StudyServiceDaemon, KilledWithMinusNineMidCalibrationItResumesRunningNoChildTwice) {
  testing::Daemon& d = daemon_;
  const std::string& token = token_;
  const std::vector<std::string>& flags = kDaemonFlags;
  std::string why;
  v1::SubmitStudyRequest req;
  req.mutable_calibration()->set_spec_json(kDemoSpec);
  v1::Study s;
  ASSERT_NO_FATAL_FAILURE(DaemonSubmit(d, token, req, &s));
  auto get = [&] { return DaemonStudy(d, token, s.id()); };
  // killed with the first evaluation logged and the second one's children running
  ASSERT_TRUE(WaitFor([&] { const v1::Study g = get(); return g.calibration().evaluations() >= 1 && g.children_running() == 2; }, 120s));
  std::this_thread::sleep_for(1000ms);  // into the runs, past a checkpoint
  const v1::Study before = get();
  d.Kill9();
  ASSERT_TRUE(d.Start(flags, {}, &why)) << why;
  ASSERT_TRUE(WaitFor([&] { return get().calibration().finished(); }, 600s));
  const v1::Study after = get();
  EXPECT_EQ(after.state(), v1::JOB_STATE_SUCCEEDED) << after.calibration().error();
  // one logged row per point measured: the replayed ones were not measured twice
  const int measured = Lines(std::filesystem::path(d.data()) / "studies" / s.id() / "calibration.csv") - 1;
  EXPECT_GE(measured, 2);
  EXPECT_LE(measured, after.calibration().evaluations());
  // two children per point measured (none lost, none added), each a job of its own with one result
  EXPECT_EQ(after.children_total(), 2 * measured);
  std::set<std::string> labels;
  for (const v1::StudyChild& c : after.children()) {
    labels.insert(c.label());
    EXPECT_EQ(c.job().state(), v1::JOB_STATE_SUCCEEDED) << c.label();
  }
  EXPECT_EQ(labels.size(), after.children().size());
  v1::ListJobsRequest lr;
  v1::ListJobsResponse list;
  auto ctx = Ctx(token);
  ASSERT_TRUE(d.stub().ListJobs(ctx.get(), lr, &list).ok());
  EXPECT_EQ(list.total_size(), after.children_total());
  // the children done before the kill were not run again; those running then ran on after it
  int done_before = 0;
  for (int k = 0; k < before.children_size(); ++k) {
    if (before.children(k).job().state() != v1::JOB_STATE_SUCCEEDED) continue;
    ++done_before;
    EXPECT_EQ(after.children(k).job().attempts(), 1) << after.children(k).label();
  }
  EXPECT_GE(done_before, 2);
  EXPECT_EQ(d.Stop(), 0);
}

}  // namespace
}  // namespace mudcrack::server
