// SlurmRunner: submit, follow, cancel, re-adopt and resubmit a job through Slurm (see slurm_runner.h).
#include "slurm_runner.h"

#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "subprocess.h"

namespace mudcrack::server {
namespace fs = std::filesystem;

namespace {

constexpr double kCommandTimeoutS = 60.0;
constexpr int kMaxUnknownPolls = 30;  // polls in a row in which no source knows the job

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  size_t k = 0;
  while (k < s.size() && (s[k] == ' ' || s[k] == '\n')) ++k;
  return s.substr(k);
}

std::string ReadFile(const fs::path& p, size_t max_bytes = 1u << 24) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  std::string text(max_bytes, '\0');
  in.read(text.data(), static_cast<std::streamsize>(max_bytes));
  text.resize(static_cast<size_t>(in.gcount()));
  return text;
}

// The last `lines` lines of a file, for an error message.
std::string Tail(const fs::path& p, int lines) {
  std::string text = Trim(ReadFile(p));
  size_t at = text.size();
  for (int k = 0; k < lines && at != std::string::npos && at > 0; ++k) at = text.rfind('\n', at - 1);
  return at == std::string::npos ? text : text.substr(at + 1);
}

bool Allowed(const std::vector<std::string>& list, const std::string& v) {
  return std::find(list.begin(), list.end(), v) != list.end();
}

std::string JoinList(const std::vector<std::string>& list) {
  std::string out;
  for (const std::string& s : list) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// The run's figures from its summary.json (the engine's units: h, % → SI).
bool SummaryFromFile(const fs::path& p, RunSummary* s) {
  nlohmann::json j = nlohmann::json::parse(ReadFile(p), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("final")) return false;
  auto num = [&](const char* ptr) {
    const nlohmann::json::json_pointer jp(ptr);
    return j.contains(jp) && j.at(jp).is_number() ? j.at(jp).get<double>() : 0.0;
  };
  s->time = num("/final/time_h") * 3600.0;
  s->w_mean = num("/final/w_mean_pct") / 100.0;
  s->microcracks_soil_soil = static_cast<int64_t>(num("/microcracks/soil_soil"));
  s->microcracks_soil_boundary = static_cast<int64_t>(num("/microcracks/soil_boundary"));
  s->blocks = static_cast<int64_t>(num("/final/blocks"));
  s->crack_intensity = num("/final/cif");
  s->wall_seconds = num("/wall_seconds");
  s->mechanical_steps = static_cast<int64_t>(num("/steps/mechanical"));
  s->hydraulic_steps = static_cast<int64_t>(num("/steps/hydraulic"));
  s->particles = static_cast<int64_t>(num("/particles/total"));
  s->bonds = static_cast<int64_t>(num("/bonds/total"));
  auto text = [&](const char* ptr) {
    const nlohmann::json::json_pointer jp(ptr);
    return j.contains(jp) && j.at(jp).is_string() ? j.at(jp).get<std::string>() : std::string();
  };
  s->status = text("/status/message");
  if (s->status.empty()) s->status = text("/status/code");
  s->stopped_by = j.value("stopped_by", std::string());
  return true;
}

RunOutcome Outcome(RunOutcome::Kind kind, ErrorCode code, std::string message) {
  RunOutcome o;
  o.kind = kind;
  o.code = code;
  o.message = std::move(message);
  return o;
}

}  // namespace

ServiceStatus CheckSlurmNarrowing(const SlurmConfig& c, const SlurmNarrowing& n) {
  if (!n.partition.empty() && !Allowed(c.partitions, n.partition))
    return ServiceStatus::BadField("slurm.partition", "must be one of this daemon's partitions (" +
                                                          (c.partitions.empty() ? std::string("none configured: the "
                                                                                              "cluster's default only")
                                                                                : JoinList(c.partitions)) +
                                                          "; got \"" + n.partition.substr(0, 80) + "\")");
  if (!n.account.empty() && !Allowed(c.accounts, n.account))
    return ServiceStatus::BadField("slurm.account", "must be one of this daemon's accounts (" +
                                                        (c.accounts.empty() ? std::string("none configured")
                                                                            : JoinList(c.accounts)) +
                                                        "; got \"" + n.account.substr(0, 80) + "\")");
  if (n.time_limit_min < 0 || (c.time_limit_min > 0 && n.time_limit_min > c.time_limit_min))
    return ServiceStatus::BadField("slurm.time_limit_min",
                                   "must be in 0 … " + std::to_string(c.time_limit_min > 0 ? c.time_limit_min : 1 << 30) +
                                       " min (got " + std::to_string(n.time_limit_min) + ")");
  if (n.cores_per_run < 0 || n.cores_per_run > c.cores_per_run)
    return ServiceStatus::BadField("slurm.cores_per_run", "must be in 0 … " + std::to_string(c.cores_per_run) +
                                                              " (got " + std::to_string(n.cores_per_run) + ")");
  return ServiceStatus::Ok();
}

std::string SlurmStateClass(const std::string& state) {
  static const char* run[] = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
                              "REQUEUE_HOLD", "REQUEUE_FED", "RESIZING", "SIGNALING", "STAGE_OUT", "RESV_DEL_HOLD"};
  for (const char* s : run)
    if (state == s) return "run";
  if (state == "COMPLETED") return "succeeded";
  if (state == "FAILED" || state == "OUT_OF_MEMORY" || state == "TIMEOUT" || state == "DEADLINE" ||
      state == "SPECIAL_EXIT" || state == "REVOKED")
    return "failed";
  if (state == "CANCELLED") return "cancelled";
  if (state == "NODE_FAIL" || state == "PREEMPTED" || state == "BOOT_FAIL") return "lost";
  return "";
}

SlurmRunner::SlurmRunner(SlurmConfig config, MetadataStore* store) : config_(std::move(config)), store_(store) {}

std::string SlurmRunner::Bin(const char* name) const {
  return config_.bin_dir.empty() ? std::string(name) : (fs::path(config_.bin_dir) / name).string();
}

std::string SlurmJobNamePrefix(const SlurmConfig& config) {
  return config.name_tag.empty() ? std::string("mudcrack") : "mudcrack-" + config.name_tag;
}

std::string SlurmRunner::JobName(int64_t id) const { return SlurmJobNamePrefix(config_) + "-" + std::to_string(id); }

ServiceStatus SlurmRunner::Submit(const JobRecord& job, const SlurmNarrowing& n, std::string* ref) {
  const std::string dir = JobDirectory(config_.jobs_dir, job.id);
  const std::string partition = !n.partition.empty() ? n.partition : config_.partitions.empty() ? "" : config_.partitions[0];
  const std::string account = !n.account.empty() ? n.account : config_.accounts.empty() ? "" : config_.accounts[0];
  const int minutes = n.time_limit_min > 0 ? n.time_limit_min : config_.time_limit_min;
  const int cores = n.cores_per_run > 0 ? n.cores_per_run : std::clamp(job.threads, 1, std::max(1, config_.cores_per_run));
  // the batch script: the run, then its exit code in a file (so the outcome is known even where Slurm
  // keeps no accounting and has forgotten the job)
  std::ostringstream script;
  script << "#!/bin/sh\n"
         << "# written by mudcrackd for job " << job.id << "\n"
         << "'" << config_.mudcrack << "' run case.json --out . --quiet --threads " << cores << "\n"
         << "rc=$?\n"
         << "echo $rc > slurm-$SLURM_JOB_ID.exit\n"
         << "exit $rc\n";
  const fs::path script_path = fs::path(dir) / "slurm-job.sh";
  {
    std::ofstream out(script_path, std::ios::trunc);
    out << script.str();
    if (!out) return ServiceStatus::Error(ErrorCode::kInternal, "cannot write " + script_path.string());
  }
  std::vector<std::string> argv = {Bin("sbatch"), "--parsable", "--job-name=" + JobName(job.id), "--chdir=" + dir,
                                   "--output=" + (fs::path(dir) / "slurm-%j.out").string(), "--ntasks=1",
                                   "--cpus-per-task=" + std::to_string(cores), "--no-requeue"};
  if (!partition.empty()) argv.push_back("--partition=" + partition);
  if (!account.empty()) argv.push_back("--account=" + account);
  if (minutes > 0) argv.push_back("--time=" + std::to_string(minutes));
  argv.push_back(script_path.string());
  ProgramResult r = RunProgram(argv, kCommandTimeoutS);
  if (!r.started) return ServiceStatus::Error(ErrorCode::kUnavailable, "Slurm: " + r.err);
  if (r.exit_code != 0 || r.timed_out) {
    std::string why = Trim(r.err.empty() ? r.out : r.err);
    if (r.timed_out) why = "sbatch did not answer within " + std::to_string(static_cast<int>(kCommandTimeoutS)) + " s";
    return ServiceStatus::Error(ErrorCode::kFailedPrecondition, "Slurm refused the submission: " + why);
  }
  // --parsable: "<id>" or "<id>;<cluster>"
  std::string id = Trim(r.out);
  id = id.substr(0, id.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    return ServiceStatus::Error(ErrorCode::kInternal, "sbatch printed no job id (got \"" + id.substr(0, 80) + "\")");
  *ref = id;
  return ServiceStatus::Ok();
}

SlurmRunner::Query SlurmRunner::Ask(const std::string& ref, const std::string& dir) const {
  Query q;
  // the controller's view first (it keeps finished jobs for MinJobAge)
  ProgramResult r = RunProgram({Bin("squeue"), "-h", "-j", ref, "--states=all", "-o", "%T"}, kCommandTimeoutS);
  std::string state = r.exit_code == 0 ? Trim(r.out) : "";
  if (state.empty()) {
    // accounting, where the cluster keeps it ("CANCELLED by 0" → "CANCELLED")
    r = RunProgram({Bin("sacct"), "-n", "-X", "-P", "-j", ref, "-o", "State"}, kCommandTimeoutS);
    if (r.exit_code == 0) {
      state = Trim(r.out);
      state = state.substr(0, state.find_first_of(" \n"));
    }
  }
  const std::string exit_text = Trim(ReadFile(fs::path(dir) / ("slurm-" + ref + ".exit"), 64));
  if (!exit_text.empty()) q.exit_code = std::atoi(exit_text.c_str());
  if (state.empty() && q.exit_code >= 0) state = q.exit_code == 0 ? "COMPLETED" : "FAILED";
  q.known = !state.empty();
  q.state = state;
  return q;
}

std::string SlurmRunner::FindByName(int64_t id) const {
  ProgramResult r = RunProgram({Bin("squeue"), "-h", "--states=all", "-n", JobName(id), "-o", "%i"}, kCommandTimeoutS);
  if (r.exit_code != 0) return {};
  std::string out = Trim(r.out);
  return out.substr(0, out.find('\n'));
}

void SlurmRunner::Scancel(const std::string& ref) const {
  ProgramResult r = RunProgram({Bin("scancel"), ref}, kCommandTimeoutS);
  if (r.exit_code != 0) spdlog::warn("scancel {} failed: {}", ref, Trim(r.err));
}

RunOutcome SlurmRunner::Run(const JobRecord& job, RunControl& control) {
  const int64_t id = job.id;
  const std::string dir = JobDirectory(config_.jobs_dir, id);
  SlurmNarrowing narrowing;
  if (job.study_id != 0) {
    StudyRecord study;
    if (store_->GetStudy(job.study_id, &study).ok()) narrowing = study.slurm;
  }
  double wall_before = 0.0;
  store_->GetWallDone(id, &wall_before);

  // re-adopt the Slurm job of an earlier attempt: by the stored id, else by the unique job name (the
  // daemon may have died between sbatch and storing the id)
  std::string ref = job.executor_ref;
  if (ref.empty()) {
    ref = FindByName(id);
    if (!ref.empty()) store_->SetExecutorRef(id, ref);
  }
  if (!ref.empty()) {
    Query q = Ask(ref, dir);
    if (q.known && SlurmStateClass(q.state) != "lost") {
      spdlog::info("job {}: re-adopted Slurm job {} ({})", id, ref, q.state);
      store_->AppendLog(id, "slurm", "re-adopted Slurm job " + ref + " (" + q.state + ") after the daemon restarted");
    } else {
      ref.clear();  // forgotten by Slurm, or lost to a node: submit again below
    }
  }
  int resubmits = 0;
  int unknown_polls = 0;
  for (;;) {
    if (ref.empty()) {
      if (control.cancelled()) {
        return control.reason() == RunControl::Reason::kUserCancel
                   ? Outcome(RunOutcome::Kind::kCancelled, ErrorCode::kCancelled, "cancelled before it was submitted to Slurm")
                   : Outcome(RunOutcome::Kind::kInterrupted, ErrorCode::kOk, "");
      }
      ServiceStatus st = Submit(job, narrowing, &ref);
      if (!st.ok()) {
        spdlog::warn("job {}: {}", id, st.message);
        return Outcome(RunOutcome::Kind::kFailed, st.code, st.message);
      }
      store_->SetExecutorRef(id, ref);
      store_->AppendLog(id, "slurm", "submitted as Slurm job " + ref + (resubmits > 0 ? " (again)" : ""));
      spdlog::info("job {}: submitted as Slurm job {}", id, ref);
      unknown_polls = 0;
    }
    // wait one period, waking early for a cancel or a stop
    for (double waited = 0; waited < config_.poll_s && !control.cancelled(); waited += 0.1)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (control.cancelled()) {
      if (control.reason() == RunControl::Reason::kShutdown) {
        // the Slurm job runs on; the next daemon start re-adopts it
        spdlog::info("job {}: daemon stopping; Slurm job {} keeps running and is re-adopted at the next start", id, ref);
        RunOutcome o = Outcome(RunOutcome::Kind::kInterrupted, ErrorCode::kOk, "");
        o.wall_total_s = wall_before;
        return o;
      }
      Scancel(ref);
      store_->AppendLog(id, "slurm", "scancel " + ref + " (the job was cancelled)");
      return Outcome(RunOutcome::Kind::kCancelled, ErrorCode::kCancelled, "cancelled; Slurm job " + ref + " scancelled");
    }
    const Query q = Ask(ref, dir);
    if (!q.known) {
      if (++unknown_polls < kMaxUnknownPolls) continue;
      return Outcome(RunOutcome::Kind::kFailed, ErrorCode::kInternal,
                     "Slurm no longer knows job " + ref + " and it left no exit code in " + dir);
    }
    unknown_polls = 0;
    const std::string cls = SlurmStateClass(q.state);
    if (cls == "run" || cls.empty()) continue;
    const std::string slurm_out = Tail(fs::path(dir) / ("slurm-" + ref + ".out"), 5);
    if (cls == "succeeded") {
      RunOutcome o = Outcome(RunOutcome::Kind::kSucceeded, ErrorCode::kOk, "");
      o.has_summary = SummaryFromFile(fs::path(dir) / "summary.json", &o.summary);
      if (!o.has_summary)
        return Outcome(RunOutcome::Kind::kFailed, ErrorCode::kInternal,
                       "Slurm job " + ref + " completed but left no readable summary.json in " + dir);
      o.summary.wall_seconds += wall_before;
      o.wall_total_s = o.summary.wall_seconds;
      return o;
    }
    if (cls == "cancelled")
      return Outcome(RunOutcome::Kind::kCancelled, ErrorCode::kCancelled,
                     "Slurm job " + ref + " was cancelled outside mudcrackd (scancel or an administrator)");
    if (cls == "lost") {
      if (resubmits >= config_.max_resubmits)
        return Outcome(RunOutcome::Kind::kFailed, ErrorCode::kUnavailable,
                       "Slurm job " + ref + " was lost (" + q.state + ") " + std::to_string(resubmits + 1) +
                           " times; giving up");
      ++resubmits;
      store_->AppendLog(id, "slurm", "Slurm job " + ref + " was lost (" + q.state + "); submitting it again");
      spdlog::warn("job {}: Slurm job {} {}: resubmitting", id, ref, q.state);
      ref.clear();
      continue;
    }
    // failed
    std::string why = "Slurm job " + ref + " " + q.state;
    if (q.state == "TIMEOUT" || q.state == "DEADLINE") {
      const int minutes = narrowing.time_limit_min > 0 ? narrowing.time_limit_min : config_.time_limit_min;
      why += minutes > 0 ? " (its time limit is " + std::to_string(minutes) + " min)" : " (the partition's time limit)";
    }
    if (q.exit_code >= 0) why += ", mudcrack run exited with " + std::to_string(q.exit_code);
    if (!slurm_out.empty()) why += ": " + slurm_out;
    RunOutcome o = Outcome(RunOutcome::Kind::kFailed, ErrorCode::kInternal, why);
    o.has_summary = SummaryFromFile(fs::path(dir) / "summary.json", &o.summary);
    return o;
  }
}

}  // namespace mudcrack::server
