// Tests for server/http_dashboard.cpp: the dashboard page's files served by an in-process Server —
// the redirect to the page, the page and its scripts (Chart.js from Debian included) with their types
// and a same-origin-only Content-Security-Policy, no token needed for them, 404 for anything else.
#include "http_dashboard.h"

// Eigen (through server.h) before httplib.h, whose system headers otherwise break Eigen's declarations
#include "server.h"
#include "test_support.h"

#include <httplib.h>
#include <gtest/gtest.h>


namespace mudcrack::server {
namespace {

class HttpDashboardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(Server::BuildAndStart(testing::FakeServerOptions(dir_.path()), &server_).ok());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->http_port());
    client_->set_read_timeout(10, 0);
  }
  testing::TempDir dir_;
  std::unique_ptr<Server> server_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpDashboardTest, RootRedirectsToThePage) {
  auto r = client_->Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 302);
  EXPECT_EQ(r->get_header_value("Location"), "/dashboard/");
}

TEST_F(HttpDashboardTest, ServesThePageAndItsScriptsWithASameOriginPolicy) {
  struct Want {
    const char* path;
    const char* type;
    const char* contains;
  };
  for (const Want& w : {Want{"/dashboard/", "text/html", "<title>mudcrack dashboard</title>"},
                        Want{"/dashboard/dashboard.js", "text/javascript", "sessionStorage"},
                        Want{"/dashboard/dashboard.css", "text/css", ".plots"},
                        Want{"/dashboard/chart.min.js", "text/javascript", "Chart.js v"}}) {
    auto r = client_->Get(w.path);
    ASSERT_TRUE(r) << w.path;
    EXPECT_EQ(r->status, 200) << w.path;
    EXPECT_EQ(r->get_header_value("Content-Type").rfind(w.type, 0), 0u) << w.path << ": " << r->get_header_value("Content-Type");
    EXPECT_NE(r->body.find(w.contains), std::string::npos) << w.path;
    std::string csp = r->get_header_value("Content-Security-Policy");
    EXPECT_NE(csp.find("script-src 'self'"), std::string::npos) << w.path << ": " << csp;
    EXPECT_NE(csp.find("connect-src 'self'"), std::string::npos) << w.path;
    EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff") << w.path;
  }
  // the page loads nothing from elsewhere: every src and href is relative or a fragment
  auto page = client_->Get("/dashboard/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->body.find("http://"), std::string::npos);
  EXPECT_EQ(page->body.find("https://"), std::string::npos);
}

TEST_F(HttpDashboardTest, AnUnknownFileIsNotFound) {
  for (const char* path : {"/dashboard/nope.js", "/dashboard/.hidden", "/dashboard/index.htm"}) {
    auto r = client_->Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
  }
}

}  // namespace
}  // namespace mudcrack::server
