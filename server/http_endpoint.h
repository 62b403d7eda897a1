// HttpEndpoint: the small HTTP server for dashboards beside gRPC (off unless --http-listen); every route
// is listed in docs/http-api.md.
//   GET /api/v1/jobs[?state=RUNNING&owner=NAME&all=1&page_size=N&page_token=T]  → {"jobs": [...], …}
//   GET /api/v1/jobs/{id}[?max_points=N]   → {"job": {...}, "series": [...], "cracks": {...}, "summary": {...}}
//   GET /metrics            → Prometheus text format 0.0.4
//   GET /healthz            → "ok" (the only JSON-free route without a token)
//   the dashboard's job routes (http_job_routes.h: whoami, series, events, artefacts, cancel, resubmit)
//   the study routes (http_study_routes.h: list, get, results, results.csv, cancel)
//   and its page (http_dashboard.h: /, /dashboard/…, static files, no token)
// Every other route needs `Authorization: Bearer <token>` and answers with the caller's visibility
// (401 without a valid token). JSON uses the proto field names and units; times are Unix ms plus an
// ISO-8601 UTC copy (`*_time`) for tools that want one. Uses cpp-httplib; no gRPC. Slow clients are
// bounded by HttpLimits (http_guard.h): a pool of workers, a read timeout, one request per connection,
// a deadline for the whole request and a cap on the waiting connections of one address.
#ifndef MUDCRACK_SERVER_HTTP_ENDPOINT_H_
#define MUDCRACK_SERVER_HTTP_ENDPOINT_H_

#include <memory>
#include <string>
#include <thread>

#include "http_guard.h"
#include "job_service.h"
#include "study_service.h"
#include "service_status.h"

namespace httplib {
class Server;
}

namespace mudcrack::server {

// Splits "host:port" (or "[v6]:port"); kInvalidArgument naming `field` otherwise.
ServiceStatus ParseHostPort(const std::string& addr, const std::string& field, std::string* host, int* port);

class HttpEndpoint {
 public:
  // studies: the study routes (http_study_routes.h) too, when given.
  explicit HttpEndpoint(JobService* service, HttpLimits limits = {}, StudyService* studies = nullptr);
  ~HttpEndpoint();

  // Binds `addr` (port 0: any free port) and serves on a background thread.
  ServiceStatus Start(const std::string& addr);
  void Stop();
  int port() const { return port_; }

  // The /metrics body (also used by tests).
  std::string MetricsText();

 private:
  JobService* service_;
  StudyService* studies_;
  HttpLimits limits_;
  std::unique_ptr<httplib::Server> http_;
  std::unique_ptr<HttpConnectionGuard> guard_;
  std::thread thread_;
  int port_ = 0;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_HTTP_ENDPOINT_H_
