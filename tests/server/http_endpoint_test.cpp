// Tests for server/http_endpoint.cpp: the dashboard endpoint of an in-process Server (fake runner),
// fetched with an HTTP client — JSON that parses with the expected fields, Prometheus text that parses
// line by line, tokens required, visibility as in gRPC.
#include "http_endpoint.h"

#include <arpa/inet.h>
#include <httplib.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "auth.h"
#include "server.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

class HttpEndpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::FakeRunner::Options fake;
    fake.steps = 10;
    fake.step = 1ms;
    ServerOptions o = testing::FakeServerOptions(dir_.path(), fake, 2);
    o.http_limits.request_deadline_s = 3.0;  // the defaults otherwise: slow clients are cut off sooner
    ASSERT_TRUE(Server::BuildAndStart(o, &server_).ok());
    ASSERT_GT(server_->http_port(), 0);
    alice_ = testing::NewUser(server_->store(), "alice");
    bob_ = testing::NewUser(server_->store(), "bob");
    ASSERT_FALSE(alice_.empty() || bob_.empty());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->http_port());
    client_->set_read_timeout(10, 0);
  }

  // Submits through gRPC and waits for the job to finish; returns its id.
  std::string RunJob(const std::string& token) {
    auto stub = testing::Stub(server_->port());
    v1::SubmitJobRequest req;
    req.set_preset("column");
    v1::Job job;
    auto ctx = testing::Ctx(token);
    EXPECT_TRUE(stub->SubmitJob(ctx.get(), req, &job).ok());
    EXPECT_TRUE(testing::WaitFor(
        [&] {
          JobRecord r;
          return server_->store()->GetJob(std::stoll(job.id()), &r).ok() && IsFinal(r.state);
        },
        10s));
    return job.id();
  }
  httplib::Result Fetch(const std::string& path, const std::string& token) {
    httplib::Headers h;
    if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
    return client_->Get(path.c_str(), h);
  }

  testing::TempDir dir_;
  std::unique_ptr<Server> server_;
  std::unique_ptr<httplib::Client> client_;
  std::string alice_, bob_;
};

TEST_F(HttpEndpointTest, JobsListIsJsonWithTheCallersJobs) {
  std::string id = RunJob(alice_);
  RunJob(bob_);
  auto res = Fetch("/api/v1/jobs", alice_);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_NE(res->get_header_value("Content-Type").find("application/json"), std::string::npos);
  json body = json::parse(res->body);
  ASSERT_EQ(body["jobs"].size(), 1u);
  const json& j = body["jobs"][0];
  EXPECT_EQ(j["id"], id);
  EXPECT_EQ(j["owner"], "alice");
  EXPECT_EQ(j["state"], "SUCCEEDED");
  EXPECT_EQ(j["stopped_by"], "end_time_h") << "the stop criterion it reached (max_wall_s: cut by the wall limit)";
  EXPECT_DOUBLE_EQ(j["progress"]["fraction"].get<double>(), 1.0);
  EXPECT_TRUE(std::regex_match(j["submit_time"].get<std::string>(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)")));
  EXPECT_EQ(body["total_size"], 1);
  // a state filter that matches nothing
  json none = json::parse(Fetch("/api/v1/jobs?state=RUNNING,QUEUED", alice_)->body);
  EXPECT_TRUE(none["jobs"].empty());
}

TEST_F(HttpEndpointTest, OneJobCarriesItsTimeSeries) {
  std::string id = RunJob(alice_);
  auto res = Fetch("/api/v1/jobs/" + id, alice_);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  json body = json::parse(res->body);
  EXPECT_EQ(body["job"]["id"], id);
  ASSERT_EQ(body["series"].size(), 10u);
  EXPECT_DOUBLE_EQ(body["series"][9]["time_h"].get<double>(), 10.0);
  EXPECT_EQ(body["series"][9]["microcracks_soil_soil"], 10);
  EXPECT_TRUE(body["summary"].is_object());
  EXPECT_TRUE(body["cracks"].is_object());
  // the fake runner's first macro-crack (halfway: step 5 of 10, break 4), in the history and on the job
  ASSERT_EQ(body["crack_history"]["rises"].size(), 1u) << body["crack_history"].dump() << body["job"].dump();
  EXPECT_EQ(body["crack_history"]["first_macro_crack"]["break_index"], 4);
  EXPECT_DOUBLE_EQ(body["crack_history"]["first_macro_crack"]["time_h"].get<double>(), 5.0 - 1.0 / 6.0);
  EXPECT_EQ(body["job"]["progress"]["first_macro_crack"]["break_index"], 4);
  EXPECT_EQ(body["job"]["progress"]["max_blocks"], 2);
  // another user's job does not exist for bob
  EXPECT_EQ(Fetch("/api/v1/jobs/" + id, bob_)->status, 404);
  EXPECT_EQ(Fetch("/api/v1/jobs/x1", alice_)->status, 400);
}

TEST_F(HttpEndpointTest, EveryRouteButHealthzNeedsAToken) {
  for (const char* path : {"/api/v1/jobs", "/api/v1/jobs/1", "/metrics"}) {
    auto res = Fetch(path, "");
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 401) << path;
    EXPECT_EQ(json::parse(res->body)["error"]["code"], "UNAUTHENTICATED");
    EXPECT_EQ(Fetch(path, "mct_wrong")->status, 401) << path;
  }
  auto ok = Fetch("/healthz", "");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST_F(HttpEndpointTest, MetricsAreValidPrometheusTextWithJobCounts) {
  RunJob(alice_);
  RunJob(alice_);
  auto res = Fetch("/metrics", alice_);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  EXPECT_NE(res->get_header_value("Content-Type").find("text/plain"), std::string::npos);
  // every line is a comment (# HELP / # TYPE) or `name{labels} value`
  const std::regex sample(R"(^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{([a-zA-Z_][a-zA-Z0-9_]*="[^"]*",?)*\})? (-?[0-9.eE+-]+|NaN|\+Inf|-Inf)$)");
  const std::regex comment(R"(^# (HELP|TYPE) [a-zA-Z_:][a-zA-Z0-9_:]* .+$)");
  std::map<std::string, double> values;
  std::set<std::string> typed;
  std::istringstream in(res->body);
  std::string line;
  int samples = 0;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, comment)) {
      if (m[1] == "TYPE") typed.insert(line.substr(7, line.find(' ', 7) - 7));
      continue;
    }
    ASSERT_TRUE(std::regex_match(line, m, sample)) << "not Prometheus text: " << line;
    std::string name = m[1];
    EXPECT_TRUE(typed.count(name)) << name << " has no # TYPE line before it";
    values[line.substr(0, line.rfind(' '))] = std::stod(m[4]);
    ++samples;
  }
  EXPECT_GT(samples, 15);
  EXPECT_EQ(values["mudcrack_jobs{state=\"succeeded\"}"], 2);
  EXPECT_EQ(values["mudcrack_queue_length"], 0);
  EXPECT_EQ(values["mudcrack_workers"], 2);
  EXPECT_EQ(values["mudcrack_jobs_finished_total{outcome=\"succeeded\"}"], 2);
  EXPECT_EQ(values["mudcrack_up"], 1);
  EXPECT_EQ(values["mudcrack_users"], 2);
}

TEST_F(HttpEndpointTest, BadQueryParametersAreClearErrors) {
  auto res = Fetch("/api/v1/jobs?state=SLEEPING", alice_);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  json e = json::parse(res->body)["error"];
  EXPECT_EQ(e["code"], "INVALID_ARGUMENT");
  EXPECT_EQ(e["field_violations"][0]["field"], "state");
  EXPECT_EQ(Fetch("/api/v1/jobs?page_size=9999", alice_)->status, 400);
  EXPECT_EQ(Fetch("/api/v1/jobs?owner=bob", alice_)->status, 403);
}

// A client that sends the start of a request and then one header line every `every` (slowloris).
class TricklingClient {
 public:
  explicit TricklingClient(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    Send("GET /api/v1/jobs HTTP/1.1\r\nHost: localhost\r\n");
  }
  ~TricklingClient() { ::close(fd_); }
  bool connected() const { return connected_; }
  void Send(const std::string& text) { (void)::send(fd_, text.data(), text.size(), MSG_NOSIGNAL); }
  // True once the server has closed the connection (a read gives end of file or an error).
  bool ClosedByServer() const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return false;
    char c;
    return ::recv(fd_, &c, 1, MSG_DONTWAIT) <= 0;
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

TEST_F(HttpEndpointTest, ClientsTricklingHeadersNeitherStopTheJobsListAndMetricsNorStayOpen) {
  // the probe of issue 25 had eight such clients; 40 is more than the per-address cap and fewer than
  // the workers
  std::vector<std::unique_ptr<TricklingClient>> slow;
  for (int k = 0; k < 40; ++k) {
    slow.push_back(std::make_unique<TricklingClient>(server_->http_port()));
    ASSERT_TRUE(slow.back()->connected());
  }
  std::atomic<bool> stop{false};
  std::thread trickle([&] {
    while (!stop) {
      for (auto& c : slow) c->Send("X-Slow: 1\r\n");
      std::this_thread::sleep_for(500ms);
    }
  });
  std::this_thread::sleep_for(1s);
  for (const char* path : {"/api/v1/jobs", "/metrics"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = Fetch(path, alice_);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(r) << path << ": no answer (" << httplib::to_string(r.error()) << ")";
    EXPECT_EQ(r->status, 200) << path;
    EXPECT_LT(took, 5.0) << path;
  }
  // every trickling connection is closed by the server once the request deadline (3 s here) has passed
  EXPECT_TRUE(testing::WaitFor(
      [&] {
        for (const auto& c : slow)
          if (!c->ClosedByServer()) return false;
        return true;
      },
      8s));
  stop = true;
  trickle.join();
}

}  // namespace
}  // namespace mudcrack::server
