// The dashboard's job routes (http_job_routes.h): parameter checks, JSON of breaks, log and artefacts,
// and artefact downloads streamed in chunks from the file JobService opened.
#include "http_job_routes.h"

#include <httplib.h>

#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "http_json.h"

namespace mudcrack::server {
namespace {

using nlohmann::json;

constexpr size_t kChunk = 64 * 1024;

// An optional integer query parameter in lo … hi (`fallback` when absent); false after replying 400.
bool IntParam(const httplib::Request& req, httplib::Response& res, const char* name, int64_t lo, int64_t hi,
              int64_t fallback, int64_t* out) {
  *out = fallback;
  if (!req.has_param(name)) return true;
  std::string v = req.get_param_value(name);
  char* end = nullptr;
  long long n = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || v.size() > 18 || *end != '\0' || n < lo || n > hi) {
    Reply(res, ServiceStatus::BadField(name, "an integer in " + std::to_string(lo) + " … " + std::to_string(hi) +
                                                 " (got \"" + v.substr(0, 40) + "\")"),
          {});
    return false;
  }
  *out = n;
  return true;
}

// Authenticates and parses the id of matches[1]; false after replying.
bool JobRequest(JobService& service, const httplib::Request& req, httplib::Response& res, User* user, int64_t* id) {
  if (!Authenticated(service, req, res, user)) return false;
  ServiceStatus st = JobService::ParseJobId(req.matches[1], "id", id);
  if (!st.ok()) Reply(res, st, {});
  return st.ok();
}

json BreakJson(const BreakEvent& e) {
  return {{"time_h", e.time / 3600.0},
          {"w_pct", e.w * 100.0},
          {"w_mean_pct", e.w_mean * 100.0},
          {"type", e.type == BondType::kSoilSoil ? "soil_soil" : "soil_boundary"},
          {"mode", BreakModeName(e.mode)},
          {"bond", e.bond},
          {"x_mm", e.position.x() * 1e3},
          {"y_mm", e.position.y() * 1e3},
          {"z_mm", e.position.z() * 1e3}};
}

std::string ContentType(const std::string& name) {
  auto ends = [&](const char* ext) {
    std::string e(ext);
    return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".png")) return "image/png";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".json")) return "application/json";
  if (ends(".csv")) return "text/csv; charset=utf-8";
  if (ends(".xmf")) return "application/xml";
  return "application/octet-stream";
}

}  // namespace

void AddJobRoutes(httplib::Server& s, JobService* service) {
  s.Get("/api/v1/whoami", [service](const httplib::Request& req, httplib::Response& res) {
    User user;
    if (!Authenticated(*service, req, res, &user)) return;
    Reply(res, ServiceStatus::Ok(), {{"user", user.name}, {"admin", user.admin}});
  });

  s.Get(R"(/api/v1/jobs/([^/]+)/series)", [service](const httplib::Request& req, httplib::Response& res) {
    User user;
    int64_t id = 0, from = 0, max_points = 0;
    if (!JobRequest(*service, req, res, &user, &id)) return;
    if (!IntParam(req, res, "from", 0, 1'000'000'000, 0, &from)) return;
    if (!IntParam(req, res, "max_points", 0, 1'000'000, 0, &max_points)) return;
    JobResults r;
    ServiceStatus st = service->Results(user, id, ResultsArgs{0, 1}, &r);
    json body;
    if (st.ok()) {
      // rows from `from` on (thinned to max_points when asked); `total` lets a poller see a resumed run
      // that dropped rows past its checkpoint (total < what it holds: fetch again from 0)
      const int64_t total = static_cast<int64_t>(r.series.size());
      body = {{"from", from}, {"total", total}, {"attempts", r.job.attempts}, {"state", JobStateName(r.job.state)},
              {"series", json::array()}};
      const int64_t n = from < total ? total - from : 0;
      const int64_t m = max_points > 0 && max_points < n ? max_points : n;
      for (int64_t k = 0; k < m; ++k) {
        int64_t idx = m == n ? from + k : (m == 1 ? total - 1 : from + k * (n - 1) / (m - 1));
        body["series"].push_back(SampleJson(r.series[static_cast<size_t>(idx)]));
      }
    }
    Reply(res, st, body);
  });

  s.Get(R"(/api/v1/jobs/([^/]+)/events)", [service](const httplib::Request& req, httplib::Response& res) {
    User user;
    int64_t id = 0, max_breaks = 0;
    if (!JobRequest(*service, req, res, &user, &id)) return;
    if (!IntParam(req, res, "max_breaks", 0, 100000, 0, &max_breaks)) return;
    JobResults r;
    ServiceStatus st = service->Results(user, id, ResultsArgs{1, static_cast<int>(max_breaks)}, &r);
    json body;
    if (st.ok()) {
      body = {{"breaks_total", r.breaks_total}, {"breaks", json::array()}, {"log", json::array()}};
      for (const BreakEvent& e : r.breaks) body["breaks"].push_back(BreakJson(e));
      for (const LogEntry& l : r.log)
        body["log"].push_back({{"time_ms", l.time_ms}, {"time", Iso(l.time_ms)}, {"kind", l.kind}, {"message", l.message}});
    }
    Reply(res, st, body);
  });

  s.Get(R"(/api/v1/jobs/([^/]+)/artefacts)", [service](const httplib::Request& req, httplib::Response& res) {
    User user;
    int64_t id = 0;
    if (!JobRequest(*service, req, res, &user, &id)) return;
    std::vector<ArtefactInfo> list;
    ServiceStatus st = service->Artefacts(user, id, &list);
    json body = {{"artefacts", json::array()}};
    for (const ArtefactInfo& a : list)
      body["artefacts"].push_back(
          {{"name", a.name}, {"size_bytes", a.size_bytes}, {"modify_time_ms", a.modify_ms}, {"modify_time", Iso(a.modify_ms)}});
    Reply(res, st, body);
  });

  s.Get(R"(/api/v1/jobs/([^/]+)/artefacts/(.+))", [service](const httplib::Request& req, httplib::Response& res) {
    User user;
    int64_t id = 0;
    if (!JobRequest(*service, req, res, &user, &id)) return;
    const std::string name = req.matches[2];
    auto file = std::make_shared<ArtefactFile>();
    ServiceStatus st = service->OpenArtefact(user, id, name, file.get());
    if (!st.ok()) {
      Reply(res, st, {});
      return;
    }
    std::string base = name.substr(name.rfind('/') == std::string::npos ? 0 : name.rfind('/') + 1);
    std::string safe;
    for (char c : base) safe += (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) ? '_' : c;
    res.set_header("Content-Disposition", "attachment; filename=\"" + safe + "\"");
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_content_provider(static_cast<size_t>(file->size()), ContentType(name),
                             [file](size_t offset, size_t length, httplib::DataSink& sink) {
                               std::string chunk;
                               ServiceStatus rs = file->Read(static_cast<int64_t>(offset), std::min(length, kChunk), &chunk);
                               if (!rs.ok() || chunk.empty()) return false;
                               return sink.write(chunk.data(), chunk.size());
                             });
  });

  auto write_route = [service](ServiceStatus (JobService::*op)(const User&, int64_t, JobRecord*)) {
    return [service, op](const httplib::Request& req, httplib::Response& res) {
      User user;
      int64_t id = 0;
      if (!JobRequest(*service, req, res, &user, &id)) return;
      JobRecord job;
      ServiceStatus st = (service->*op)(user, id, &job);
      Reply(res, st, st.ok() ? json{{"job", JobJson(job)}} : json{});
    };
  };
  s.Post(R"(/api/v1/jobs/([^/]+)/cancel)", write_route(&JobService::Cancel));
  s.Post(R"(/api/v1/jobs/([^/]+)/resubmit)", write_route(&JobService::Resubmit));
}

}  // namespace mudcrack::server
