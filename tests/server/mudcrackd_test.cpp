// Tests for server/main.cpp: the real mudcrackd binary (from MUDCRACK_BIN_DIR) with the real engine,
// driven over loopback by the real mudcrack CLI and a gRPC stub — help, health check, reflection, a
// port in use, clean SIGTERM stop, submit → watch → results (→ download) on the column and demo
// presets, cancelling a running job, a watch's progress line on a terminal, kill -9 and restart with
// jobs queued and running (all complete, none lost or duplicated), a crash loop of five kill -9 at random
// moments (no job lost or duplicated, each result that of an uninterrupted run), and 20 jobs from 4 users on 2
// workers starting in fair order.
#include <gtest/gtest.h>

#include <grpcpp/generic/generic_stub.h>

#include <sqlite3.h>

#include <algorithm>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>

#include "grpc/health/v1/health.grpc.pb.h"
#include "../terminal_child.h"
#include "server.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::CommandResult;
using testing::Ctx;
using testing::RunCommand;
using testing::Subprocess;
using testing::WaitFor;

namespace fs = std::filesystem;
const std::string kBin = MUDCRACK_BIN_DIR;
// Waits for a job to progress or end return as soon as it does; the bound only catches a hang. A sanitized
// daemon on a loaded 2-core box takes minutes over the demo, so the bound is not a speed requirement.
constexpr auto kHangBound = 600s;

class MudcrackdTest : public ::testing::Test {
 protected:
  std::string Data() const { return dir_ / "data"; }

  // Starts the daemon on a free loopback port and waits until it listens.
  void StartDaemon(std::vector<std::string> extra = {}) {
    daemon_ = std::make_unique<Subprocess>();
    std::vector<std::string> argv = {kBin + "/mudcrackd", "--listen", "127.0.0.1:0", "--data", Data(),
                                     "--workers", "2", "--cores", "2", "--checkpoint-min-interval-s", "0.2"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    ++starts_;
    ASSERT_TRUE(daemon_->Start(argv, dir_ / ("daemon" + std::to_string(starts_) + ".out"),
                               dir_ / ("daemon" + std::to_string(starts_) + ".err")));
    std::smatch m;
    const std::regex listening(R"(\(port (\d+)\))");
    ASSERT_TRUE(WaitFor(
        [&] {
          std::string out = daemon_->out();
          return std::regex_search(out, m, listening);
        },
        30s))
        << daemon_->err();
    std::string out = daemon_->out();
    std::regex_search(out, m, listening);
    port_ = std::stoi(m[1]);
    stub_ = testing::Stub(port_);
  }
  // Stops it with SIGTERM; returns its exit code (−1 if it did not stop within 30 s).
  int StopDaemon() {
    daemon_->Signal(SIGTERM);
    if (!daemon_->Wait(30s)) return -1;
    return daemon_->exit_code();
  }
  std::string AddUser(const std::string& name, bool admin = false) {
    std::vector<std::string> argv = {kBin + "/mudcrackd", "user", "add", name, "--data", Data()};
    if (admin) argv.push_back("--admin");
    CommandResult r = RunCommand(argv, dir_.path());
    EXPECT_EQ(r.code, 0) << r.err;
    std::string t = r.out.substr(0, r.out.find('\n'));
    EXPECT_EQ(t.rfind("mct_", 0), 0u) << r.out;
    return t;
  }
  // Runs the mudcrack CLI against the daemon as `token`'s user (server and token from the environment).
  CommandResult Cli(const std::string& token, std::vector<std::string> args, std::chrono::milliseconds timeout = 120s) {
    return CliWithEnv({"MUDCRACK_SERVER=127.0.0.1:" + std::to_string(port_), "MUDCRACK_TOKEN=" + token}, args, timeout);
  }
  // The same with only `env` (plus a private HOME and XDG_CONFIG_HOME) in the environment.
  CommandResult CliWithEnv(std::vector<std::string> env, std::vector<std::string> args,
                           std::chrono::milliseconds timeout = 120s) {
    args.insert(args.begin(), kBin + "/mudcrack");
    env.push_back("HOME=" + dir_.path());
    env.push_back("XDG_CONFIG_HOME=" + (dir_ / "config"));
    return RunCommand(args, dir_.path(), env, timeout);
  }
  v1::Job Submit(const std::string& token, const std::vector<std::string>& overrides, const std::string& preset = "column") {
    v1::SubmitJobRequest req;
    req.set_preset(preset);
    for (const std::string& o : overrides) req.add_overrides(o);
    v1::Job job;
    auto ctx = Ctx(token);
    grpc::Status st = stub_->SubmitJob(ctx.get(), req, &job);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return job;
  }
  v1::Job Get(const std::string& token, const std::string& id) {
    v1::GetJobRequest req;
    req.set_job_id(id);
    v1::Job job;
    auto ctx = Ctx(token);
    stub_->GetJob(ctx.get(), req, &job);
    return job;
  }
  static bool Final(const v1::Job& j) {
    return j.state() == v1::JOB_STATE_SUCCEEDED || j.state() == v1::JOB_STATE_FAILED || j.state() == v1::JOB_STATE_CANCELLED;
  }
  // Waits until every (token, id) job has ended; false after `timeout`.
  bool WaitAllFinal(const std::vector<std::pair<std::string, std::string>>& jobs, std::chrono::seconds timeout) {
    return WaitFor(
        [&] {
          for (const auto& [tok, id] : jobs)
            if (!Final(Get(tok, id))) return false;
          return true;
        },
        timeout);
  }
  // Every job of every user, listed by a new admin: the reported total and the distinct ids listed.
  void ListEveryJob(int* total, std::set<std::string>* ids) {
    const std::string root = AddUser("root", true);
    v1::ListJobsRequest lr;
    lr.set_all_users(true);
    v1::ListJobsResponse list;
    auto ctx = Ctx(root);
    ASSERT_TRUE(stub_->ListJobs(ctx.get(), lr, &list).ok());
    *total = list.total_size();
    for (const v1::Job& j : list.jobs()) ids->insert(j.id());
  }
  v1::GetResultsResponse Results(const std::string& token, const std::string& id) {
    v1::GetResultsRequest req;
    req.set_job_id(id);
    v1::GetResultsResponse r;
    auto ctx = Ctx(token);
    EXPECT_TRUE(stub_->GetResults(ctx.get(), req, &r).ok());
    return r;
  }

  // The physical time of the checkpoint that the daemon's store records for job `id` [s] (0: none yet),
  // read from the store's file (read-only, beside the daemon).
  double StoredCheckpointTime(const std::string& id) const {
    sqlite3* db = nullptr;
    double t = 0.0;
    if (sqlite3_open_v2(StorePath(Data()).c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
      sqlite3_busy_timeout(db, 1000);
      sqlite3_stmt* s = nullptr;
      if (sqlite3_prepare_v2(db, "SELECT checkpoint_time FROM jobs WHERE id = ? AND checkpoint != ''", -1, &s, nullptr) ==
          SQLITE_OK) {
        sqlite3_bind_int64(s, 1, std::stoll(id));
        if (sqlite3_step(s) == SQLITE_ROW) t = sqlite3_column_double(s, 0);
      }
      sqlite3_finalize(s);
    }
    sqlite3_close(db);
    return t;
  }

  testing::TempDir dir_;
  std::unique_ptr<Subprocess> daemon_;
  int starts_ = 0;
  int port_ = 0;
  std::unique_ptr<v1::SimulationService::Stub> stub_;
};

TEST_F(MudcrackdTest, HelpDescribesTheDaemonAndExitsZero) {
  CommandResult r = RunCommand({kBin + "/mudcrackd", "--help"}, dir_.path());
  EXPECT_EQ(r.code, 0);
  for (const char* flag : {"--listen", "--data", "--workers", "--engine-threads", "--config", "--http-listen", "--tls-cert",
                           "--max-queued-per-user", "user"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  CommandResult bad = RunCommand({kBin + "/mudcrackd", "--workers", "0", "--data", Data()}, dir_.path());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--workers"), std::string::npos) << bad.err;
}

TEST_F(MudcrackdTest, StartsAnswersAHealthCheckAndStopsCleanlyOnSigterm) {
  StartDaemon();
  auto health = grpc::health::v1::Health::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(port_), grpc::InsecureChannelCredentials()));
  grpc::health::v1::HealthCheckRequest req;
  grpc::health::v1::HealthCheckResponse resp;
  auto ctx = Ctx("", 10);
  ASSERT_TRUE(health->Check(ctx.get(), req, &resp).ok());
  EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(StopDaemon(), 0) << daemon_->err();
  // a generous bound (an idle daemon stops in milliseconds; a hang is the failure this catches)
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 20s) << daemon_->err();
  EXPECT_NE(daemon_->err().find("stopped cleanly"), std::string::npos) << daemon_->err();
}

TEST_F(MudcrackdTest, ServerReflectionListsTheSimulationService) {
  StartDaemon();
  // grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo with list_services (field 7) = "",
  // through a generic stub: raw bytes, so the test needs no reflection protos
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(port_), grpc::InsecureChannelCredentials());
  grpc::GenericStub generic(channel);
  grpc::CompletionQueue cq;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + 10s);
  auto call = generic.PrepareCall(&ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  void* tag = nullptr;
  bool ok = false;
  auto step = [&](intptr_t want) { return cq.Next(&tag, &ok) && reinterpret_cast<intptr_t>(tag) == want && ok; };
  call->StartCall(reinterpret_cast<void*>(1));
  ASSERT_TRUE(step(1));
  const char request[] = {0x3a, 0x00};
  grpc::Slice slice(request, sizeof request);
  grpc::ByteBuffer out(&slice, 1);
  call->Write(out, reinterpret_cast<void*>(2));
  ASSERT_TRUE(step(2));
  grpc::ByteBuffer in;
  call->Read(&in, reinterpret_cast<void*>(3));
  ASSERT_TRUE(step(3)) << "no reflection reply";
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(in.Dump(&slices).ok());
  std::string reply;
  for (const grpc::Slice& sl : slices) reply.append(reinterpret_cast<const char*>(sl.begin()), sl.size());
  EXPECT_NE(reply.find("mudcrack.v1.SimulationService"), std::string::npos);
  EXPECT_NE(reply.find("grpc.health.v1.Health"), std::string::npos);
  call->WritesDone(reinterpret_cast<void*>(4));
  ASSERT_TRUE(step(4));
  grpc::Status st;
  call->Finish(&st, reinterpret_cast<void*>(5));
  ASSERT_TRUE(step(5));
  EXPECT_TRUE(st.ok()) << st.error_message();
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, BytesThatAreNotProtobufAreRefusedWithAMessageSayingSo) {
  std::string alice = AddUser("alice");
  StartDaemon();
  // raw bytes that do not decode as protobuf, through a generic stub, to four of the unary methods
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(port_), grpc::InsecureChannelCredentials());
  grpc::GenericStub generic(channel);
  const std::vector<std::pair<std::string, std::string>> methods = {
      {"SubmitJob", "SubmitJobRequest"}, {"GetJob", "GetJobRequest"}, {"ListJobs", "ListJobsRequest"},
      {"GetServerInfo", "GetServerInfoRequest"}};
  for (const auto& [method, type] : methods) {
    grpc::CompletionQueue cq;
    const std::string junk = "\xff\xff\xff\xff not a protobuf message";
    grpc::Slice slice(junk.data(), junk.size());
    grpc::ByteBuffer request(&slice, 1), reply;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + 10s);
    ctx.AddMetadata("authorization", "Bearer " + alice);
    auto call = generic.PrepareUnaryCall(&ctx, "/mudcrack.v1.SimulationService/" + method, request, &cq);
    call->StartCall();
    grpc::Status st;
    call->Finish(&reply, &st, reinterpret_cast<void*>(1));
    void* tag = nullptr;
    bool ok = false;
    ASSERT_TRUE(cq.Next(&tag, &ok));
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << method << ": " << st.error_message();
    EXPECT_NE(st.error_message().find("is not a mudcrack.v1." + type + " protobuf message"), std::string::npos)
        << method << ": " << st.error_message();
    cq.Shutdown();
    while (cq.Next(&tag, &ok)) {
    }
  }
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, ASecondDaemonOnAPortInUseExitsInsteadOfSharingIt) {
  StartDaemon({"--http-listen", "127.0.0.1:0"});
  std::smatch m;
  std::string err;
  ASSERT_TRUE(WaitFor(
      [&] {
        err = daemon_->err();
        return std::regex_search(err, m, std::regex(R"(dashboard HTTP endpoint on \S+ \(port (\d+)\))"));
      },
      10s))
      << err;
  const std::string http_port = m[1];
  // the same gRPC port, then the same HTTP port, each with a data directory of its own
  for (const std::vector<std::string>& listen :
       {std::vector<std::string>{"--listen", "127.0.0.1:" + std::to_string(port_)},
        std::vector<std::string>{"--listen", "127.0.0.1:0", "--http-listen", "127.0.0.1:" + http_port}}) {
    std::vector<std::string> argv = {kBin + "/mudcrackd", "--data", dir_ / ("other" + listen.back())};
    argv.insert(argv.end(), listen.begin(), listen.end());
    CommandResult second = RunCommand(argv, dir_.path(), {}, 20s);
    EXPECT_EQ(second.code, 1) << listen.back() << ": " << second.err;
    EXPECT_NE(second.err.find("cannot listen"), std::string::npos) << second.err;
  }
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, ConfigFileSetsOptionsAndUserCommandsManageTokens) {
  std::ofstream(dir_ / "mudcrackd.conf") << "max-running-per-user = 3\nmax-queued-per-user = 7\nmax-wall-s = 1234.5\n";
  std::string root = AddUser("root", true);
  StartDaemon({"--config", dir_ / "mudcrackd.conf"});
  v1::ServerInfo info;
  auto ctx = Ctx(root);
  ASSERT_TRUE(stub_->GetServerInfo(ctx.get(), v1::GetServerInfoRequest(), &info).ok());
  EXPECT_EQ(info.max_running_per_user(), 3);
  EXPECT_EQ(info.max_queued_per_user(), 7);
  EXPECT_DOUBLE_EQ(info.max_wall_s(), 1234.5);
  EXPECT_TRUE(info.admin());
  // a user added while the daemon runs can call at once; a rotated token replaces the old one
  std::string alice = AddUser("alice");
  CommandResult jobs = Cli(alice, {"jobs"});
  EXPECT_EQ(jobs.code, 0) << jobs.err;
  CommandResult dup = RunCommand({kBin + "/mudcrackd", "user", "add", "alice", "--data", Data()}, dir_.path());
  EXPECT_EQ(dup.code, 4);
  CommandResult rot = RunCommand({kBin + "/mudcrackd", "user", "token", "alice", "--data", Data()}, dir_.path());
  ASSERT_EQ(rot.code, 0);
  EXPECT_EQ(Cli(alice, {"jobs"}).code, 6);
  EXPECT_EQ(Cli(rot.out.substr(0, rot.out.find('\n')), {"jobs"}).code, 0);
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, TheExampleConfigStartsTheDaemon) {
  std::string root = AddUser("root", true);
  StartDaemon({"--config", std::string(MUDCRACK_SOURCE_DIR) + "/deploy/mudcrackd.conf.example"});
  v1::ServerInfo info;
  auto ctx = Ctx(root);
  ASSERT_TRUE(stub_->GetServerInfo(ctx.get(), v1::GetServerInfoRequest(), &info).ok());
  EXPECT_EQ(info.max_queued_per_user(), 100);
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, WithTlsTheCliConnectsThroughTheServersCertificate) {
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) GTEST_SKIP() << "no openssl binary to make a certificate";
  std::string key = dir_ / "server.key", cert = dir_ / "server.crt";
  CommandResult gen = RunCommand({"/bin/sh", "-c",
                                  "openssl req -x509 -newkey rsa:2048 -nodes -keyout '" + key + "' -out '" + cert +
                                      "' -days 1 -subj /CN=localhost -addext subjectAltName=IP:127.0.0.1,DNS:localhost"},
                                 dir_.path());
  ASSERT_EQ(gen.code, 0) << gen.err;
  std::string alice = AddUser("alice");
  StartDaemon({"--tls-cert", cert, "--tls-key", key});
  CommandResult ok = Cli(alice, {"jobs", "--ca-cert", cert});
  EXPECT_EQ(ok.code, 0) << ok.err;
  // a plain-text client cannot talk to it
  EXPECT_EQ(Cli(alice, {"jobs"}, 30s).code, 7);
  EXPECT_EQ(StopDaemon(), 0);
}

// A tmpfs of `mb` MiB mounted over `dir` for the test's lifetime (needs root; mounted() false elsewhere),
// and a file that fills it to the last block and can be removed again.
class SmallDisk {
 public:
  SmallDisk(const std::string& dir, int mb) : dir_(dir) {
    fs::create_directories(dir);
    mounted_ = std::system(("mount -t tmpfs -o size=" + std::to_string(mb) + "m tmpfs " + dir + " 2>/dev/null").c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) std::system(("umount -l " + dir_).c_str());
  }
  bool mounted() const { return mounted_; }
  void Fill() {
    std::ofstream f(fs::path(dir_) / "filler", std::ios::binary | std::ios::app);
    const std::string block(65536, 'f');
    while (f.write(block.data(), block.size())) f.flush();
  }
  void Free() { fs::remove(fs::path(dir_) / "filler"); }

 private:
  std::string dir_;
  bool mounted_ = false;
};

TEST_F(MudcrackdTest, OnAFullDiskSubmitIsRefusedAndARunningJobFailsWithAReasonOnceSpaceReturns) {
  SmallDisk disk(Data(), 24);
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  std::string alice = AddUser("alice");
  StartDaemon();
  // submitting while the disk is full: RESOURCE_EXHAUSTED saying so, not INTERNAL
  disk.Fill();
  {
    v1::SubmitJobRequest req;
    req.set_preset("column");
    v1::Job job;
    auto ctx = Ctx(alice);
    const grpc::Status st = stub_->SubmitJob(ctx.get(), req, &job);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
    EXPECT_NE(st.error_message().find("disk is full"), std::string::npos) << st.error_message();
  }
  disk.Free();
  // a running job whose results cannot be stored: it ends FAILED with the reason once space returns,
  // and the watch ends with it
  // (result.h5 off: an HDF5 file whose writes failed on a full disk makes the library crash at the
  // daemon's exit, in HDF5's own clean-up; reported separately, see docs/store.md)
  const v1::Job job = Submit(alice, {"output.checkpoint_every_s=0.5", "output.hdf5=false"}, "demo");
  ASSERT_TRUE(WaitFor([&] { return Get(alice, job.id()).progress().time_h() > 0.01; }, kHangBound));
  Subprocess watch;
  ASSERT_TRUE(watch.Start({kBin + "/mudcrack", "watch", job.id()}, dir_ / "watch.out", dir_ / "watch.err",
                          {"MUDCRACK_SERVER=127.0.0.1:" + std::to_string(port_), "MUDCRACK_TOKEN=" + alice,
                           "HOME=" + dir_.path()}));
  disk.Fill();
  // the first write that fails: a progress flush, else at the latest the run's files or its outcome when
  // it ends (the job then ends FAILED). No time window: under a sanitizer or a load the demo run takes
  // minutes; the bound catches a hang only
  EXPECT_TRUE(WaitFor(
      [&] { return daemon_->err().find("not stored") != std::string::npos || Final(Get(alice, job.id())); }, 600s))
      << daemon_->err();
  std::this_thread::sleep_for(2s);
  EXPECT_NE(Get(alice, job.id()).state(), v1::JOB_STATE_SUCCEEDED);
  disk.Free();
  // the rest of the run (under a sanitizer it ends up to two minutes later); the bound catches a hang only
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice, job.id())); }, 600s)) << daemon_->err();
  const v1::Job end = Get(alice, job.id());
  EXPECT_EQ(end.state(), v1::JOB_STATE_FAILED) << end.error().message();
  EXPECT_NE(end.error().message().find("not"), std::string::npos) << end.error().message();
  EXPECT_TRUE(watch.Wait(20s)) << "the watch ends with the job";
  for (const auto& e : fs::recursive_directory_iterator(Data()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  const int code = StopDaemon();
  EXPECT_EQ(code, 0) << daemon_->err().substr(daemon_->err().size() > 3000 ? daemon_->err().size() - 3000 : 0);
}

TEST_F(MudcrackdTest, HostileStringsAreBoundedInErrorsAndEscapedInTheLogAndTheCliListings) {
  std::string alice = AddUser("alice");
  StartDaemon();
  // a 100 kB value: INVALID_ARGUMENT (exit 2) with a short message, not a metadata overflow
  {
    std::ofstream f(dir_ / "big.json");
    f << "{\"preset\": \"column\", \"scene\": \"" << std::string(100000, 'x') << "\"}";
  }
  CommandResult big = Cli(alice, {"submit", dir_ / "big.json"});
  EXPECT_EQ(big.code, 2) << big.err.substr(0, 300);
  EXPECT_NE(big.err.find("INVALID_ARGUMENT"), std::string::npos) << big.err.substr(0, 300);
  EXPECT_NE(big.err.find("bytes)"), std::string::npos) << big.err.substr(0, 300);
  EXPECT_LT(big.err.size(), 4000u);
  // a refused value with a newline that mimics a log line: the daemon logs the refusal on one line
  CommandResult forged = Cli(alice, {"submit", "column", "--set", "scene=q\n2026-12-19 00:00:00.000 info job 998: finished: OK"});
  EXPECT_EQ(forged.code, 2) << forged.err;
  EXPECT_EQ(std::count(forged.err.begin(), forged.err.end(), '\n'), 1) << forged.err;
  // a job name with a newline that mimics a log line, a NUL and a terminal escape
  const std::string name = std::string("n\n2026-12-19 00:00:00.000 info job 999: finished: OK") + '\0' + "z\x1b[2J";
  v1::SubmitJobRequest req;
  req.set_preset("column");
  req.add_overrides("stop.end_time_h=0.5");
  req.set_name(name);
  v1::Job job;
  auto ctx = Ctx(alice);
  const grpc::Status st = stub_->SubmitJob(ctx.get(), req, &job);
  if (st.ok()) {
    CommandResult jobs = Cli(alice, {"jobs"});
    ASSERT_EQ(jobs.code, 0) << jobs.err;
    EXPECT_EQ(jobs.out.find('\x1b'), std::string::npos) << "no raw escape reaches the terminal";
    EXPECT_NE(jobs.out.find("n\\n2026"), std::string::npos) << jobs.out;
    CommandResult one = Cli(alice, {"show", job.id()});
    EXPECT_EQ(one.out.find('\x1b'), std::string::npos);
    EXPECT_NE(one.out.find("\\0z\\x1b[2J"), std::string::npos) << "the NUL does not cut the line short: " << one.out;
  } else {
    // refused: the message names the field and is escaped
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(st.error_message().find('\n'), std::string::npos) << st.error_message();
    EXPECT_EQ(st.error_message().find('\x1b'), std::string::npos) << st.error_message();
  }
  ASSERT_EQ(StopDaemon(), 0);
  const std::string log = daemon_->err();
  EXPECT_EQ(log.find("\n2026-12-19 00:00:00.000 info job 999"), std::string::npos) << "a forged log line";
  EXPECT_EQ(log.find("\n2026-12-19 00:00:00.000 info job 998"), std::string::npos) << "a forged log line";
  EXPECT_NE(log.find("q\\n2026-12-19 00:00:00.000 info job 998"), std::string::npos) << "the refusal, escaped";
  EXPECT_EQ(log.find('\x1b'), std::string::npos);
  EXPECT_EQ(log.find(std::string(1, '\0')), std::string::npos);
}

TEST_F(MudcrackdTest, SubmitWatchAndResultsOfTheColumnPresetThroughTheCli) {
  std::string alice = AddUser("alice");
  StartDaemon();
  CommandResult sub = Cli(alice, {"submit", "column", "--set", "stop.end_time_h=3", "--watch"});
  ASSERT_EQ(sub.code, 0) << sub.out << sub.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(sub.out, m, std::regex(R"(submitted job (\d+))"))) << sub.out;
  std::string id = m[1];
  EXPECT_NE(sub.out.find("SUCCEEDED"), std::string::npos) << sub.out;
  // progress lines (not a terminal) end with the final state's; RUNNING lines before it depend on the watch
  // attaching before this 0.1-second job ends, so they are not asserted here (the terminal test has them)
  EXPECT_NE(sub.err.find("SUCCEEDED  100.0%"), std::string::npos) << sub.err;

  CommandResult res = Cli(alice, {"results", id, "--json"});
  ASSERT_EQ(res.code, 0) << res.err;
  json r = json::parse(res.out);
  EXPECT_EQ(r["job"]["state"], "JOB_STATE_SUCCEEDED");
  ASSERT_GE(r["series"].size(), 2u);
  EXPECT_NEAR(r["series"].back()["time_h"].get<double>(), 3.0, 1e-9);
  // the column dries: mean water content falls
  EXPECT_LT(r["series"].back()["w_mean_pct"].get<double>(), r["series"][0]["w_mean_pct"].get<double>());
  EXPECT_EQ(r["summary"]["status"], "OK");

  CommandResult table = Cli(alice, {"results", id});
  EXPECT_EQ(table.code, 0);
  EXPECT_NE(table.out.find("TIME_H"), std::string::npos);
  CommandResult jobs = Cli(alice, {"jobs", "--json"});
  ASSERT_EQ(jobs.code, 0);
  EXPECT_EQ(json::parse(jobs.out)["jobs"].size(), 1u);
  CommandResult show = Cli(alice, {"show", id});
  EXPECT_EQ(show.code, 0);
  EXPECT_NE(show.out.find("SUCCEEDED"), std::string::npos);

  // the run writer's files come down intact
  CommandResult dl = Cli(alice, {"download", id, "--out", dir_ / "dl"});
  ASSERT_EQ(dl.code, 0) << dl.err;
  EXPECT_TRUE(fs::exists(dir_ / "dl/case.json"));
  EXPECT_TRUE(fs::exists(dir_ / ("dl/" + std::string("summary.json"))));
  EXPECT_EQ(testing::ReadFile(dir_ / "dl/case.json"), testing::ReadFile(Data() + "/jobs/" + id + "/case.json"));

  // errors: one line with the field path, and a documented exit code
  CommandResult bad = Cli(alice, {"submit", "column", "--set", "soil.w0_pct=-5"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("soil.w0_pct"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_EQ(Cli(alice, {"show", "999"}).code, 5);
  EXPECT_EQ(Cli("mct_bogus", {"jobs"}).code, 6);
  EXPECT_EQ(Cli(alice, {"cancel", id}).code, 9);
  EXPECT_EQ(StopDaemon(), 0);
  EXPECT_EQ(Cli(alice, {"jobs"}, 30s).code, 7);
}

TEST_F(MudcrackdTest, SubmitWatchResultsAndDownloadOfTheDemoPresetThroughTheCli) {
  std::string alice = AddUser("alice");
  StartDaemon();
  // stopped at w = 140 % (the preset goes on to 120 %): cracked and detached already, in half the time
  CommandResult sub = Cli(alice, {"submit", "demo", "--set", "stop.end_w_pct=140", "--watch"});
  ASSERT_EQ(sub.code, 0) << sub.out << sub.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(sub.out, m, std::regex(R"(submitted job (\d+) \(scene drying, preset demo, 1 thread\b)")))
      << sub.out;
  std::string id = m[1];
  EXPECT_NE(sub.out.find("SUCCEEDED"), std::string::npos) << sub.out;
  EXPECT_NE(sub.err.find("RUNNING"), std::string::npos) << sub.err;

  CommandResult res = Cli(alice, {"results", id, "--json"});
  ASSERT_EQ(res.code, 0) << res.err;
  json r = json::parse(res.out);
  auto count = [](const json& v) { return std::stoll(v.get<std::string>()); };  // int64 is a string in proto JSON
  EXPECT_EQ(r["summary"]["status"], "OK");
  // the strip dries, cracks inside and detaches from the mould
  const json& series = r["series"];
  ASSERT_GE(series.size(), 3u);
  EXPECT_LT(series.back()["w_mean_pct"].get<double>(), series[0]["w_mean_pct"].get<double>());
  const json& cracks = r["cracks"];
  EXPECT_GT(count(cracks["soil_soil"]), 0);
  EXPECT_GT(count(cracks["soil_boundary"]), 0);
  // the store's crack statistics agree with themselves and with the last sample of the series
  EXPECT_EQ(count(cracks["tensile"]) + count(cracks["shear"]) + count(cracks["mixed"]),
            count(cracks["soil_soil"]) + count(cracks["soil_boundary"]));
  EXPECT_EQ(count(series.back()["microcracks_soil_soil"]), count(cracks["soil_soil"]));
  EXPECT_EQ(count(series.back()["microcracks_soil_boundary"]), count(cracks["soil_boundary"]));
  for (size_t k = 1; k < series.size(); ++k)
    EXPECT_GE(count(series[k]["microcracks_soil_soil"]), count(series[k - 1]["microcracks_soil_soil"])) << "sample " << k;
  EXPECT_EQ(count(r["summary"]["microcracks_soil_soil"]), count(cracks["soil_soil"]));
  // the engine's crack history: returned as the job's summary.json has it, and shown by `results`
  const json& history = r["crack_history"];
  ASSERT_TRUE(history.contains("first_macro_crack")) << res.out;
  const json summary_file = json::parse(testing::ReadFile(Data() + "/jobs/" + id + "/summary.json"));
  EXPECT_EQ(count(history["first_macro_crack"]["break_index"]),
            summary_file["first_macro_crack"]["break_index"].get<int64_t>());
  EXPECT_EQ(history["rises"].size(), summary_file["blocks"]["rises"].size());
  CommandResult text = Cli(alice, {"results", id});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_TRUE(std::regex_search(text.out, std::regex(R"(macro-cracks: \d+ block rises, \d+ blocks initially, \d+ at most; )"
                                                     R"(first at t [0-9.e+-]+ h, w [0-9.]+ %)")))
      << text.out;

  // the HDF5 result and its ParaView companion come down byte for byte
  CommandResult dl = Cli(alice, {"download", id, "result.h5", "result.xmf", "--out", dir_ / "dl"});
  ASSERT_EQ(dl.code, 0) << dl.err;
  for (const char* f : {"result.h5", "result.xmf"}) {
    std::string got = testing::ReadFile(dir_ / ("dl/" + std::string(f)));
    EXPECT_FALSE(got.empty()) << f;
    EXPECT_EQ(got, testing::ReadFile(Data() + "/jobs/" + id + "/" + f)) << f;
  }
  // watching the finished job replays its final state and exits 0 at once
  CommandResult again = Cli(alice, {"watch", id}, 20s);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("SUCCEEDED"), std::string::npos) << again.out;
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, OnATerminalAWatchIsOneLineRedrawnWithinTheTerminalsWidth) {
  std::string alice = AddUser("alice");
  StartDaemon();
  v1::Job job = Submit(alice, {"stop.end_time_h=100000"});
  ASSERT_TRUE(WaitFor([&] { return Get(alice, job.id()).progress().fraction() > 0; }, kHangBound));
  // `mudcrack watch` with a pseudo-terminal 60 columns wide as its stdout and stderr
  const std::vector<std::string> env = {"TERM=xterm", "HOME=" + dir_.path(), "XDG_CONFIG_HOME=" + (dir_ / "config"),
                                        "MUDCRACK_SERVER=127.0.0.1:" + std::to_string(port_), "MUDCRACK_TOKEN=" + alice};
  const std::string id = job.id();
  int master = -1;
  const pid_t pid = mudcrack::testing::SpawnOnTerminal({kBin + "/mudcrack", "watch", id}, 60, env, &master);
  ASSERT_GT(pid, 0);
  std::string output;
  std::mutex output_mu;
  std::thread reader([&] {
    char buf[4096];
    ssize_t n = 0;
    while ((n = read(master, buf, sizeof buf)) > 0) {
      std::lock_guard<std::mutex> lock(output_mu);
      output.append(buf, static_cast<size_t>(n));
    }
  });
  const std::string redraw = "\r\033[K[";
  auto redraws_so_far = [&] {
    std::lock_guard<std::mutex> lock(output_mu);
    int n = 0;
    for (size_t at = output.find(redraw); at != std::string::npos; at = output.find(redraw, at + 1)) ++n;
    return n;
  };
  // an event, not a window: the watch has redrawn its line twice (however slow the box)
  EXPECT_TRUE(WaitFor([&] { return redraws_so_far() >= 2; }, 60s)) << "fewer than two redraws in 60 s";
  v1::CancelJobRequest cancel;
  cancel.set_job_id(id);
  v1::Job after;
  auto ctx = Ctx(alice);
  EXPECT_TRUE(stub_->CancelJob(ctx.get(), cancel, &after).ok());
  int status = 0;
  const bool exited = WaitFor([&] { return waitpid(pid, &status, WNOHANG) == pid; }, 20s);
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  reader.join();
  close(master);
  ASSERT_TRUE(exited) << "the watch did not end after the cancel: " << output;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << output;  // the watched job was cancelled
  EXPECT_NE(output.find("CANCELLED"), std::string::npos) << output;
  int redraws = 0;
  for (size_t at = output.find(redraw); at != std::string::npos; at = output.find(redraw, at + 1)) {
    ++redraws;
    const size_t start = at + 4;  // past "\r\033[K"
    const size_t end = output.find_first_of("\r\n", start);
    const std::string line = output.substr(start, end == std::string::npos ? std::string::npos : end - start);
    EXPECT_LT(line.size(), 60u) << "a redrawn line wider than the terminal: " << line;
  }
  EXPECT_GE(redraws, 2) << output;
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, TheCliSubmitsACaseFileUsingTheServerAndTokenOfItsConfigFile) {
  std::string alice = AddUser("alice");
  StartDaemon();
  fs::create_directories(dir_ / "config/mudcrack");
  std::ofstream(dir_ / "config/mudcrack/config")
      << "# the CLI's settings\nserver = \"127.0.0.1:" << port_ << "\"\ntoken = " << alice << "\n";
  // a complete case file from the preset, edited
  CommandResult preset = CliWithEnv({}, {"preset", "column", "--set", "stop.end_time_h=1.5"});
  ASSERT_EQ(preset.code, 0) << preset.err;
  std::ofstream(dir_ / "my_column.json") << preset.out;
  CommandResult sub = CliWithEnv({}, {"submit", dir_ / "my_column.json", "--set", "seed=7", "--watch", "--json"});
  ASSERT_EQ(sub.code, 0) << sub.err;
  // --watch --json: the job, then one JSON event per line, the last one final
  std::istringstream lines(sub.out);
  std::string line, last;
  int n = 0;
  while (std::getline(lines, line))
    if (!line.empty()) {
      EXPECT_TRUE(json::accept(line)) << line;
      last = line;
      ++n;
    }
  EXPECT_GE(n, 2);  // the job, then at least the final event (a short run may be over before the watch)
  EXPECT_EQ(json::parse(last)["job"]["state"], "JOB_STATE_SUCCEEDED");
  EXPECT_EQ(json::parse(last)["job"]["name"], "my_column");
  v1::GetResultsResponse r = Results(alice, json::parse(last)["job"]["id"]);
  EXPECT_NEAR(r.series(r.series_size() - 1).time_h(), 1.5, 1e-9);
  // a missing file is a usage error, not a preset lookup
  CommandResult missing = CliWithEnv({}, {"submit", dir_ / "nope.json"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos);
  // flags win over the config file
  EXPECT_EQ(CliWithEnv({}, {"jobs", "--token", "mct_wrong"}).code, 6);
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, AJobOverTheParticleLimitFailsNamingTheCount) {
  std::string alice = AddUser("alice");
  StartDaemon({"--max-particles", "100"});
  // the column preset builds 136 particles: within the rough estimate at submit, over the exact check
  v1::Job job = Submit(alice, {"stop.end_time_h=1"});
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice, job.id())); }, kHangBound));
  v1::Job after = Get(alice, job.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(after.error().code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
  EXPECT_NE(after.error().message().find("136 particles"), std::string::npos) << after.error().message();
  // a case far over the limit is refused at submit
  v1::SubmitJobRequest req;
  req.set_preset("column");
  req.add_overrides("resolution=4");
  v1::Job refused;
  auto ctx = Ctx(alice);
  grpc::Status st = stub_->SubmitJob(ctx.get(), req, &refused);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("resolution"), std::string::npos) << st.error_message();
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, AJobCutShortByItsWallTimeLimitSaysSoInTheApiTheCliAndItsLog) {
  std::string alice = AddUser("alice");
  StartDaemon();
  v1::Job cut = Submit(alice, {"stop.end_time_h=100000", "stop.max_wall_s=1"});
  v1::Job whole = Submit(alice, {"stop.end_time_h=1"});
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice, cut.id())) && Final(Get(alice, whole.id())); }, kHangBound));
  EXPECT_EQ(Get(alice, cut.id()).state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(Get(alice, cut.id()).stopped_by(), "max_wall_s") << "the API says it was cut";
  EXPECT_EQ(Get(alice, whole.id()).stopped_by(), "end_time_h") << "a run to its end says which end";
  CommandResult show = Cli(alice, {"show", cut.id()});
  EXPECT_EQ(show.code, 0) << show.err;
  EXPECT_NE(show.out.find("SUCCEEDED (cut by the wall-time limit)"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("stopped by the wall-time limit"), std::string::npos) << "and its log: " << show.out;
  CommandResult jobs = Cli(alice, {"jobs"});
  EXPECT_EQ(jobs.code, 0) << jobs.err;
  EXPECT_EQ(std::count(jobs.out.begin(), jobs.out.end(), '\n'), 3) << "a header and two rows: " << jobs.out;
  EXPECT_NE(jobs.out.find("SUCCEEDED (cut by the wall-time limit)"), std::string::npos) << jobs.out;
  CommandResult show_whole = Cli(alice, {"show", whole.id()});
  EXPECT_NE(show_whole.out.find("SUCCEEDED"), std::string::npos) << show_whole.out;
  EXPECT_EQ(show_whole.out.find("cut by"), std::string::npos) << show_whole.out;
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, CancellingARunningJobStopsItWithinSeconds) {
  std::string alice = AddUser("alice");
  std::string bob = AddUser("bob");
  StartDaemon();
  v1::Job job = Submit(alice, {"stop.end_time_h=100000"});
  ASSERT_TRUE(WaitFor([&] { return Get(alice, job.id()).progress().fraction() > 0; }, kHangBound));
  // bob cannot cancel it
  EXPECT_EQ(Cli(bob, {"cancel", job.id()}).code, 5);
  auto t0 = std::chrono::steady_clock::now();
  CommandResult c = Cli(alice, {"cancel", job.id()});
  EXPECT_EQ(c.code, 0) << c.err;
  // a generous bound: the run stops at its next step boundary (milliseconds here), so 20 s is only
  // reached by a cancel that is not honoured, never by a slow or loaded box
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice, job.id())); }, 20s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 20s);
  v1::Job after = Get(alice, job.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_LT(after.progress().fraction(), 1.0);
  // watching a cancelled job ends at once with the cancelled exit code
  EXPECT_EQ(Cli(alice, {"watch", job.id()}).code, 3);
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, AfterKillNineEveryAcceptedJobCompletesOnceResumingFromItsCheckpoint) {
  std::string alice = AddUser("alice");
  std::string bob = AddUser("bob");
  StartDaemon();
  // 2000 h: long enough to be running at the kill (on the box of 2026-12-19 the column ran 400 h in 0.4 s,
  // done before its first checkpoint was recorded; 2000 h take ≈ 2 s)
  const std::vector<std::string> long_case = {"stop.end_time_h=2000", "output.checkpoint_every_s=0.3"};
  v1::Job run1 = Submit(alice, long_case);
  v1::Job run2 = Submit(bob, long_case);
  std::vector<v1::Job> queued = {Submit(alice, {"stop.end_time_h=2"}), Submit(bob, {"stop.end_time_h=2"}),
                                 Submit(alice, {"stop.end_time_h=3"})};
  // both long jobs running with a checkpoint that the store has recorded (an event read from the store,
  // not a wait of so many ms), the short ones still queued
  ASSERT_TRUE(WaitFor([&] { return StoredCheckpointTime(run1.id()) > 0 && StoredCheckpointTime(run2.id()) > 0; },
                      kHangBound));
  EXPECT_EQ(Get(alice, queued[0].id()).state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(Get(alice, run1.id()).state(), v1::JOB_STATE_RUNNING);
  double before = Get(alice, run1.id()).progress().time_h();
  daemon_->Signal(SIGKILL);
  ASSERT_TRUE(daemon_->Wait(10s));

  StartDaemon();
  std::vector<std::pair<std::string, std::string>> all = {{alice, run1.id()}, {bob, run2.id()}, {alice, queued[0].id()},
                                                          {bob, queued[1].id()}, {alice, queued[2].id()}};
  ASSERT_TRUE(WaitAllFinal(all, kHangBound));
  for (auto& [tok, id] : all) EXPECT_EQ(Get(tok, id).state(), v1::JOB_STATE_SUCCEEDED) << "job " << id;
  // nothing lost, nothing duplicated: exactly the five accepted jobs exist
  int total = 0;
  std::set<std::string> ids;
  ASSERT_NO_FATAL_FAILURE(ListEveryJob(&total, &ids));
  EXPECT_EQ(total, 5);
  EXPECT_EQ(ids.size(), 5u);
  // the interrupted run resumed (did not restart) and its series has each time once, in order
  v1::GetResultsResponse r = Results(alice, run1.id());
  bool resumed = false;
  for (const auto& e : r.log()) resumed = resumed || e.kind() == "resumed";
  EXPECT_TRUE(resumed) << "job " << run1.id() << " did not resume from its checkpoint";
  EXPECT_GT(before, 0.0);
  ASSERT_GE(r.series_size(), 2);
  for (int k = 1; k < r.series_size(); ++k) EXPECT_GT(r.series(k).time_h(), r.series(k - 1).time_h());
  EXPECT_NEAR(r.series(r.series_size() - 1).time_h(), 2000.0, 1e-6);
  EXPECT_EQ(Get(alice, run1.id()).attempts(), 2);
  // and it ends where an uninterrupted run of the same case ends
  v1::Job ref = Submit(alice, long_case);
  ASSERT_TRUE(WaitFor([&] { return Final(Get(alice, ref.id())); }, kHangBound));
  EXPECT_NEAR(Get(alice, ref.id()).progress().w_mean_pct(), Get(alice, run1.id()).progress().w_mean_pct(), 1e-9);
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, ACrashLoopOfKillNineAtRandomMomentsLosesAndDuplicatesNoJobAndChangesNoResult) {
  std::string alice = AddUser("alice");
  std::string bob = AddUser("bob");
  const std::vector<std::string> crash_flags = {"--max-crashes", "100"};
  StartDaemon(crash_flags);
  // two long jobs (checkpointed) and three short ones behind them; five kill -9 at seeded random moments
  const std::vector<std::vector<std::string>> cases = {{"stop.end_time_h=1500", "output.checkpoint_every_s=0.2"},
                                                       {"stop.end_time_h=1200", "output.checkpoint_every_s=0.2"},
                                                       {"stop.end_time_h=3"},
                                                       {"stop.end_time_h=2"},
                                                       {"stop.end_time_h=4"}};
  std::vector<std::pair<std::string, std::string>> jobs;  // (token, id)
  for (size_t k = 0; k < cases.size(); ++k) {
    const std::string& tok = k % 2 == 0 ? alice : bob;
    jobs.push_back({tok, Submit(tok, cases[k]).id()});
  }
  std::mt19937 rng(25);
  std::uniform_int_distribution<int> pause_ms(50, 900);
  int kills = 0;
  for (int cycle = 0; cycle < 5; ++cycle) {
    std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms(rng)));
    daemon_->Signal(SIGKILL);
    ASSERT_TRUE(daemon_->Wait(10s));
    ++kills;
    StartDaemon(crash_flags);
  }
  EXPECT_EQ(kills, 5);
  ASSERT_TRUE(WaitAllFinal(jobs, kHangBound));
  // nothing lost, nothing duplicated: exactly the accepted jobs, each once
  int total = 0;
  std::set<std::string> ids;
  ASSERT_NO_FATAL_FAILURE(ListEveryJob(&total, &ids));
  EXPECT_EQ(total, static_cast<int>(jobs.size()));
  EXPECT_EQ(ids.size(), jobs.size());
  // the kills hit running jobs: some job started more than once and resumed from a checkpoint
  int restarts = 0, resumes = 0;
  for (auto& [tok, id] : jobs) {
    restarts += Get(tok, id).attempts() - 1;
    const v1::GetResultsResponse r = Results(tok, id);
    for (const auto& e : r.log()) resumes += e.kind() == "resumed" ? 1 : 0;
  }
  EXPECT_GE(restarts, 1);
  EXPECT_GE(resumes, 1);
  std::printf("crash loop: %d kills, %d restarts of a running job, %d resumes from a checkpoint\n", kills, restarts,
              resumes);
  // each ends as an uninterrupted run of its case does (resume reproduces the run exactly)
  for (size_t k = 0; k < cases.size(); ++k) {
    const auto& [tok, id] = jobs[k];
    const v1::Job cut = Get(tok, id);
    ASSERT_EQ(cut.state(), v1::JOB_STATE_SUCCEEDED) << "job " << id << ": " << cut.error().message();
    const v1::Job ref0 = Submit(tok, cases[k]);
    ASSERT_TRUE(WaitFor([&] { return Final(Get(tok, ref0.id())); }, kHangBound));
    const v1::Job ref = Get(tok, ref0.id());
    EXPECT_EQ(cut.progress().time_h(), ref.progress().time_h()) << "job " << id;
    EXPECT_EQ(cut.progress().w_mean_pct(), ref.progress().w_mean_pct()) << "job " << id;
    const v1::GetResultsResponse a = Results(tok, id), b = Results(tok, ref.id());
    ASSERT_EQ(a.series_size(), b.series_size()) << "job " << id;
    for (int i = 0; i < a.series_size(); ++i) {
      EXPECT_EQ(a.series(i).time_h(), b.series(i).time_h()) << "job " << id << " row " << i;
      EXPECT_EQ(a.series(i).w_mean_pct(), b.series(i).w_mean_pct()) << "job " << id << " row " << i;
    }
  }
  EXPECT_EQ(StopDaemon(), 0);
}

TEST_F(MudcrackdTest, TwentyJobsFromFourUsersOnTwoWorkersAllCompleteInFairStartOrder) {
  std::map<std::string, std::string> token;
  for (const char* u : {"a", "b", "c", "d", "z"}) token[u] = AddUser(u);
  StartDaemon();
  // z's two long jobs hold both workers while a, b, c, d queue five jobs each, one user after another
  v1::Job z1 = Submit(token["z"], {"stop.end_time_h=100000"});
  v1::Job z2 = Submit(token["z"], {"stop.end_time_h=100000"});
  ASSERT_TRUE(WaitFor([&] { return Get(token["z"], z2.id()).state() == v1::JOB_STATE_RUNNING; }, kHangBound));
  std::map<std::string, std::string> owner;
  for (const char* u : {"a", "b", "c", "d"})
    for (int k = 0; k < 5; ++k) owner[Submit(token[u], {"stop.end_time_h=1"}).id()] = u;
  EXPECT_EQ(Cli(token["z"], {"cancel", z1.id()}).code, 0);
  EXPECT_EQ(Cli(token["z"], {"cancel", z2.id()}).code, 0);
  std::string root = AddUser("root", true);
  v1::ListJobsResponse list;
  ASSERT_TRUE(WaitFor(
      [&] {
        v1::ListJobsRequest lr;
        lr.set_all_users(true);
        lr.add_states(v1::JOB_STATE_SUCCEEDED);
        auto ctx = Ctx(root);
        return stub_->ListJobs(ctx.get(), lr, &list).ok() && list.total_size() == 20;
      },
      kHangBound));
  std::vector<v1::Job> jobs(list.jobs().begin(), list.jobs().end());
  std::sort(jobs.begin(), jobs.end(), [](const v1::Job& x, const v1::Job& y) {
    return std::make_pair(x.start_time_ms(), std::stoll(x.id())) < std::make_pair(y.start_time_ms(), std::stoll(y.id()));
  });
  std::map<std::string, int> count;
  std::set<std::string> first4;
  for (size_t k = 0; k < jobs.size(); ++k) {
    const std::string& u = owner[jobs[k].id()];
    ++count[u];
    if (k < 4) first4.insert(u);
    int lo = 100, hi = 0;
    for (const char* v : {"a", "b", "c", "d"}) {
      lo = std::min(lo, count[v]);
      hi = std::max(hi, count[v]);
    }
    EXPECT_LE(hi - lo, 2) << "after " << k + 1 << " starts";
  }
  EXPECT_EQ(first4.size(), 4u);
  EXPECT_EQ(StopDaemon(), 0);
}

}  // namespace
}  // namespace mudcrack::server
