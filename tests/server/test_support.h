// Helpers for the server tests: a temporary directory, child processes (the real mudcrackd and mudcrack
// binaries), a gRPC client with a token, and FakeRunner — a JobRunner that needs no engine, publishes
// progress like the real one, honours cancellation and records the order in which jobs started.
#ifndef MUDCRACK_TESTS_SERVER_TEST_SUPPORT_H_
#define MUDCRACK_TESTS_SERVER_TEST_SUPPORT_H_

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "auth.h"
#include "job_runner.h"
#include "metadata_store.h"
#include "mudcrack/v1/simulation_service.grpc.pb.h"
#include "server.h"
#include "watch_hub.h"

namespace mudcrack::server::testing {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "mudcrack-test-XXXXXX").string();
    char* p = mkdtemp(tmpl.data());
    path_ = p != nullptr ? p : tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& rel) const { return (fs::path(path_) / rel).string(); }

 private:
  std::string path_;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A child process with stdout and stderr in files.
class Subprocess {
 public:
  Subprocess() = default;
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;
  ~Subprocess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      int st;
      ::waitpid(pid_, &st, 0);
    }
  }

  // env: extra NAME=VALUE entries on top of this process's environment.
  bool Start(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path,
             const std::vector<std::string>& env = {}) {
    out_path_ = out_path;
    err_path_ = err_path;
    pid_ = ::fork();
    if (pid_ < 0) return false;
    if (pid_ == 0) {
      int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      ::dup2(out, 1);
      ::dup2(err, 2);
      int null = ::open("/dev/null", O_RDONLY);
      ::dup2(null, 0);
      for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    return true;
  }

  pid_t pid() const { return pid_; }
  void Signal(int sig) const { ::kill(pid_, sig); }

  // Waits up to `timeout`; true when it exited (exit_code() then holds its status, 128+signal when killed).
  bool Wait(std::chrono::milliseconds timeout) {
    if (exited_) return true;
    auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int st = 0;
      pid_t r = ::waitpid(pid_, &st, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  int exit_code() const { return code_; }
  std::string out() const { return ReadFile(out_path_); }
  std::string err() const { return ReadFile(err_path_); }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
  std::string out_path_, err_path_;
};

struct CommandResult {
  int code = -1;
  std::string out;
  std::string err;
};

// Runs a command to completion (at most `timeout`).
inline CommandResult RunCommand(const std::vector<std::string>& argv, const std::string& scratch,
                                const std::vector<std::string>& env = {},
                                std::chrono::milliseconds timeout = std::chrono::seconds(120)) {
  static std::atomic<int> n{0};
  int k = n++;
  Subprocess p;
  CommandResult r;
  std::string o = scratch + "/cmd" + std::to_string(k) + ".out", e = scratch + "/cmd" + std::to_string(k) + ".err";
  if (!p.Start(argv, o, e, env)) return r;
  if (!p.Wait(timeout)) {
    p.Signal(SIGKILL);
    p.Wait(std::chrono::seconds(5));
    r.code = -2;
  } else {
    r.code = p.exit_code();
  }
  r.out = p.out();
  r.err = p.err();
  return r;
}

inline std::unique_ptr<v1::SimulationService::Stub> Stub(int port) {
  return v1::SimulationService::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials()));
}

inline std::unique_ptr<grpc::ClientContext> Ctx(const std::string& token, int timeout_s = 20) {
  auto c = std::make_unique<grpc::ClientContext>();
  if (!token.empty()) c->AddMetadata("authorization", "Bearer " + token);
  if (timeout_s > 0) c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(timeout_s));
  return c;
}

// Polls `pred` every 20 ms until it holds or `timeout` passes.
inline bool WaitFor(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

// A JobRunner without an engine: `steps` steps of `step` wall time each, publishing progress to the hub
// every step and to the store every `flush_every` steps; stops at the next step when cancelled.
class FakeRunner : public JobRunner {
 public:
  struct Options {
    int steps = 20;
    std::chrono::microseconds step{std::chrono::milliseconds(5)};
    int flush_every = 5;
  };
  FakeRunner(MetadataStore* store, WatchHub* hub, Options o) : store_(store), hub_(hub), options_(o) {}

  RunOutcome Run(const JobRecord& job, RunControl& control) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      started_.push_back(job.id);
      running_now_ += job.threads;
      max_threads_ = std::max(max_threads_, running_now_);
    }
    RunOutcome out;
    JobRecord j = job;
    j.case_json.clear();
    ProgressBatch batch;
    for (int k = 1; k <= options_.steps; ++k) {
      if (control.cancelled()) break;
      if (options_.step.count() > 0) std::this_thread::sleep_for(options_.step);
      Sample s;
      s.time = 3600.0 * k;
      s.w_mean = 1.5 - 0.01 * k;
      s.progress = static_cast<double>(k) / options_.steps;
      s.microcracks_soil_soil = k;
      batch.samples.push_back(s);
      JobProgress& p = batch.progress;
      p.has_sample = true;
      p.fraction = s.progress;
      p.time = s.time;
      p.w_mean = s.w_mean;
      p.microcracks_soil_soil = k;
      if (k == (options_.steps + 1) / 2) {  // halfway: the first macro-crack, completed by break k − 1
        BlockRise r;
        r.blocks = 2;
        r.break_index = k - 1;
        r.bond = 40 + k;
        r.time = s.time - 600.0;
        r.w_mean = s.w_mean;
        r.position = Vec3(1e-3, 2e-3, 3e-3);
        batch.rises.push_back(r);
        batch.initial_blocks = 1;
        batch.max_blocks = p.max_blocks = 2;
        p.has_first_macro_crack = true;
        p.first_macro_crack = r;
      }
      j.progress = p;
      hub_->Publish(JobUpdate::Kind::kProgress, j);
      if (k % options_.flush_every == 0 || k == options_.steps) {
        store_->RecordProgress(job.id, batch);
        batch.first_rise_index += static_cast<int64_t>(batch.rises.size());
        batch.samples.clear();
        batch.rises.clear();
      }
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      running_now_ -= job.threads;
    }
    if (control.reason() == RunControl::Reason::kShutdown) {
      out.kind = RunOutcome::Kind::kInterrupted;
    } else if (control.reason() == RunControl::Reason::kUserCancel) {
      out.kind = RunOutcome::Kind::kCancelled;
      out.code = ErrorCode::kCancelled;
      out.message = "cancelled";
    } else {
      out.kind = RunOutcome::Kind::kSucceeded;
      out.code = ErrorCode::kOk;
      out.has_summary = true;
      out.summary.time = 3600.0 * options_.steps;
      out.summary.status = "OK";
      out.summary.stopped_by = "end_time_h";
    }
    return out;
  }

  std::vector<int64_t> started() const {
    std::lock_guard<std::mutex> lock(mu_);
    return started_;
  }
  int max_threads() const {
    std::lock_guard<std::mutex> lock(mu_);
    return max_threads_;
  }

 private:
  MetadataStore* store_;
  WatchHub* hub_;
  Options options_;
  mutable std::mutex mu_;
  std::vector<int64_t> started_;
  int running_now_ = 0;
  int max_threads_ = 0;
};

// Options for an in-process Server on free loopback ports, gRPC and HTTP, over `data_dir`, whose jobs a
// FakeRunner with `fake` runs on `workers` workers (as many cores).
inline ServerOptions FakeServerOptions(const std::string& data_dir, FakeRunner::Options fake = {}, int workers = 1) {
  ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.http_listen = "127.0.0.1:0";
  o.data_dir = data_dir;
  o.workers = workers;
  o.cores = workers;
  o.runner_factory = [fake](MetadataStore* store, WatchHub* hub, const std::string&) {
    return std::make_unique<FakeRunner>(store, hub, fake);
  };
  return o;
}

// Adds a user to the store; returns their new token ("" if the store refused).
inline std::string NewUser(MetadataStore* store, const std::string& name, bool admin = false) {
  std::string token = NewToken();
  return store->AddUser(name, HashToken(token), admin, nullptr).ok() ? token : "";
}

// The real mudcrackd as a child process on a free loopback port, with its data directory, for tests
// that need several daemons (or several starts of one) side by side.
class Daemon {
 public:
  // `scratch` holds its output files; `data` is its --data.
  Daemon(std::string bin_dir, std::string scratch, std::string data)
      : bin_(std::move(bin_dir)), scratch_(std::move(scratch)), data_(std::move(data)) {}

  // Starts it with `flags` (and `env`) and waits until it listens; false (with its stderr in *why) otherwise.
  bool Start(const std::vector<std::string>& flags, const std::vector<std::string>& env, std::string* why) {
    process_ = std::make_unique<Subprocess>();
    std::vector<std::string> argv = {bin_ + "/mudcrackd", "--listen", "127.0.0.1:0", "--data", data_};
    argv.insert(argv.end(), flags.begin(), flags.end());
    ++starts_;
    const std::string base = scratch_ + "/" + std::filesystem::path(data_).filename().string() + std::to_string(starts_);
    if (!process_->Start(argv, base + ".out", base + ".err", env)) return false;
    const std::regex listening(R"(\(port (\d+)\))");
    std::smatch m;
    std::string out;
    const bool up = WaitFor([&] { return std::regex_search(out = process_->out(), m, listening); }, std::chrono::seconds(30));
    if (!up) {
      *why = process_->err();
      return false;
    }
    port_ = std::stoi(m[1]);
    stub_ = Stub(port_);
    return true;
  }
  // A new user's token (`mudcrackd user add`).
  std::string AddUser(const std::string& name) {
    CommandResult r = RunCommand({bin_ + "/mudcrackd", "user", "add", name, "--data", data_}, scratch_);
    return r.out.substr(0, r.out.find('\n'));
  }
  void Kill9() {
    process_->Signal(SIGKILL);
    process_->Wait(std::chrono::seconds(10));
  }
  // SIGTERM; its exit code (−1 when it did not stop within 60 s).
  int Stop() {
    process_->Signal(SIGTERM);
    return process_->Wait(std::chrono::seconds(60)) ? process_->exit_code() : -1;
  }
  std::string err() const { return process_ ? process_->err() : ""; }
  v1::SimulationService::Stub& stub() { return *stub_; }
  int port() const { return port_; }
  const std::string& data() const { return data_; }

 private:
  std::string bin_, scratch_, data_;
  std::unique_ptr<Subprocess> process_;
  int starts_ = 0;
  int port_ = 0;
  std::unique_ptr<v1::SimulationService::Stub> stub_;
};

}  // namespace mudcrack::server::testing

#endif  // MUDCRACK_TESTS_SERVER_TEST_SUPPORT_H_
