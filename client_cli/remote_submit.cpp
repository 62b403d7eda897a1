// mudcrack submit: a case file or preset sent to mudcrackd with an idempotency key (retried while the
// daemon is unreachable), optionally watched to its end (declarations in remote_parts.h).
#include "remote_parts.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <CLI/CLI.hpp>

namespace mudcrack::cli {

namespace fs = std::filesystem;

std::string RandomRequestId() {
  std::random_device rd;
  std::mt19937_64 g((static_cast<uint64_t>(rd()) << 32) ^ rd() ^ static_cast<uint64_t>(NowMs()));
  char buf[40];
  std::snprintf(buf, sizeof buf, "cli-%016llx", static_cast<unsigned long long>(g()));
  return buf;
}

namespace {

bool ReadWholeFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return true;
}

}  // namespace

bool ReadCaseSource(const std::string& source, std::string* case_json) {
  std::error_code ec;
  bool looks_like_file = source.find('/') != std::string::npos ||
                         (source.size() > 5 && source.substr(source.size() - 5) == ".json");
  if (fs::is_regular_file(source, ec)) {
    if (!ReadWholeFile(source, case_json)) Fail(kRemoteInvalid, "cannot read " + source);
    return true;
  }
  if (looks_like_file)
    Fail(kRemoteInvalid, "no case file " + source + " (give a case file or a preset name; `mudcrack presets` lists them)");
  return false;
}

void RunSubmit(const SubmitFlags& f) {
  v1::SubmitJobRequest req;
  if (std::string text; ReadCaseSource(f.source, &text)) req.set_case_json(std::move(text));
  else req.set_preset(f.source);
  for (const std::string& s : f.sets) req.add_overrides(s);
  req.set_name(f.name.empty() ? fs::path(f.source).stem().string() : f.name);
  req.set_priority(f.priority);
  req.set_request_id(f.request_id.empty() ? RandomRequestId() : f.request_id);

  RemoteClient client = Connect(f.conn);
  v1::Job job;
  // the request id makes a retry after a lost reply return the same job, never a second one
  client.Call(&RemoteClient::Stub::SubmitJob, req, &job, "submit " + f.source, {.retry_unavailable = true});
  if (f.json) std::printf("%s\n", ToJson(job).c_str());
  else if (f.quiet) std::printf("%s\n", job.id().c_str());
  else
    std::printf("submitted job %s (scene %s%s, %d thread%s%s)\n", job.id().c_str(), job.scene().c_str(),
                job.preset().empty() ? "" : (", preset " + job.preset()).c_str(), job.threads(),
                job.threads() == 1 ? "" : "s",
                job.queue_position() > 0 ? (", queue position " + std::to_string(job.queue_position())).c_str() : "");
  std::fflush(stdout);
  if (!f.watch) return;
  v1::Job final = Watch(client, job.id(), f.json);
  if (!f.json) PrintFinal(final);
  if (int code = ExitForState(final.state()); code != kRemoteOk) throw CLI::RuntimeError(code);
}

}  // namespace mudcrack::cli
