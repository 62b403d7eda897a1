// The study routes (http_study_routes.h): id and parameter checks, the study messages as JSON, the CSV.
#include "http_study_routes.h"

#include <google/protobuf/util/json_util.h>
#include <httplib.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "http_json.h"
#include "proto_convert.h"

namespace mudcrack::server {
namespace {

using nlohmann::json;

json MessageJson(const google::protobuf::Message& m) {
  std::string text;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  if (!google::protobuf::util::MessageToJsonString(m, &text, o).ok()) return json::object();
  return json::parse(text, nullptr, false);
}

// Authenticates and parses the study id of matches[1]; false after replying.
bool StudyRequest(JobService& service, const httplib::Request& req, httplib::Response& res, User* user, int64_t* id) {
  if (!Authenticated(service, req, res, user)) return false;
  ServiceStatus st = JobService::ParseJobId(req.matches[1], "id", id);
  if (!st.ok()) Reply(res, st, {});
  return st.ok();
}

}  // namespace

void AddStudyRoutes(httplib::Server& s, JobService* service, StudyService* studies) {
  s.Get("/api/v1/studies", [service, studies](const httplib::Request& req, httplib::Response& res) {
    User user;
    if (!Authenticated(*service, req, res, &user)) return;
    int limit = 0;
    if (req.has_param("page_size")) {
      const std::string v = req.get_param_value("page_size");
      if (v.empty() || v.size() > 4 || v.find_first_not_of("0123456789") != std::string::npos) {
        Reply(res, ServiceStatus::BadField("page_size", "an integer in 0 … 500 (got \"" + v.substr(0, 40) + "\")"), {});
        return;
      }
      limit = std::stoi(v);
    }
    std::vector<StudyView> views;
    ServiceStatus st = studies->List(user, req.get_param_value("all") == "1", limit, &views);
    json body = {{"studies", json::array()}};
    for (const StudyView& v : views) {
      v1::Study m;
      StudyToProto(v, false, &m);
      body["studies"].push_back(MessageJson(m));
    }
    Reply(res, st, body);
  });

  // the study with its children, after a cancel when `cancel`
  auto study = [service, studies](bool cancel) {
    return [service, studies, cancel](const httplib::Request& req, httplib::Response& res) {
      User user;
      int64_t id = 0;
      if (!StudyRequest(*service, req, res, &user, &id)) return;
      StudyView v;
      ServiceStatus st = cancel ? studies->Cancel(user, id, &v) : studies->Get(user, id, &v);
      v1::Study m;
      if (st.ok()) StudyToProto(v, true, &m);
      Reply(res, st, st.ok() ? json{{"study", MessageJson(m)}} : json{});
    };
  };
  s.Get(R"(/api/v1/studies/([^/]+))", study(false));
  s.Post(R"(/api/v1/studies/([^/]+)/cancel)", study(true));

  auto results = [service, studies](bool csv) {
    return [service, studies, csv](const httplib::Request& req, httplib::Response& res) {
      User user;
      int64_t id = 0;
      if (!StudyRequest(*service, req, res, &user, &id)) return;
      StudyView v;
      StudyTable t;
      ServiceStatus st = studies->Results(user, id, &v, &t);
      if (!st.ok()) {
        Reply(res, st, {});
        return;
      }
      if (csv) {
        res.set_header("Content-Disposition", "attachment; filename=\"study-" + std::to_string(id) + ".csv\"");
        res.set_header("X-Content-Type-Options", "nosniff");
        res.set_content(StudyCsv(t), "text/csv; charset=utf-8");
        return;
      }
      v1::GetStudyResultsResponse m;
      StudyResultsToProto(v, t, &m);
      Reply(res, st, MessageJson(m));
    };
  };
  s.Get(R"(/api/v1/studies/([^/]+)/files/([^/]+))", [service, studies](const httplib::Request& req, httplib::Response& res) {
    User user;
    int64_t id = 0;
    if (!StudyRequest(*service, req, res, &user, &id)) return;
    std::string path;
    const std::string name = req.matches[2];
    ServiceStatus st = studies->CalibrationFile(user, id, name, &path);
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!st.ok() || !in) {
      Reply(res, st.ok() ? ServiceStatus::Error(ErrorCode::kInternal, "cannot read " + name) : st, {});
      return;
    }
    const bool svg = name.size() > 4 && name.substr(name.size() - 4) == ".svg";
    const bool csv = name.size() > 4 && name.substr(name.size() - 4) == ".csv";
    res.set_header("X-Content-Type-Options", "nosniff");
    if (csv) res.set_header("Content-Disposition", "attachment; filename=\"study-" + std::to_string(id) + "-" + name + "\"");
    res.set_content(text.str(), svg ? "image/svg+xml" : csv ? "text/csv; charset=utf-8" : "application/json");
  });
  s.Get(R"(/api/v1/studies/([^/]+)/results)", results(false));
  s.Get(R"(/api/v1/studies/([^/]+)/results\.csv)", results(true));
}

}  // namespace mudcrack::server
