// Status: the result of an engine operation that can fail (bad case, unstable run, cancelled, I/O).
// Like leveldb::Status: cheap when OK, carries a code and a readable message otherwise.
#ifndef MUDCRACK_STATUS_H_
#define MUDCRACK_STATUS_H_

#include <string>
#include <utility>

namespace mudcrack {

class Status {
 public:
  enum class Code { kOk, kInvalidArgument, kNotFound, kUnstable, kCancelled, kIoError, kUnimplemented, kInternal };

  Status() = default;
  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string msg) { return Status(Code::kInvalidArgument, std::move(msg)); }
  static Status NotFound(std::string msg) { return Status(Code::kNotFound, std::move(msg)); }
  // The integration blew up: the message names the step, the particle and the quantity.
  static Status Unstable(std::string msg) { return Status(Code::kUnstable, std::move(msg)); }
  static Status Cancelled(std::string msg) { return Status(Code::kCancelled, std::move(msg)); }
  static Status IoError(std::string msg) { return Status(Code::kIoError, std::move(msg)); }
  static Status Unimplemented(std::string msg) { return Status(Code::kUnimplemented, std::move(msg)); }
  static Status Internal(std::string msg) { return Status(Code::kInternal, std::move(msg)); }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  std::string ToString() const;

 private:
  Status(Code code, std::string msg) : code_(code), message_(std::move(msg)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

}  // namespace mudcrack

#endif  // MUDCRACK_STATUS_H_
