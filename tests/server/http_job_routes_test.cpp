// Tests for server/http_job_routes.cpp: the dashboard's job routes on an in-process Server (fake runner)
// — whoami, a series from a row on and thinned, breaks and the log, artefacts listed and downloaded,
// cancel and resubmit — each with the API's refusals: no or a wrong token, another user's job, odd ids
// and parameters.
#include "http_job_routes.h"

#include <httplib.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "server.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;

class HttpJobRoutesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::FakeRunner::Options fake;
    fake.steps = 20;
    fake.step = 20ms;
    ASSERT_TRUE(Server::BuildAndStart(testing::FakeServerOptions(dir_.path(), fake), &server_).ok());
    alice_ = testing::NewUser(server_->store(), "alice");
    bob_ = testing::NewUser(server_->store(), "bob");
    ASSERT_FALSE(alice_.empty() || bob_.empty());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->http_port());
    client_->set_read_timeout(10, 0);
  }

  std::string Submit(const std::string& token) {
    auto stub = testing::Stub(server_->port());
    v1::SubmitJobRequest req;
    req.set_preset("column");
    req.set_name("first try");
    v1::Job job;
    auto ctx = testing::Ctx(token);
    EXPECT_TRUE(stub->SubmitJob(ctx.get(), req, &job).ok());
    return job.id();
  }
  bool WaitFinal(const std::string& id) {
    return testing::WaitFor(
        [&] {
          JobRecord r;
          return server_->store()->GetJob(std::stoll(id), &r).ok() && IsFinal(r.state);
        },
        30s);
  }
  std::string RunJob(const std::string& token) {
    std::string id = Submit(token);
    EXPECT_TRUE(WaitFinal(id));
    return id;
  }
  httplib::Headers Auth(const std::string& token) {
    httplib::Headers h;
    if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
    return h;
  }
  httplib::Result Get(const std::string& path, const std::string& token) { return client_->Get(path.c_str(), Auth(token)); }
  httplib::Result Post(const std::string& path, const std::string& token) {
    return client_->Post(path.c_str(), Auth(token), "", "application/json");
  }
  json Body(const httplib::Result& r) { return r ? json::parse(r->body) : json(); }
  std::string JobDir(const std::string& id) { return (fs::path(dir_.path()) / "jobs" / id).string(); }

  testing::TempDir dir_;
  std::unique_ptr<Server> server_;
  std::unique_ptr<httplib::Client> client_;
  std::string alice_, bob_;
};

TEST_F(HttpJobRoutesTest, WhoamiNamesTheTokensUserAndRefusesAWrongToken) {
  json me = Body(Get("/api/v1/whoami", alice_));
  EXPECT_EQ(me["user"], "alice");
  EXPECT_EQ(me["admin"], false);
  auto bad = Get("/api/v1/whoami", "mct_not_a_token");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 401);
  EXPECT_EQ(Body(bad)["error"]["code"], "UNAUTHENTICATED");
}

TEST_F(HttpJobRoutesTest, SeriesRouteReturnsTheRowsFromARowOnOrThinned) {
  std::string id = RunJob(alice_);
  json all = Body(Get("/api/v1/jobs/" + id + "/series", alice_));
  EXPECT_EQ(all["total"], 20);
  EXPECT_EQ(all["state"], "SUCCEEDED");
  ASSERT_EQ(all["series"].size(), 20u);
  json tail = Body(Get("/api/v1/jobs/" + id + "/series?from=15", alice_));
  ASSERT_EQ(tail["series"].size(), 5u);
  EXPECT_DOUBLE_EQ(tail["series"][0]["time_h"].get<double>(), 16.0);
  EXPECT_EQ(tail["from"], 15);
  EXPECT_TRUE(Body(Get("/api/v1/jobs/" + id + "/series?from=25", alice_))["series"].empty());
  json thin = Body(Get("/api/v1/jobs/" + id + "/series?max_points=3", alice_));
  ASSERT_EQ(thin["series"].size(), 3u);
  EXPECT_DOUBLE_EQ(thin["series"][0]["time_h"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(thin["series"][2]["time_h"].get<double>(), 20.0);
  for (const char* q : {"?from=-1", "?from=x", "?from=", "?max_points=1.5"}) {
    auto r = Get("/api/v1/jobs/" + id + "/series" + q, alice_);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << q;
    EXPECT_EQ(Body(r)["error"]["code"], "INVALID_ARGUMENT") << q;
  }
  // the job's own route keeps only the latest row with max_points=1
  json latest = Body(Get("/api/v1/jobs/" + id + "?max_points=1", alice_));
  ASSERT_EQ(latest["series"].size(), 1u);
  EXPECT_DOUBLE_EQ(latest["series"][0]["time_h"].get<double>(), 20.0);
  EXPECT_EQ(Get("/api/v1/jobs/" + id + "?max_points=many", alice_)->status, 400);
}

TEST_F(HttpJobRoutesTest, EventsRouteListsTheBreaksAndTheLog) {
  std::string id = RunJob(alice_);
  JobRecord job;
  ASSERT_TRUE(server_->store()->GetJob(std::stoll(id), &job).ok());
  ProgressBatch batch;
  batch.progress = job.progress;
  BreakEvent e;
  e.bond = 7;
  e.type = BondType::kSoilBoundary;
  e.mode = BreakMode::kShear;
  e.time = 5400.0;
  e.w_mean = 0.42;
  e.position = Vec3(1e-3, 0, 0);
  batch.breaks.push_back(e);
  batch.cracks.Add(e);
  ASSERT_TRUE(server_->store()->RecordProgress(std::stoll(id), batch).ok());
  json ev = Body(Get("/api/v1/jobs/" + id + "/events", alice_));
  EXPECT_EQ(ev["breaks_total"], 1);
  ASSERT_EQ(ev["breaks"].size(), 1u);
  EXPECT_EQ(ev["breaks"][0]["mode"], "shear");
  EXPECT_EQ(ev["breaks"][0]["type"], "soil_boundary");
  EXPECT_DOUBLE_EQ(ev["breaks"][0]["time_h"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(ev["breaks"][0]["x_mm"].get<double>(), 1.0);
  std::set<std::string> kinds;
  for (const json& l : ev["log"]) kinds.insert(l["kind"].get<std::string>());
  EXPECT_TRUE(kinds.count("submitted") && kinds.count("finished")) << ev["log"].dump();
  EXPECT_EQ(Get("/api/v1/jobs/" + id + "/events?max_breaks=100001", alice_)->status, 400);
  EXPECT_EQ(Get("/api/v1/jobs/" + id + "/events", bob_)->status, 404);
}

TEST_F(HttpJobRoutesTest, ArtefactsAreListedAndDownloadedByTheirOwnerOnly) {
  std::string id = RunJob(alice_);
  const std::string png("\x89PNG\r\n\x1a\n-not-really-an-image-", 29);
  std::ofstream(fs::path(JobDir(id)) / "crack_map_final.png", std::ios::binary) << png;
  json list = Body(Get("/api/v1/jobs/" + id + "/artefacts", alice_));
  std::map<std::string, int64_t> sizes;
  for (const json& a : list["artefacts"]) sizes[a["name"]] = a["size_bytes"];
  ASSERT_TRUE(sizes.count("case.json")) << list.dump();
  EXPECT_EQ(sizes["crack_map_final.png"], static_cast<int64_t>(png.size()));
  auto file = Get("/api/v1/jobs/" + id + "/artefacts/crack_map_final.png", alice_);
  ASSERT_TRUE(file);
  EXPECT_EQ(file->status, 200);
  EXPECT_EQ(file->body, png);
  EXPECT_EQ(file->get_header_value("Content-Type"), "image/png");
  EXPECT_NE(file->get_header_value("Content-Disposition").find("crack_map_final.png"), std::string::npos);
  // bob cannot see it, list it or tell it exists; odd names are refused before any file is touched
  EXPECT_EQ(Get("/api/v1/jobs/" + id + "/artefacts", bob_)->status, 404);
  EXPECT_EQ(Get("/api/v1/jobs/" + id + "/artefacts/crack_map_final.png", bob_)->status, 404);
  EXPECT_EQ(Get("/api/v1/jobs/" + id + "/artefacts/no_such.png", alice_)->status, 404);
  auto up = Get("/api/v1/jobs/" + id + "/artefacts/sub/../../x", alice_);
  ASSERT_TRUE(up);
  EXPECT_EQ(up->status, 400);
  EXPECT_EQ(Body(up)["error"]["field_violations"][0]["field"], "name");
  EXPECT_EQ(Get("/api/v1/jobs/0" + id + "/artefacts", alice_)->status, 400);
}

TEST_F(HttpJobRoutesTest, CancelAndResubmitKeepTheServicesRefusals) {
  std::string blocker = Submit(alice_);  // one worker: the next job waits behind it
  std::string id = Submit(alice_);
  auto theirs = Post("/api/v1/jobs/" + id + "/cancel", bob_);
  ASSERT_TRUE(theirs);
  EXPECT_EQ(theirs->status, 404);
  EXPECT_EQ(Post("/api/v1/jobs/" + id + "/cancel", "mct_wrong")->status, 401);
  auto mine = Post("/api/v1/jobs/" + id + "/cancel", alice_);
  ASSERT_TRUE(mine);
  ASSERT_EQ(mine->status, 200) << mine->body;
  EXPECT_EQ(Body(mine)["job"]["id"], id);
  ASSERT_TRUE(WaitFinal(id));
  JobRecord r;
  ASSERT_TRUE(server_->store()->GetJob(std::stoll(id), &r).ok());
  EXPECT_EQ(r.state, JobState::kCancelled);
  auto again = Post("/api/v1/jobs/" + id + "/cancel", alice_);
  EXPECT_EQ(again->status, 409);
  EXPECT_EQ(Body(again)["error"]["code"], "FAILED_PRECONDITION");

  // resubmit: a new job of the caller's with the same case and name; not for someone else's job
  EXPECT_EQ(Post("/api/v1/jobs/" + id + "/resubmit", bob_)->status, 404);
  auto re = Post("/api/v1/jobs/" + id + "/resubmit", alice_);
  ASSERT_TRUE(re);
  ASSERT_EQ(re->status, 200) << re->body;
  json job = Body(re)["job"];
  EXPECT_NE(job["id"], id);
  EXPECT_EQ(job["owner"], "alice");
  EXPECT_EQ(job["preset"], "column");
  EXPECT_EQ(job["name"], "first try");
  EXPECT_TRUE(WaitFinal(job["id"]));
  EXPECT_TRUE(WaitFinal(blocker));
  EXPECT_EQ(Body(Get("/api/v1/jobs/" + job["id"].get<std::string>(), alice_))["job"]["state"], "SUCCEEDED");
  EXPECT_EQ(Post("/api/v1/jobs/x/resubmit", alice_)->status, 400);
  EXPECT_EQ(Post("/api/v1/jobs/99999/resubmit", alice_)->status, 404);
}

TEST_F(HttpJobRoutesTest, EveryRouteNeedsAToken) {
  std::string id = RunJob(alice_);
  const std::string job = "/api/v1/jobs/" + id;
  for (const std::string& path : {std::string("/api/v1/whoami"), job + "/series", job + "/events", job + "/artefacts",
                                  job + "/artefacts/case.json"}) {
    auto r = Get(path, "");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
    EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer") << path;
  }
  for (const char* op : {"cancel", "resubmit"}) EXPECT_EQ(Post("/api/v1/jobs/" + id + "/" + op, "")->status, 401) << op;
}

}  // namespace
}  // namespace mudcrack::server
