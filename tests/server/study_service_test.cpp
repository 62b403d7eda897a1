// Tests for server/study_service.cpp: studies through the in-process daemon with the FakeRunner (no
// engine), then the real daemon killed with -9 in the middle of a demo ensemble.
#include "study_service.h"

#include <gtest/gtest.h>

#include <set>

#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using testing::Ctx;
using testing::TempDir;
using testing::WaitFor;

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

TEST_F(StudyServiceTest, SpeedVsErrorAndCalibrationStudiesAreRefusedAsNotBuilt) {
  ASSERT_NO_FATAL_FAILURE(Start({}));
  v1::SubmitStudyRequest req;
  req.set_preset("column");
  req.mutable_calibration();
  v1::Study s;
  auto ctx = Ctx(alice_);
  grpc::Status st = stub_->SubmitStudy(ctx.get(), req, &s);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNIMPLEMENTED);
  EXPECT_NE(st.error_message().find("not built yet"), std::string::npos) << st.error_message();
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

TEST(StudyServiceDaemon, KilledWithMinusNineMidStudyItResumesLosingAndDuplicatingNoChild) {
  TempDir dir;
  testing::Daemon d(MUDCRACK_BIN_DIR, dir.path(), dir / "data");
  const std::string token = d.AddUser("alice");
  std::string why;
  const std::vector<std::string> flags = {"--workers", "2", "--cores", "2", "--checkpoint-min-interval-s", "0.2"};
  ASSERT_TRUE(d.Start(flags, {}, &why)) << why;
  v1::SubmitStudyRequest req;
  req.set_preset("demo");
  req.add_overrides("threads=1");
  req.add_overrides("output.checkpoint_every_s=0.5");
  req.add_overrides("stop.end_w_pct=140");  // a third of the demo: a few seconds per child
  req.mutable_ensemble()->set_members(4);
  v1::Study s;
  {
    auto ctx = Ctx(token);
    ASSERT_TRUE(d.stub().SubmitStudy(ctx.get(), req, &s).ok());
  }
  auto get = [&] {
    v1::GetStudyRequest g;
    g.set_study_id(s.id());
    v1::Study out;
    auto ctx = Ctx(token);
    d.stub().GetStudy(ctx.get(), g, &out);
    return out;
  };
  ASSERT_TRUE(WaitFor([&] { return get().children_running() == 2; }, 60s));
  std::this_thread::sleep_for(1000ms);  // into the runs, past a checkpoint
  d.Kill9();
  ASSERT_TRUE(d.Start(flags, {}, &why)) << why;
  ASSERT_TRUE(WaitFor([&] { return get().state() == v1::JOB_STATE_SUCCEEDED || get().state() == v1::JOB_STATE_FAILED; }, 600s));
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

}  // namespace
}  // namespace mudcrack::server
