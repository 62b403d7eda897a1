// Tests for deploy/grafana-dashboard.json against server/http_endpoint.cpp's /metrics: the dashboard is
// valid JSON for Grafana's import (a Prometheus data-source input, panels with unique ids and a query
// each), and every metric its queries name is one the daemon exports, so a renamed metric fails here.
// Eigen (through server.h) before httplib.h, whose system headers otherwise break Eigen's declarations
#include "server.h"
#include "test_support.h"

#include <httplib.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>


namespace mudcrack::server {
namespace {

using nlohmann::json;

json Dashboard() {
  std::ifstream in(std::string(MUDCRACK_SOURCE_DIR) + "/deploy/grafana-dashboard.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str());
}

// The metric names of a running daemon's /metrics (from its # TYPE lines).
std::set<std::string> ExportedMetrics() {
  testing::TempDir dir;
  std::unique_ptr<Server> server;
  EXPECT_TRUE(Server::BuildAndStart(testing::FakeServerOptions(dir.path()), &server).ok());
  if (!server) return {};
  std::string token = testing::NewUser(server->store(), "alice");
  httplib::Client client("127.0.0.1", server->http_port());
  auto res = client.Get("/metrics", httplib::Headers{{"Authorization", "Bearer " + token}});
  std::set<std::string> names;
  if (!res) return names;
  std::istringstream lines(res->body);
  const std::regex type(R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) )");
  std::smatch m;
  for (std::string line; std::getline(lines, line);)
    if (std::regex_search(line, m, type)) names.insert(m[1]);
  return names;
}

TEST(GrafanaDashboard, IsAnImportableDashboardOverAPrometheusInput) {
  json d = Dashboard();
  ASSERT_TRUE(d["__inputs"].is_array());
  EXPECT_EQ(d["__inputs"][0]["pluginId"], "prometheus");
  EXPECT_FALSE(d["title"].get<std::string>().empty());
  std::set<int> ids;
  ASSERT_GE(d["panels"].size(), 8u);
  for (const json& p : d["panels"]) {
    EXPECT_TRUE(ids.insert(p["id"].get<int>()).second) << "duplicate panel id " << p["id"];
    ASSERT_FALSE(p["targets"].empty()) << p["title"];
    for (const json& t : p["targets"]) EXPECT_FALSE(t["expr"].get<std::string>().empty()) << p["title"];
    EXPECT_EQ(p["datasource"]["uid"], "${DS_PROMETHEUS}") << p["title"];
  }
}

TEST(GrafanaDashboard, QueriesOnlyMetricsTheDaemonExports) {
  std::set<std::string> exported = ExportedMetrics();
  ASSERT_TRUE(exported.count("mudcrack_up")) << "no /metrics from the daemon";
  json d = Dashboard();
  std::set<std::string> used;
  const std::regex name(R"(mudcrack_[a-z_]+)");
  auto collect = [&](const std::string& text) {
    for (std::sregex_iterator it(text.begin(), text.end(), name), end; it != end; ++it) used.insert(it->str());
  };
  for (const json& p : d["panels"])
    for (const json& t : p["targets"]) collect(t["expr"].get<std::string>());
  for (const json& v : d["templating"]["list"]) collect(v["definition"].get<std::string>());
  ASSERT_GE(used.size(), 10u);
  for (const std::string& m : used) EXPECT_TRUE(exported.count(m)) << m << " is not among /metrics' names";
}

}  // namespace
}  // namespace mudcrack::server
