// The remote commands: submit, watch, jobs, show, cancel, results, download — each a thin CLI11
// subcommand over RemoteClient, printing tables for people and `--json` for scripts. A failure prints
// one line to stderr and throws CLI::RuntimeError with an exit code from remote_client.h.
#include "remote_commands.h"

#include <google/protobuf/util/json_util.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "remote_client.h"

namespace mudcrack::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// --server, --token, --ca-cert on every remote command.
struct ConnectionFlags {
  std::string server;
  std::string token;
  std::string ca_cert;
};

void AddConnectionFlags(CLI::App* cmd, ConnectionFlags* f) {
  cmd->add_option("--server", f->server, "mudcrackd address HOST:PORT (default: MUDCRACK_SERVER, the config, 127.0.0.1:7878)");
  cmd->add_option("--token", f->token, "bearer token (default: MUDCRACK_TOKEN or the config file)");
  cmd->add_option("--ca-cert", f->ca_cert, "PEM CA certificate: connect with TLS (default: MUDCRACK_CA_CERT)");
  cmd->footer(RemoteExitCodesHelp());
}

RemoteClient Connect(const ConnectionFlags& f) { return RemoteClient(ResolveSettings(f.server, f.token, f.ca_cert)); }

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

// "42s", "3m12s", "2h05m", "3d04h"; "--" when unknown.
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

// Short relative age ("5s", "3m", "2h", "4d").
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

// The one-line state of a job: progress figures for a running one, the error for a failed one.
std::string JobLine(const v1::Job& j) {
  const v1::Progress& p = j.progress();
  std::string s = "job " + j.id() + " " + StateName(j.state());
  if (j.state() == v1::JOB_STATE_QUEUED && j.queue_position() > 0) s += " (position " + std::to_string(j.queue_position()) + ")";
  if (j.has_progress()) {
    s += Fmt("  %5.1f%%", 100.0 * p.fraction()) + Fmt("  t %.3g h", p.time_h()) + Fmt("  w %.1f%%", p.w_mean_pct());
    s += "  cracks " + std::to_string(p.microcracks_soil_soil()) + "+" + std::to_string(p.microcracks_soil_boundary());
    s += "  blocks " + std::to_string(p.blocks());
    if (j.state() == v1::JOB_STATE_RUNNING) s += "  ETA " + Duration(p.eta_s());
  }
  if (j.has_error() && !j.error().message().empty()) s += ": " + j.error().message();
  return s;
}

// Columns of the terminal on stderr (100 when unknown); asked at every redraw, so a resize is followed.
size_t TerminalColumns() {
  winsize ws{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 20) return ws.ws_col;
  return 100;
}

// Live view of a watch on stderr: a redrawn bar (cut to the terminal's width) on a terminal, else a
// line per 10 % or state change.
class WatchView {
 public:
  WatchView() : terminal_(isatty(STDERR_FILENO) != 0 && std::getenv("TERM") != nullptr && std::string(std::getenv("TERM")) != "dumb") {}

  void Update(const v1::Job& j) {
    int decile = static_cast<int>(10.0 * j.progress().fraction());
    bool changed = j.state() != state_;
    state_ = j.state();
    if (terminal_) {
      auto now = Clock::now();
      if (!changed && !IsFinal(j.state()) && now - last_draw_ < std::chrono::milliseconds(100)) return;
      last_draw_ = now;
      constexpr int kWidth = 24;
      int filled = std::clamp(static_cast<int>(kWidth * j.progress().fraction()), 0, kWidth);
      std::string line = "[" + std::string(filled, '#') + std::string(kWidth - filled, '-') + "] " + JobLine(j);
      // a line that wrapped would leave its first rows behind at every redraw
      if (size_t columns = TerminalColumns(); line.size() >= columns) {
        size_t cut = columns - 1;
        while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
        line.resize(cut);
      }
      std::fprintf(stderr, "\r\033[K%s", line.c_str());
      drawn_ = true;
      if (IsFinal(j.state())) End();
    } else if (changed || decile != decile_ || IsFinal(j.state())) {
      std::fprintf(stderr, "%s\n", JobLine(j).c_str());
    }
    decile_ = decile;
  }
  void Note(const std::string& text) {
    End();
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  void End() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }

 private:
  bool terminal_;
  bool drawn_ = false;
  int decile_ = -1;
  v1::JobState state_ = v1::JOB_STATE_UNSPECIFIED;
  Clock::time_point last_draw_{};
};

int ExitForState(v1::JobState s) {
  if (s == v1::JOB_STATE_SUCCEEDED) return kRemoteOk;
  if (s == v1::JOB_STATE_CANCELLED) return kRemoteJobCancelled;
  return kRemoteJobFailed;
}

// Streams a job's events until it reaches a final state, reconnecting (with resume_after_seq) for up
// to a minute while the daemon is unreachable. Returns the final job.
v1::Job Watch(RemoteClient& client, const std::string& id, bool json) {
  WatchView view;
  uint64_t seq = 0;
  v1::Job last;
  bool have = false;
  int unavailable = 0;
  for (;;) {
    auto ctx = client.Context(std::chrono::milliseconds(0));
    v1::WatchJobRequest req;
    req.set_job_id(id);
    req.set_resume_after_seq(seq);
    std::unique_ptr<grpc::ClientReader<v1::JobEvent>> reader = client.stub().WatchJob(ctx.get(), req);
    v1::JobEvent ev;
    while (reader->Read(&ev)) {
      unavailable = 0;
      seq = ev.seq();
      last = ev.job();
      have = true;
      if (json) std::printf("%s\n", ToJson(ev).c_str()), std::fflush(stdout);
      else view.Update(last);
      if (IsFinal(last.state())) break;
    }
    if (have && IsFinal(last.state())) {
      ctx->TryCancel();
      reader->Finish();
      view.End();
      return last;
    }
    grpc::Status st = reader->Finish();
    bool retry = st.ok() || st.error_code() == grpc::StatusCode::UNAVAILABLE;
    if (retry && ++unavailable <= 60) {
      if (unavailable == 1 && !json) view.Note("mudcrack: lost mudcrackd (" + (st.ok() ? std::string("stream ended") : st.error_message()) + "); reconnecting…");
      std::this_thread::sleep_for(std::chrono::seconds(1));
      continue;
    }
    view.End();
    FailCall("watch " + id, st, client.settings());
  }
}

std::string RandomRequestId() {
  std::random_device rd;
  std::mt19937_64 g((static_cast<uint64_t>(rd()) << 32) ^ rd() ^ static_cast<uint64_t>(NowMs()));
  char buf[40];
  std::snprintf(buf, sizeof buf, "cli-%016llx", static_cast<unsigned long long>(g()));
  return buf;
}

bool ReadWholeFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return true;
}

void PrintFinal(const v1::Job& j) {
  const v1::Progress& p = j.progress();
  std::string line = "job " + j.id() + " " + StateName(j.state());
  if (j.has_progress())
    line += " after " + Duration(p.wall_s()) + Fmt(": t %.4g h", p.time_h()) + Fmt(", w %.2f%%", p.w_mean_pct()) + ", " +
            std::to_string(p.microcracks_soil_soil()) + " soil–soil and " + std::to_string(p.microcracks_soil_boundary()) +
            " soil–mould micro-cracks, " + std::to_string(p.blocks()) + " blocks";
  if (j.has_error() && !j.error().message().empty()) line += " (" + j.error().message() + ")";
  std::printf("%s\n", line.c_str());
}

// ---- submit

struct SubmitFlags {
  ConnectionFlags conn;
  std::string source;
  std::vector<std::string> sets;
  std::string name;
  int priority = 0;
  std::string request_id;
  bool watch = false;
  bool json = false;
  bool quiet = false;
};

void RunSubmit(const SubmitFlags& f) {
  v1::SubmitJobRequest req;
  std::error_code ec;
  bool looks_like_file = f.source.find('/') != std::string::npos ||
                         (f.source.size() > 5 && f.source.substr(f.source.size() - 5) == ".json");
  if (fs::is_regular_file(f.source, ec)) {
    if (!ReadWholeFile(f.source, req.mutable_case_json())) Fail(kRemoteInvalid, "cannot read " + f.source);
  } else if (looks_like_file) {
    Fail(kRemoteInvalid, "no case file " + f.source + " (give a case file or a preset name; `mudcrack presets` lists them)");
  } else {
    req.set_preset(f.source);
  }
  for (const std::string& s : f.sets) req.add_overrides(s);
  req.set_name(f.name.empty() ? fs::path(f.source).stem().string() : f.name);
  req.set_priority(f.priority);
  req.set_request_id(f.request_id.empty() ? RandomRequestId() : f.request_id);

  RemoteClient client = Connect(f.conn);
  v1::Job job;
  grpc::Status st;
  // the request id makes a retry after a lost reply return the same job, never a second one
  for (int attempt = 0;; ++attempt) {
    auto ctx = client.Context();
    st = client.stub().SubmitJob(ctx.get(), req, &job);
    if (st.ok() || attempt >= 2 ||
        (st.error_code() != grpc::StatusCode::UNAVAILABLE && st.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED))
      break;
    std::this_thread::sleep_for(std::chrono::seconds(1 << attempt));
  }
  if (!st.ok()) FailCall("submit " + f.source, st, client.settings());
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

// ---- watch

void RunWatch(const ConnectionFlags& conn, const std::string& id, bool json) {
  RemoteClient client = Connect(conn);
  v1::Job final = Watch(client, id, json);
  if (!json) PrintFinal(final);
  if (int code = ExitForState(final.state()); code != kRemoteOk) throw CLI::RuntimeError(code);
}

// ---- jobs

struct JobsFlags {
  ConnectionFlags conn;
  std::vector<std::string> states;
  std::string owner;
  bool all = false;
  int limit = 50;
  bool json = false;
};

void RunJobs(const JobsFlags& f) {
  v1::ListJobsRequest req;
  for (const std::string& s : f.states) {
    v1::JobState js;
    if (!ParseState(s, &js)) Fail(kRemoteInvalid, "--state: one of QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED (got " + s + ")");
    req.add_states(js);
  }
  if (f.limit < 1) Fail(kRemoteInvalid, "--limit: must be ≥ 1 (got " + std::to_string(f.limit) + ")");
  req.set_owner(f.owner);
  req.set_all_users(f.all);
  RemoteClient client = Connect(f.conn);
  v1::ListJobsResponse all;
  for (;;) {
    req.set_page_size(std::min(500, f.limit - all.jobs_size()));
    v1::ListJobsResponse page;
    auto ctx = client.Context();
    grpc::Status st = client.stub().ListJobs(ctx.get(), req, &page);
    if (!st.ok()) FailCall("jobs", st, client.settings());
    for (const v1::Job& j : page.jobs()) *all.add_jobs() = j;
    all.set_total_size(page.total_size());
    if (page.next_page_token().empty() || all.jobs_size() >= f.limit) {
      all.set_next_page_token(page.next_page_token());
      break;
    }
    req.set_page_token(page.next_page_token());
  }
  if (f.json) {
    std::printf("%s\n", ToJson(all).c_str());
    return;
  }
  if (all.jobs_size() == 0) {
    std::printf("no jobs\n");
    return;
  }
  size_t wname = 4, wowner = 5;
  for (const v1::Job& j : all.jobs()) {
    wname = std::max(wname, std::min<size_t>(24, j.name().size()));
    wowner = std::max(wowner, j.owner().size());
  }
  std::printf("%6s  %-*s  %-*s  %-9s  %8s  %5s  %9s  %7s  %7s\n", "JOB", static_cast<int>(wname), "NAME",
              static_cast<int>(wowner), "OWNER", "STATE", "PROGRESS", "AGE", "TIME_H", "W_%", "CRACKS");
  for (const v1::Job& j : all.jobs()) {
    const v1::Progress& p = j.progress();
    std::string name = j.name().substr(0, 24);
    bool hp = j.has_progress();
    std::printf("%6s  %-*s  %-*s  %-9s  %7.1f%%  %5s  %9s  %7s  %7s\n", j.id().c_str(), static_cast<int>(wname), name.c_str(),
                static_cast<int>(wowner), j.owner().c_str(), StateName(j.state()), 100.0 * p.fraction(),
                Age(j.submit_time_ms()).c_str(), hp ? Fmt("%.3g", p.time_h()).c_str() : "-",
                hp ? Fmt("%.1f", p.w_mean_pct()).c_str() : "-",
                hp ? std::to_string(p.microcracks_soil_soil() + p.microcracks_soil_boundary()).c_str() : "-");
  }
  if (all.total_size() > all.jobs_size())
    std::printf("(%d of %d jobs; --limit shows more)\n", all.jobs_size(), all.total_size());
}

// ---- show

std::string Time(int64_t ms) {
  if (ms <= 0) return "-";
  std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return std::string(buf) + " (" + Age(ms) + " ago)";
}

void RunShow(const ConnectionFlags& conn, const std::string& id, bool json) {
  RemoteClient client = Connect(conn);
  v1::GetResultsRequest req;
  req.set_job_id(id);
  req.set_max_points(1);
  req.set_max_breaks(1);
  v1::GetResultsResponse r;
  auto ctx = client.Context();
  grpc::Status st = client.stub().GetResults(ctx.get(), req, &r);
  if (!st.ok()) FailCall("show " + id, st, client.settings());
  const v1::Job& j = r.job();
  if (json) {
    std::printf("%s\n", ToJson(j).c_str());
    return;
  }
  const v1::Progress& p = j.progress();
  std::printf("job        %s\n", j.id().c_str());
  std::printf("name       %s\n", j.name().c_str());
  std::printf("owner      %s\n", j.owner().c_str());
  std::printf("state      %s%s\n", StateName(j.state()),
              j.queue_position() > 0 ? (" (queue position " + std::to_string(j.queue_position()) + ")").c_str() : "");
  if (j.has_error()) std::printf("error      %s\n", j.error().message().c_str());
  std::printf("scene      %s%s\n", j.scene().c_str(), j.preset().empty() ? "" : (" (preset " + j.preset() + ")").c_str());
  std::printf("threads    %d\n", j.threads());
  std::printf("particles  %lld\n", static_cast<long long>(j.particles()));
  std::printf("priority   %d\n", j.priority());
  std::printf("attempts   %d\n", j.attempts());
  std::printf("submitted  %s\n", Time(j.submit_time_ms()).c_str());
  std::printf("started    %s\n", Time(j.start_time_ms()).c_str());
  std::printf("ended      %s\n", Time(j.end_time_ms()).c_str());
  if (j.has_progress()) {
    std::printf("progress   %.1f%%  (ETA %s)\n", 100.0 * p.fraction(), Duration(p.eta_s()).c_str());
    std::printf("time       %.4g h\n", p.time_h());
    std::printf("w          %.2f %%\n", p.w_mean_pct());
    std::printf("cracks     %lld soil–soil, %lld soil–mould\n", static_cast<long long>(p.microcracks_soil_soil()),
                static_cast<long long>(p.microcracks_soil_boundary()));
    std::printf("blocks     %lld (at most %lld)\n", static_cast<long long>(p.blocks()), static_cast<long long>(p.max_blocks()));
    if (p.has_first_macro_crack())
      std::printf("macro      first at t %.4g h, w %.2f %%\n", p.first_macro_crack().time_h(), p.first_macro_crack().w_mean_pct());
    std::printf("wall       %s\n", Duration(p.wall_s()).c_str());
  }
  std::printf("artefacts  %d files\n", r.artefacts_size());
  std::printf("log:\n");
  for (const v1::JobLogEntry& e : r.log())
    std::printf("  %s  %-11s %s\n", Time(e.time_ms()).substr(0, 19).c_str(), e.kind().c_str(), e.message().c_str());
}

// ---- cancel

void RunCancel(const ConnectionFlags& conn, const std::string& id) {
  RemoteClient client = Connect(conn);
  v1::CancelJobRequest req;
  req.set_job_id(id);
  v1::Job j;
  auto ctx = client.Context();
  grpc::Status st = client.stub().CancelJob(ctx.get(), req, &j);
  if (!st.ok()) FailCall("cancel " + id, st, client.settings());
  if (j.state() == v1::JOB_STATE_CANCELLED) std::printf("job %s cancelled\n", j.id().c_str());
  else std::printf("job %s: cancel requested (it is %s; it stops within seconds)\n", j.id().c_str(), StateName(j.state()));
}

// ---- results

// "macro-cracks: …": the engine's crack history (block rises and the first macro-crack).
void PrintCrackHistory(const v1::CrackHistory& h) {
  std::printf("macro-cracks: %d block rises, %lld blocks initially, %lld at most", h.rises_size(),
              static_cast<long long>(h.initial_blocks()), static_cast<long long>(h.max_blocks()));
  if (h.has_first_macro_crack()) {
    const v1::BlockRise& f = h.first_macro_crack();
    std::printf("; first at t %.4g h, w %.2f %%, (%.3g, %.3g, %.3g) mm, break %lld (bond %d)", f.time_h(), f.w_mean_pct(),
                f.x_mm(), f.y_mm(), f.z_mm(), static_cast<long long>(f.break_index()), f.bond());
  } else {
    std::printf("; no macro-crack yet");
  }
  std::printf("\n");
}

void RunResults(const ConnectionFlags& conn, const std::string& id, int points, bool json) {
  if (points < 0) Fail(kRemoteInvalid, "--points: must be ≥ 0 (got " + std::to_string(points) + ")");
  RemoteClient client = Connect(conn);
  v1::GetResultsRequest req;
  req.set_job_id(id);
  req.set_max_points(points);
  v1::GetResultsResponse r;
  auto ctx = client.Context(std::chrono::seconds(120));
  grpc::Status st = client.stub().GetResults(ctx.get(), req, &r);
  if (!st.ok()) FailCall("results " + id, st, client.settings());
  if (json) {
    std::printf("%s\n", ToJson(r).c_str());
    return;
  }
  std::printf("%s\n", JobLine(r.job()).c_str());
  if (r.has_summary()) {
    const v1::Summary& s = r.summary();
    std::printf("summary: t %.4g h, w %.2f %%, %lld soil–soil + %lld soil–mould micro-cracks, %lld blocks, CIF %.3f, "
                "%lld particles, %s wall, status %s\n",
                s.time_h(), s.w_mean_pct(), static_cast<long long>(s.microcracks_soil_soil()),
                static_cast<long long>(s.microcracks_soil_boundary()), static_cast<long long>(s.blocks()), s.crack_intensity(),
                static_cast<long long>(s.particles()), Duration(s.wall_s()).c_str(), s.status().c_str());
  }
  const v1::CrackStatistics& c = r.cracks();
  std::printf("cracks: %lld soil–soil, %lld soil–mould; %lld tensile, %lld shear, %lld mixed", static_cast<long long>(c.soil_soil()),
              static_cast<long long>(c.soil_boundary()), static_cast<long long>(c.tensile()), static_cast<long long>(c.shear()),
              static_cast<long long>(c.mixed()));
  if (c.first_crack_time_h() >= 0) std::printf("; first at t %.4g h, w %.2f %%", c.first_crack_time_h(), c.first_crack_w_pct());
  std::printf("\n");
  PrintCrackHistory(r.crack_history());
  std::printf("\n%9s  %7s  %7s  %7s  %8s  %8s  %6s  %6s  %9s\n", "TIME_H", "W_%", "W_TOP_%", "W_BOT_%", "CRK_SS", "CRK_SB",
              "BLOCKS", "CIF", "LOAD_N");
  for (const v1::TimeSeriesPoint& p : r.series())
    std::printf("%9.4g  %7.2f  %7.2f  %7.2f  %8lld  %8lld  %6lld  %6.3f  %9.4g\n", p.time_h(), p.w_mean_pct(), p.w_top_pct(),
                p.w_bottom_pct(), static_cast<long long>(p.microcracks_soil_soil()),
                static_cast<long long>(p.microcracks_soil_boundary()), static_cast<long long>(p.blocks()), p.crack_intensity(),
                p.load_n());
  if (r.series_size() == 0) std::printf("(no samples yet)\n");
  std::printf("\n%d artefacts (mudcrack download %s)\n", r.artefacts_size(), id.c_str());
}

// ---- download

// A server-provided name made safe to join under the output directory.
bool SafeRelative(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.find('\\') != std::string::npos) return false;
  std::stringstream ss(name);
  std::string part;
  while (std::getline(ss, part, '/'))
    if (part.empty() || part == "." || part == "..") return false;
  return true;
}

void RunDownload(const ConnectionFlags& conn, const std::string& id, std::string out, const std::vector<std::string>& names) {
  RemoteClient client = Connect(conn);
  std::vector<v1::Artefact> wanted;
  {
    v1::ListArtefactsRequest req;
    req.set_job_id(id);
    v1::ListArtefactsResponse resp;
    auto ctx = client.Context();
    grpc::Status st = client.stub().ListArtefacts(ctx.get(), req, &resp);
    if (!st.ok()) FailCall("download " + id, st, client.settings());
    for (const v1::Artefact& a : resp.artefacts())
      if (names.empty() || std::find(names.begin(), names.end(), a.name()) != names.end()) wanted.push_back(a);
    for (const std::string& n : names)
      if (std::none_of(wanted.begin(), wanted.end(), [&](const v1::Artefact& a) { return a.name() == n; }))
        Fail(kRemoteNotFound, "download " + id + ": job " + id + " has no artefact \"" + n + "\"");
  }
  if (out.empty()) out = "job-" + id;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) Fail(kRemoteInvalid, "--out: cannot create " + out + ": " + ec.message());
  int64_t total = 0;
  for (const v1::Artefact& a : wanted) {
    if (!SafeRelative(a.name())) Fail(kRemoteJobFailed, "download " + id + ": refusing unsafe artefact name \"" + a.name() + "\"");
    fs::path dest = fs::path(out) / a.name();
    fs::create_directories(dest.parent_path(), ec);
    fs::path part = dest;
    part += ".part";
    std::ofstream file(part, std::ios::binary | std::ios::trunc);
    if (!file) Fail(kRemoteInvalid, "cannot write " + part.string());
    v1::DownloadArtefactRequest req;
    req.set_job_id(id);
    req.set_name(a.name());
    auto ctx = client.Context(std::chrono::milliseconds(0));
    auto reader = client.stub().DownloadArtefact(ctx.get(), req);
    v1::ArtefactChunk chunk;
    int64_t got = 0, expect = -1;
    while (reader->Read(&chunk)) {
      if (chunk.offset() != got) {
        ctx->TryCancel();
        reader->Finish();
        Fail(kRemoteJobFailed, "download " + id + ": " + a.name() + ": chunk out of order");
      }
      file.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
      got += static_cast<int64_t>(chunk.data().size());
      expect = chunk.total_bytes();
    }
    grpc::Status st = reader->Finish();
    file.close();
    if (!st.ok()) {
      fs::remove(part, ec);
      FailCall("download " + id + " " + a.name(), st, client.settings());
    }
    if (!file || (expect >= 0 && got != expect)) {
      fs::remove(part, ec);
      Fail(kRemoteJobFailed, "download " + id + ": " + a.name() + ": got " + std::to_string(got) + " of " +
                                 std::to_string(expect) + " bytes");
    }
    fs::rename(part, dest, ec);
    if (ec) Fail(kRemoteInvalid, "cannot write " + dest.string() + ": " + ec.message());
    total += got;
  }
  std::printf("downloaded %zu files (%.1f MB) of job %s to %s\n", wanted.size(), static_cast<double>(total) / 1e6, id.c_str(),
              out.c_str());
}

}  // namespace

void AddRemoteCommands(CLI::App& app) {
  auto submit = std::make_shared<SubmitFlags>();
  CLI::App* s = app.add_subcommand("submit", "Submit a case file or preset to mudcrackd (prints the job id)");
  s->add_option("case", submit->source, "case file (protobuf JSON) or preset name")->required();
  s->add_option("--set", submit->sets, "override a field: dotted.path=value (repeatable)")->allow_extra_args(false);
  s->add_option("--name", submit->name, "label for the job (default: the file or preset name)");
  s->add_option("--priority", submit->priority, "-10 … 10: order among your own queued jobs")->capture_default_str();
  s->add_option("--request-id", submit->request_id, "idempotency key: resubmitting it returns the same job");
  s->add_flag("--watch,-w", submit->watch, "then watch the job until it ends (exit code from its final state)");
  s->add_flag("--json", submit->json, "print the job (and with --watch each event) as JSON");
  s->add_flag("--quiet,-q", submit->quiet, "print only the job id");
  AddConnectionFlags(s, &submit->conn);
  s->callback([submit] { RunSubmit(*submit); });

  auto watch_conn = std::make_shared<ConnectionFlags>();
  auto watch_id = std::make_shared<std::string>();
  auto watch_json = std::make_shared<bool>(false);
  CLI::App* w = app.add_subcommand("watch", "Stream a job's progress (progress bar) until it ends");
  w->add_option("job", *watch_id, "job id")->required();
  w->add_flag("--json", *watch_json, "print each event as a JSON line");
  AddConnectionFlags(w, watch_conn.get());
  w->callback([watch_conn, watch_id, watch_json] { RunWatch(*watch_conn, *watch_id, *watch_json); });

  auto jobs = std::make_shared<JobsFlags>();
  CLI::App* j = app.add_subcommand("jobs", "List your jobs, newest first (admins: --all for everyone's)");
  j->add_option("--state", jobs->states, "only these states (repeatable): QUEUED RUNNING SUCCEEDED FAILED CANCELLED");
  j->add_option("--owner", jobs->owner, "only this user's jobs (admins)");
  j->add_flag("--all", jobs->all, "every user's jobs (admins)");
  j->add_option("--limit", jobs->limit, "at most this many rows")->capture_default_str();
  j->add_flag("--json", jobs->json, "print the list as JSON");
  AddConnectionFlags(j, &jobs->conn);
  j->callback([jobs] { RunJobs(*jobs); });

  auto show_conn = std::make_shared<ConnectionFlags>();
  auto show_id = std::make_shared<std::string>();
  auto show_json = std::make_shared<bool>(false);
  CLI::App* sh = app.add_subcommand("show", "Show one job: state, timing, progress and its log");
  sh->add_option("job", *show_id, "job id")->required();
  sh->add_flag("--json", *show_json, "print the job as JSON");
  AddConnectionFlags(sh, show_conn.get());
  sh->callback([show_conn, show_id, show_json] { RunShow(*show_conn, *show_id, *show_json); });

  auto cancel_conn = std::make_shared<ConnectionFlags>();
  auto cancel_id = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("cancel", "Cancel a queued or running job");
  c->add_option("job", *cancel_id, "job id")->required();
  AddConnectionFlags(c, cancel_conn.get());
  c->callback([cancel_conn, cancel_id] { RunCancel(*cancel_conn, *cancel_id); });

  auto results_conn = std::make_shared<ConnectionFlags>();
  auto results_id = std::make_shared<std::string>();
  auto results_points = std::make_shared<int>(20);
  auto results_json = std::make_shared<bool>(false);
  CLI::App* r = app.add_subcommand("results", "Print a job's time series, crack statistics and summary");
  r->add_option("job", *results_id, "job id")->required();
  r->add_option("--points", *results_points, "time-series rows, evenly thinned (0: all)")->capture_default_str();
  r->add_flag("--json", *results_json, "print everything (series, cracks, breaks, log, artefacts) as JSON");
  AddConnectionFlags(r, results_conn.get());
  r->callback([results_conn, results_id, results_points, results_json] {
    RunResults(*results_conn, *results_id, *results_json && *results_points == 20 ? 0 : *results_points, *results_json);
  });

  auto dl_conn = std::make_shared<ConnectionFlags>();
  auto dl_id = std::make_shared<std::string>();
  auto dl_out = std::make_shared<std::string>();
  auto dl_names = std::make_shared<std::vector<std::string>>();
  CLI::App* d = app.add_subcommand("download", "Download a job's output files (HDF5, XDMF, PNG, CSV, JSON)");
  d->add_option("job", *dl_id, "job id")->required();
  d->add_option("names", *dl_names, "only these artefacts (default: all)");
  d->add_option("--out", *dl_out, "directory to write into (default: ./job-<id>)");
  AddConnectionFlags(d, dl_conn.get());
  d->callback([dl_conn, dl_id, dl_out, dl_names] { RunDownload(*dl_conn, *dl_id, *dl_out, *dl_names); });
}

}  // namespace mudcrack::cli
