// SimulationServiceImpl: the gRPC callback-API adapter over JobService (TF Serving style): per call it
// authenticates the `authorization` metadata, converts the request proto to domain arguments (resolving
// the case with proto/convert), calls the domain service and maps the result with ToGrpcStatus.
// WatchJob and DownloadArtefact use write reactors: a watch writes whenever its Watcher has an update
// and never blocks the publisher; a download reads the next chunk when the previous write completed.
#ifndef MUDCRACK_SERVER_SIMULATION_SERVICE_IMPL_H_
#define MUDCRACK_SERVER_SIMULATION_SERVICE_IMPL_H_

#include <atomic>

#include "job_service.h"
#include "study_service.h"
#include "mudcrack/v1/simulation_service.grpc.pb.h"

namespace mudcrack::server {

// Every method uses the raw (ByteBuffer) callback API and parses its request itself (ParseRequest in the
// .cpp), so that bytes that are not protobuf get a clear INVALID_ARGUMENT; the two streams serialize the
// JobEvent and ArtefactChunk messages they write.
using ServiceBase =
    v1::SimulationService::WithRawCallbackMethod_SubmitJob<v1::SimulationService::WithRawCallbackMethod_GetJob<
        v1::SimulationService::WithRawCallbackMethod_ListJobs<v1::SimulationService::WithRawCallbackMethod_CancelJob<
            v1::SimulationService::WithRawCallbackMethod_WatchJob<v1::SimulationService::WithRawCallbackMethod_GetResults<
                v1::SimulationService::WithRawCallbackMethod_ListArtefacts<
                    v1::SimulationService::WithRawCallbackMethod_DownloadArtefact<
                        v1::SimulationService::WithRawCallbackMethod_GetServerInfo<
                            v1::SimulationService::WithRawCallbackMethod_SubmitStudy<
                                v1::SimulationService::WithRawCallbackMethod_GetStudy<
                                    v1::SimulationService::WithRawCallbackMethod_ListStudies<
                                        v1::SimulationService::WithRawCallbackMethod_CancelStudy<
                                            v1::SimulationService::WithRawCallbackMethod_GetStudyResults<
                                                v1::SimulationService::Service>>>>>>>>>>>>>>;

class SimulationServiceImpl final : public ServiceBase {
 public:
  SimulationServiceImpl(JobService* service, StudyService* studies) : service_(service), studies_(studies) {}

  // From now on every call is refused with UNAVAILABLE (the daemon is stopping).
  void BeginShutdown() { shutting_down_ = true; }

  grpc::ServerUnaryReactor* SubmitJob(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                      grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* GetJob(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                   grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* ListJobs(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                     grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* CancelJob(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                      grpc::ByteBuffer* out) override;
  grpc::ServerWriteReactor<grpc::ByteBuffer>* WatchJob(grpc::CallbackServerContext* ctx,
                                                      const grpc::ByteBuffer* in) override;
  grpc::ServerUnaryReactor* GetResults(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                       grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* ListArtefacts(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                          grpc::ByteBuffer* out) override;
  grpc::ServerWriteReactor<grpc::ByteBuffer>* DownloadArtefact(grpc::CallbackServerContext* ctx,
                                                                const grpc::ByteBuffer* in) override;
  grpc::ServerUnaryReactor* GetServerInfo(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                          grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* SubmitStudy(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                        grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* GetStudy(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                     grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* ListStudies(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                        grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* CancelStudy(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                        grpc::ByteBuffer* out) override;
  grpc::ServerUnaryReactor* GetStudyResults(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                            grpc::ByteBuffer* out) override;

 private:
  // The unary methods on their parsed requests.
  ServiceStatus HandleSubmitJob(grpc::CallbackServerContext* ctx, const v1::SubmitJobRequest* req, v1::Job* resp);
  ServiceStatus HandleGetJob(grpc::CallbackServerContext* ctx, const v1::GetJobRequest* req, v1::Job* resp);
  ServiceStatus HandleListJobs(grpc::CallbackServerContext* ctx, const v1::ListJobsRequest* req,
                               v1::ListJobsResponse* resp);
  ServiceStatus HandleCancelJob(grpc::CallbackServerContext* ctx, const v1::CancelJobRequest* req, v1::Job* resp);
  ServiceStatus HandleGetResults(grpc::CallbackServerContext* ctx, const v1::GetResultsRequest* req,
                                 v1::GetResultsResponse* resp);
  ServiceStatus HandleListArtefacts(grpc::CallbackServerContext* ctx, const v1::ListArtefactsRequest* req,
                                    v1::ListArtefactsResponse* resp);
  ServiceStatus HandleGetServerInfo(grpc::CallbackServerContext* ctx, const v1::GetServerInfoRequest* req,
                                    v1::ServerInfo* resp);
  ServiceStatus HandleSubmitStudy(grpc::CallbackServerContext* ctx, const v1::SubmitStudyRequest* req, v1::Study* resp);
  // GetStudy and CancelStudy (cancel: true).
  ServiceStatus HandleStudy(grpc::CallbackServerContext* ctx, const std::string& study_id, bool cancel, v1::Study* resp);
  ServiceStatus HandleListStudies(grpc::CallbackServerContext* ctx, const v1::ListStudiesRequest* req,
                                  v1::ListStudiesResponse* resp);
  ServiceStatus HandleGetStudyResults(grpc::CallbackServerContext* ctx, const v1::GetStudyResultsRequest* req,
                                      v1::GetStudyResultsResponse* resp);
  // Checks shutdown and the caller's token.
  ServiceStatus Begin(grpc::CallbackServerContext* ctx, User* user) const;

  JobService* service_;
  StudyService* studies_;
  std::atomic<bool> shutting_down_{false};
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_SIMULATION_SERVICE_IMPL_H_
