// Names of job states and error codes, crack-statistics accumulation, the clock.
#include "job_types.h"

#include <algorithm>
#include <cctype>
#include <chrono>

namespace mudcrack::server {

const char* ErrorCodeName(ErrorCode c) {
  switch (c) {
    case ErrorCode::kOk: return "OK";
    case ErrorCode::kInvalidArgument: return "INVALID_ARGUMENT";
    case ErrorCode::kNotFound: return "NOT_FOUND";
    case ErrorCode::kPermissionDenied: return "PERMISSION_DENIED";
    case ErrorCode::kUnauthenticated: return "UNAUTHENTICATED";
    case ErrorCode::kResourceExhausted: return "RESOURCE_EXHAUSTED";
    case ErrorCode::kFailedPrecondition: return "FAILED_PRECONDITION";
    case ErrorCode::kAlreadyExists: return "ALREADY_EXISTS";
    case ErrorCode::kUnavailable: return "UNAVAILABLE";
    case ErrorCode::kCancelled: return "CANCELLED";
    case ErrorCode::kInternal: return "INTERNAL";
    case ErrorCode::kUnimplemented: return "UNIMPLEMENTED";
  }
  return "UNKNOWN";
}

const char* JobStateName(JobState s) {
  switch (s) {
    case JobState::kQueued: return "QUEUED";
    case JobState::kRunning: return "RUNNING";
    case JobState::kSucceeded: return "SUCCEEDED";
    case JobState::kFailed: return "FAILED";
    case JobState::kCancelled: return "CANCELLED";
  }
  return "UNKNOWN";
}

bool ParseJobState(const std::string& name, JobState* out) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char ch) { return std::toupper(ch); });
  if (n.rfind("JOB_STATE_", 0) == 0) n = n.substr(10);
  if (n == "QUEUED" || n == "PENDING") *out = JobState::kQueued;
  else if (n == "RUNNING") *out = JobState::kRunning;
  else if (n == "SUCCEEDED" || n == "COMPLETED") *out = JobState::kSucceeded;
  else if (n == "FAILED") *out = JobState::kFailed;
  else if (n == "CANCELLED" || n == "CANCELED") *out = JobState::kCancelled;
  else return false;
  return true;
}

void CrackStats::Add(const BreakEvent& e) {
  if (e.type == BondType::kSoilSoil) {
    if (soil_soil == 0) {
      first_crack_time = e.time;
      first_crack_w = e.w_mean;
    }
    ++soil_soil;
  } else {
    if (soil_boundary == 0) {
      first_detach_time = e.time;
      first_detach_w = e.w_mean;
    }
    ++soil_boundary;
  }
  switch (e.mode) {
    case BreakMode::kTensile: ++tensile; break;
    case BreakMode::kShear: ++shear; break;
    case BreakMode::kMixed: ++mixed; break;
    case BreakMode::kNone: break;
  }
}

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace mudcrack::server
