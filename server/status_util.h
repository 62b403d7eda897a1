// ToGrpcStatus: a domain ServiceStatus as a grpc::Status, with its field violations attached as
// google.rpc.BadRequest details (a serialized google.rpc.Status in the status' binary details).
#ifndef MUDCRACK_SERVER_STATUS_UTIL_H_
#define MUDCRACK_SERVER_STATUS_UTIL_H_

#include <grpcpp/support/status.h>

#include "service_status.h"

namespace mudcrack::server {

grpc::Status ToGrpcStatus(const ServiceStatus& s);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_STATUS_UTIL_H_
