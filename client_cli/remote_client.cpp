// RemoteClient: settings resolution, channel and context, error lines and exit codes.
#include "display_text.h"
#include "remote_client.h"

#include <grpcpp/support/error_details.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace mudcrack::cli {
namespace fs = std::filesystem;

namespace {

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::string(v) : std::string();
}

std::string Trim(std::string s) {
  size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

std::string ConfigPath() {
  std::string xdg = Env("XDG_CONFIG_HOME");
  if (!xdg.empty()) return (fs::path(xdg) / "mudcrack" / "config").string();
  std::string home = Env("HOME");
  if (!home.empty()) return (fs::path(home) / ".config" / "mudcrack" / "config").string();
  return "";
}

// Reads `key = value` lines into *s; a missing file is fine.
void ReadConfig(const std::string& path, RemoteSettings* s) {
  std::ifstream in(path);
  if (!in) return;
  s->config_path = path;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    line = Trim(line);
    if (line.empty() || line.front() == '[') continue;  // blank, comment or a TOML table header
    size_t eq = line.find('=');
    if (eq == std::string::npos)
      Fail(kRemoteInvalid, path + ":" + std::to_string(n) + ": expected `key = value` (keys: server, token, ca_cert, tls)");
    std::string key = Trim(line.substr(0, eq));
    std::string value = Trim(line.substr(eq + 1));
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front())
      value = value.substr(1, value.size() - 2);
    if (key == "server") s->server = value;
    else if (key == "token") s->token = value;
    else if (key == "ca_cert") s->ca_cert = value;
    else if (key == "tls") s->tls = value == "true" || value == "1" || value == "yes";
    else
      Fail(kRemoteInvalid, path + ":" + std::to_string(n) + ": unknown key \"" + key + "\" (keys: server, token, ca_cert, tls)");
  }
}

}  // namespace

const char* RemoteExitCodesHelp() {
  return "Exit codes of the remote commands (submit, watch, jobs, show, cancel, results, download):\n"
         "  0  success (for watch and submit --watch: the job SUCCEEDED)\n"
         "  1  the job FAILED, or the server failed internally\n"
         "  2  invalid input or usage: the server's INVALID_ARGUMENT (with the field path), a bad file\n"
         "  3  the watched job was CANCELLED\n"
         "  5  no such job or artefact\n"
         "  6  no token, a bad token, or not allowed\n"
         "  7  mudcrackd unreachable or shutting down\n"
         "  8  a quota or server limit was reached\n"
         "  9  not possible in the job's state (e.g. cancelling a finished job)\n"
         "Server and token: --server/--token, else MUDCRACK_SERVER/MUDCRACK_TOKEN (MUDCRACK_CA_CERT for TLS),\n"
         "else ~/.config/mudcrack/config with lines `server = HOST:PORT`, `token = ...`, `ca_cert = FILE`.\n";
}

RemoteSettings ResolveSettings(const std::string& flag_server, const std::string& flag_token,
                               const std::string& flag_ca_cert) {
  RemoteSettings s;
  std::string path = ConfigPath();
  if (!path.empty()) ReadConfig(path, &s);
  if (std::string v = Env("MUDCRACK_SERVER"); !v.empty()) s.server = v;
  if (std::string v = Env("MUDCRACK_TOKEN"); !v.empty()) s.token = v;
  if (std::string v = Env("MUDCRACK_CA_CERT"); !v.empty()) s.ca_cert = v;
  if (!flag_server.empty()) s.server = flag_server;
  if (!flag_token.empty()) s.token = flag_token;
  if (!flag_ca_cert.empty()) s.ca_cert = flag_ca_cert;
  if (!s.ca_cert.empty()) s.tls = true;
  return s;
}

RemoteClient::RemoteClient(RemoteSettings settings) : settings_(std::move(settings)) {
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (settings_.tls) {
    grpc::SslCredentialsOptions ssl;
    if (!settings_.ca_cert.empty()) {
      std::ifstream in(settings_.ca_cert, std::ios::binary);
      if (!in) Fail(kRemoteInvalid, "cannot read the CA certificate " + settings_.ca_cert);
      std::ostringstream ss;
      ss << in.rdbuf();
      ssl.pem_root_certs = ss.str();
    }
    creds = grpc::SslCredentials(ssl);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(64 << 20);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 30000);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 10000);
  channel_ = grpc::CreateCustomChannel(settings_.server, creds, args);
  stub_ = v1::SimulationService::NewStub(channel_);
}

std::unique_ptr<grpc::ClientContext> RemoteClient::Context(std::chrono::milliseconds timeout) const {
  auto ctx = std::make_unique<grpc::ClientContext>();
  if (!settings_.token.empty()) ctx->AddMetadata("authorization", "Bearer " + settings_.token);
  if (timeout.count() > 0) ctx->set_deadline(std::chrono::system_clock::now() + timeout);
  return ctx;
}

std::string DescribeError(const grpc::Status& st) {
  static const char* kNames[] = {"OK",
                                 "CANCELLED",
                                 "UNKNOWN",
                                 "INVALID_ARGUMENT",
                                 "DEADLINE_EXCEEDED",
                                 "NOT_FOUND",
                                 "ALREADY_EXISTS",
                                 "PERMISSION_DENIED",
                                 "RESOURCE_EXHAUSTED",
                                 "FAILED_PRECONDITION",
                                 "ABORTED",
                                 "OUT_OF_RANGE",
                                 "UNIMPLEMENTED",
                                 "INTERNAL",
                                 "UNAVAILABLE",
                                 "DATA_LOSS",
                                 "UNAUTHENTICATED"};
  int code = static_cast<int>(st.error_code());
  std::string out = code >= 0 && code <= 16 ? kNames[code] : "UNKNOWN";
  out += ": ";
  google::rpc::Status rpc;
  std::string fields;
  if (!st.error_details().empty() && rpc.ParseFromString(st.error_details())) {
    for (const auto& any : rpc.details()) {
      google::rpc::BadRequest bad;
      if (!any.UnpackTo(&bad)) continue;
      for (const auto& v : bad.field_violations()) {
        if (!fields.empty()) fields += "; ";
        fields += v.field().empty() ? DisplayText(v.description(), 600)
                                    : DisplayText(v.field(), 200) + ": " + DisplayText(v.description(), 600);
      }
    }
  }
  // the server's text escaped (a NUL would end the printed line, an ESC drive the terminal)
  return out + (fields.empty() ? DisplayText(st.error_message(), 2000) : fields);
}

int ExitCodeFor(const grpc::Status& st) {
  switch (st.error_code()) {
    case grpc::StatusCode::OK: return kRemoteOk;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::OUT_OF_RANGE: return kRemoteInvalid;
    case grpc::StatusCode::NOT_FOUND: return kRemoteNotFound;
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED: return kRemoteAuth;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED: return kRemoteUnavailable;
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return kRemoteQuota;
    case grpc::StatusCode::FAILED_PRECONDITION: return kRemoteWrongState;
    case grpc::StatusCode::CANCELLED: return kRemoteJobCancelled;
    default: return kRemoteJobFailed;
  }
}

void Fail(int code, const std::string& line) {
  std::fprintf(stderr, "mudcrack: %s\n", line.c_str());
  throw CLI::RuntimeError(code);
}

void FailCall(const std::string& what, const grpc::Status& st, const RemoteSettings& settings) {
  std::string line = what + ": " + DescribeError(st);
  if (st.error_code() == grpc::StatusCode::UNAVAILABLE) line += " (is mudcrackd running at " + settings.server + "?)";
  if (st.error_code() == grpc::StatusCode::UNAUTHENTICATED && settings.token.empty())
    line += " (no token: use --token, MUDCRACK_TOKEN or `token = ...` in ~/.config/mudcrack/config)";
  Fail(ExitCodeFor(st), line);
}

}  // namespace mudcrack::cli
