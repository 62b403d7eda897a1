// ToGrpcStatus: code mapping and BadRequest details.
#include "status_util.h"

#include <grpcpp/support/error_details.h>

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "display_text.h"
#include "proto_convert.h"

namespace mudcrack::server {

// Every text that leaves the daemon in a status is escaped and bounded (display_text.h): a hostile value
// echoed in a message can neither exceed the client's metadata limit nor carry control characters.
grpc::Status ToGrpcStatus(const ServiceStatus& s) {
  if (s.ok()) return grpc::Status::OK;
  auto code = static_cast<grpc::StatusCode>(RpcCode(s.code));
  const std::string message = DisplayText(s.message, 2000);
  if (s.violations.empty()) return grpc::Status(code, message);
  google::rpc::BadRequest bad;
  for (const FieldViolation& v : s.violations) {
    if (bad.field_violations_size() == 20) break;  // the message lists them all (bounded)
    google::rpc::BadRequest::FieldViolation* f = bad.add_field_violations();
    f->set_field(DisplayText(v.field, 200));
    f->set_description(DisplayText(v.description, 600));
  }
  google::rpc::Status rpc;
  rpc.set_code(static_cast<int>(code));
  rpc.set_message(message);
  rpc.add_details()->PackFrom(bad);
  grpc::Status out;
  if (!grpc::SetErrorDetails(rpc, &out).ok()) return grpc::Status(code, message);
  return out;
}

}  // namespace mudcrack::server
