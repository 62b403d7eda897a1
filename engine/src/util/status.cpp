// Status::ToString: "<code>: <message>" for logs and error lines.
#include "mudcrack/status.h"

namespace mudcrack {

std::string Status::ToString() const {
  const char* name = "OK";
  switch (code_) {
    case Code::kOk: return "OK";
    case Code::kInvalidArgument: name = "invalid argument"; break;
    case Code::kNotFound: name = "not found"; break;
    case Code::kUnstable: name = "unstable"; break;
    case Code::kCancelled: name = "cancelled"; break;
    case Code::kIoError: name = "I/O error"; break;
    case Code::kUnimplemented: name = "not implemented"; break;
    case Code::kInternal: name = "internal error"; break;
  }
  return std::string(name) + ": " + message_;
}

}  // namespace mudcrack
