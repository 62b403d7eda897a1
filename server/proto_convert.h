// Domain records (SI units) → mudcrack.v1 messages (the lab's units: h, %, mm, mL), shared by the gRPC
// adapter and the HTTP endpoint. Protobuf messages only; no gRPC.
#ifndef MUDCRACK_SERVER_PROTO_CONVERT_H_
#define MUDCRACK_SERVER_PROTO_CONVERT_H_

#include <vector>

#include "job_service.h"
#include "job_types.h"
#include "mudcrack/v1/job.pb.h"
#include "mudcrack/v1/results.pb.h"
#include "mudcrack/v1/simulation_service.pb.h"
#include "mudcrack/v1/study.pb.h"
#include "study_service.h"

namespace mudcrack::server {

// The google.rpc.Code (= grpc::StatusCode) number of a domain code.
int RpcCode(ErrorCode c);

v1::JobState StateToProto(JobState s);
// False for JOB_STATE_UNSPECIFIED and unknown values.
bool StateFromProto(int s, JobState* out);

void JobToProto(const JobRecord& j, v1::Job* out);
void UpdateToProto(const JobUpdate& u, v1::JobEvent* out);
void SampleToProto(const Sample& s, v1::TimeSeriesPoint* out);
void BreakToProto(const BreakEvent& e, int64_t index, v1::BreakEvent* out);
void RiseToProto(const BlockRise& r, v1::BlockRise* out);
void CrackHistoryToProto(const CrackHistory& h, v1::CrackHistory* out);
void CracksToProto(const CrackStats& c, v1::CrackStatistics* out);
void SummaryToProto(const RunSummary& s, v1::Summary* out);
void ArtefactToProto(const ArtefactInfo& a, v1::Artefact* out);
void ResultsToProto(const JobResults& r, const std::vector<ArtefactInfo>& artefacts, v1::GetResultsResponse* out);
// A study, its counts and (with_children) each child's job.
void CalibrationProgressToProto(const CalibrationState& s, v1::CalibrationProgress* out);
void StudyToProto(const StudyView& v, bool with_children, v1::Study* out);
void StudyResultsToProto(const StudyView& v, const StudyTable& t, v1::GetStudyResultsResponse* out);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_PROTO_CONVERT_H_
