// ToGrpcStatus: code mapping and BadRequest details.
#include "status_util.h"

#include <grpcpp/support/error_details.h>

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "proto_convert.h"

namespace mudcrack::server {

grpc::Status ToGrpcStatus(const ServiceStatus& s) {
  if (s.ok()) return grpc::Status::OK;
  auto code = static_cast<grpc::StatusCode>(RpcCode(s.code));
  if (s.violations.empty()) return grpc::Status(code, s.message);
  google::rpc::BadRequest bad;
  for (const FieldViolation& v : s.violations) {
    google::rpc::BadRequest::FieldViolation* f = bad.add_field_violations();
    f->set_field(v.field);
    f->set_description(v.description);
  }
  google::rpc::Status rpc;
  rpc.set_code(static_cast<int>(code));
  rpc.set_message(s.message);
  rpc.add_details()->PackFrom(bad);
  grpc::Status out;
  if (!grpc::SetErrorDetails(rpc, &out).ok()) return grpc::Status(code, s.message);
  return out;
}

}  // namespace mudcrack::server
