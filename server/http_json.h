// The HTTP endpoint's shared pieces (defined in http_endpoint.cpp): the JSON forms of jobs, samples and
// crack histories in the lab's units (as the mudcrack.v1 messages), the error reply that maps a
// ServiceStatus to an HTTP status with the gRPC code's name, and the bearer-token check every route but
// /healthz and the dashboard's static files makes.
#ifndef MUDCRACK_SERVER_HTTP_JSON_H_
#define MUDCRACK_SERVER_HTTP_JSON_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "job_service.h"
#include "job_types.h"
#include "service_status.h"

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace mudcrack::server {

// Unix ms as ISO-8601 UTC with milliseconds ("" for ≤ 0).
std::string Iso(int64_t ms);
nlohmann::json RiseJson(const BlockRise& r);
nlohmann::json JobJson(const JobRecord& j);
nlohmann::json CrackHistoryJson(const CrackHistory& h);
nlohmann::json SampleJson(const Sample& s);
// null for a negative value (unknown), v·scale otherwise.
nlohmann::json NoneOr(double v, double scale);
int HttpCode(ErrorCode c);
// `body` with 200, or {"error": {"code", "message", "field_violations"}} with the status's HTTP code.
void Reply(httplib::Response& res, const ServiceStatus& st, const nlohmann::json& body);
// Authenticates the request's Authorization header; on failure replies 401 and returns false.
bool Authenticated(JobService& service, const httplib::Request& req, httplib::Response& res, User* user);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_HTTP_JSON_H_
