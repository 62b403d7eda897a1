// mudcrackd entry point: flags and config file (CLI11), logging (spdlog), the daemon's life (start, wait
// for SIGTERM/SIGINT, graceful stop) and the `user` subcommands that manage bearer tokens.
//
// Exit codes: 0 clean stop or command done; 1 runtime error (cannot listen, store unusable, …);
// 2 bad flags or config; 3 user not found; 4 user already exists.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "log_format.h"
#include "auth.h"
#include "metadata_store.h"
#include "server.h"

namespace {

namespace fs = std::filesystem;
using mudcrack::server::ErrorCode;
using mudcrack::server::ServerOptions;
using mudcrack::server::ServiceStatus;

std::string DefaultDataDir() {
  if (const char* x = std::getenv("XDG_DATA_HOME"); x != nullptr && *x != '\0') return (fs::path(x) / "mudcrack").string();
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0')
    return (fs::path(h) / ".local" / "share" / "mudcrack").string();
  return "mudcrack-data";
}

int ExitCode(const ServiceStatus& st) {
  switch (st.code) {
    case ErrorCode::kOk: return 0;
    case ErrorCode::kInvalidArgument: return 2;
    case ErrorCode::kNotFound: return 3;
    case ErrorCode::kAlreadyExists: return 4;
    default: return 1;
  }
}

int Fail(const ServiceStatus& st) {
  std::fprintf(stderr, "mudcrackd: %s\n", st.ToString().c_str());
  return ExitCode(st);
}

ServiceStatus OpenStore(const std::string& data_dir, std::unique_ptr<mudcrack::server::MetadataStore>* store) {
  std::error_code ec;
  fs::create_directories(data_dir, ec);
  if (ec) return ServiceStatus::Error(ErrorCode::kInvalidArgument, "--data: cannot create " + data_dir + ": " + ec.message());
  return mudcrack::server::MetadataStore::Open(mudcrack::server::StorePath(data_dir), store);
}

// Runs the daemon until SIGTERM or SIGINT; a second signal during the stop exits at once (jobs then
// recover as after a crash).
int RunDaemon(const ServerOptions& options) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  // every thread started from here on inherits the mask, so only sigwait below sees these signals
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ::signal(SIGPIPE, SIG_IGN);

  std::unique_ptr<mudcrack::server::Server> server;
  ServiceStatus st = mudcrack::server::Server::BuildAndStart(options, &server);
  if (!st.ok()) {
    spdlog::error("cannot start: {}", st.ToString());
    return ExitCode(st) == 0 ? 1 : (st.code == ErrorCode::kInvalidArgument ? 2 : 1);
  }
  std::printf("mudcrackd: listening on %s (port %d)\n", options.listen.c_str(), server->port());
  std::fflush(stdout);
  for (;;) {
    int sig = 0;
    if (sigwait(&signals, &sig) != 0) continue;
    if (sig == SIGHUP) {
      spdlog::info("SIGHUP ignored (restart the daemon to change its configuration)");
      continue;
    }
    spdlog::info("{} received", sig == SIGTERM ? "SIGTERM" : "SIGINT");
    break;
  }
  std::thread force([&signals] {
    int sig = 0;
    while (sigwait(&signals, &sig) == 0 && sig == SIGHUP) {
    }
    std::fputs("mudcrackd: second signal: exiting without waiting for jobs to checkpoint\n", stderr);
    std::_Exit(1);
  });
  force.detach();
  server->Shutdown();
  server.reset();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mudcrackd — the mudcrack simulation daemon: accepts desiccation-cracking cases over gRPC, runs them on "
               "worker threads, keeps jobs and results in SQLite and streams progress."};
  app.set_version_flag("--version", MUDCRACK_VERSION);
  app.set_config("--config", "", "read options from this TOML/INI file (keys are the long flag names, e.g. workers = 2)");
  app.footer(
      "Subcommands `user add NAME [--admin]`, `user list`, `user token NAME`, `user remove NAME` manage the bearer\n"
      "tokens of the store in --data (they work while the daemon runs). Exit codes: 0 ok; 1 runtime error;\n"
      "2 bad flags or config; 3 user not found; 4 user already exists. SIGTERM/SIGINT stop the daemon gracefully:\n"
      "running jobs checkpoint and go back to the queue.");

  ServerOptions o;
  o.data_dir = DefaultDataDir();
  std::string log_level = "info";
  app.add_option("--listen", o.listen, "gRPC address HOST:PORT (loopback by default; other hosts should use TLS)")
      ->capture_default_str();
  app.add_option("--data", o.data_dir, "data directory: the SQLite store and one directory per job")->capture_default_str();
  app.add_option("--workers", o.workers, "jobs that run at once")->capture_default_str();
  app.add_option("--cores", o.cores, "engine threads all running jobs share (0: the machine's cores)")->capture_default_str();
  app.add_option("--engine-threads", o.engine_threads, "threads of a job whose case asks for 0 (0: cores / workers)")
      ->capture_default_str();
  app.add_option("--http-listen", o.http_listen, "HTTP endpoint HOST:PORT for the dashboard page, its JSON API and /metrics (off when empty)");
  app.add_option("--tls-cert", o.tls_cert, "PEM certificate chain (with --tls-key: serve gRPC over TLS)");
  app.add_option("--tls-key", o.tls_key, "PEM private key");
  app.add_option("--tls-client-ca", o.tls_client_ca, "PEM CA that client certificates must chain to (mutual TLS)");
  app.add_option("--max-message-bytes", o.max_message_bytes, "largest request accepted [bytes]")->capture_default_str();
  app.add_option("--max-queued-per-user", o.max_queued_per_user, "queued jobs per user (0: no limit)")->capture_default_str();
  app.add_option("--max-running-per-user", o.max_running_per_user, "running jobs per user (0: no limit)")->capture_default_str();
  app.add_option("--max-queued-total", o.max_queued_total, "queued jobs on the server (0: no limit)")->capture_default_str();
  app.add_option("--max-particles", o.max_particles, "particles per job (0: no limit)")->capture_default_str();
  app.add_option("--max-wall-s", o.max_wall_s, "engine wall time per job [s] (0: no limit)")->capture_default_str();
  app.add_option("--max-crashes", o.max_crashes, "daemon crashes during one job before it fails")->capture_default_str();
  app.add_option("--checkpoint-min-interval-s", o.min_checkpoint_interval_s, "floor on a case's checkpoint period [s]")
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace | debug | info | warn | error")->capture_default_str();
  // the executor (docs/slurm.md): local worker threads, or a Slurm cluster that shares --data
  app.add_option("--executor", o.executor, "where jobs run: local (worker threads here) or slurm (sbatch)")
      ->capture_default_str();
  app.add_option("--slurm-partitions", o.slurm.partitions, "Slurm partitions a study may use; the first is the default")
      ->delimiter(',');
  app.add_option("--slurm-accounts", o.slurm.accounts, "Slurm accounts a study may use; the first is the default")
      ->delimiter(',');
  app.add_option("--slurm-time-limit-min", o.slurm.time_limit_min, "per-run Slurm time limit, default and maximum [min] (0: the partition's)")
      ->capture_default_str();
  app.add_option("--slurm-cores-per-run", o.slurm.cores_per_run, "cores (engine threads) per run, default and maximum")
      ->capture_default_str();
  app.add_option("--slurm-mudcrack", o.slurm.mudcrack, "the mudcrack binary as compute nodes see it (default: beside mudcrackd)");
  app.add_option("--slurm-bin-dir", o.slurm.bin_dir, "directory of sbatch, squeue, sacct, scancel (default: PATH)");
  app.add_option("--slurm-poll-s", o.slurm.poll_s, "how often each run is followed with squeue [s]")->capture_default_str();
  app.add_option("--slurm-max-resubmits", o.slurm.max_resubmits, "resubmissions of a run lost to a node failure or preemption")
      ->capture_default_str();

  CLI::App* user = app.add_subcommand("user", "manage users and their bearer tokens")->require_subcommand(1);
  user->fallthrough();
  std::string name;
  bool admin = false;
  CLI::App* add = user->add_subcommand("add", "create a user and print their token once (only its hash is stored)");
  add->add_option("NAME", name, "user name")->required();
  add->add_flag("--admin", admin, "the user sees and cancels every user's jobs");
  add->fallthrough();
  CLI::App* list = user->add_subcommand("list", "list users");
  list->fallthrough();
  CLI::App* token = user->add_subcommand("token", "issue a new token for a user (the old one stops working)");
  token->add_option("NAME", name, "user name")->required();
  token->fallthrough();
  CLI::App* remove = user->add_subcommand("remove", "delete a user: their queued jobs are cancelled, their open watches closed, and their jobs kept under the archived owner NAME~removed-ID (a new user of the same name starts with none)");
  remove->add_option("NAME", name, "user name")->required();
  remove->fallthrough();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  auto logger = spdlog::stderr_color_mt("mudcrackd");
  spdlog::set_default_logger(logger);
  spdlog::set_formatter(mudcrack::server::SafeLogFormatter());  // user strings escaped and bounded
  spdlog::level::level_enum level = spdlog::level::from_str(log_level);
  if (level == spdlog::level::off && log_level != "off") {
    std::fprintf(stderr, "mudcrackd: --log-level: one of trace, debug, info, warn, error, off (got %s)\n", log_level.c_str());
    return 2;
  }
  spdlog::set_level(level);

  if (*user) {
    ServiceStatus st;
    if (*add || *token || *remove) {
      st = mudcrack::server::ValidateUserName(name);
      if (!st.ok()) return Fail(st);
    }
    std::unique_ptr<mudcrack::server::MetadataStore> store;
    st = OpenStore(o.data_dir, &store);
    if (!st.ok()) return Fail(st);
    if (*add || *token) {
      std::string t = mudcrack::server::NewToken();
      st = *add ? store->AddUser(name, mudcrack::server::HashToken(t), admin, nullptr)
                : store->SetUserToken(name, mudcrack::server::HashToken(t));
      if (!st.ok()) return Fail(st);
      std::printf("%s\n", t.c_str());
      std::fprintf(stderr,
                   "%s %s%s. The token above is shown only once; give it to the user, who puts it in\n"
                   "~/.config/mudcrack/config as `token = ...` or exports MUDCRACK_TOKEN.\n",
                   *add ? "created user" : "new token for", name.c_str(), admin && *add ? " (admin)" : "");
      return 0;
    }
    if (*remove) {
      st = store->RemoveUser(name);
      if (!st.ok()) return Fail(st);
      std::fprintf(stderr, "removed user %s\n", name.c_str());
      return 0;
    }
    std::vector<mudcrack::server::User> users;
    st = store->ListUsers(&users);
    if (!st.ok()) return Fail(st);
    for (const auto& u : users) std::printf("%s%s\n", u.name.c_str(), u.admin ? "\tadmin" : "");
    return 0;
  }
  if (o.executor == "slurm" && o.slurm.mudcrack.empty()) {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) o.slurm.mudcrack = (self.parent_path() / "mudcrack").string();
  }
  return RunDaemon(o);
}
