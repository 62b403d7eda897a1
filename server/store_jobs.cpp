// MetadataStore: jobs — insert (idempotent by request id), get, list and count, and the state machine's
// conditional updates (claim, cancel, finish, requeue, crash recovery), plus the run facts kept on the
// job's row (checkpoint, particles, wall time done) (contract in metadata_store.h).
#include "metadata_store.h"

#include "store_rows.h"

namespace mudcrack::server {

using sql::Exec;
using sql::Finite;
using sql::FullSync;
using sql::InsertJobRow;
using sql::InsertLog;
using sql::Internal;
using sql::kJobColumns;
using sql::ReadJob;
using sql::ReadTxn;
using sql::Stmt;
using sql::StoreError;
using sql::WriteTxn;

ServiceStatus MetadataStore::InsertJob(JobRecord* job, bool* existed) {
  std::lock_guard<std::mutex> lock(write_mu_);
  *existed = false;
  try {
    // an accepted job survives even a power cut: this commit is synced to disk (FULL), the others
    // (progress, state changes that a restart can redo) stay NORMAL
    FullSync full(writer_);
    WriteTxn txn(writer_);
    if (!job->request_id.empty()) {
      Stmt q(writer_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE owner = ? AND request_id = ?").c_str());
      q.Bind(1, job->owner).Bind(2, job->request_id);
      if (q.Step()) {
        *job = ReadJob(q);
        *existed = true;
        return ServiceStatus::Ok();
      }
    }
    InsertJobRow(writer_, job);
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::GetJob(int64_t id, JobRecord* out) {
  return Read([&] {
    Stmt s(reader_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?").c_str());
    s.Bind(1, id);
    if (!s.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " not found");
    *out = ReadJob(s);
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::ListJobs(const JobFilter& f, std::vector<JobRecord>* out, int64_t* total) {
  out->clear();
  return Read([&] {
    std::string where = " WHERE 1";
    if (!f.owner.empty()) where += " AND owner = ?1";
    if (!f.states.empty()) {
      where += " AND state IN (";
      for (size_t k = 0; k < f.states.size(); ++k)
      {
        if (k > 0) where += ',';
        where += std::to_string(static_cast<int>(f.states[k]));
      }
      where += ")";
    }
    ReadTxn txn(reader_);
    {
      Stmt c(reader_, ("SELECT COUNT(*) FROM jobs" + where).c_str());
      if (!f.owner.empty()) c.Bind(1, f.owner);
      *total = c.Step() ? c.Int(0) : 0;
    }
    std::string page = where;
    if (f.before_id > 0) page += " AND id < ?2";
    Stmt s(reader_, (std::string("SELECT ") + kJobColumns + " FROM jobs" + page + " ORDER BY id DESC LIMIT ?3").c_str());
    if (!f.owner.empty()) s.Bind(1, f.owner);
    if (f.before_id > 0) s.Bind(2, f.before_id);
    s.Bind(3, f.limit);
    while (s.Step()) out->push_back(ReadJob(s));
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::JobsInState(JobState state, std::vector<JobRecord>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE state = ? ORDER BY id").c_str());
    s.Bind(1, static_cast<int>(state));
    while (s.Step()) out->push_back(ReadJob(s));
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::CountByState(std::map<JobState, int64_t>* out) {
  out->clear();
  return Read([&] {
    Stmt s(reader_, "SELECT state, COUNT(*) FROM jobs GROUP BY state");
    while (s.Step()) (*out)[static_cast<JobState>(s.Int(0))] = s.Int(1);
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::CountJobs(const std::string& owner, JobState state, int64_t* n) {
  return Read([&] {
    Stmt s(reader_, "SELECT COUNT(*) FROM jobs WHERE owner = ? AND state = ?");
    s.Bind(1, owner).Bind(2, static_cast<int>(state));
    *n = s.Step() ? s.Int(0) : 0;
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::MarkRunning(int64_t id, uint64_t boot_id, bool* applied) {
  return Write([&] {
    int64_t now = NowMs();
    Stmt s(writer_,
           "UPDATE jobs SET state = ?, attempts = attempts + 1, start_ms = ?, update_ms = ?, boot_id = ? "
           "WHERE id = ? AND state = ?");
    s.Bind(1, static_cast<int>(JobState::kRunning)).Bind(2, now).Bind(3, now).Bind(4, static_cast<int64_t>(boot_id));
    s.Bind(5, id).Bind(6, static_cast<int>(JobState::kQueued)).Run();
    *applied = sqlite3_changes(writer_) > 0;
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::CancelIfQueued(int64_t id, const std::string& message, bool* applied) {
  return Write([&] {
    int64_t now = NowMs();
    Stmt s(writer_,
           "UPDATE jobs SET state = ?, end_ms = ?, update_ms = ?, error_code = ?, error_message = ?, cancel_requested = 1 "
           "WHERE id = ? AND state = ?");
    s.Bind(1, static_cast<int>(JobState::kCancelled)).Bind(2, now).Bind(3, now);
    s.Bind(4, static_cast<int>(ErrorCode::kCancelled)).Bind(5, message).Bind(6, id);
    s.Bind(7, static_cast<int>(JobState::kQueued)).Run();
    *applied = sqlite3_changes(writer_) > 0;
    if (*applied) InsertLog(writer_, id, "finished", message);
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::SetCancelRequested(int64_t id) {
  return Write([&] {
    Stmt s(writer_, "UPDATE jobs SET cancel_requested = 1, update_ms = ? WHERE id = ?");
    s.Bind(1, NowMs()).Bind(2, id).Run();
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::FinishJob(int64_t id, JobState state, ErrorCode code, const std::string& message,
                                       const RunSummary* summary) {
  return Write([&] {
    int64_t now = NowMs();
    Stmt s(writer_, "UPDATE jobs SET state = ?, end_ms = ?, update_ms = ?, error_code = ?, error_message = ? WHERE id = ?");
    s.Bind(1, static_cast<int>(state)).Bind(2, now).Bind(3, now).Bind(4, static_cast<int>(code)).Bind(5, message);
    s.Bind(6, id).Run();
    if (sqlite3_changes(writer_) == 0) return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " not found");
    if (summary != nullptr) {
      Stmt u(writer_,
             "INSERT OR REPLACE INTO summaries(job_id, time, w_mean, ss, sb, blocks, cif, wall, mech, hyd, particles, bonds, "
             "status) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      u.Bind(1, id).Bind(2, Finite(summary->time)).Bind(3, Finite(summary->w_mean)).Bind(4, summary->microcracks_soil_soil);
      u.Bind(5, summary->microcracks_soil_boundary).Bind(6, summary->blocks).Bind(7, Finite(summary->crack_intensity));
      u.Bind(8, Finite(summary->wall_seconds)).Bind(9, summary->mechanical_steps).Bind(10, summary->hydraulic_steps);
      u.Bind(11, summary->particles).Bind(12, summary->bonds).Bind(13, summary->status).Run();
      Stmt b(writer_, "UPDATE jobs SET stopped_by = ? WHERE id = ?");
      b.Bind(1, summary->stopped_by).Bind(2, id).Run();
    }
    InsertLog(writer_, id, "finished", std::string(JobStateName(state)) + (message.empty() ? "" : ": " + message));
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::RequeueJob(int64_t id, double wall_total_s) {
  return Write([&] {
    Stmt s(writer_, "UPDATE jobs SET state = ?, update_ms = ?, wall_done = ? WHERE id = ? AND state = ?");
    s.Bind(1, static_cast<int>(JobState::kQueued)).Bind(2, NowMs()).Bind(3, Finite(wall_total_s)).Bind(4, id);
    s.Bind(5, static_cast<int>(JobState::kRunning)).Run();
    InsertLog(writer_, id, "interrupted", "the daemon stopped; the job goes back to the queue");
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::RecoverInterrupted(int max_crashes, std::vector<int64_t>* requeued,
                                                std::vector<int64_t>* ended) {
  std::lock_guard<std::mutex> lock(write_mu_);
  requeued->clear();
  ended->clear();
  try {
    WriteTxn txn(writer_);
    struct Row {
      int64_t id;
      int crashes;
      bool cancel;
      std::string checkpoint;
      double checkpoint_time;
    };
    std::vector<Row> rows;
    {
      Stmt q(writer_, "SELECT id, crashes, cancel_requested, checkpoint, checkpoint_time FROM jobs WHERE state = ?");
      q.Bind(1, static_cast<int>(JobState::kRunning));
      while (q.Step())
        rows.push_back({q.Int(0), static_cast<int>(q.Int(1)), q.Int(2) != 0, q.Text(3), q.Real(4)});
    }
    int64_t now = NowMs();
    for (const Row& r : rows) {
      if (r.cancel || r.crashes + 1 >= max_crashes) {
        bool cancel = r.cancel;
        std::string msg = cancel ? "cancelled (the daemon stopped while the job was being cancelled)"
                                 : "the daemon was interrupted " + std::to_string(r.crashes + 1) +
                                       " times while running this job; giving up";
        Stmt u(writer_,
               "UPDATE jobs SET state = ?, crashes = crashes + 1, end_ms = ?, update_ms = ?, error_code = ?, "
               "error_message = ? WHERE id = ?");
        u.Bind(1, static_cast<int>(cancel ? JobState::kCancelled : JobState::kFailed)).Bind(2, now).Bind(3, now);
        u.Bind(4, static_cast<int>(cancel ? ErrorCode::kCancelled : ErrorCode::kInternal)).Bind(5, msg).Bind(6, r.id).Run();
        InsertLog(writer_, r.id, "finished", msg);
        ended->push_back(r.id);
      } else {
        Stmt u(writer_,
               "UPDATE jobs SET state = ?, crashes = crashes + 1, update_ms = ?, wall_done = MAX(wall_done, p_wall) "
               "WHERE id = ?");
        u.Bind(1, static_cast<int>(JobState::kQueued)).Bind(2, now).Bind(3, r.id).Run();
        InsertLog(writer_, r.id, "recovered",
                  r.checkpoint.empty() ? "the daemon stopped while the job ran; it reruns from the start"
                                       : "the daemon stopped while the job ran; it resumes from its checkpoint at t = " +
                                             std::to_string(r.checkpoint_time / 3600.0) + " h");
        requeued->push_back(r.id);
      }
    }
    txn.Commit();
  } catch (const std::exception& e) {
    return Internal(e);
  }
  return ServiceStatus::Ok();
}

ServiceStatus MetadataStore::SetCheckpoint(int64_t id, const std::string& file, double time) {
  return Write([&] {
    Stmt s(writer_, "UPDATE jobs SET checkpoint = ?, checkpoint_time = ? WHERE id = ?");
    s.Bind(1, file).Bind(2, Finite(time)).Bind(3, id).Run();
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::SetParticles(int64_t id, int64_t particles) {
  return Write([&] {
    Stmt s(writer_, "UPDATE jobs SET particles = ? WHERE id = ?");
    s.Bind(1, particles).Bind(2, id).Run();
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::SetWallDone(int64_t id, double wall_s) {
  return Write([&] {
    Stmt s(writer_, "UPDATE jobs SET wall_done = ? WHERE id = ?");
    s.Bind(1, Finite(wall_s)).Bind(2, id).Run();
    return ServiceStatus::Ok();
  });
}

ServiceStatus MetadataStore::GetWallDone(int64_t id, double* wall_s) {
  return Read([&] {
    Stmt s(reader_, "SELECT wall_done FROM jobs WHERE id = ?");
    s.Bind(1, id);
    if (!s.Step()) return ServiceStatus::Error(ErrorCode::kNotFound, "job " + std::to_string(id) + " not found");
    *wall_s = s.Real(0);
    return ServiceStatus::Ok();
  });
}

}  // namespace mudcrack::server
