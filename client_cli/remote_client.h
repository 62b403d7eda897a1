// RemoteClient: the CLI's connection to mudcrackd — where the server and token come from (flags, then
// MUDCRACK_SERVER / MUDCRACK_TOKEN / MUDCRACK_CA_CERT, then ~/.config/mudcrack/config), the gRPC
// channel (plain on loopback, TLS when a CA file or `tls = true` is configured), per-call contexts
// with the bearer token and a deadline, the unary call held once (Call: context, stub method, and on
// failure one readable line and an exit code), and that translation of a failed call.
#ifndef MUDCRACK_CLIENT_CLI_REMOTE_CLIENT_H_
#define MUDCRACK_CLIENT_CLI_REMOTE_CLIENT_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "mudcrack/v1/simulation_service.grpc.pb.h"

namespace mudcrack::cli {

// Exit codes of the remote commands (run_commands.h has 0–4 for the stand-alone runner; these agree).
inline constexpr int kRemoteOk = 0;
inline constexpr int kRemoteJobFailed = 1;         // the job FAILED, or the server failed internally
inline constexpr int kRemoteInvalid = 2;           // invalid input or usage (INVALID_ARGUMENT, bad file)
inline constexpr int kRemoteJobCancelled = 3;      // the watched job was CANCELLED
inline constexpr int kRemoteNotFound = 5;          // no such job or artefact (NOT_FOUND)
inline constexpr int kRemoteAuth = 6;              // no or bad token, or not allowed
inline constexpr int kRemoteUnavailable = 7;       // mudcrackd unreachable or shutting down
inline constexpr int kRemoteQuota = 8;             // quota or server limit (RESOURCE_EXHAUSTED)
inline constexpr int kRemoteWrongState = 9;        // not possible in the job's state (FAILED_PRECONDITION)

// The remote exit-code table, for --help.
const char* RemoteExitCodesHelp();

struct RemoteSettings {
  std::string server = "127.0.0.1:7878";  // HOST:PORT
  std::string token;                      // bearer token
  std::string ca_cert;                    // PEM file of the CA that signed the server's certificate
  bool tls = false;                       // TLS with the system's roots (implied by ca_cert)
  std::string config_path;                // the config file that was read ("" when none)
};

// Flags (non-empty ones) win over the environment, which wins over the config file
// ($XDG_CONFIG_HOME/mudcrack/config, else ~/.config/mudcrack/config; lines `key = value`, keys
// server, token, ca_cert, tls; '#' starts a comment). Throws CLI::RuntimeError(kRemoteInvalid) after
// printing a line when the config file is malformed.
RemoteSettings ResolveSettings(const std::string& flag_server, const std::string& flag_token,
                               const std::string& flag_ca_cert);

// Fail with the call's description and exit code; `what` says which call ("submit", "watch 42", …).
[[noreturn]] void FailCall(const std::string& what, const grpc::Status& st, const RemoteSettings& settings);

class RemoteClient {
 public:
  explicit RemoteClient(RemoteSettings settings);

  v1::SimulationService::Stub& stub() { return *stub_; }
  const RemoteSettings& settings() const { return settings_; }
  // A context carrying the token, with a deadline `timeout` from now (zero: none, for streams).
  std::unique_ptr<grpc::ClientContext> Context(std::chrono::milliseconds timeout = std::chrono::seconds(30)) const;

  using Stub = v1::SimulationService::Stub;
  template <typename Request, typename Response>
  using Method = grpc::Status (Stub::*)(grpc::ClientContext*, const Request&, Response*);
  struct CallOptions {
    std::chrono::milliseconds timeout = std::chrono::seconds(30);
    // also retried (twice, after 1 s and 2 s) while the daemon is unreachable: only for a request
    // that is idempotent (one with a request id)
    bool retry_unavailable = false;
  };

  // One unary call, e.g. Call(&Stub::GetStudy, req, &study, "study show 4"): a fresh context, the stub's
  // method, and on failure FailCall(what, …) (a line on stderr and CLI::RuntimeError with its exit code).
  template <typename Request, typename Response>
  void Call(Method<Request, Response> method, const Request& request, Response* response, const std::string& what,
            CallOptions options) {
    for (int attempt = 0;; ++attempt) {
      auto ctx = Context(options.timeout);
      const grpc::Status st = (stub_.get()->*method)(ctx.get(), request, response);
      if (st.ok()) return;
      const bool unreachable =
          st.error_code() == grpc::StatusCode::UNAVAILABLE || st.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED;
      if (!options.retry_unavailable || !unreachable || attempt >= 2) FailCall(what, st, settings_);
      std::this_thread::sleep_for(std::chrono::seconds(1 << attempt));
    }
  }
  template <typename Request, typename Response>
  void Call(Method<Request, Response> method, const Request& request, Response* response, const std::string& what) {
    Call(method, request, response, what, CallOptions{});
  }

 private:
  RemoteSettings settings_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::SimulationService::Stub> stub_;
};

// "INVALID_ARGUMENT: hydraulics.n: must be > 1 (got 0.9); …" — the code, then each BadRequest field
// violation with its path (or the status message when there are none), on one line.
std::string DescribeError(const grpc::Status& st);
int ExitCodeFor(const grpc::Status& st);
// Prints "mudcrack: <line>" to stderr and throws CLI::RuntimeError(code).
[[noreturn]] void Fail(int code, const std::string& line);

}  // namespace mudcrack::cli

#endif  // MUDCRACK_CLIENT_CLI_REMOTE_CLIENT_H_
