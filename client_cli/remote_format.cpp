// How the remote commands show jobs: protobuf JSON for scripts, state names, durations and ages, the
// one-line job summary, and the exit code of a final state (declarations in remote_parts.h).
#include "display_text.h"
#include "remote_parts.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace mudcrack::cli {

std::string ToJson(const google::protobuf::Message& m) {
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  std::string out;
  if (!google::protobuf::util::MessageToJsonString(m, &out, o).ok()) return "{}";
  return out;
}

const char* StateName(v1::JobState s) {
  switch (s) {
    case v1::JOB_STATE_QUEUED: return "QUEUED";
    case v1::JOB_STATE_RUNNING: return "RUNNING";
    case v1::JOB_STATE_SUCCEEDED: return "SUCCEEDED";
    case v1::JOB_STATE_FAILED: return "FAILED";
    case v1::JOB_STATE_CANCELLED: return "CANCELLED";
    default: return "UNKNOWN";
  }
}

std::string StateText(const v1::Job& j) {
  std::string s = StateName(j.state());
  if (j.state() == v1::JOB_STATE_SUCCEEDED && j.stopped_by() == "max_wall_s") s += " (cut by the wall-time limit)";
  return s;
}

bool IsFinal(v1::JobState s) {
  return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED || s == v1::JOB_STATE_CANCELLED;
}

bool ParseState(const std::string& name, v1::JobState* out) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::toupper(c); });
  if (n == "QUEUED" || n == "PENDING") *out = v1::JOB_STATE_QUEUED;
  else if (n == "RUNNING") *out = v1::JOB_STATE_RUNNING;
  else if (n == "SUCCEEDED" || n == "COMPLETED") *out = v1::JOB_STATE_SUCCEEDED;
  else if (n == "FAILED") *out = v1::JOB_STATE_FAILED;
  else if (n == "CANCELLED" || n == "CANCELED") *out = v1::JOB_STATE_CANCELLED;
  else return false;
  return true;
}

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string Duration(double s) {
  if (!(s >= 0) || !std::isfinite(s)) return "--";
  char buf[32];
  long t = std::lround(s);
  if (t < 60) std::snprintf(buf, sizeof buf, "%lds", t);
  else if (t < 3600) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else if (t < 86400) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else std::snprintf(buf, sizeof buf, "%ldd%02ldh", t / 86400, (t % 86400) / 3600);
  return buf;
}

std::string Age(int64_t ms) {
  if (ms <= 0) return "-";
  double s = static_cast<double>(NowMs() - ms) / 1000.0;
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%ds", static_cast<int>(std::max(0.0, s)));
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm", static_cast<int>(s / 60));
  else if (s < 86400) std::snprintf(buf, sizeof buf, "%dh", static_cast<int>(s / 3600));
  else std::snprintf(buf, sizeof buf, "%dd", static_cast<int>(s / 86400));
  return buf;
}

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string JobLine(const v1::Job& j) {
  const v1::Progress& p = j.progress();
  std::string s = "job " + j.id() + " " + StateText(j);
  if (j.state() == v1::JOB_STATE_QUEUED && j.queue_position() > 0) s += " (position " + std::to_string(j.queue_position()) + ")";
  if (j.has_progress()) {
    s += Fmt("  %5.1f%%", 100.0 * p.fraction()) + Fmt("  t %.3g h", p.time_h()) + Fmt("  w %.1f%%", p.w_mean_pct());
    s += "  cracks " + std::to_string(p.microcracks_soil_soil()) + "+" + std::to_string(p.microcracks_soil_boundary());
    s += "  blocks " + std::to_string(p.blocks());
    if (j.state() == v1::JOB_STATE_RUNNING) s += "  ETA " + Duration(p.eta_s());
  }
  if (j.has_error() && !j.error().message().empty()) s += ": " + DisplayText(j.error().message(), 2000);
  return s;
}

std::string Time(int64_t ms) {
  if (ms <= 0) return "-";
  std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return std::string(buf) + " (" + Age(ms) + " ago)";
}

int ExitForState(v1::JobState s) {
  if (s == v1::JOB_STATE_SUCCEEDED) return kRemoteOk;
  if (s == v1::JOB_STATE_CANCELLED) return kRemoteJobCancelled;
  return kRemoteJobFailed;
}

void PrintFinal(const v1::Job& j) {
  const v1::Progress& p = j.progress();
  std::string line = "job " + j.id() + " " + StateText(j);
  if (j.has_progress())
    line += " after " + Duration(p.wall_s()) + Fmt(": t %.4g h", p.time_h()) + Fmt(", w %.2f%%", p.w_mean_pct()) + ", " +
            std::to_string(p.microcracks_soil_soil()) + " soil–soil and " + std::to_string(p.microcracks_soil_boundary()) +
            " soil–mould micro-cracks, " + std::to_string(p.blocks()) + " blocks";
  if (j.has_error() && !j.error().message().empty()) line += " (" + DisplayText(j.error().message(), 2000) + ")";
  std::printf("%s\n", line.c_str());
}

}  // namespace mudcrack::cli
