// Server: start-up (store, recovery, scheduler, gRPC with health/reflection/TLS, HTTP) and ordered shutdown.
#include "server.h"

#include <sys/stat.h>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "http_endpoint.h"
#include "scheduler.h"
#include "simulation_service_impl.h"

namespace mudcrack::server {
namespace fs = std::filesystem;

namespace {

bool ReadFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return true;
}

int MachineCores() { return std::max(1u, std::thread::hardware_concurrency()); }

// A short tag (FNV-1a of the data directory's absolute path, hex) that makes this daemon's Slurm job
// names unique on a cluster that several daemons share.
std::string DataDirTag(const std::string& data_dir) {
  std::error_code ec;
  const std::string path = fs::absolute(data_dir, ec).lexically_normal().string();
  uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : path) h = (h ^ ch) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08llx", static_cast<unsigned long long>(h & 0xffffffffull));
  return buf;
}

}  // namespace

std::string StorePath(const std::string& data_dir) { return (fs::path(data_dir) / "mudcrack.db").string(); }

ServiceStatus ValidateServerOptions(const ServerOptions& o) {
  std::vector<FieldViolation> bad;
  auto range = [&bad](const char* flag, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "must be in %g … %g (got %g)", lo, hi, v);
      bad.push_back({flag, buf});
    }
  };
  if (o.data_dir.empty()) bad.push_back({"--data", "a data directory is required"});
  range("--workers", o.workers, 1, 256);
  range("--cores", o.cores, 0, 4096);
  range("--engine-threads", o.engine_threads, 0, 4096);
  range("--max-message-bytes", o.max_message_bytes, 4096, 1 << 30);
  range("--max-queued-per-user", o.max_queued_per_user, 0, 1e6);
  range("--max-running-per-user", o.max_running_per_user, 0, 4096);
  range("--max-queued-total", o.max_queued_total, 0, 1e7);
  range("--max-particles", static_cast<double>(o.max_particles), 0, 1e12);
  range("--max-wall-s", o.max_wall_s, 0, 1e9);
  range("--max-crashes", o.max_crashes, 1, 100);
  range("--checkpoint-min-interval-s", o.min_checkpoint_interval_s, 0, 86400);
  if (o.executor != "local" && o.executor != "slurm")
    bad.push_back({"--executor", "one of local, slurm (got \"" + o.executor.substr(0, 40) + "\")"});
  if (o.executor == "slurm") {
    range("--slurm-cores-per-run", o.slurm.cores_per_run, 1, 4096);
    range("--slurm-time-limit-min", o.slurm.time_limit_min, 0, 1 << 24);
    range("--slurm-poll-s", o.slurm.poll_s, 0.1, 600);
    range("--slurm-max-resubmits", o.slurm.max_resubmits, 0, 100);
    if (o.slurm.mudcrack.empty())
      bad.push_back({"--slurm-mudcrack", "the mudcrack binary as the compute nodes see it is required with executor = slurm"});
  }
  if (o.tls_cert.empty() != o.tls_key.empty())
    bad.push_back({o.tls_cert.empty() ? "--tls-cert" : "--tls-key", "TLS needs both --tls-cert and --tls-key"});
  if (!o.tls_client_ca.empty() && o.tls_cert.empty()) bad.push_back({"--tls-client-ca", "needs --tls-cert and --tls-key"});
  std::string host;
  int port = 0;
  ServiceStatus st = ParseHostPort(o.listen, "--listen", &host, &port);
  if (!st.ok()) bad.insert(bad.end(), st.violations.begin(), st.violations.end());
  if (!o.http_listen.empty()) {
    st = ParseHostPort(o.http_listen, "--http-listen", &host, &port);
    if (!st.ok()) bad.insert(bad.end(), st.violations.begin(), st.violations.end());
  }
  if (bad.empty()) return ServiceStatus::Ok();
  ServiceStatus out{ErrorCode::kInvalidArgument, "", bad};
  for (const FieldViolation& v : bad) out.message += (out.message.empty() ? "" : "; ") + v.field + ": " + v.description;
  return out;
}

ServiceStatus Server::BuildAndStart(const ServerOptions& options, std::unique_ptr<Server>* out) {
  ServiceStatus st = ValidateServerOptions(options);
  if (!st.ok()) return st;
  std::unique_ptr<Server> s(new Server());
  s->options_ = options;
  const ServerOptions& o = s->options_;

  // data directory: private to the daemon's user
  std::error_code ec;
  fs::create_directories(o.data_dir, ec);
  if (ec) return ServiceStatus::Error(ErrorCode::kInvalidArgument, "--data: cannot create " + o.data_dir + ": " + ec.message());
  ::chmod(o.data_dir.c_str(), 0700);
  const std::string jobs_dir = (fs::path(o.data_dir) / "jobs").string();
  fs::create_directories(jobs_dir, ec);
  if (ec) return ServiceStatus::Error(ErrorCode::kInvalidArgument, "--data: cannot create " + jobs_dir + ": " + ec.message());

  // store, boot and crash recovery
  st = MetadataStore::Open(StorePath(o.data_dir), &s->store_);
  if (!st.ok()) return st;
  st = s->store_->StartBoot(&s->boot_id_);
  if (!st.ok()) return st;
  std::vector<int64_t> requeued, ended;
  st = s->store_->RecoverInterrupted(o.max_crashes, &requeued, &ended);
  if (!st.ok()) return st;
  if (!requeued.empty() || !ended.empty())
    spdlog::warn("recovery: {} jobs were running when the daemon last stopped uncleanly; {} requeued, {} ended",
                 requeued.size() + ended.size(), requeued.size(), ended.size());
  for (int64_t id : requeued) spdlog::info("job {}: requeued after an unclean stop", id);
  for (int64_t id : ended) spdlog::warn("job {}: ended after an unclean stop (cancel pending or too many crashes)", id);

  // scheduling
  // with Slurm, a job's threads are its cores on a compute node; the scheduler's budget never binds
  const bool on_slurm = o.executor == "slurm";
  const int cores = on_slurm ? std::max(1, o.slurm.cores_per_run) : o.cores > 0 ? o.cores : MachineCores();
  const int per_job = o.engine_threads > 0 ? std::min(o.engine_threads, cores) : on_slurm ? cores : std::max(1, cores / o.workers);
  s->hub_ = std::make_unique<WatchHub>(s->boot_id_);
  SlurmConfig slurm = o.slurm;
  slurm.jobs_dir = jobs_dir;
  slurm.name_tag = DataDirTag(o.data_dir);
  if (o.runner_factory) {
    s->runner_ = o.runner_factory(s->store_.get(), s->hub_.get(), jobs_dir);
  } else if (o.executor == "slurm") {
    s->runner_ = std::make_unique<SlurmRunner>(slurm, s->store_.get());
  } else {
    SimulationRunnerOptions ro;
    ro.jobs_dir = jobs_dir;
    ro.max_particles = o.max_particles;
    ro.min_checkpoint_interval_s = o.min_checkpoint_interval_s;
    s->runner_ = std::make_unique<SimulationRunner>(ro, s->store_.get(), s->hub_.get());
  }
  SchedulerOptions so;
  so.workers = o.workers;
  so.cores = on_slurm ? cores * o.workers : cores;
  so.max_running_per_user = o.max_running_per_user;
  s->scheduler_ = std::make_unique<Scheduler>(so, s->store_.get(), s->runner_.get(), s->hub_.get(), s->boot_id_);
  s->auth_ = std::make_unique<Authenticator>(s->store_.get());
  ServiceLimits limits;
  limits.max_queued_per_user = o.max_queued_per_user;
  limits.max_running_per_user = o.max_running_per_user;
  limits.max_queued_total = o.max_queued_total;
  limits.max_particles = o.max_particles;
  limits.max_wall_s = o.max_wall_s;
  limits.default_engine_threads = per_job;
  limits.cores = cores;
  limits.workers = o.workers;
  limits.executor = o.executor;
  s->service_ = std::make_unique<JobService>(limits, jobs_dir, s->store_.get(), s->scheduler_.get(), s->hub_.get(),
                                             s->auth_.get());

  // gRPC: the service, health checking, reflection; TLS when configured
  NarrowingCheck check = [slurm, on_slurm](const SlurmNarrowing& n) {
    if (on_slurm) return CheckSlurmNarrowing(slurm, n);
    if (n.partition.empty() && n.account.empty() && n.time_limit_min == 0 && n.cores_per_run == 0) return ServiceStatus::Ok();
    return ServiceStatus::BadField("slurm", "this mudcrackd runs jobs on its own workers (executor = local); Slurm "
                                            "options need a daemon started with executor = slurm");
  };
  s->studies_ = std::make_unique<StudyService>(s->service_.get(), s->store_.get(), jobs_dir, check);
  s->grpc_service_ = std::make_unique<SimulationServiceImpl>(s->service_.get(), s->studies_.get());
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  std::shared_ptr<grpc::ServerCredentials> creds;
  if (!o.tls_cert.empty()) {
    grpc::SslServerCredentialsOptions ssl;
    grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
    if (!ReadFile(o.tls_key, &pair.private_key))
      return ServiceStatus::BadField("--tls-key", "cannot read " + o.tls_key);
    if (!ReadFile(o.tls_cert, &pair.cert_chain))
      return ServiceStatus::BadField("--tls-cert", "cannot read " + o.tls_cert);
    ssl.pem_key_cert_pairs.push_back(pair);
    if (!o.tls_client_ca.empty()) {
      if (!ReadFile(o.tls_client_ca, &ssl.pem_root_certs))
        return ServiceStatus::BadField("--tls-client-ca", "cannot read " + o.tls_client_ca);
      ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
    }
    creds = grpc::SslServerCredentials(ssl);
  } else {
    creds = grpc::InsecureServerCredentials();
    std::string host;
    int port = 0;
    ParseHostPort(o.listen, "--listen", &host, &port);
    if (host != "127.0.0.1" && host != "localhost" && host != "::1")
      spdlog::warn("listening on {} without TLS: tokens and cases travel in clear text (set tls_cert/tls_key)", o.listen);
  }
  // gRPC sets SO_REUSEPORT by default: a second daemon (or anything else) on the same port would then
  // share it, and the kernel would hand each connection to either of them
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddListeningPort(o.listen, creds, &s->port_);
  builder.SetMaxReceiveMessageSize(o.max_message_bytes);
  builder.SetMaxSendMessageSize(64 << 20);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, 60000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20000);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 10000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.RegisterService(s->grpc_service_.get());
  s->grpc_ = builder.BuildAndStart();
  if (!s->grpc_ || s->port_ == 0)
    return ServiceStatus::Error(ErrorCode::kUnavailable, "cannot listen on " + o.listen + " (address in use or not local?)");
  grpc::HealthCheckServiceInterface* health = s->grpc_->GetHealthCheckService();
  if (health != nullptr) {
    health->SetServingStatus(true);
    health->SetServingStatus("mudcrack.v1.SimulationService", true);
  }

  st = s->scheduler_->Start();
  if (!st.ok()) return st;
  s->studies_->FinishInterruptedCancels();

  if (!o.http_listen.empty()) {
    s->http_ = std::make_unique<HttpEndpoint>(s->service_.get(), o.http_limits, s->studies_.get());
    st = s->http_->Start(o.http_listen);
    if (!st.ok()) return st;
  }

  std::vector<User> users;
  s->store_->ListUsers(&users);
  spdlog::info("mudcrackd {} listening on {} (port {}{}), data {}, {} workers, {} cores ({} threads per job), boot {}",
               MUDCRACK_VERSION, o.listen, s->port_, o.tls_cert.empty() ? "" : ", TLS", o.data_dir, o.workers, cores,
               per_job, s->boot_id_);
  if (s->http_) spdlog::info("dashboard HTTP endpoint on {} (port {})", o.http_listen, s->http_->port());
  if (on_slurm)
    spdlog::info("executor: Slurm (partition {}, {} cores per run, time limit {}); runs `{} run`; job names {}-<job id>",
                 slurm.partitions.empty() ? "the cluster's default" : slurm.partitions[0], slurm.cores_per_run,
                 slurm.time_limit_min > 0 ? std::to_string(slurm.time_limit_min) + " min" : "the partition's",
                 slurm.mudcrack, SlurmJobNamePrefix(slurm));
  if (users.empty()) spdlog::warn("no users yet: add one with `mudcrackd user add NAME --data {}`", o.data_dir);
  Server* raw = s.get();
  s->sweeper_ = std::thread([raw] { raw->SweepRemovedUsers(); });
  *out = std::move(s);
  return ServiceStatus::Ok();
}

int Server::http_port() const { return http_ ? http_->port() : 0; }

void Server::SweepRemovedUsers() {
  std::unique_lock<std::mutex> lock(sweep_mu_);
  while (!sweep_cv_.wait_for(lock, std::chrono::seconds(1), [this] { return sweep_stop_; })) {
    std::vector<User> users;
    if (!store_->ListUsers(&users).ok()) continue;
    std::vector<int64_t> ids;
    for (const User& u : users) ids.push_back(u.id);
    if (const int n = hub_->CloseWatchersOfRemovedUsers(ids); n > 0)
      spdlog::info("closed {} watch{} of removed users", n, n == 1 ? "" : "es");
  }
}

void Server::Shutdown() {
  std::lock_guard<std::mutex> lock(shutdown_mu_);
  if (shut_down_) return;
  shut_down_ = true;
  spdlog::info("shutting down: interrupting running jobs (they checkpoint and go back to the queue)");
  if (grpc_service_) grpc_service_->BeginShutdown();
  if (studies_) studies_->Shutdown();  // calibration drivers first: they wait on children
  if (grpc_ && grpc_->GetHealthCheckService() != nullptr) grpc_->GetHealthCheckService()->SetServingStatus(false);
  if (scheduler_) scheduler_->Shutdown();
  {
    std::lock_guard<std::mutex> sweep(sweep_mu_);
    sweep_stop_ = true;
  }
  sweep_cv_.notify_all();
  if (sweeper_.joinable()) sweeper_.join();
  if (hub_) hub_->CloseAll();
  if (http_) http_->Stop();
  // watches are ended and unary calls take milliseconds; an idle client connection would otherwise
  // hold the shutdown for the whole deadline
  if (grpc_) grpc_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
  spdlog::info("stopped cleanly");
}

Server::~Server() {
  Shutdown();
  // members are destroyed in reverse order: gRPC before the service it calls, the store last
}

}  // namespace mudcrack::server
