// MetadataStore: studies — a study and all its children inserted in one synced transaction (idempotent
// by request id), children added to a growing study (a calibration's evaluations), reading a study and
// its children, the cancel mark, a calibration's progress, and a job's executor handle (contract in
// metadata_store.h).
#include "metadata_store.h"

#include "store_rows.h"

namespace mudcrack::server {

using sql::FullSync;
using sql::InsertJobRow;
using sql::Internal;
using sql::kJobColumns;
using sql::ReadJob;
using sql::Stmt;
using sql::StoreError;
using sql::WriteTxn;

namespace {

constexpr const char* kStudyColumns =
    "id, owner, name, COALESCE(request_id, ''), kind, plan_json, base_case_json, submit_ms, cancel_requested, "
    "slurm_partition, slurm_account, slurm_time_limit_min, slurm_cores_per_run, children, progress_json";

StudyRecord ReadStudy(const Stmt& s) {
  StudyRecord r;
  int c = 0;
  r.id = s.Int(c++);
  r.owner = s.Text(c++);
  r.name = s.Text(c++);
  r.request_id = s.Text(c++);
  r.kind = s.Text(c++);
  r.plan_json = s.Text(c++);
  r.base_case_json = s.Text(c++);
  r.submit_ms = s.Int(c++);
  r.cancel_requested = s.Int(c++) != 0;
  r.slurm.partition = s.Text(c++);
  r.slurm.account = s.Text(c++);
  r.slurm.time_limit_min = static_cast<int>(s.Int(c++));
  r.slurm.cores_per_run = static_cast<int>(s.Int(c++));
  r.children = static_cast<int>(s.Int(c++));
  r.progress_json = s.Text(c++);
  return r;
}

}  // namespace

ServiceStatus MetadataStore::InsertStudy(StudyRecord* study, std::vector<JobRecord>* children, bool* existed) {
  std::lock_guard<std::mutex> lock(write_mu_);
  *existed = false;
  try {
    FullSync full(writer_);  // an accepted study survives a power cut, as an accepted job does
    WriteTxn txn(writer_);
    if (!study->request_id.empty()) {
      Stmt q(writer_, (std::string("SELECT ") + kStudyColumns + " FROM studies WHERE owner = ? AND request_id = ?").c_str());
      q.Bind(1, study->owner).Bind(2, study->request_id);
      if (q.Step()) {
        *study = ReadStudy(q);
        *existed = true;
        return ServiceStatus::Ok();
      }
    }
    study->submit_ms = NowMs();
    study->children = static_cast<int>(children->size());
    Stmt s(writer_,
           "INSERT INTO studies(owner, name, request_id, kind, plan_json, base_case_json, submit_ms, slurm_partition, "
           "slurm_account, slurm_time_limit_min, slurm_cores_per_run, children, progress_json) "
           "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
    s.Bind(1, study->owner).Bind(2, study->name);
    if (study->request_id.empty()) s.BindNull(3); else s.Bind(3, study->request_id);
    s.Bind(4, study->kind).Bind(5, study->plan_json).Bind(6, study->base_case_json).Bind(7, study->submit_ms);
    s.Bind(8, study->slurm.partition).Bind(9, study->slurm.account).Bind(10, study->slurm.time_limit_min);
    s.Bind(11, study->slurm.cores_per_run).Bind(12, study->children).Bind(13, study->progress_json);
    if (!s.Step()) throw StoreError("insert study");
    study->id = s.Int(0);
    s.Reset();
    for (size_t k = 0; k < children->size(); ++k) {
      JobRecord& child = (*children)[k];
      child.study_id = study->id;
      child.study_index = static_cast<int>(k);
      InsertJobRow(writer_, &child);
    }
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::GetStudy(int64_t id, StudyRecord* out) {
  return Read([&] {
    Stmt s(reader_, (std::string("SELECT ") + kStudyColumns + " FROM studies WHERE id = ?").c_str());
    s.Bind(1, id);
    if (!s.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "study " + std::to_string(id) + " not found");
    *out = ReadStudy(s);
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::ListStudies(const std::string& owner, int limit, std::vector<StudyRecord>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_, (std::string("SELECT ") + kStudyColumns +
                     " FROM studies WHERE (?1 = '' OR owner = ?1) ORDER BY id DESC LIMIT ?2")
                        .c_str());
    s.Bind(1, owner).Bind(2, limit);
    while (s.Step()) out->push_back(ReadStudy(s));
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::StudyChildren(int64_t study_id, std::vector<JobRecord>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE study_id = ? ORDER BY study_index").c_str());
    s.Bind(1, study_id);
    while (s.Step()) out->push_back(ReadJob(s));
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::StudiesBeingCancelled(std::vector<int64_t>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_,
           "SELECT DISTINCT s.id FROM studies s JOIN jobs j ON j.study_id = s.id "
           "WHERE s.cancel_requested = 1 AND j.state IN (?, ?) ORDER BY s.id");
    s.Bind(1, static_cast<int>(JobState::kQueued)).Bind(2, static_cast<int>(JobState::kRunning));
    while (s.Step()) out->push_back(s.Int(0));
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::SetStudyCancelRequested(int64_t id) {
  return Write([&] {
    Stmt s(writer_, "UPDATE studies SET cancel_requested = 1 WHERE id = ?");
    s.Bind(1, id).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "study " + std::to_string(id) + " not found");
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::AddStudyChildren(int64_t study_id, std::vector<JobRecord>* children) {
  std::lock_guard<std::mutex> lock(write_mu_);
  try {
    FullSync full(writer_);  // as InsertStudy: an accepted child survives a power cut
    WriteTxn txn(writer_);
    for (JobRecord& child : *children) {
      child.study_id = study_id;
      InsertJobRow(writer_, &child);
    }
    Stmt s(writer_, "UPDATE studies SET children = (SELECT COUNT(*) FROM jobs WHERE study_id = ?1) WHERE id = ?1");
    s.Bind(1, study_id).Run();
    if (sqlite3_changes(writer_) == 0) throw StoreError("study " + std::to_string(study_id) + " not found");
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::SetStudyProgress(int64_t id, const std::string& progress_json) {
  return Write([&] {
    Stmt s(writer_, "UPDATE studies SET progress_json = ? WHERE id = ?");
    s.Bind(1, progress_json).Bind(2, id).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "study " + std::to_string(id) + " not found");
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::StudiesOfKind(const std::string& kind, std::vector<StudyRecord>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_, (std::string("SELECT ") + kStudyColumns + " FROM studies WHERE kind = ? ORDER BY id").c_str());
    s.Bind(1, kind);
    while (s.Step()) out->push_back(ReadStudy(s));
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::SetExecutorRef(int64_t id, const std::string& ref) {
  return Write([&] {
    Stmt s(writer_, "UPDATE jobs SET executor_ref = ?, update_ms = ? WHERE id = ?");
    s.Bind(1, ref).Bind(2, NowMs()).Bind(3, id).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " not found");
    return ServiceStatus::Ok();
  });
}

}  // namespace mudcrack::server
