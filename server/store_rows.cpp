// The metadata store's row helpers (see store_rows.h).
#include "store_rows.h"

#include <cmath>

namespace mudcrack::server::sql {

const char* const kJobColumns =
    "id, owner, name, COALESCE(request_id, ''), scene, preset, case_json, state, priority, threads, particles, "
    "submit_ms, start_ms, end_ms, update_ms, attempts, cancel_requested, checkpoint, checkpoint_time, "
    "p_has, p_fraction, p_time, p_w_mean, p_ss, p_sb, p_blocks, p_cif, p_eta, p_wall, p_mech, p_hyd, p_load, p_disp, "
    "error_code, error_message, p_max_blocks, p_macro_blocks, p_macro_break, p_macro_bond, p_macro_time, p_macro_w, "
    "p_macro_x, p_macro_y, p_macro_z, stopped_by, COALESCE(study_id, 0), study_index, study_label, executor_ref";

JobRecord ReadJob(const Stmt& s) {
  JobRecord j;
  int c = 0;
  j.id = s.Int(c++);
  j.owner = s.Text(c++);
  j.name = s.Text(c++);
  j.request_id = s.Text(c++);
  j.scene = s.Text(c++);
  j.preset = s.Text(c++);
  j.case_json = s.Text(c++);
  j.state = static_cast<JobState>(s.Int(c++));
  j.priority = static_cast<int>(s.Int(c++));
  j.threads = static_cast<int>(s.Int(c++));
  j.particles = s.Int(c++);
  j.submit_ms = s.Int(c++);
  j.start_ms = s.Int(c++);
  j.end_ms = s.Int(c++);
  j.update_ms = s.Int(c++);
  j.attempts = static_cast<int>(s.Int(c++));
  j.cancel_requested = s.Int(c++) != 0;
  j.checkpoint = s.Text(c++);
  j.checkpoint_time = s.Real(c++);
  JobProgress& p = j.progress;
  p.has_sample = s.Int(c++) != 0;
  p.fraction = s.Real(c++);
  p.time = s.Real(c++);
  p.w_mean = s.Real(c++);
  p.microcracks_soil_soil = s.Int(c++);
  p.microcracks_soil_boundary = s.Int(c++);
  p.blocks = s.Int(c++);
  p.crack_intensity = s.Real(c++);
  p.eta_seconds = s.Real(c++);
  p.wall_seconds = s.Real(c++);
  p.mechanical_steps = s.Int(c++);
  p.hydraulic_steps = s.Int(c++);
  p.load = s.Real(c++);
  p.displacement = s.Real(c++);
  j.error_code = static_cast<ErrorCode>(s.Int(c++));
  j.error_message = s.Text(c++);
  p.max_blocks = s.Int(c++);
  BlockRise& r = p.first_macro_crack;
  r.blocks = s.Int(c++);
  r.break_index = s.Int(c++);
  r.bond = static_cast<int32_t>(s.Int(c++));
  r.time = s.Real(c++);
  r.w_mean = s.Real(c++);
  const double x = s.Real(c++), y = s.Real(c++), z = s.Real(c++);
  r.position = Vec3{x, y, z};
  p.has_first_macro_crack = r.blocks > 0;
  j.stopped_by = s.Text(c++);
  j.study_id = s.Int(c++);
  j.study_index = static_cast<int>(s.Int(c++));
  j.study_label = s.Text(c++);
  j.executor_ref = s.Text(c++);
  return j;
}

void InsertJobRow(sqlite3* db, JobRecord* job) {
  int64_t now = NowMs();
  Stmt s(db,
         "INSERT INTO jobs(owner, name, request_id, scene, preset, case_json, state, priority, threads, submit_ms, "
         "update_ms, study_id, study_index, study_label) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
  s.Bind(1, job->owner).Bind(2, job->name);
  if (job->request_id.empty()) s.BindNull(3); else s.Bind(3, job->request_id);
  s.Bind(4, job->scene).Bind(5, job->preset).Bind(6, job->case_json).Bind(7, static_cast<int>(JobState::kQueued));
  s.Bind(8, job->priority).Bind(9, job->threads).Bind(10, now).Bind(11, now);
  if (job->study_id == 0) s.BindNull(12); else s.Bind(12, job->study_id);
  s.Bind(13, job->study_index).Bind(14, job->study_label);
  if (!s.Step()) throw StoreError("insert job");
  job->id = s.Int(0);
  s.Reset();
  job->state = JobState::kQueued;
  job->submit_ms = job->update_ms = now;
  InsertLog(db, job->id, "submitted",
            "accepted from " + job->owner + " (scene " + job->scene + ", " + std::to_string(job->threads) +
                (job->threads == 1 ? " thread" : " threads") +
                (job->study_id == 0 ? ")" : "; study " + std::to_string(job->study_id) + " child " +
                                                std::to_string(job->study_index) + ": " + job->study_label + ")"));
}

FullSync::FullSync(sqlite3* d) : db(d) { Exec(db, "PRAGMA synchronous=FULL"); }
FullSync::~FullSync() { sqlite3_exec(db, "PRAGMA synchronous=NORMAL", nullptr, nullptr, nullptr); }

void InsertLog(sqlite3* db, int64_t id, const std::string& kind, const std::string& message) {
  Stmt s(db, "INSERT INTO job_log(job_id, time_ms, kind, message) VALUES(?, ?, ?, ?)");
  s.Bind(1, id).Bind(2, NowMs()).Bind(3, kind).Bind(4, message).Run();
}

double Finite(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace mudcrack::server::sql
