// The dashboard page: a single-page app (server/dashboard/: index.html, dashboard.js, dashboard.css) and
// Chart.js from Debian's libjs-chart.js, compiled into the daemon at build time (cmake/EmbedFiles.cmake)
// so it serves every asset itself, with no internet and nothing from a CDN. The files carry no data and
// need no token; the page asks for a token, keeps it in the tab's sessionStorage (never in a URL) and
// sends it as `Authorization: Bearer` to the JSON routes.
//   GET /                      → 302 to /dashboard/
//   GET /dashboard/            → index.html
//   GET /dashboard/{file}      → one of the embedded files (404 otherwise)
// Responses carry a Content-Security-Policy that allows only the daemon's own scripts, styles and
// connections (and blob: images, the crack maps the page fetched with its token).
#ifndef MUDCRACK_SERVER_HTTP_DASHBOARD_H_
#define MUDCRACK_SERVER_HTTP_DASHBOARD_H_

#include <string_view>
#include <vector>

namespace httplib {
class Server;
}

namespace mudcrack::server {

struct EmbeddedFile {
  std::string_view name;   // as served under /dashboard/
  std::string_view bytes;
};

// The embedded files (generated source: dashboard_assets.cpp in the build tree).
const std::vector<EmbeddedFile>& DashboardAssetTable();

// The Content-Type for an embedded file's name (by extension).
std::string_view DashboardContentType(std::string_view name);

void AddDashboardRoutes(httplib::Server& s);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_HTTP_DASHBOARD_H_
