// ServiceStatus: the outcome of a daemon operation in domain code (store, queue, runner, service),
// with a gRPC-independent code set that status_util.h maps one to one onto grpc::StatusCode, and the
// per-field violations that become google.rpc.BadRequest details.
#ifndef MUDCRACK_SERVER_SERVICE_STATUS_H_
#define MUDCRACK_SERVER_SERVICE_STATUS_H_

#include <string>
#include <utility>
#include <vector>

#include "mudcrack/case.h"

namespace mudcrack::server {

enum class ErrorCode {
  kOk = 0,
  kInvalidArgument,     // bad input: names the field and what is allowed
  kNotFound,            // unknown job, user, artefact (or another user's job)
  kPermissionDenied,    // authenticated, but not allowed
  kUnauthenticated,     // no or bad token
  kResourceExhausted,   // quota or limit
  kFailedPrecondition,  // the operation does not fit the job's state
  kAlreadyExists,       // e.g. a user name taken
  kUnavailable,         // shutting down
  kCancelled,           // a job's run was cancelled
  kInternal,            // a bug, an engine failure or an I/O error
  kUnimplemented,       // a kind of request this daemon does not build yet
};

// "INVALID_ARGUMENT", … (the gRPC spelling).
const char* ErrorCodeName(ErrorCode c);

struct ServiceStatus {
  ErrorCode code = ErrorCode::kOk;
  std::string message;
  std::vector<FieldViolation> violations;  // for kInvalidArgument: one per bad field

  static ServiceStatus Ok() { return {}; }
  static ServiceStatus Error(ErrorCode c, std::string msg) { return {c, std::move(msg), {}}; }
  // One bad field: the message is "field: description".
  static ServiceStatus BadField(const std::string& field, const std::string& description) {
    return {ErrorCode::kInvalidArgument, field + ": " + description, {{field, description}}};
  }
  bool ok() const { return code == ErrorCode::kOk; }
  // "CODE: message".
  std::string ToString() const { return ok() ? "OK" : std::string(ErrorCodeName(code)) + ": " + message; }
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_SERVICE_STATUS_H_
