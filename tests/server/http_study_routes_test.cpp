// Tests for server/http_study_routes.cpp: a study listed, fetched with its children, its results as JSON
// and as a CSV download, and cancelled, a calibration's fit and files, on an in-process Server (fake
// runner), with the API's refusals.
#include "http_study_routes.h"

#include <httplib.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "server.h"
#include "test_support.h"

namespace mudcrack::server {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

class HttpStudyRoutesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::FakeRunner::Options fake;
    fake.steps = 10;
    fake.step = 5ms;
    ASSERT_TRUE(Server::BuildAndStart(testing::FakeServerOptions(dir_.path(), fake, 2), &server_).ok());
    alice_ = testing::NewUser(server_->store(), "alice");
    bob_ = testing::NewUser(server_->store(), "bob");
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->http_port());
    client_->set_read_timeout(10, 0);
  }
  // A 2-member ensemble of alice's, run to its end; each child's directory gets a summary.json.
  std::string RunStudy() {
    auto stub = testing::Stub(server_->port());
    v1::SubmitStudyRequest req;
    req.set_preset("column");
    req.mutable_ensemble()->set_members(2);
    v1::Study s;
    auto ctx = testing::Ctx(alice_);
    EXPECT_TRUE(stub->SubmitStudy(ctx.get(), req, &s).ok());
    EXPECT_TRUE(testing::WaitFor(
        [&] {
          StudyView v;
          User u{0, "alice", false, 0};
          return server_->studies()->Get(u, std::stoll(s.id()), &v).ok() && IsFinal(v.counts.state);
        },
        30s));
    for (int k = 0; k < s.children_size(); ++k)
      std::ofstream(dir_ / ("jobs/" + s.children(k).job().id() + "/summary.json"))
          << R"({"format": "mudcrack-summary-1", "final": {"time_h": )" << (k + 1) << R"(, "blocks": 2}})";
    return s.id();
  }
  httplib::Result Get(const std::string& path, const std::string& token) {
    httplib::Headers h;
    if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
    return client_->Get(path, h);
  }

  testing::TempDir dir_;
  std::unique_ptr<Server> server_;
  std::string alice_, bob_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpStudyRoutesTest, AStudyIsListedAndFetchedWithItsChildren) {
  const std::string id = RunStudy();
  auto r = Get("/api/v1/studies", alice_);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  json list = json::parse(r->body);
  ASSERT_EQ(list["studies"].size(), 1u);
  EXPECT_EQ(list["studies"][0]["id"], id);
  r = Get("/api/v1/studies/" + id, alice_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  json s = json::parse(r->body)["study"];
  EXPECT_EQ(s["state"], "JOB_STATE_SUCCEEDED");
  EXPECT_EQ(s["children_succeeded"], 2);
  ASSERT_EQ(s["children"].size(), 2u);
  EXPECT_EQ(s["children"][1]["label"], "seed=2");
}

TEST_F(HttpStudyRoutesTest, ACalibrationGivesItsFitAndItsPlotsAndLog) {
  auto stub = testing::Stub(server_->port());
  v1::SubmitStudyRequest req;
  req.mutable_calibration()->set_spec_json(R"({"name": "http-fit",
    "parameters": [{"name": "end_h", "field": "stop.end_time_h", "lower": 1, "upper": 3}],
    "experiments": [{"name": "col", "case": {"preset": "column"}}],
    "targets": [{"name": "w_end", "experiment": "col", "observable": "summary.final.w_mean_pct", "value": 50, "tolerance": 1}],
    "budget": {"max_evaluations": 2}})");
  v1::Study s;
  {
    auto ctx = testing::Ctx(alice_);
    ASSERT_TRUE(stub->SubmitStudy(ctx.get(), req, &s).ok());
  }
  ASSERT_TRUE(testing::WaitFor(
      [&] {
        auto r = Get("/api/v1/studies/" + s.id(), alice_);
        return r && r->status == 200 && json::parse(r->body)["study"]["calibration"]["finished"] == true;
      },
      30s));
  auto r = Get("/api/v1/studies/" + s.id() + "/results", alice_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  json fit = json::parse(r->body)["fit"];
  EXPECT_EQ(fit["progress"]["best_evaluation"], 0);
  EXPECT_EQ(fit["parameters"][0]["name"], "end_h");
  EXPECT_EQ(fit["targets"][0]["name"], "w_end");
  r = Get("/api/v1/studies/" + s.id() + "/files/calibration_targets.svg", alice_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_NE(r->body.find("<svg"), std::string::npos);
  r = Get("/api/v1/studies/" + s.id() + "/files/calibration.csv", alice_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->body.rfind("evaluation,objective,wall_s,end_h,w_end", 0), 0u) << r->body;
  // only the calibration's outputs, only of a calibration, only to its owner
  r = Get("/api/v1/studies/" + s.id() + "/files/calibration_spec.json.tmp", alice_);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  r = Get("/api/v1/studies/" + s.id() + "/files/calibration.csv", bob_);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  r = Get("/api/v1/studies/" + RunStudy() + "/files/calibration.csv", alice_);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
}

TEST_F(HttpStudyRoutesTest, ASpeedVsErrorStudysResultsGiveEachChildsErrorsAndTheParetoFront) {
  auto stub = testing::Stub(server_->port());
  v1::SubmitStudyRequest req;
  req.set_preset("column");
  req.mutable_speed_vs_error()->add_reference("hydraulics.max_step_s=30");
  req.mutable_speed_vs_error()->add_variants()->add_overrides("hydraulics.max_step_s=120");
  v1::Study s;
  {
    auto ctx = testing::Ctx(alice_);
    grpc::Status st = stub->SubmitStudy(ctx.get(), req, &s);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  ASSERT_TRUE(testing::WaitFor(
      [&] {
        auto r = Get("/api/v1/studies/" + s.id(), alice_);
        return r && r->status == 200 && json::parse(r->body)["study"]["state"] == "JOB_STATE_SUCCEEDED";
      },
      30s));
  // the reference: 10 s, 3 blocks; the variant: 4 s, 5 blocks (2 off, the score's largest part)
  const int wall[] = {10, 4}, blocks[] = {3, 5};
  for (int k = 0; k < 2; ++k) {
    const std::string dir = dir_ / ("jobs/" + s.children(k).job().id());
    std::ofstream(dir + "/summary.json") << R"({"format": "mudcrack-summary-1", "status": {"code": "ok"}, "wall_seconds": )"
                                         << wall[k] << R"(, "blocks": {"final": )" << blocks[k]
                                         << R"(}, "first_macro_crack": {"w_mean_pct": 150}})";
    std::ofstream(dir + "/timeseries.csv") << "time_h,w_mean_pct,w_top_pct,w_bottom_pct,cif\n0,160,160,160,0\n1,150,145,155,0.02\n";
  }
  auto r = Get("/api/v1/studies/" + s.id() + "/results", alice_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  json body = json::parse(r->body);
  ASSERT_EQ(body["error_metrics"].size(), 7u);
  EXPECT_EQ(body["error_metrics"][1]["name"], "e_blocks");
  const json& ref = body["rows"][0];
  const json& var = body["rows"][1];
  EXPECT_EQ(ref["is_reference"], true);
  EXPECT_EQ(ref["score"], 0.0);
  EXPECT_EQ(ref["errors"][1], 0.0);
  EXPECT_EQ(var["reference_index"], 0);
  EXPECT_EQ(var["errors"][1], 2.0);
  EXPECT_EQ(var["score"], 2.0);
  EXPECT_EQ(var["cost_s"], 4.0);
  EXPECT_EQ(ref["pareto"], true);  // the most accurate
  EXPECT_EQ(var["pareto"], true);  // the fastest
  r = Get("/api/v1/studies/" + s.id() + "/results.csv", alice_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const std::string header = r->body.substr(0, r->body.find('\n'));
  EXPECT_EQ(header.substr(header.size() - 13), ",score,pareto") << header;
}

TEST_F(HttpStudyRoutesTest, ResultsComeAsJsonAndAsACsvDownload) {
  const std::string id = RunStudy();
  auto r = Get("/api/v1/studies/" + id + "/results", alice_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  json body = json::parse(r->body);
  EXPECT_EQ(body["metrics"][0], "time_h");
  ASSERT_EQ(body["stats"][0]["n"], 2);
  EXPECT_EQ(body["stats"][0]["mean"], 1.5);
  r = Get("/api/v1/studies/" + id + "/results.csv", alice_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/csv; charset=utf-8");
  EXPECT_NE(r->get_header_value("Content-Disposition").find("study-" + id + ".csv"), std::string::npos);
  EXPECT_EQ(r->body.rfind("index,job_id,label,state,time_h", 0), 0u) << r->body;
  EXPECT_NE(r->body.find(",,,mean,1.5,"), std::string::npos) << r->body;
}

TEST_F(HttpStudyRoutesTest, RefusalsAreThoseOfTheApi) {
  const std::string id = RunStudy();
  auto r = Get("/api/v1/studies/" + id, "");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  r = Get("/api/v1/studies/" + id, bob_);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);  // another user's study is not revealed
  r = Get("/api/v1/studies/x1", alice_);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  httplib::Headers h = {{"Authorization", "Bearer " + alice_}};
  auto c = client_->Post("/api/v1/studies/" + id + "/cancel", h, "", "application/json");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->status, 409) << c->body;  // every child had ended
}

}  // namespace
}  // namespace mudcrack::server
