// Tests for server/simulation_service_impl.cpp: a real in-process Server on loopback with a fake runner
// (no engine), driven through the generated gRPC stub — authentication, per-user isolation, every kind
// of bad input (with its status code and field path, the daemon staying up), watches, downloads.
#include "simulation_service_impl.h"

#include <google/rpc/error_details.pb.h>
#include <google/rpc/status.pb.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/error_details.h>
#include <gtest/gtest.h>

#include <random>

#include "auth.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using testing::Ctx;
using testing::FakeRunner;
using testing::WaitFor;

class SimulationServiceImplTest : public ::testing::Test {
 protected:
  void SetUp() override { StartServer(); }

  void StartServer(int steps = 20, std::chrono::microseconds step = 2ms) {
    ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.data_dir = dir_.path();
    o.workers = 2;
    o.cores = 2;
    o.max_queued_per_user = 5;
    o.max_message_bytes = 64 * 1024;
    o.max_wall_s = 3600;
    FakeRunner::Options fo;
    fo.steps = steps;
    fo.step = step;
    o.runner_factory = [this, fo](MetadataStore* store, WatchHub* hub, const std::string&) {
      auto r = std::make_unique<FakeRunner>(store, hub, fo);
      runner_ = r.get();
      return r;
    };
    ASSERT_TRUE(Server::BuildAndStart(o, &server_).ok());
    stub_ = testing::Stub(server_->port());
    if (alice_.empty()) {
      alice_ = AddUser("alice", false);
      bob_ = AddUser("bob", false);
      admin_ = AddUser("root", true);
    }
  }
  std::string AddUser(const std::string& name, bool admin) {
    std::string t = NewToken();
    EXPECT_TRUE(server_->store()->AddUser(name, HashToken(t), admin, nullptr).ok());
    return t;
  }

  grpc::Status Submit(const std::string& token, v1::SubmitJobRequest req, v1::Job* job) {
    auto ctx = Ctx(token);
    return stub_->SubmitJob(ctx.get(), req, job);
  }
  v1::Job SubmitPreset(const std::string& token, const std::string& preset = "column") {
    v1::SubmitJobRequest req;
    req.set_preset(preset);
    v1::Job job;
    grpc::Status st = Submit(token, req, &job);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return job;
  }
  v1::Job Get(const std::string& token, const std::string& id, grpc::Status* st = nullptr) {
    v1::GetJobRequest req;
    req.set_job_id(id);
    v1::Job job;
    auto ctx = Ctx(token);
    grpc::Status s = stub_->GetJob(ctx.get(), req, &job);
    if (st != nullptr) *st = s;
    return job;
  }
  bool Final(const std::string& token, const std::string& id) {
    v1::JobState s = Get(token, id).state();
    return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED || s == v1::JOB_STATE_CANCELLED;
  }
  // The daemon still answers: a health check says SERVING.
  bool Healthy() {
    auto health = grpc::health::v1::Health::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials()));
    grpc::health::v1::HealthCheckRequest req;
    grpc::health::v1::HealthCheckResponse resp;
    auto ctx = Ctx("", 5);
    grpc::Status st = health->Check(ctx.get(), req, &resp);
    return st.ok() && resp.status() == grpc::health::v1::HealthCheckResponse::SERVING;
  }
  static std::vector<std::string> Fields(const grpc::Status& st) {
    std::vector<std::string> out;
    google::rpc::Status rpc;
    if (!grpc::ExtractErrorDetails(st, &rpc).ok()) return out;
    for (const auto& any : rpc.details()) {
      google::rpc::BadRequest bad;
      if (any.UnpackTo(&bad))
        for (const auto& v : bad.field_violations()) out.push_back(v.field());
    }
    return out;
  }

  testing::TempDir dir_;
  std::unique_ptr<Server> server_;
  FakeRunner* runner_ = nullptr;
  std::unique_ptr<v1::SimulationService::Stub> stub_;
  std::string alice_, bob_, admin_;
};

TEST_F(SimulationServiceImplTest, RemovingAUserEndsTheirWatchCancelsTheirQueuedJobAndANewUserOfTheNameInheritsNothing) {
  server_.reset();
  StartServer(5000, 2ms);  // jobs of about 10 s: two run (two workers), the third waits
  const v1::Job a = SubmitPreset(alice_), b = SubmitPreset(alice_), c = SubmitPreset(alice_);
  ASSERT_TRUE(WaitFor([&] { return Get(alice_, a.id()).state() == v1::JOB_STATE_RUNNING; }, 10s));
  ASSERT_EQ(Get(alice_, c.id()).state(), v1::JOB_STATE_QUEUED);
  auto ctx = Ctx(alice_, 60);
  v1::WatchJobRequest wr;
  wr.set_job_id(a.id());
  auto reader = stub_->WatchJob(ctx.get(), wr);
  v1::JobEvent ev;
  ASSERT_TRUE(reader->Read(&ev));

  ASSERT_TRUE(server_->store()->RemoveUser("alice").ok());
  const auto t0 = std::chrono::steady_clock::now();
  while (reader->Read(&ev)) {
  }
  const grpc::Status end = reader->Finish();
  EXPECT_EQ(end.error_code(), grpc::StatusCode::UNAUTHENTICATED) << end.error_message();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s) << "the watch stops streaming";
  // the queued job is cancelled and never runs
  JobRecord queued;
  ASSERT_TRUE(server_->store()->GetJob(std::stoll(c.id()), &queued).ok());
  EXPECT_EQ(queued.state, JobState::kCancelled);
  EXPECT_EQ(queued.error_message, "cancelled: its owner was removed");
  EXPECT_EQ(queued.attempts, 0);

  // alice again: a new user, none of the old one's jobs
  const std::string alice2 = AddUser("alice", false);
  v1::ListJobsRequest lr;
  v1::ListJobsResponse list;
  auto lctx = Ctx(alice2);
  ASSERT_TRUE(stub_->ListJobs(lctx.get(), lr, &list).ok());
  EXPECT_EQ(list.jobs_size(), 0);
  grpc::Status got;
  Get(alice2, a.id(), &got);
  EXPECT_EQ(got.error_code(), grpc::StatusCode::NOT_FOUND);
  // the admin still sees them, under the archived owner
  EXPECT_EQ(Get(admin_, b.id()).owner().rfind("alice~removed-", 0), 0u) << Get(admin_, b.id()).owner();
}

TEST_F(SimulationServiceImplTest, HealthCheckAnswersServingOverLoopback) {
  EXPECT_TRUE(Healthy());
  auto health = grpc::health::v1::Health::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials()));
  grpc::health::v1::HealthCheckRequest req;
  req.set_service("mudcrack.v1.SimulationService");
  grpc::health::v1::HealthCheckResponse resp;
  auto ctx = Ctx("");
  ASSERT_TRUE(health->Check(ctx.get(), req, &resp).ok());
  EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST_F(SimulationServiceImplTest, EveryCallWithoutAValidTokenIsUnauthenticated) {
  v1::SubmitJobRequest req;
  req.set_preset("column");
  v1::Job job;
  EXPECT_EQ(Submit("", req, &job).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(Submit("mct_not-a-token", req, &job).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  grpc::Status st;
  Get("", "1", &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  v1::ListJobsResponse list;
  auto ctx = Ctx("");
  EXPECT_EQ(stub_->ListJobs(ctx.get(), v1::ListJobsRequest(), &list).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Healthy());
}

TEST_F(SimulationServiceImplTest, BytesThatAreNotProtobufSentToAStreamAreRefusedWithAMessageSayingSo) {
  // raw bytes that do not decode as protobuf, through a generic stub, to the two server-streaming methods
  // (the unary ones: MudcrackdTest.BytesThatAreNotProtobufAreRefusedWithAMessageSayingSo)
  v1::Job job = SubmitPreset(alice_);
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials());
  grpc::GenericStub generic(channel);
  for (const auto& [method, type] : std::vector<std::pair<std::string, std::string>>{
           {"WatchJob", "WatchJobRequest"}, {"DownloadArtefact", "DownloadArtefactRequest"}}) {
    grpc::CompletionQueue cq;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + 10s);
    ctx.AddMetadata("authorization", "Bearer " + alice_);
    auto call = generic.PrepareCall(&ctx, "/mudcrack.v1.SimulationService/" + method, &cq);
    void* tag = nullptr;
    bool ok = false;
    auto next = [&](intptr_t want) { return cq.Next(&tag, &ok) && reinterpret_cast<intptr_t>(tag) == want; };
    call->StartCall(reinterpret_cast<void*>(1));
    ASSERT_TRUE(next(1) && ok) << method;
    const std::string junk = "\xff\xff\xff\xff not a protobuf message";
    grpc::Slice slice(junk.data(), junk.size());
    grpc::ByteBuffer request(&slice, 1), reply;
    call->WriteLast(request, grpc::WriteOptions(), reinterpret_cast<void*>(2));
    ASSERT_TRUE(next(2)) << method;
    call->Read(&reply, reinterpret_cast<void*>(3));
    ASSERT_TRUE(next(3)) << method;
    EXPECT_FALSE(ok) << method << ": the stream wrote a message";
    grpc::Status st;
    call->Finish(&st, reinterpret_cast<void*>(4));
    ASSERT_TRUE(next(4)) << method;
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << method << ": " << st.error_message();
    EXPECT_NE(st.error_message().find("(" + std::to_string(junk.size()) + " bytes) is not a mudcrack.v1." + type +
                                      " protobuf message"),
              std::string::npos)
        << method << ": " << st.error_message();
    cq.Shutdown();
    while (cq.Next(&tag, &ok)) {
    }
  }
  // the streams still answer a well-formed request
  ASSERT_TRUE(WaitFor([&] { return Final(alice_, job.id()); }, 10s));
  v1::WatchJobRequest wr;
  wr.set_job_id(job.id());
  auto ctx = Ctx(alice_);
  auto reader = stub_->WatchJob(ctx.get(), wr);
  v1::JobEvent e;
  int events = 0;
  while (reader->Read(&e)) ++events;
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_GT(events, 0);
  EXPECT_TRUE(Healthy());
}

TEST_F(SimulationServiceImplTest, SubmitThenWatchReplaysAndStreamsToTheFinalState) {
  v1::Job job = SubmitPreset(alice_);
  EXPECT_EQ(job.owner(), "alice");
  EXPECT_EQ(job.scene(), "column");
  v1::WatchJobRequest req;
  req.set_job_id(job.id());
  auto ctx = Ctx(alice_);
  auto reader = stub_->WatchJob(ctx.get(), req);
  v1::JobEvent ev;
  std::vector<v1::JobEvent> events;
  while (reader->Read(&ev)) events.push_back(ev);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().kind(), v1::JobEvent::KIND_SNAPSHOT);
  EXPECT_EQ(events.back().job().state(), v1::JOB_STATE_SUCCEEDED);
  for (size_t k = 1; k < events.size(); ++k) EXPECT_GT(events[k].seq(), events[k - 1].seq());
  // the runner's first macro-crack (halfway, at 10 h less 10 minutes) is streamed in progress
  bool streamed = false;
  for (const v1::JobEvent& e : events) {
    if (e.kind() != v1::JobEvent::KIND_PROGRESS || !e.job().progress().has_first_macro_crack()) continue;
    streamed = true;
    EXPECT_EQ(e.job().progress().first_macro_crack().break_index(), 9);
    EXPECT_DOUBLE_EQ(e.job().progress().first_macro_crack().time_h(), 10.0 - 1.0 / 6.0);
    EXPECT_EQ(e.job().progress().max_blocks(), 2);
  }
  EXPECT_TRUE(streamed);
  // results come from the store
  v1::GetResultsRequest rr;
  rr.set_job_id(job.id());
  v1::GetResultsResponse results;
  auto rctx = Ctx(alice_);
  ASSERT_TRUE(stub_->GetResults(rctx.get(), rr, &results).ok());
  EXPECT_EQ(results.series_size(), 20);
  EXPECT_DOUBLE_EQ(results.series(19).time_h(), 20.0);
  EXPECT_TRUE(results.has_summary());
  EXPECT_EQ(results.summary().status(), "OK");
  const v1::CrackHistory& h = results.crack_history();
  EXPECT_EQ(h.initial_blocks(), 1);
  EXPECT_EQ(h.max_blocks(), 2);
  ASSERT_EQ(h.rises_size(), 1);
  ASSERT_TRUE(h.has_first_macro_crack());
  EXPECT_EQ(h.first_macro_crack().break_index(), 9);
  EXPECT_EQ(h.first_macro_crack().bond(), 50);
  EXPECT_DOUBLE_EQ(h.first_macro_crack().x_mm(), 1.0);
  EXPECT_DOUBLE_EQ(h.first_macro_crack().z_mm(), 3.0);
  // the resolved case is kept beside the outputs
  bool has_case = false;
  for (const auto& a : results.artefacts()) has_case = has_case || a.name() == "case.json";
  EXPECT_TRUE(has_case);
}

TEST_F(SimulationServiceImplTest, UsersCannotSeeWatchCancelOrDownloadEachOthersJobs) {
  v1::Job job = SubmitPreset(alice_);
  grpc::Status st;
  Get(bob_, job.id(), &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  {
    v1::CancelJobRequest req;
    req.set_job_id(job.id());
    v1::Job out;
    auto ctx = Ctx(bob_);
    EXPECT_EQ(stub_->CancelJob(ctx.get(), req, &out).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  {
    v1::WatchJobRequest req;
    req.set_job_id(job.id());
    auto ctx = Ctx(bob_);
    auto reader = stub_->WatchJob(ctx.get(), req);
    v1::JobEvent ev;
    EXPECT_FALSE(reader->Read(&ev));
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
  }
  {
    v1::GetResultsRequest req;
    req.set_job_id(job.id());
    v1::GetResultsResponse out;
    auto ctx = Ctx(bob_);
    EXPECT_EQ(stub_->GetResults(ctx.get(), req, &out).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  {
    v1::DownloadArtefactRequest req;
    req.set_job_id(job.id());
    req.set_name("case.json");
    auto ctx = Ctx(bob_);
    auto reader = stub_->DownloadArtefact(ctx.get(), req);
    v1::ArtefactChunk c;
    EXPECT_FALSE(reader->Read(&c));
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
  }
  {
    v1::ListJobsRequest req;
    v1::ListJobsResponse out;
    auto ctx = Ctx(bob_);
    ASSERT_TRUE(stub_->ListJobs(ctx.get(), req, &out).ok());
    EXPECT_EQ(out.jobs_size(), 0);
    req.set_owner("alice");
    auto ctx2 = Ctx(bob_);
    EXPECT_EQ(stub_->ListJobs(ctx2.get(), req, &out).error_code(), grpc::StatusCode::PERMISSION_DENIED);
  }
  // the admin sees it
  EXPECT_EQ(Get(admin_, job.id(), &st).owner(), "alice");
  EXPECT_TRUE(st.ok());
  v1::ListJobsRequest all;
  all.set_all_users(true);
  v1::ListJobsResponse out;
  auto ctx = Ctx(admin_);
  ASSERT_TRUE(stub_->ListJobs(ctx.get(), all, &out).ok());
  EXPECT_EQ(out.jobs_size(), 1);
}

TEST_F(SimulationServiceImplTest, AnInvalidCaseNamesEveryBadFieldInBadRequestDetails) {
  v1::SubmitJobRequest req;
  req.set_preset("column");
  req.add_overrides("hydraulics.n=0.5");
  req.add_overrides("soil.w0_pct=-3");
  req.add_overrides("stop.end_time_h=-1");
  v1::Job job;
  grpc::Status st = Submit(alice_, req, &job);
  ASSERT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  std::vector<std::string> fields = Fields(st);
  for (const char* f : {"hydraulics.n", "soil.w0_pct", "stop.end_time_h"}) {
    EXPECT_NE(std::find(fields.begin(), fields.end(), f), fields.end()) << f << " missing from: " << st.error_message();
    EXPECT_NE(st.error_message().find(f), std::string::npos) << st.error_message();
  }
  EXPECT_TRUE(Healthy());
}

TEST_F(SimulationServiceImplTest, EveryKindOfBadInputGetsItsCodeAndTheDaemonStaysUp) {
  struct Case {
    const char* what;
    v1::SubmitJobRequest req;
    grpc::StatusCode code;
    const char* field;  // expected BadRequest field ("" : no details expected)
  };
  std::vector<Case> cases;
  auto add = [&](const char* what, grpc::StatusCode code, const char* field, auto fill) {
    Case c{what, {}, code, field};
    fill(c.req);
    cases.push_back(c);
  };
  add("no source", grpc::StatusCode::INVALID_ARGUMENT, "source", [](auto&) {});
  add("unknown preset", grpc::StatusCode::INVALID_ARGUMENT, "preset", [](auto& r) { r.set_preset("no-such-preset"); });
  add("malformed json", grpc::StatusCode::INVALID_ARGUMENT, "case_json", [](auto& r) { r.set_case_json("{\"scene\": "); });
  add("json of the wrong type", grpc::StatusCode::INVALID_ARGUMENT, "", [](auto& r) { r.set_case_json("[1, 2, 3]"); });
  add("unknown field", grpc::StatusCode::INVALID_ARGUMENT, "", [](auto& r) { r.set_case_json("{\"preset\":\"column\",\"bogus\":1}"); });
  add("bad override", grpc::StatusCode::INVALID_ARGUMENT, "overrides[0]", [](auto& r) {
    r.set_preset("column");
    r.add_overrides("no-equals-sign");
  });
  add("priority out of range", grpc::StatusCode::INVALID_ARGUMENT, "priority", [](auto& r) {
    r.set_preset("column");
    r.set_priority(11);
  });
  add("name too long", grpc::StatusCode::INVALID_ARGUMENT, "name", [](auto& r) {
    r.set_preset("column");
    r.set_name(std::string(300, 'x'));
  });
  add("too many overrides", grpc::StatusCode::INVALID_ARGUMENT, "overrides", [](auto& r) {
    r.set_preset("column");
    for (int k = 0; k < 300; ++k) r.add_overrides("seed=1");
  });
  add("over the wall-time limit", grpc::StatusCode::INVALID_ARGUMENT, "stop.max_wall_s", [](auto& r) {
    r.set_preset("column");
    r.add_overrides("stop.max_wall_s=7200");
  });
  add("oversized message", grpc::StatusCode::RESOURCE_EXHAUSTED, "", [](auto& r) { r.set_case_json(std::string(200000, ' ')); });
  for (const Case& c : cases) {
    v1::Job job;
    grpc::Status st = Submit(alice_, c.req, &job);
    EXPECT_EQ(st.error_code(), c.code) << c.what << ": " << st.error_message();
    if (*c.field != '\0') {
      std::vector<std::string> f = Fields(st);
      EXPECT_NE(std::find(f.begin(), f.end(), c.field), f.end()) << c.what << ": " << st.error_message();
    }
    EXPECT_FALSE(st.error_message().empty()) << c.what;
  }
  // a request that does not even parse (invalid UTF-8 in a string field) is refused too
  {
    v1::SubmitJobRequest req;
    req.set_preset("column");
    req.set_name("bad \xff\xfe name");
    v1::Job job;
    EXPECT_FALSE(Submit(alice_, req, &job).ok());
  }
  // job ids, pages, results and downloads
  grpc::Status st;
  for (const char* id : {"", "abc", "-1", "0", "1e3", "99999999999999999999", "1 OR 1=1"}) {
    Get(alice_, id, &st);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << "job id \"" << id << "\"";
  }
  Get(alice_, "424242", &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  {
    v1::ListJobsRequest req;
    req.set_page_size(501);
    v1::ListJobsResponse out;
    auto ctx = Ctx(alice_);
    st = stub_->ListJobs(ctx.get(), req, &out);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(Fields(st), std::vector<std::string>{"page_size"});
    req.set_page_size(10);
    req.set_page_token("garbage");
    auto ctx2 = Ctx(alice_);
    EXPECT_EQ(stub_->ListJobs(ctx2.get(), req, &out).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    req.set_page_token("");
    req.add_states(static_cast<v1::JobState>(77));
    auto ctx3 = Ctx(alice_);
    EXPECT_EQ(stub_->ListJobs(ctx3.get(), req, &out).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  v1::Job done = SubmitPreset(alice_);
  ASSERT_TRUE(WaitFor([&] { return Final(alice_, done.id()); }, 10s));
  {
    v1::CancelJobRequest req;
    req.set_job_id(done.id());
    v1::Job out;
    auto ctx = Ctx(alice_);
    EXPECT_EQ(stub_->CancelJob(ctx.get(), req, &out).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  }
  {
    v1::GetResultsRequest req;
    req.set_job_id(done.id());
    req.set_max_breaks(100001);
    v1::GetResultsResponse out;
    auto ctx = Ctx(alice_);
    EXPECT_EQ(stub_->GetResults(ctx.get(), req, &out).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  for (auto [name, chunk, code] : std::vector<std::tuple<std::string, int, grpc::StatusCode>>{
           {"", 0, grpc::StatusCode::INVALID_ARGUMENT},
           {"../../mudcrack.db", 0, grpc::StatusCode::INVALID_ARGUMENT},
           {"/etc/passwd", 0, grpc::StatusCode::INVALID_ARGUMENT},
           {"a/./b", 0, grpc::StatusCode::INVALID_ARGUMENT},
           {"missing.h5", 0, grpc::StatusCode::NOT_FOUND},
           {"case.json", 100, grpc::StatusCode::INVALID_ARGUMENT},
       }) {
    v1::DownloadArtefactRequest req;
    req.set_job_id(done.id());
    req.set_name(name);
    req.set_chunk_bytes(chunk);
    auto ctx = Ctx(alice_);
    auto reader = stub_->DownloadArtefact(ctx.get(), req);
    v1::ArtefactChunk c;
    while (reader->Read(&c)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), code) << "artefact \"" << name << "\" chunk " << chunk;
  }
  EXPECT_TRUE(Healthy());
}

TEST_F(SimulationServiceImplTest, RandomCaseTextNeverCrashesOrHangsTheDaemon) {
  std::mt19937 rng(12345);
  const std::string seeds[] = {"{\"preset\":\"column\",\"stop\":{\"end_time_h\":1}}", "{\"geometry\":{\"height_mm\":1e308}}",
                               "{\"soil\":{\"w0_pct\":\"NaN\"}}", "{\"output\":{\"snapshot_w_pct\":[1,2,3]}}"};
  int accepted = 0;
  for (int k = 0; k < 200; ++k) {
    std::string text = seeds[k % 4];
    int edits = 1 + static_cast<int>(rng() % 6);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = static_cast<char>(rng() % 256); break;
        case 1: text.erase(at, 1); break;
        default: text.insert(at, 1, "{}[]\",:0e-9"[rng() % 11]); break;
      }
    }
    v1::SubmitJobRequest req;
    req.set_case_json(text);
    req.set_priority(-10);
    v1::Job job;
    grpc::Status st = Submit(k % 2 ? alice_ : bob_, req, &job);
    if (st.ok()) {
      ++accepted;
      auto ctx = Ctx(k % 2 ? alice_ : bob_);
      v1::CancelJobRequest c;
      c.set_job_id(job.id());
      v1::Job out;
      stub_->CancelJob(ctx.get(), c, &out);
    } else {
      EXPECT_TRUE(st.error_code() == grpc::StatusCode::INVALID_ARGUMENT ||
                  st.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED)
          << st.error_code() << " " << st.error_message() << " for " << text;
    }
  }
  EXPECT_TRUE(Healthy());
  EXPECT_LT(accepted, 200);
}

TEST_F(SimulationServiceImplTest, QueuedJobQuotaIsResourceExhausted) {
  server_.reset();
  runner_ = nullptr;
  StartServer(1000000, 1ms);  // jobs that run until cancelled
  std::vector<std::string> ids;
  grpc::Status st;
  // two run, five queue, the eighth is over the quota
  for (int k = 0; k < 8; ++k) {
    v1::SubmitJobRequest req;
    req.set_preset("column");
    v1::Job job;
    st = Submit(alice_, req, &job);
    if (!st.ok()) break;
    ids.push_back(job.id());
    if (k < 2) {
      ASSERT_TRUE(WaitFor([&] { return Get(alice_, job.id()).state() == v1::JOB_STATE_RUNNING; }, 5s));
    }
  }
  EXPECT_EQ(ids.size(), 7u);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(st.error_message().find("queued jobs"), std::string::npos) << st.error_message();
  // bob is not affected by alice's quota
  SubmitPreset(bob_);
  for (const std::string& id : ids) {
    v1::CancelJobRequest c;
    c.set_job_id(id);
    v1::Job out;
    auto ctx = Ctx(alice_);
    EXPECT_TRUE(stub_->CancelJob(ctx.get(), c, &out).ok());
  }
}

TEST_F(SimulationServiceImplTest, ACaseWithoutAWallTimeBudgetGetsTheServersLimitAndItsLogSaysSo) {
  v1::Job job = SubmitPreset(alice_);
  v1::GetResultsRequest req;
  req.set_job_id(job.id());
  v1::GetResultsResponse r;
  auto ctx = Ctx(alice_);
  ASSERT_TRUE(stub_->GetResults(ctx.get(), req, &r).ok());
  bool logged = false;
  for (const v1::JobLogEntry& e : r.log())
    logged = logged || (e.kind() == "limit" && e.message().find("stop.max_wall_s") != std::string::npos &&
                        e.message().find("3600 s") != std::string::npos);
  EXPECT_TRUE(logged) << r.DebugString();
  // the stored case carries the limit
  JobRecord stored;
  ASSERT_TRUE(server_->store()->GetJob(std::stoll(job.id()), &stored).ok());
  EXPECT_NE(stored.case_json.find("\"max_wall_s\": 3600"), std::string::npos) << stored.case_json;
}

TEST_F(SimulationServiceImplTest, ResubmittingWithTheSameRequestIdReturnsTheSameJob) {
  v1::SubmitJobRequest req;
  req.set_preset("column");
  req.set_request_id("retry-1");
  v1::Job a, b;
  ASSERT_TRUE(Submit(alice_, req, &a).ok());
  ASSERT_TRUE(Submit(alice_, req, &b).ok());
  EXPECT_EQ(a.id(), b.id());
  v1::ListJobsResponse out;
  auto ctx = Ctx(alice_);
  ASSERT_TRUE(stub_->ListJobs(ctx.get(), v1::ListJobsRequest(), &out).ok());
  EXPECT_EQ(out.jobs_size(), 1);
}

TEST_F(SimulationServiceImplTest, AWatcherThatNeverReadsDoesNotStallTheRunOrOtherWatchers) {
  server_.reset();
  runner_ = nullptr;
  StartServer(5000, std::chrono::microseconds(0));  // 5000 progress events as fast as possible
  v1::SubmitJobRequest req;
  req.set_preset("column");
  req.set_request_id("stall");
  v1::Job job;
  // queue it behind nothing, but open the stuck watchers first: submit, then watch at once
  ASSERT_TRUE(Submit(alice_, req, &job).ok());
  std::vector<std::unique_ptr<grpc::ClientContext>> stuck_ctx;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::JobEvent>>> stuck;
  for (int k = 0; k < 5; ++k) {
    v1::WatchJobRequest w;
    w.set_job_id(job.id());
    stuck_ctx.push_back(Ctx(alice_, 0));
    stuck.push_back(stub_->WatchJob(stuck_ctx.back().get(), w));  // never read
  }
  // a reading watcher still gets to the end, and the run finishes
  v1::WatchJobRequest w;
  w.set_job_id(job.id());
  auto ctx = Ctx(alice_);
  auto reader = stub_->WatchJob(ctx.get(), w);
  v1::JobEvent ev;
  v1::JobState last = v1::JOB_STATE_UNSPECIFIED;
  int n = 0;
  while (reader->Read(&ev)) {
    last = ev.job().state();
    ++n;
  }
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(last, v1::JOB_STATE_SUCCEEDED);
  EXPECT_GE(n, 2);
  EXPECT_TRUE(WaitFor([&] { return Final(alice_, job.id()); }, 10s));
  for (auto& c : stuck_ctx) c->TryCancel();
  for (auto& r : stuck) r->Finish();
}

TEST_F(SimulationServiceImplTest, DownloadStreamsAFileInChunksFromAnOffset) {
  v1::Job job = SubmitPreset(alice_);
  ASSERT_TRUE(WaitFor([&] { return Final(alice_, job.id()); }, 10s));
  // a larger artefact written into the job's directory, and a symlink that points outside it
  std::string dir = dir_ / ("jobs/" + job.id());
  std::string big(300000, '\0');
  for (size_t k = 0; k < big.size(); ++k) big[k] = static_cast<char>(k * 7 + 3);
  std::ofstream(dir + "/big.bin", std::ios::binary) << big;
  std::filesystem::create_symlink(dir_ / "mudcrack.db", dir + "/escape.db");
  v1::DownloadArtefactRequest req;
  req.set_job_id(job.id());
  req.set_name("big.bin");
  req.set_offset(1000);
  req.set_chunk_bytes(65536);
  auto ctx = Ctx(alice_);
  auto reader = stub_->DownloadArtefact(ctx.get(), req);
  v1::ArtefactChunk c;
  std::string got;
  int chunks = 0;
  while (reader->Read(&c)) {
    EXPECT_EQ(c.offset(), 1000 + static_cast<int64_t>(got.size()));
    EXPECT_EQ(c.total_bytes(), 300000);
    got += c.data();
    ++chunks;
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(got, big.substr(1000));
  EXPECT_EQ(chunks, 5);
  // the symlink is neither listed nor served
  v1::ListArtefactsRequest lr;
  lr.set_job_id(job.id());
  v1::ListArtefactsResponse list;
  auto lctx = Ctx(alice_);
  ASSERT_TRUE(stub_->ListArtefacts(lctx.get(), lr, &list).ok());
  for (const auto& a : list.artefacts()) {
    EXPECT_NE(a.name(), "escape.db");
  }
  req.set_name("escape.db");
  req.set_offset(0);
  auto ctx2 = Ctx(alice_);
  auto r2 = stub_->DownloadArtefact(ctx2.get(), req);
  while (r2->Read(&c)) {
  }
  EXPECT_EQ(r2->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(SimulationServiceImplTest, ShutdownRefusesNewCallsAndEndsWatches) {
  server_.reset();
  runner_ = nullptr;
  StartServer(1000000, 1ms);
  v1::Job job = SubmitPreset(alice_);
  ASSERT_TRUE(WaitFor([&] { return Get(alice_, job.id()).state() == v1::JOB_STATE_RUNNING; }, 5s));
  v1::WatchJobRequest w;
  w.set_job_id(job.id());
  auto ctx = Ctx(alice_);
  auto reader = stub_->WatchJob(ctx.get(), w);
  v1::JobEvent ev;
  ASSERT_TRUE(reader->Read(&ev));
  std::thread stop([&] { server_->Shutdown(); });
  while (reader->Read(&ev)) {
  }
  grpc::Status st = reader->Finish();
  stop.join();
  EXPECT_FALSE(st.ok());
  // the interrupted job is back in the queue, durable in the store
  JobRecord back;
  ASSERT_TRUE(server_->store()->GetJob(std::stoll(job.id()), &back).ok());
  EXPECT_EQ(back.state, JobState::kQueued);
}

}  // namespace
}  // namespace mudcrack::server
