// SimulationServiceImpl: the gRPC callback-API adapter over JobService (TF Serving style): per call it
// authenticates the `authorization` metadata, converts the request proto to domain arguments (resolving
// the case with proto/convert), calls the domain service and maps the result with ToGrpcStatus.
// WatchJob and DownloadArtefact use write reactors: a watch writes whenever its Watcher has an update
// and never blocks the publisher; a download reads the next chunk when the previous write completed.
#ifndef MUDCRACK_SERVER_SIMULATION_SERVICE_IMPL_H_
#define MUDCRACK_SERVER_SIMULATION_SERVICE_IMPL_H_

#include <atomic>

#include "job_service.h"
#include "mudcrack/v1/simulation_service.grpc.pb.h"

namespace mudcrack::server {

class SimulationServiceImpl final : public v1::SimulationService::CallbackService {
 public:
  explicit SimulationServiceImpl(JobService* service) : service_(service) {}

  // From now on every call is refused with UNAVAILABLE (the daemon is stopping).
  void BeginShutdown() { shutting_down_ = true; }

  grpc::ServerUnaryReactor* SubmitJob(grpc::CallbackServerContext* ctx, const v1::SubmitJobRequest* req,
                                      v1::Job* resp) override;
  grpc::ServerUnaryReactor* GetJob(grpc::CallbackServerContext* ctx, const v1::GetJobRequest* req,
                                   v1::Job* resp) override;
  grpc::ServerUnaryReactor* ListJobs(grpc::CallbackServerContext* ctx, const v1::ListJobsRequest* req,
                                     v1::ListJobsResponse* resp) override;
  grpc::ServerUnaryReactor* CancelJob(grpc::CallbackServerContext* ctx, const v1::CancelJobRequest* req,
                                      v1::Job* resp) override;
  grpc::ServerWriteReactor<v1::JobEvent>* WatchJob(grpc::CallbackServerContext* ctx,
                                                   const v1::WatchJobRequest* req) override;
  grpc::ServerUnaryReactor* GetResults(grpc::CallbackServerContext* ctx, const v1::GetResultsRequest* req,
                                       v1::GetResultsResponse* resp) override;
  grpc::ServerUnaryReactor* ListArtefacts(grpc::CallbackServerContext* ctx, const v1::ListArtefactsRequest* req,
                                          v1::ListArtefactsResponse* resp) override;
  grpc::ServerWriteReactor<v1::ArtefactChunk>* DownloadArtefact(grpc::CallbackServerContext* ctx,
                                                                const v1::DownloadArtefactRequest* req) override;
  grpc::ServerUnaryReactor* GetServerInfo(grpc::CallbackServerContext* ctx, const v1::GetServerInfoRequest* req,
                                          v1::ServerInfo* resp) override;

 private:
  // Checks shutdown and the caller's token.
  ServiceStatus Begin(grpc::CallbackServerContext* ctx, User* user) const;

  JobService* service_;
  std::atomic<bool> shutting_down_{false};
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_SIMULATION_SERVICE_IMPL_H_
