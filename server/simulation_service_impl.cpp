// SimulationServiceImpl: request protos (parsed here, from the raw API's bytes) → domain calls →
// ToGrpcStatus; the watch and download reactors (which serialize the messages they write).
#include "simulation_service_impl.h"

#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "case_convert.h"
#include "proto_convert.h"
#include "status_util.h"

namespace mudcrack::server {
namespace {

constexpr int kMaxOverrides = 256;
constexpr size_t kMaxOverrideBytes = 1024;
constexpr int kDefaultChunk = 256 * 1024;
constexpr int kMinChunk = 4096;
constexpr int kMaxChunk = 1024 * 1024;

grpc::ServerUnaryReactor* Done(grpc::CallbackServerContext* ctx, const ServiceStatus& st) {
  grpc::ServerUnaryReactor* r = ctx->DefaultReactor();
  r->Finish(ToGrpcStatus(st));
  return r;
}

// A request of the raw (ByteBuffer) API parsed as a `Req`: bytes that are not a protobuf message of its type
// get INVALID_ARGUMENT saying so (the typed callback API answers them with UNIMPLEMENTED and no message).
template <class Req>
ServiceStatus ParseRequest(const grpc::ByteBuffer* in, Req* req) {
  grpc::ByteBuffer copy(*in);  // Deserialize consumes its buffer
  const size_t bytes = in->Length();
  if (grpc::SerializationTraits<Req>::Deserialize(&copy, req).ok()) return ServiceStatus::Ok();
  return ServiceStatus::Error(ErrorCode::kInvalidArgument, "the request (" + std::to_string(bytes) + " bytes) is not a " +
                                                               Req::descriptor()->full_name() +
                                                               " protobuf message; send the message of "
                                                               "mudcrack/v1/simulation_service.proto");
}

// A response message into the raw API's buffer (replacing what it held: a stream reuses one).
template <class Resp>
ServiceStatus SerializeResponse(const Resp& resp, grpc::ByteBuffer* out) {
  grpc::ByteBuffer fresh;  // gRPC's serializer writes only into an empty buffer
  bool own = false;
  if (!grpc::SerializationTraits<Resp>::Serialize(resp, &fresh, &own).ok())
    return ServiceStatus::Error(ErrorCode::kInternal, "the response could not be serialized");
  out->Swap(&fresh);
  return ServiceStatus::Ok();
}

// A unary call of the raw API: the request parsed (ParseRequest), then `handle`, then its response
// serialized and the call finished.
template <class Req, class Resp, class Handle>
grpc::ServerUnaryReactor* Unary(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in, grpc::ByteBuffer* out,
                                const Handle& handle) {
  Req req;
  ServiceStatus st = ParseRequest(in, &req);
  Resp resp;
  if (st.ok()) st = handle(&req, &resp);
  if (st.ok()) st = SerializeResponse(resp, out);
  return Done(ctx, st);
}

// The case of a submit request (a job's or a study's base case), resolved (not yet validated).
template <class Req>
ServiceStatus ResolveSubmit(const Req& req, CaseSpec* spec) {
  std::vector<FieldViolation> bad;
  if (req.overrides_size() > kMaxOverrides)
    bad.push_back({"overrides", "at most " + std::to_string(kMaxOverrides) + " (got " + std::to_string(req.overrides_size()) + ")"});
  for (int k = 0; k < req.overrides_size() && k < kMaxOverrides; ++k) {
    const std::string& o = req.overrides(k);
    std::string field = "overrides[" + std::to_string(k) + "]";
    if (o.size() > kMaxOverrideBytes)
      bad.push_back({field, "at most " + std::to_string(kMaxOverrideBytes) + " bytes"});
    else if (size_t eq = o.find('='); eq == std::string::npos || eq == 0)
      bad.push_back({field, "an override has the form dotted.path=value, e.g. stop.end_time_h=2 (got \"" + o.substr(0, 80) + "\")"});
  }
  if (!bad.empty()) return ServiceStatus{ErrorCode::kInvalidArgument, FormatViolations(bad), bad};

  std::vector<std::string> overrides(req.overrides().begin(), req.overrides().end());
  std::vector<FieldViolation> problems;
  Status st;
  std::string whole;  // the field that names the case as a whole
  switch (req.source_case()) {
    case Req::kCase:
      whole = "case";
      st = ResolveCaseProto(req.case_(), overrides, spec, &problems);
      break;
    case Req::kCaseJson:
      whole = "case_json";
      if (req.case_json().empty()) return ServiceStatus::BadField("case_json", "the case file is empty");
      st = ResolveCase(req.case_json(), overrides, spec, &problems);
      break;
    case Req::kPreset:
      whole = "preset";
      if (req.preset().empty()) return ServiceStatus::BadField("preset", "a preset name is required");
      st = ResolvePreset(req.preset(), overrides, spec, &problems);
      break;
    case Req::SOURCE_NOT_SET:
      return ServiceStatus::BadField("source", "one of case, case_json or preset is required");
  }
  if (st.ok()) return ServiceStatus::Ok();
  if (problems.empty()) problems.push_back({whole, st.message()});
  for (FieldViolation& v : problems)
    if (v.field.empty()) v.field = whole;
  ServiceStatus out{ErrorCode::kInvalidArgument, FormatViolations(problems), problems};
  return out;
}

// A server-streaming watch: writes the Watcher's updates (JobEvent messages) one at a time until a final state.
class WatchReactor : public grpc::ServerWriteReactor<grpc::ByteBuffer> {
 public:
  // The state shared with the Watcher's notify callback, which may outlive the reactor.
  struct Link {
    std::mutex mu;
    WatchReactor* reactor = nullptr;
  };

  WatchReactor(JobService* service, int64_t job_id) : service_(service), job_id_(job_id), link_(std::make_shared<Link>()) {
    link_->reactor = this;
  }

  std::function<void()> Notifier() {
    std::weak_ptr<Link> weak = link_;
    return [weak] {
      std::shared_ptr<Link> link = weak.lock();
      if (!link) return;
      std::unique_lock<std::mutex> lock(link->mu);
      if (link->reactor != nullptr) link->reactor->PumpLocked(lock);
    };
  }

  void Attach(std::shared_ptr<Watcher> w) {
    std::unique_lock<std::mutex> lock(link_->mu);
    watcher_ = std::move(w);
    PumpLocked(lock);
  }

  void Fail(const grpc::Status& st) {
    std::unique_lock<std::mutex> lock(link_->mu);
    finished_ = true;
    lock.unlock();
    Finish(st);
  }

  void OnWriteDone(bool ok) override {
    std::unique_lock<std::mutex> lock(link_->mu);
    writing_ = false;
    if (!ok || cancelled_) {
      FinishLocked(lock, grpc::Status(grpc::StatusCode::CANCELLED, "watch ended by the client"));
      return;
    }
    if (final_sent_) {
      FinishLocked(lock, grpc::Status::OK);
      return;
    }
    PumpLocked(lock);
  }

  void OnCancel() override {
    std::unique_lock<std::mutex> lock(link_->mu);
    cancelled_ = true;
    if (!writing_) FinishLocked(lock, grpc::Status(grpc::StatusCode::CANCELLED, "watch ended by the client"));
  }

  void OnDone() override {
    {
      std::lock_guard<std::mutex> lock(link_->mu);
      link_->reactor = nullptr;
    }
    if (watcher_) service_->Unwatch(job_id_, watcher_.get());
    delete this;
  }

 private:
  // Starts the next write when none is in flight. Called with link_->mu held; releases it before
  // calling into gRPC.
  void PumpLocked(std::unique_lock<std::mutex>& lock) {
    if (writing_ || finished_ || !watcher_) return;
    JobUpdate u;
    if (watcher_->Pop(&u)) {
      v1::JobEvent event;
      UpdateToProto(u, &event);
      if (ServiceStatus st = SerializeResponse(event, &message_); !st.ok()) {
        FinishLocked(lock, ToGrpcStatus(st));
        return;
      }
      final_sent_ = u.final();
      writing_ = true;
      lock.unlock();
      StartWrite(&message_);
      return;
    }
    if (watcher_->user_removed())
      FinishLocked(lock, grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "your user was removed; the watch is closed"));
    else if (watcher_->closed())
      FinishLocked(lock, grpc::Status(grpc::StatusCode::UNAVAILABLE, "mudcrackd is shutting down"));
  }

  void FinishLocked(std::unique_lock<std::mutex>& lock, const grpc::Status& st) {
    if (finished_) return;
    finished_ = true;
    lock.unlock();
    Finish(st);
  }

  JobService* service_;
  int64_t job_id_;
  std::shared_ptr<Link> link_;
  std::shared_ptr<Watcher> watcher_;
  grpc::ByteBuffer message_;  // the JobEvent being written
  bool writing_ = false;
  bool finished_ = false;
  bool final_sent_ = false;
  bool cancelled_ = false;
};

// Streams one artefact in chunks (ArtefactChunk messages).
class DownloadReactor : public grpc::ServerWriteReactor<grpc::ByteBuffer> {
 public:
  DownloadReactor() = default;

  void Start(std::unique_ptr<ArtefactFile> file, int64_t offset, int chunk) {
    file_ = std::move(file);
    offset_ = offset;
    chunk_ = chunk;
    total_ = file_->size();
    Next();
  }

  void OnWriteDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "download ended by the client"));
      return;
    }
    Next();
  }

  void OnDone() override { delete this; }

 private:
  void Next() {
    if (offset_ >= total_ && sent_any_) {
      Finish(grpc::Status::OK);
      return;
    }
    std::string data;
    size_t want = static_cast<size_t>(std::min<int64_t>(chunk_, total_ - offset_));
    ServiceStatus st = file_->Read(offset_, want, &data);
    if (!st.ok()) {
      Finish(ToGrpcStatus(st));
      return;
    }
    msg_.set_offset(offset_);
    msg_.set_total_bytes(total_);
    offset_ += static_cast<int64_t>(data.size());
    if (data.empty()) offset_ = total_;  // the file shrank: end here
    *msg_.mutable_data() = std::move(data);
    sent_any_ = true;
    if (ServiceStatus sst = SerializeResponse(msg_, &message_); !sst.ok()) {
      Finish(ToGrpcStatus(sst));
      return;
    }
    StartWrite(&message_);
  }

  std::unique_ptr<ArtefactFile> file_;
  int64_t offset_ = 0;
  int64_t total_ = 0;
  int chunk_ = kDefaultChunk;
  bool sent_any_ = false;
  v1::ArtefactChunk msg_;
  grpc::ByteBuffer message_;  // msg_ serialized, being written
};

}  // namespace

ServiceStatus SimulationServiceImpl::Begin(grpc::CallbackServerContext* ctx, User* user) const {
  if (shutting_down_) return ServiceStatus::Error(ErrorCode::kUnavailable, "mudcrackd is shutting down");
  const auto& md = ctx->client_metadata();
  auto it = md.find("authorization");
  std::string_view value;
  if (it != md.end()) value = std::string_view(it->second.data(), it->second.size());
  return service_->Authenticate(value, user);
}

ServiceStatus SimulationServiceImpl::HandleSubmitJob(grpc::CallbackServerContext* ctx, const v1::SubmitJobRequest* req,
                                                     v1::Job* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  if (!st.ok()) return st;
  SubmitArgs args;
  st = ResolveSubmit(*req, &args.spec);
  if (!st.ok()) {
    spdlog::info("submit by {} refused: {}", user.name, st.message);
    return st;
  }
  args.name = req->name();
  args.priority = req->priority();
  args.request_id = req->request_id();
  JobRecord job;
  st = service_->Submit(user, std::move(args), &job);
  if (!st.ok()) {
    spdlog::info("submit by {} refused: {}", user.name, st.ToString());
    return st;
  }
  JobToProto(job, resp);
  return st;
}

grpc::ServerUnaryReactor* SimulationServiceImpl::SubmitJob(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                                           grpc::ByteBuffer* out) {
  return Unary<v1::SubmitJobRequest, v1::Job>(
      ctx, in, out, [&](const v1::SubmitJobRequest* req, v1::Job* resp) { return HandleSubmitJob(ctx, req, resp); });
}

ServiceStatus SimulationServiceImpl::HandleGetJob(grpc::CallbackServerContext* ctx, const v1::GetJobRequest* req,
                                                  v1::Job* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  int64_t id = 0;
  if (st.ok()) st = JobService::ParseJobId(req->job_id(), "job_id", &id);
  JobRecord job;
  if (st.ok()) st = service_->Get(user, id, &job);
  if (st.ok()) JobToProto(job, resp);
  return st;
}

grpc::ServerUnaryReactor* SimulationServiceImpl::GetJob(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                                        grpc::ByteBuffer* out) {
  return Unary<v1::GetJobRequest, v1::Job>(
      ctx, in, out, [&](const v1::GetJobRequest* req, v1::Job* resp) { return HandleGetJob(ctx, req, resp); });
}

ServiceStatus SimulationServiceImpl::HandleListJobs(grpc::CallbackServerContext* ctx, const v1::ListJobsRequest* req,
                                                    v1::ListJobsResponse* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  if (!st.ok()) return st;
  ListArgs args;
  for (int k = 0; k < req->states_size(); ++k) {
    JobState s;
    if (!StateFromProto(req->states(k), &s))
      return ServiceStatus::BadField("states[" + std::to_string(k) + "]",
                                     "must be one of QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED");
    args.states.push_back(s);
  }
  args.owner = req->owner();
  args.all_users = req->all_users();
  args.page_size = req->page_size();
  args.page_token = req->page_token();
  ListResult result;
  st = service_->List(user, args, &result);
  if (!st.ok()) return st;
  for (const JobRecord& j : result.jobs) JobToProto(j, resp->add_jobs());
  resp->set_next_page_token(result.next_page_token);
  resp->set_total_size(static_cast<int32_t>(result.total));
  return st;
}

grpc::ServerUnaryReactor* SimulationServiceImpl::ListJobs(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                                          grpc::ByteBuffer* out) {
  return Unary<v1::ListJobsRequest, v1::ListJobsResponse>(
      ctx, in, out,
      [&](const v1::ListJobsRequest* req, v1::ListJobsResponse* resp) { return HandleListJobs(ctx, req, resp); });
}

ServiceStatus SimulationServiceImpl::HandleCancelJob(grpc::CallbackServerContext* ctx, const v1::CancelJobRequest* req,
                                                     v1::Job* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  int64_t id = 0;
  if (st.ok()) st = JobService::ParseJobId(req->job_id(), "job_id", &id);
  JobRecord job;
  if (st.ok()) st = service_->Cancel(user, id, &job);
  if (st.ok()) JobToProto(job, resp);
  return st;
}

grpc::ServerUnaryReactor* SimulationServiceImpl::CancelJob(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                                           grpc::ByteBuffer* out) {
  return Unary<v1::CancelJobRequest, v1::Job>(
      ctx, in, out, [&](const v1::CancelJobRequest* req, v1::Job* resp) { return HandleCancelJob(ctx, req, resp); });
}

grpc::ServerWriteReactor<grpc::ByteBuffer>* SimulationServiceImpl::WatchJob(grpc::CallbackServerContext* ctx,
                                                                           const grpc::ByteBuffer* in) {
  v1::WatchJobRequest request;
  const v1::WatchJobRequest* req = &request;
  ServiceStatus st = ParseRequest(in, &request);
  User user;
  if (st.ok()) st = Begin(ctx, &user);
  int64_t id = 0;
  if (st.ok()) st = JobService::ParseJobId(req->job_id(), "job_id", &id);
  auto* reactor = new WatchReactor(service_, id);
  if (!st.ok()) {
    reactor->Fail(ToGrpcStatus(st));
    return reactor;
  }
  std::shared_ptr<Watcher> watcher;
  st = service_->Watch(user, id, req->resume_after_seq(), reactor->Notifier(), &watcher);
  if (!st.ok()) {
    reactor->Fail(ToGrpcStatus(st));
    return reactor;
  }
  reactor->Attach(std::move(watcher));
  return reactor;
}

ServiceStatus SimulationServiceImpl::HandleGetResults(grpc::CallbackServerContext* ctx,
                                                      const v1::GetResultsRequest* req, v1::GetResultsResponse* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  int64_t id = 0;
  if (st.ok()) st = JobService::ParseJobId(req->job_id(), "job_id", &id);
  JobResults results;
  std::vector<ArtefactInfo> artefacts;
  if (st.ok()) st = service_->Results(user, id, ResultsArgs{req->max_points(), req->max_breaks()}, &results);
  if (st.ok()) st = service_->Artefacts(user, id, &artefacts);
  if (st.ok()) ResultsToProto(results, artefacts, resp);
  return st;
}

grpc::ServerUnaryReactor* SimulationServiceImpl::GetResults(grpc::CallbackServerContext* ctx,
                                                            const grpc::ByteBuffer* in, grpc::ByteBuffer* out) {
  return Unary<v1::GetResultsRequest, v1::GetResultsResponse>(
      ctx, in, out,
      [&](const v1::GetResultsRequest* req, v1::GetResultsResponse* resp) { return HandleGetResults(ctx, req, resp); });
}

ServiceStatus SimulationServiceImpl::HandleListArtefacts(grpc::CallbackServerContext* ctx,
                                                         const v1::ListArtefactsRequest* req,
                                                         v1::ListArtefactsResponse* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  int64_t id = 0;
  if (st.ok()) st = JobService::ParseJobId(req->job_id(), "job_id", &id);
  std::vector<ArtefactInfo> artefacts;
  if (st.ok()) st = service_->Artefacts(user, id, &artefacts);
  if (st.ok())
    for (const ArtefactInfo& a : artefacts) ArtefactToProto(a, resp->add_artefacts());
  return st;
}

grpc::ServerUnaryReactor* SimulationServiceImpl::ListArtefacts(grpc::CallbackServerContext* ctx,
                                                               const grpc::ByteBuffer* in, grpc::ByteBuffer* out) {
  return Unary<v1::ListArtefactsRequest, v1::ListArtefactsResponse>(
      ctx, in, out, [&](const v1::ListArtefactsRequest* req, v1::ListArtefactsResponse* resp) {
        return HandleListArtefacts(ctx, req, resp);
      });
}

grpc::ServerWriteReactor<grpc::ByteBuffer>* SimulationServiceImpl::DownloadArtefact(grpc::CallbackServerContext* ctx,
                                                                                   const grpc::ByteBuffer* in) {
  auto* reactor = new DownloadReactor();
  v1::DownloadArtefactRequest request;
  const v1::DownloadArtefactRequest* req = &request;
  ServiceStatus st = ParseRequest(in, &request);
  User user;
  if (st.ok()) st = Begin(ctx, &user);
  int64_t id = 0;
  if (st.ok()) st = JobService::ParseJobId(req->job_id(), "job_id", &id);
  int chunk = req->chunk_bytes() == 0 ? kDefaultChunk : req->chunk_bytes();
  if (st.ok() && (chunk < kMinChunk || chunk > kMaxChunk))
    st = ServiceStatus::BadField("chunk_bytes", "must be 0 or in " + std::to_string(kMinChunk) + " … " +
                                                    std::to_string(kMaxChunk) + " (got " + std::to_string(chunk) + ")");
  auto file = std::make_unique<ArtefactFile>();
  if (st.ok()) st = service_->OpenArtefact(user, id, req->name(), file.get());
  if (st.ok() && (req->offset() < 0 || req->offset() > file->size()))
    st = ServiceStatus::BadField("offset", "must be in 0 … " + std::to_string(file->size()) + " (the file's size; got " +
                                               std::to_string(req->offset()) + ")");
  if (!st.ok()) {
    reactor->Finish(ToGrpcStatus(st));
    return reactor;
  }
  reactor->Start(std::move(file), req->offset(), chunk);
  return reactor;
}

ServiceStatus SimulationServiceImpl::HandleGetServerInfo(grpc::CallbackServerContext* ctx,
                                                         const v1::GetServerInfoRequest* req, v1::ServerInfo* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  if (!st.ok()) return st;
  const ServiceLimits& l = service_->limits();
  ServerCounts counts;
  st = service_->Counts(&counts);
  if (!st.ok()) return st;
  resp->set_version(MUDCRACK_VERSION);
  resp->set_user(user.name);
  resp->set_admin(user.admin);
  resp->set_workers(l.workers);
  resp->set_cores(l.cores);
  resp->set_default_engine_threads(l.default_engine_threads);
  resp->set_max_queued_per_user(l.max_queued_per_user);
  resp->set_max_running_per_user(l.max_running_per_user);
  resp->set_max_particles(l.max_particles);
  resp->set_max_wall_s(l.max_wall_s);
  resp->set_queued(counts.scheduler.queued);
  resp->set_running(counts.scheduler.running);
  resp->set_executor(service_->limits().executor);
  return st;
}

grpc::ServerUnaryReactor* SimulationServiceImpl::GetServerInfo(grpc::CallbackServerContext* ctx,
                                                               const grpc::ByteBuffer* in, grpc::ByteBuffer* out) {
  return Unary<v1::GetServerInfoRequest, v1::ServerInfo>(
      ctx, in, out,
      [&](const v1::GetServerInfoRequest* req, v1::ServerInfo* resp) { return HandleGetServerInfo(ctx, req, resp); });
}

// --- studies

namespace {

ServiceStatus PlanFromProto(const v1::SubmitStudyRequest& req, StudyPlan* plan) {
  switch (req.plan_case()) {
    case v1::SubmitStudyRequest::kEnsemble:
      plan->kind = StudyPlan::Kind::kEnsemble;
      plan->members = req.ensemble().members();
      plan->has_first_seed = req.ensemble().has_first_seed();
      plan->first_seed = req.ensemble().first_seed();
      return ServiceStatus::Ok();
    case v1::SubmitStudyRequest::kSweep:
      plan->kind = StudyPlan::Kind::kSweep;
      for (const v1::SweepAxis& a : req.sweep().axes())
        plan->axes.push_back(SweepAxis{a.field(), std::vector<std::string>(a.values().begin(), a.values().end())});
      return ServiceStatus::Ok();
    case v1::SubmitStudyRequest::kSpeedVsError: {
      const v1::SpeedVsErrorPlan& p = req.speed_vs_error();
      plan->kind = StudyPlan::Kind::kSpeedVsError;
      plan->reference.assign(p.reference().begin(), p.reference().end());
      for (const v1::SpeedVsErrorVariant& v : p.variants())
        plan->variants.push_back({v.name(), std::vector<std::string>(v.overrides().begin(), v.overrides().end())});
      plan->seeds.assign(p.seeds().begin(), p.seeds().end());
      plan->has_at_w = p.has_at_w_pct();
      plan->at_w_pct = p.at_w_pct();
      plan->score_metrics.assign(p.score_metrics().begin(), p.score_metrics().end());
      return ServiceStatus::Ok();
    }
    case v1::SubmitStudyRequest::kCalibration: {
      plan->kind = StudyPlan::Kind::kCalibration;
      const v1::CalibrationPlan& c = req.calibration();
      if (c.spec_source_case() == v1::CalibrationPlan::kSpecJson) {
        plan->calibration_json = c.spec_json();
      } else if (c.spec_source_case() == v1::CalibrationPlan::kSpec) {
        google::protobuf::util::JsonPrintOptions o;
        o.preserve_proto_field_names = true;  // the spec file's names (table_scale, first_seed, …)
        if (!google::protobuf::util::MessageToJsonString(c.spec(), &plan->calibration_json, o).ok())
          return ServiceStatus::BadField("calibration.spec", "cannot be read as a calibration spec");
      } else {
        return ServiceStatus::BadField("calibration", "one of spec or spec_json (a `mudcrack calibrate` spec) is required");
      }
      if (req.source_case() != v1::SubmitStudyRequest::SOURCE_NOT_SET || req.overrides_size() > 0)
        return ServiceStatus::BadField(req.overrides_size() > 0 ? "overrides" : "source",
                                       "a calibration's experiments name their cases and overrides: leave the base "
                                       "case (case, case_json, preset) and overrides unset");
      return ServiceStatus::Ok();
    }
    case v1::SubmitStudyRequest::PLAN_NOT_SET: break;
  }
  return ServiceStatus::BadField("plan", "one of ensemble, sweep, speed_vs_error or calibration is required");
}

}  // namespace

ServiceStatus SimulationServiceImpl::HandleSubmitStudy(grpc::CallbackServerContext* ctx, const v1::SubmitStudyRequest* req,
                                                       v1::Study* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  if (!st.ok()) return st;
  StudySubmitArgs args;
  if (!(st = PlanFromProto(*req, &args.plan)).ok()) return st;
  if (args.plan.kind != StudyPlan::Kind::kCalibration && !(st = ResolveSubmit(*req, &args.base)).ok()) return st;
  args.name = req->name();
  args.priority = req->priority();
  args.request_id = req->request_id();
  args.slurm = SlurmNarrowing{req->slurm().partition(), req->slurm().account(), req->slurm().time_limit_min(),
                              req->slurm().cores_per_run()};
  StudyView view;
  st = studies_->Submit(user, std::move(args), &view);
  if (!st.ok()) {
    spdlog::info("study submit by {} refused: {}", user.name, st.ToString());
    return st;
  }
  StudyToProto(view, true, resp);
  return st;
}
grpc::ServerUnaryReactor* SimulationServiceImpl::SubmitStudy(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                                             grpc::ByteBuffer* out) {
  return Unary<v1::SubmitStudyRequest, v1::Study>(
      ctx, in, out, [&](const v1::SubmitStudyRequest* req, v1::Study* resp) { return HandleSubmitStudy(ctx, req, resp); });
}
ServiceStatus SimulationServiceImpl::HandleStudy(grpc::CallbackServerContext* ctx, const std::string& study_id, bool cancel,
                                                 v1::Study* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  int64_t id = 0;
  if (st.ok()) st = JobService::ParseJobId(study_id, "study_id", &id);
  StudyView view;
  if (st.ok()) st = cancel ? studies_->Cancel(user, id, &view) : studies_->Get(user, id, &view);
  if (st.ok()) StudyToProto(view, true, resp);
  return st;
}
grpc::ServerUnaryReactor* SimulationServiceImpl::GetStudy(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                                          grpc::ByteBuffer* out) {
  return Unary<v1::GetStudyRequest, v1::Study>(ctx, in, out, [&](const v1::GetStudyRequest* req, v1::Study* resp) {
    return HandleStudy(ctx, req->study_id(), false, resp);
  });
}
grpc::ServerUnaryReactor* SimulationServiceImpl::CancelStudy(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                                             grpc::ByteBuffer* out) {
  return Unary<v1::CancelStudyRequest, v1::Study>(ctx, in, out, [&](const v1::CancelStudyRequest* req, v1::Study* resp) {
    return HandleStudy(ctx, req->study_id(), true, resp);
  });
}
ServiceStatus SimulationServiceImpl::HandleListStudies(grpc::CallbackServerContext* ctx, const v1::ListStudiesRequest* req,
                                                       v1::ListStudiesResponse* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  std::vector<StudyView> views;
  if (st.ok()) st = studies_->List(user, req->all_users(), req->page_size(), &views);
  if (st.ok())
    for (const StudyView& v : views) StudyToProto(v, false, resp->add_studies());
  return st;
}
grpc::ServerUnaryReactor* SimulationServiceImpl::ListStudies(grpc::CallbackServerContext* ctx, const grpc::ByteBuffer* in,
                                                             grpc::ByteBuffer* out) {
  return Unary<v1::ListStudiesRequest, v1::ListStudiesResponse>(
      ctx, in, out,
      [&](const v1::ListStudiesRequest* req, v1::ListStudiesResponse* resp) { return HandleListStudies(ctx, req, resp); });
}
ServiceStatus SimulationServiceImpl::HandleGetStudyResults(grpc::CallbackServerContext* ctx,
                                                           const v1::GetStudyResultsRequest* req,
                                                           v1::GetStudyResultsResponse* resp) {
  User user;
  ServiceStatus st = Begin(ctx, &user);
  int64_t id = 0;
  if (st.ok()) st = JobService::ParseJobId(req->study_id(), "study_id", &id);
  StudyView view;
  StudyTable table;
  if (st.ok()) st = studies_->Results(user, id, &view, &table);
  if (st.ok()) StudyResultsToProto(view, table, resp);
  return st;
}
grpc::ServerUnaryReactor* SimulationServiceImpl::GetStudyResults(grpc::CallbackServerContext* ctx,
                                                                 const grpc::ByteBuffer* in, grpc::ByteBuffer* out) {
  return Unary<v1::GetStudyResultsRequest, v1::GetStudyResultsResponse>(
      ctx, in, out, [&](const v1::GetStudyResultsRequest* req, v1::GetStudyResultsResponse* resp) {
        return HandleGetStudyResults(ctx, req, resp);
      });
}

}  // namespace mudcrack::server
