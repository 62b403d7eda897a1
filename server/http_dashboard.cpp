// The dashboard page's routes (http_dashboard.h): the embedded files with their types and security headers.
#include "http_dashboard.h"

#include <httplib.h>

#include <string>

namespace mudcrack::server {
namespace {

constexpr const char* kPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

void Serve(std::string_view name, httplib::Response& res) {
  for (const EmbeddedFile& f : DashboardAssetTable()) {
    if (f.name != name) continue;
    res.set_header("Content-Security-Policy", kPolicy);
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("X-Frame-Options", "DENY");
    res.set_header("Referrer-Policy", "no-referrer");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::string(f.bytes), std::string(DashboardContentType(name)));
    return;
  }
  res.status = 404;
  res.set_content("no such dashboard file\n", "text/plain");
}

}  // namespace

std::string_view DashboardContentType(std::string_view name) {
  if (name.ends_with(".html")) return "text/html; charset=utf-8";
  if (name.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (name.ends_with(".css")) return "text/css; charset=utf-8";
  if (name.ends_with(".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

void AddDashboardRoutes(httplib::Server& s) {
  auto to_page = [](const httplib::Request&, httplib::Response& res) { res.set_redirect("/dashboard/"); };
  s.Get("/", to_page);
  s.Get("/dashboard", to_page);
  s.Get("/dashboard/", [](const httplib::Request&, httplib::Response& res) { Serve("index.html", res); });
  s.Get(R"(/dashboard/([A-Za-z0-9_.-]+))",
        [](const httplib::Request& req, httplib::Response& res) { Serve(std::string(req.matches[1]), res); });
}

}  // namespace mudcrack::server
