// HttpEndpoint: routes, bearer-token check, JSON rendering with nlohmann-json (http_json.h) and the metrics
// text; the job routes of the dashboard (http_job_routes) and its page (http_dashboard) are added here.
#include "http_endpoint.h"

#include <httplib.h>
#include <sys/socket.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>

#include "display_text.h"
#include "http_dashboard.h"
#include "http_job_routes.h"
#include "http_study_routes.h"
#include "http_json.h"
#include "proto_convert.h"

namespace mudcrack::server {
namespace {

using nlohmann::json;

constexpr double kHour = 3600.0;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string Iso(int64_t ms) {
  if (ms <= 0) return "";
  std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms % 1000));
  return buf;
}

json RiseJson(const BlockRise& r) {
  return {{"blocks", r.blocks},
          {"break_index", r.break_index},
          {"bond", r.bond},
          {"time_h", r.time / kHour},
          {"w_mean_pct", r.w_mean * 100.0},
          {"x_mm", r.position.x() * 1e3},
          {"y_mm", r.position.y() * 1e3},
          {"z_mm", r.position.z() * 1e3}};
}

json JobJson(const JobRecord& j) {
  json o = {
      {"id", std::to_string(j.id)},
      {"owner", j.owner},
      {"name", j.name},
      {"state", JobStateName(j.state)},
      {"priority", j.priority},
      {"scene", j.scene},
      {"preset", j.preset},
      {"threads", j.threads},
      {"particles", j.particles},
      {"attempts", j.attempts},
      {"queue_position", j.queue_position},
      {"submit_time_ms", j.submit_ms},
      {"start_time_ms", j.start_ms},
      {"end_time_ms", j.end_ms},
      {"update_time_ms", j.update_ms},
      {"submit_time", Iso(j.submit_ms)},
      {"start_time", Iso(j.start_ms)},
      {"end_time", Iso(j.end_ms)},
  };
  const JobProgress& p = j.progress;
  o["progress"] = {
      {"fraction", p.fraction},
      {"time_h", p.time / kHour},
      {"w_mean_pct", p.w_mean * 100.0},
      {"microcracks_soil_soil", p.microcracks_soil_soil},
      {"microcracks_soil_boundary", p.microcracks_soil_boundary},
      {"blocks", p.blocks},
      {"crack_intensity", p.crack_intensity},
      {"eta_s", p.eta_seconds},
      {"wall_s", p.wall_seconds},
      {"mechanical_steps", p.mechanical_steps},
      {"hydraulic_steps", p.hydraulic_steps},
      {"max_blocks", p.max_blocks},
      {"first_macro_crack", p.has_first_macro_crack ? RiseJson(p.first_macro_crack) : json(nullptr)},
  };
  o["stopped_by"] = j.stopped_by.empty() ? json(nullptr) : json(j.stopped_by);
  if (j.error_code != ErrorCode::kOk || !j.error_message.empty())
    o["error"] = {{"code", ErrorCodeName(j.error_code)}, {"message", j.error_message}};
  return o;
}

json CrackHistoryJson(const CrackHistory& h) {
  json rises = json::array();
  for (const BlockRise& r : h.rises) rises.push_back(RiseJson(r));
  return {{"initial_blocks", h.initial_blocks},
          {"max_blocks", h.max_blocks},
          {"rises", rises},
          {"first_macro_crack", h.rises.empty() ? json(nullptr) : rises[0]}};
}

json SampleJson(const Sample& s) {
  return {
      {"time_h", s.time / kHour},
      {"w_mean_pct", s.w_mean * 100.0},
      {"w_top_pct", s.w_top * 100.0},
      {"w_bottom_pct", s.w_bottom * 100.0},
      {"microcracks_soil_soil", s.microcracks_soil_soil},
      {"microcracks_soil_boundary", s.microcracks_soil_boundary},
      {"blocks", s.blocks},
      {"crack_intensity", s.crack_intensity},
      {"tension_fraction", s.tension_fraction},
      {"curling_mm", s.curling * 1000.0},
      {"evaporated_ml", s.evaporated * 1e6},
      {"load_n", s.load},
      {"displacement_mm", s.displacement * 1000.0},
      {"wall_s", s.wall_seconds},
      {"progress", s.progress},
  };
}

json NoneOr(double v, double scale) { return v < 0 ? json(nullptr) : json(v * scale); }

int HttpCode(ErrorCode c) {
  switch (c) {
    case ErrorCode::kOk: return 200;
    case ErrorCode::kInvalidArgument: return 400;
    case ErrorCode::kUnauthenticated: return 401;
    case ErrorCode::kPermissionDenied: return 403;
    case ErrorCode::kNotFound: return 404;
    case ErrorCode::kAlreadyExists:
    case ErrorCode::kFailedPrecondition: return 409;
    case ErrorCode::kResourceExhausted: return 429;
    case ErrorCode::kUnavailable: return 503;
    case ErrorCode::kUnimplemented: return 501;
    default: return 500;
  }
}

void Reply(httplib::Response& res, const ServiceStatus& st, const json& body) {
  if (!st.ok()) {
    json err = {{"code", ErrorCodeName(st.code)}, {"message", DisplayText(st.message, 2000)}};
    for (const FieldViolation& v : st.violations)
      err["field_violations"].push_back({{"field", DisplayText(v.field, 200)}, {"description", DisplayText(v.description, 600)}});
    res.status = HttpCode(st.code);
    if (st.code == ErrorCode::kUnauthenticated) res.set_header("WWW-Authenticate", "Bearer");
    res.set_content(json{{"error", err}}.dump(), "application/json");
    return;
  }
  res.status = 200;
  res.set_content(body.dump(), "application/json");
}

bool Authenticated(JobService& service, const httplib::Request& req, httplib::Response& res, User* user) {
  ServiceStatus a = service.Authenticate(req.get_header_value("Authorization"), user);
  if (!a.ok()) Reply(res, a, {});
  return a.ok();
}

ServiceStatus ParseHostPort(const std::string& addr, const std::string& field, std::string* host, int* port) {
  auto bad = [&] { return ServiceStatus::BadField(field, "expected HOST:PORT such as 127.0.0.1:9464 (got \"" + addr + "\")"); };
  size_t colon = addr.rfind(':');
  if (colon == std::string::npos || colon + 1 >= addr.size()) return bad();
  std::string h = addr.substr(0, colon);
  if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  if (h.empty()) return bad();
  std::string p = addr.substr(colon + 1);
  for (char c : p)
    if (c < '0' || c > '9') return bad();
  if (p.size() > 5) return bad();
  int n = std::stoi(p);
  if (n > 65535) return bad();
  *host = h;
  *port = n;
  return ServiceStatus::Ok();
}

HttpEndpoint::HttpEndpoint(JobService* service, HttpLimits limits, StudyService* studies)
    : service_(service), studies_(studies), limits_(limits) {}

HttpEndpoint::~HttpEndpoint() { Stop(); }

ServiceStatus HttpEndpoint::Start(const std::string& addr) {
  std::string host;
  int port = 0;
  ServiceStatus st = ParseHostPort(addr, "http_listen", &host, &port);
  if (!st.ok()) return st;
  http_ = std::make_unique<httplib::Server>();
  httplib::Server& s = *http_;
  s.set_read_timeout(limits_.read_timeout_s, 0);
  s.set_write_timeout(10, 0);
  s.set_payload_max_length(64 * 1024);
  // slow clients: enough workers, one request per connection (the guard's deadline covers it whole)
  const int workers = std::max(1, limits_.workers);
  s.new_task_queue = [workers] { return new httplib::ThreadPool(static_cast<size_t>(workers)); };
  s.set_keep_alive_max_count(1);
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response&) {
    if (guard_) guard_->Served(req.remote_addr, req.remote_port);
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // httplib's default adds SO_REUSEPORT, which lets a second listener share the port; keep SO_REUSEADDR
  // only (a restart can bind again at once)
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });

  auto authed = [this](const httplib::Request& req, httplib::Response& res, User* user) {
    return Authenticated(*service_, req, res, user);
  };

  s.Get("/healthz", [](const httplib::Request&, httplib::Response& res) { res.set_content("ok\n", "text/plain"); });

  s.Get("/api/v1/jobs", [this, authed](const httplib::Request& req, httplib::Response& res) {
    User user;
    if (!authed(req, res, &user)) return;
    ListArgs args;
    ServiceStatus st;
    if (req.has_param("state")) {
      std::string states = req.get_param_value("state");
      std::stringstream ss(states);
      std::string one;
      while (std::getline(ss, one, ',')) {
        JobState js;
        if (!ParseJobState(one, &js)) {
          Reply(res, ServiceStatus::BadField("state", "one of QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED (got \"" + one + "\")"), {});
          return;
        }
        args.states.push_back(js);
      }
    }
    args.owner = req.get_param_value("owner");
    std::string all = Lower(req.get_param_value("all"));
    args.all_users = all == "1" || all == "true" || all == "yes";
    if (req.has_param("page_size")) {
      std::string v = req.get_param_value("page_size");
      char* end = nullptr;
      long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 0 || n > 500) {
        Reply(res, ServiceStatus::BadField("page_size", "an integer in 0 … 500 (got \"" + v + "\")"), {});
        return;
      }
      args.page_size = static_cast<int>(n);
    }
    args.page_token = req.get_param_value("page_token");
    ListResult result;
    st = service_->List(user, args, &result);
    json body = {{"jobs", json::array()}, {"next_page_token", result.next_page_token}, {"total_size", result.total}};
    for (const JobRecord& j : result.jobs) body["jobs"].push_back(JobJson(j));
    Reply(res, st, body);
  });

  s.Get(R"(/api/v1/jobs/([^/]+))", [this, authed](const httplib::Request& req, httplib::Response& res) {
    User user;
    if (!authed(req, res, &user)) return;
    int64_t id = 0;
    ServiceStatus st = JobService::ParseJobId(req.matches[1], "id", &id);
    // ?max_points=N thins the series (1: the latest row only, for a poller that reads /series)
    int max_points = 0;
    if (st.ok() && req.has_param("max_points")) {
      std::string v = req.get_param_value("max_points");
      char* end = nullptr;
      long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 0 || n > 1000000)
        st = ServiceStatus::BadField("max_points", "an integer in 0 … 1000000 (got \"" + v.substr(0, 40) + "\")");
      else
        max_points = static_cast<int>(n);
    }
    JobResults r;
    if (st.ok()) st = service_->Results(user, id, ResultsArgs{max_points, 1}, &r);
    json body;
    if (st.ok()) {
      body["job"] = JobJson(r.job);
      body["series"] = json::array();
      for (const Sample& x : r.series) body["series"].push_back(SampleJson(x));
      const CrackStats& c = r.cracks;
      body["cracks"] = {{"soil_soil", c.soil_soil},
                        {"soil_boundary", c.soil_boundary},
                        {"tensile", c.tensile},
                        {"shear", c.shear},
                        {"mixed", c.mixed},
                        {"first_crack_time_h", NoneOr(c.first_crack_time, 1.0 / kHour)},
                        {"first_crack_w_pct", NoneOr(c.first_crack_w, 100.0)},
                        {"first_detach_time_h", NoneOr(c.first_detach_time, 1.0 / kHour)},
                        {"first_detach_w_pct", NoneOr(c.first_detach_w, 100.0)}};
      body["crack_history"] = CrackHistoryJson(r.crack_history);
      if (r.has_summary) {
        const RunSummary& m = r.summary;
        body["summary"] = {{"time_h", m.time / kHour},
                           {"w_mean_pct", m.w_mean * 100.0},
                           {"microcracks_soil_soil", m.microcracks_soil_soil},
                           {"microcracks_soil_boundary", m.microcracks_soil_boundary},
                           {"blocks", m.blocks},
                           {"crack_intensity", m.crack_intensity},
                           {"wall_s", m.wall_seconds},
                           {"particles", m.particles},
                           {"bonds", m.bonds},
                           {"status", m.status}};
      } else {
        body["summary"] = nullptr;
      }
    }
    Reply(res, st, body);
  });

  s.Get("/metrics", [this, authed](const httplib::Request& req, httplib::Response& res) {
    User user;
    if (!authed(req, res, &user)) return;
    res.set_content(MetricsText(), "text/plain; version=0.0.4; charset=utf-8");
  });

  AddJobRoutes(s, service_);
  if (studies_ != nullptr) AddStudyRoutes(s, service_, studies_);
  AddDashboardRoutes(s);

  if (port == 0) {
    port_ = s.bind_to_any_port(host);
    if (port_ < 0) port_ = 0;
  } else {
    port_ = s.bind_to_port(host, port) ? port : 0;
  }
  if (port_ == 0) {
    http_.reset();
    return ServiceStatus::Error(ErrorCode::kUnavailable, "cannot listen for HTTP on " + addr);
  }
  guard_ = std::make_unique<HttpConnectionGuard>(port_, limits_);
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  return ServiceStatus::Ok();
}

void HttpEndpoint::Stop() {
  if (http_) http_->stop();
  if (thread_.joinable()) thread_.join();
  guard_.reset();
  http_.reset();
}

std::string HttpEndpoint::MetricsText() {
  ServerCounts c;
  ServiceStatus st = service_->Counts(&c);
  int64_t steps = 0;
  double simulated = 0, wall = 0;
  if (st.ok()) st = service_->EngineTotals(&steps, &simulated, &wall);
  std::string out;
  auto metric = [&out](const char* name, const char* type, const char* help) {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
  };
  auto value = [&out](const std::string& series, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %.17g\n", v);
    out += series + buf;
  };
  metric("mudcrack_up", "gauge", "1 when the store answered for this scrape.");
  value("mudcrack_up", st.ok() ? 1 : 0);
  metric("mudcrack_build_info", "gauge", "The daemon's version.");
  value(std::string("mudcrack_build_info{version=\"") + MUDCRACK_VERSION + "\"}", 1);
  metric("mudcrack_jobs", "gauge", "Jobs in the store by state.");
  for (JobState s : {JobState::kQueued, JobState::kRunning, JobState::kSucceeded, JobState::kFailed, JobState::kCancelled}) {
    auto it = c.jobs_by_state.find(s);
    value(std::string("mudcrack_jobs{state=\"") + Lower(JobStateName(s)) + "\"}",
          it == c.jobs_by_state.end() ? 0.0 : static_cast<double>(it->second));
  }
  metric("mudcrack_queue_length", "gauge", "Jobs waiting for a worker.");
  value("mudcrack_queue_length", c.scheduler.queued);
  metric("mudcrack_running_jobs", "gauge", "Jobs running now.");
  value("mudcrack_running_jobs", c.scheduler.running);
  metric("mudcrack_workers", "gauge", "Worker threads.");
  value("mudcrack_workers", c.scheduler.workers);
  metric("mudcrack_engine_cores", "gauge", "Engine-thread budget shared by running jobs.");
  value("mudcrack_engine_cores", c.scheduler.cores);
  metric("mudcrack_engine_cores_busy", "gauge", "Engine threads of the running jobs.");
  value("mudcrack_engine_cores_busy", c.scheduler.cores_busy);
  metric("mudcrack_jobs_started_total", "counter", "Job starts since the daemon started.");
  value("mudcrack_jobs_started_total", static_cast<double>(c.scheduler.started));
  metric("mudcrack_jobs_finished_total", "counter", "Job outcomes since the daemon started.");
  value("mudcrack_jobs_finished_total{outcome=\"succeeded\"}", static_cast<double>(c.scheduler.succeeded));
  value("mudcrack_jobs_finished_total{outcome=\"failed\"}", static_cast<double>(c.scheduler.failed));
  value("mudcrack_jobs_finished_total{outcome=\"cancelled\"}", static_cast<double>(c.scheduler.cancelled));
  value("mudcrack_jobs_finished_total{outcome=\"interrupted\"}", static_cast<double>(c.scheduler.interrupted));
  metric("mudcrack_engine_steps_total", "counter", "Mechanical plus hydraulic steps of all jobs (throughput: rate of this).");
  value("mudcrack_engine_steps_total", static_cast<double>(steps));
  metric("mudcrack_engine_simulated_seconds_total", "counter", "Physical time simulated by all jobs [s].");
  value("mudcrack_engine_simulated_seconds_total", simulated);
  metric("mudcrack_engine_wall_seconds_total", "counter", "Engine wall time of all jobs [s].");
  value("mudcrack_engine_wall_seconds_total", wall);
  metric("mudcrack_watchers", "gauge", "Open progress watches.");
  value("mudcrack_watchers", static_cast<double>(c.watchers));
  metric("mudcrack_watch_merged_events_total", "counter", "Progress events merged because a watcher was behind.");
  value("mudcrack_watch_merged_events_total", static_cast<double>(c.merged_progress));
  metric("mudcrack_users", "gauge", "Registered users.");
  value("mudcrack_users", static_cast<double>(c.users));
  return out;
}

}  // namespace mudcrack::server
