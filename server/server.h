// Server: the whole daemon in one object. BuildAndStart(options) opens the store under the data
// directory, recovers jobs a crash interrupted, starts the scheduler's workers, the gRPC server (with
// health checking and reflection, optional TLS) and the optional HTTP endpoint; Shutdown() stops them
// in order so that running jobs checkpoint and go back to the queue. Owns everything it starts.
#ifndef MUDCRACK_SERVER_SERVER_H_
#define MUDCRACK_SERVER_SERVER_H_

#include <functional>
#include <memory>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "http_guard.h"
#include "job_runner.h"
#include "job_service.h"
#include "metadata_store.h"
#include "slurm_runner.h"
#include "study_service.h"
#include "service_status.h"
#include "watch_hub.h"

namespace grpc {
class Server;
}

namespace mudcrack::server {

class Scheduler;
class SimulationServiceImpl;
class HttpEndpoint;

struct ServerOptions {
  std::string listen = "127.0.0.1:7878";  // gRPC address (port 0: any free port)
  std::string data_dir;                   // mudcrack.db and jobs/<id>/ live here (created 0700)
  int workers = 1;                        // jobs running at once
  int cores = 0;                          // engine-thread budget of all running jobs (0: the machine's cores)
  int engine_threads = 0;                 // threads of a job whose case asks for 0 (0: cores / workers)
  std::string http_listen;                // dashboard HTTP endpoint ("" : off)
  HttpLimits http_limits;                 // its workers and slow-client bounds (http_guard.h)
  std::string tls_cert;                   // PEM certificate chain; with tls_key turns TLS on
  std::string tls_key;                    // PEM private key
  std::string tls_client_ca;              // PEM CA: clients must present a certificate it signed
  int max_message_bytes = 4 << 20;        // largest request accepted [bytes]
  int max_queued_per_user = 100;          // [count] (0: no limit)
  int max_running_per_user = 0;           // [count] (0: no limit beyond workers)
  int max_queued_total = 10000;           // [count] (0: no limit)
  int64_t max_particles = 0;              // per job [count] (0: no limit)
  double max_wall_s = 0.0;                // per job engine wall time [s] (0: no limit)
  int max_crashes = 3;                    // a job interrupted by this many daemon crashes fails
  double min_checkpoint_interval_s = 5.0; // floor on a case's output.checkpoint_every_s [s]
  std::string executor = "local";         // where jobs run: "local" (worker threads here) or "slurm"
  SlurmConfig slurm;                      // executor = slurm: the cluster's settings (jobs_dir is set here)

  // Tests: replaces the SimulationRunner (e.g. with a fake that needs no engine).
  std::function<std::unique_ptr<JobRunner>(MetadataStore* store, WatchHub* hub, const std::string& jobs_dir)> runner_factory;
};

// Checks option ranges; kInvalidArgument naming the flag.
ServiceStatus ValidateServerOptions(const ServerOptions& o);
// Path of the store inside a data directory.
std::string StorePath(const std::string& data_dir);

class Server {
 public:
  static ServiceStatus BuildAndStart(const ServerOptions& options, std::unique_ptr<Server>* out);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Graceful stop (idempotent): refuse new calls, interrupt running jobs (checkpoint, back to QUEUED),
  // end watches, stop HTTP and gRPC.
  void Shutdown();

  int port() const { return port_; }
  int http_port() const;
  uint64_t boot_id() const { return boot_id_; }
  MetadataStore* store() { return store_.get(); }
  JobService* service() { return service_.get(); }
  StudyService* studies() { return studies_.get(); }
  const ServerOptions& options() const { return options_; }

 private:
  Server() = default;

  ServerOptions options_;
  std::mutex shutdown_mu_;
  bool shut_down_ = false;
  int port_ = 0;
  uint64_t boot_id_ = 0;
  std::unique_ptr<MetadataStore> store_;
  std::unique_ptr<WatchHub> hub_;
  std::unique_ptr<JobRunner> runner_;
  std::unique_ptr<Scheduler> scheduler_;
  std::unique_ptr<Authenticator> auth_;
  std::unique_ptr<JobService> service_;
  std::unique_ptr<StudyService> studies_;
  std::unique_ptr<SimulationServiceImpl> grpc_service_;
  std::unique_ptr<grpc::Server> grpc_;
  std::unique_ptr<HttpEndpoint> http_;
  // every second: closes the watches of users removed since (also by `mudcrackd user remove` from
  // another process, which writes the store directly)
  void SweepRemovedUsers();
  std::mutex sweep_mu_;
  std::condition_variable sweep_cv_;
  bool sweep_stop_ = false;
  std::thread sweeper_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_SERVER_H_
