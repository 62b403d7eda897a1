// Domain → proto conversion with the unit changes named in the proto fields.
#include "proto_convert.h"

#include "study_speed_error.h"

namespace mudcrack::server {
namespace {

constexpr double kHour = 3600.0;  // [s]
constexpr double kPct = 100.0;    // fraction → %
constexpr double kMm = 1000.0;    // m → mm
constexpr double kMl = 1e6;       // m³ → mL

double Hours(double s) { return s / kHour; }
// −1 ("none") stays −1
double HoursOrNone(double s) { return s < 0 ? -1.0 : s / kHour; }
double PctOrNone(double w) { return w < 0 ? -1.0 : w * kPct; }

}  // namespace

int RpcCode(ErrorCode c) {
  switch (c) {
    case ErrorCode::kOk: return 0;
    case ErrorCode::kCancelled: return 1;
    case ErrorCode::kInvalidArgument: return 3;
    case ErrorCode::kNotFound: return 5;
    case ErrorCode::kAlreadyExists: return 6;
    case ErrorCode::kPermissionDenied: return 7;
    case ErrorCode::kResourceExhausted: return 8;
    case ErrorCode::kFailedPrecondition: return 9;
    case ErrorCode::kUnimplemented: return 12;
    case ErrorCode::kInternal: return 13;
    case ErrorCode::kUnavailable: return 14;
    case ErrorCode::kUnauthenticated: return 16;
  }
  return 2;  // UNKNOWN
}

v1::JobState StateToProto(JobState s) { return static_cast<v1::JobState>(static_cast<int>(s)); }

bool StateFromProto(int s, JobState* out) {
  if (s < static_cast<int>(JobState::kQueued) || s > static_cast<int>(JobState::kCancelled)) return false;
  *out = static_cast<JobState>(s);
  return true;
}

void JobToProto(const JobRecord& j, v1::Job* out) {
  out->Clear();
  out->set_id(std::to_string(j.id));
  out->set_owner(j.owner);
  out->set_name(j.name);
  out->set_state(StateToProto(j.state));
  out->set_priority(j.priority);
  out->set_scene(j.scene);
  out->set_preset(j.preset);
  out->set_threads(j.threads);
  out->set_submit_time_ms(j.submit_ms);
  out->set_start_time_ms(j.start_ms);
  out->set_end_time_ms(j.end_ms);
  out->set_update_time_ms(j.update_ms);
  out->set_attempts(j.attempts);
  out->set_particles(j.particles);
  out->set_queue_position(j.queue_position);
  if (j.progress.has_sample) {
    const JobProgress& p = j.progress;
    v1::Progress* q = out->mutable_progress();
    q->set_fraction(p.fraction);
    q->set_time_h(Hours(p.time));
    q->set_w_mean_pct(p.w_mean * kPct);
    q->set_microcracks_soil_soil(p.microcracks_soil_soil);
    q->set_microcracks_soil_boundary(p.microcracks_soil_boundary);
    q->set_blocks(p.blocks);
    q->set_crack_intensity(p.crack_intensity);
    q->set_eta_s(p.eta_seconds);
    q->set_wall_s(p.wall_seconds);
    q->set_mechanical_steps(p.mechanical_steps);
    q->set_hydraulic_steps(p.hydraulic_steps);
    q->set_load_n(p.load);
    q->set_displacement_mm(p.displacement * kMm);
    q->set_max_blocks(p.max_blocks);
    if (p.has_first_macro_crack) RiseToProto(p.first_macro_crack, q->mutable_first_macro_crack());
  }
  out->set_stopped_by(j.stopped_by);
  if (j.study_id != 0) {
    out->set_study_id(std::to_string(j.study_id));
    out->set_study_label(j.study_label);
  }
  if (j.error_code != ErrorCode::kOk || !j.error_message.empty()) {
    out->mutable_error()->set_code(RpcCode(j.error_code));
    out->mutable_error()->set_message(j.error_message);
  }
}

void UpdateToProto(const JobUpdate& u, v1::JobEvent* out) {
  out->set_seq(u.seq);
  switch (u.kind) {
    case JobUpdate::Kind::kSnapshot: out->set_kind(v1::JobEvent::KIND_SNAPSHOT); break;
    case JobUpdate::Kind::kProgress: out->set_kind(v1::JobEvent::KIND_PROGRESS); break;
    case JobUpdate::Kind::kState: out->set_kind(v1::JobEvent::KIND_STATE); break;
  }
  JobToProto(u.job, out->mutable_job());
}

void SampleToProto(const Sample& s, v1::TimeSeriesPoint* out) {
  out->set_time_h(Hours(s.time));
  out->set_w_mean_pct(s.w_mean * kPct);
  out->set_w_top_pct(s.w_top * kPct);
  out->set_w_bottom_pct(s.w_bottom * kPct);
  out->set_microcracks_soil_soil(s.microcracks_soil_soil);
  out->set_microcracks_soil_boundary(s.microcracks_soil_boundary);
  out->set_blocks(s.blocks);
  out->set_crack_intensity(s.crack_intensity);
  out->set_tension_fraction(s.tension_fraction);
  out->set_mean_tensile_force_n(s.mean_tensile_force);
  out->set_mean_compressive_force_n(s.mean_compressive_force);
  out->set_curling_mm(s.curling * kMm);
  out->set_evaporated_ml(s.evaporated * kMl);
  out->set_evaporation_shortfall_ml(s.evaporation_shortfall * kMl);
  out->set_load_n(s.load);
  out->set_displacement_mm(s.displacement * kMm);
  out->set_mechanical_steps(s.mechanical_steps);
  out->set_hydraulic_steps(s.hydraulic_steps);
  out->set_wall_s(s.wall_seconds);
  out->set_progress(s.progress);
}

void BreakToProto(const BreakEvent& e, int64_t index, v1::BreakEvent* out) {
  out->set_index(index);
  out->set_time_h(Hours(e.time));
  out->set_bond(e.bond);
  out->set_i(e.i);
  out->set_j(e.j);
  out->set_type(e.type == BondType::kSoilSoil ? v1::BOND_TYPE_SOIL_SOIL : v1::BOND_TYPE_SOIL_BOUNDARY);
  switch (e.mode) {
    case BreakMode::kTensile: out->set_mode(v1::BREAK_MODE_TENSILE); break;
    case BreakMode::kShear: out->set_mode(v1::BREAK_MODE_SHEAR); break;
    case BreakMode::kMixed: out->set_mode(v1::BREAK_MODE_MIXED); break;
    case BreakMode::kNone: out->set_mode(v1::BREAK_MODE_UNSPECIFIED); break;
  }
  out->set_w_pct(e.w * kPct);
  out->set_w_mean_pct(e.w_mean * kPct);
  out->set_x_mm(e.position.x() * kMm);
  out->set_y_mm(e.position.y() * kMm);
  out->set_z_mm(e.position.z() * kMm);
}

void RiseToProto(const BlockRise& r, v1::BlockRise* out) {
  out->set_blocks(r.blocks);
  out->set_break_index(r.break_index);
  out->set_bond(r.bond);
  out->set_time_h(Hours(r.time));
  out->set_w_mean_pct(r.w_mean * kPct);
  out->set_x_mm(r.position.x() * kMm);
  out->set_y_mm(r.position.y() * kMm);
  out->set_z_mm(r.position.z() * kMm);
}

void CrackHistoryToProto(const CrackHistory& h, v1::CrackHistory* out) {
  out->set_initial_blocks(h.initial_blocks);
  out->set_max_blocks(h.max_blocks);
  for (const BlockRise& r : h.rises) RiseToProto(r, out->add_rises());
  if (const BlockRise* first = h.FirstMacroCrack()) RiseToProto(*first, out->mutable_first_macro_crack());
}

void CracksToProto(const CrackStats& c, v1::CrackStatistics* out) {
  out->set_soil_soil(c.soil_soil);
  out->set_soil_boundary(c.soil_boundary);
  out->set_tensile(c.tensile);
  out->set_shear(c.shear);
  out->set_mixed(c.mixed);
  out->set_first_crack_time_h(HoursOrNone(c.first_crack_time));
  out->set_first_crack_w_pct(PctOrNone(c.first_crack_w));
  out->set_first_detach_time_h(HoursOrNone(c.first_detach_time));
  out->set_first_detach_w_pct(PctOrNone(c.first_detach_w));
}

void SummaryToProto(const RunSummary& s, v1::Summary* out) {
  out->set_time_h(Hours(s.time));
  out->set_w_mean_pct(s.w_mean * kPct);
  out->set_microcracks_soil_soil(s.microcracks_soil_soil);
  out->set_microcracks_soil_boundary(s.microcracks_soil_boundary);
  out->set_blocks(s.blocks);
  out->set_crack_intensity(s.crack_intensity);
  out->set_wall_s(s.wall_seconds);
  out->set_mechanical_steps(s.mechanical_steps);
  out->set_hydraulic_steps(s.hydraulic_steps);
  out->set_particles(s.particles);
  out->set_bonds(s.bonds);
  out->set_status(s.status);
}

void ArtefactToProto(const ArtefactInfo& a, v1::Artefact* out) {
  out->set_name(a.name);
  out->set_size_bytes(a.size_bytes);
  out->set_modify_time_ms(a.modify_ms);
}

void ResultsToProto(const JobResults& r, const std::vector<ArtefactInfo>& artefacts, v1::GetResultsResponse* out) {
  JobToProto(r.job, out->mutable_job());
  for (const Sample& s : r.series) SampleToProto(s, out->add_series());
  CracksToProto(r.cracks, out->mutable_cracks());
  CrackHistoryToProto(r.crack_history, out->mutable_crack_history());
  int64_t k = 0;
  for (const BreakEvent& e : r.breaks) BreakToProto(e, k++, out->add_breaks());
  out->set_breaks_total(r.breaks_total);
  for (const LogEntry& l : r.log) {
    v1::JobLogEntry* e = out->add_log();
    e->set_time_ms(l.time_ms);
    e->set_kind(l.kind);
    e->set_message(l.message);
  }
  for (const ArtefactInfo& a : artefacts) ArtefactToProto(a, out->add_artefacts());
  if (r.has_summary) SummaryToProto(r.summary, out->mutable_summary());
}

void CalibrationProgressToProto(const CalibrationState& s, v1::CalibrationProgress* out) {
  out->set_evaluations(s.evaluations);
  out->set_max_evaluations(s.max_evaluations);
  out->set_best_evaluation(s.best);
  out->set_best_objective(s.best_objective);
  out->set_finished(s.finished);
  out->set_stop_reason(s.stop_reason);
  out->set_error(s.error);
}

void StudyToProto(const StudyView& v, bool with_children, v1::Study* out) {
  out->Clear();
  const StudyRecord& s = v.study;
  out->set_id(std::to_string(s.id));
  out->set_owner(s.owner);
  out->set_name(s.name);
  out->set_kind(s.kind);
  out->set_state(StateToProto(v.counts.state));
  out->set_submit_time_ms(s.submit_ms);
  out->set_children_total(static_cast<int32_t>(v.children.size()));
  out->set_children_queued(v.counts.queued);
  out->set_children_running(v.counts.running);
  out->set_children_succeeded(v.counts.succeeded);
  out->set_children_failed(v.counts.failed);
  out->set_children_cancelled(v.counts.cancelled);
  out->set_cancel_requested(s.cancel_requested);
  out->set_plan_json(s.plan_json);
  v1::SlurmOptions* slurm = out->mutable_slurm();
  slurm->set_partition(s.slurm.partition);
  slurm->set_account(s.slurm.account);
  slurm->set_time_limit_min(s.slurm.time_limit_min);
  slurm->set_cores_per_run(s.slurm.cores_per_run);
  if (v.has_calibration) CalibrationProgressToProto(v.calibration, out->mutable_calibration());
  if (!with_children) return;
  for (const JobRecord& j : v.children) {
    v1::StudyChild* c = out->add_children();
    c->set_index(j.study_index);
    c->set_label(j.study_label);
    JobToProto(j, c->mutable_job());
  }
}

void StudyResultsToProto(const StudyView& v, const StudyTable& t, v1::GetStudyResultsResponse* out) {
  out->Clear();
  StudyToProto(v, false, out->mutable_study());
  const std::vector<StudyMetric>& metrics = StudyMetrics();
  for (const StudyMetric& m : metrics) out->add_metrics(m.column);
  for (const StudyRow& r : t.rows) {
    v1::StudyResultRow* row = out->add_rows();
    row->set_index(r.job.study_index);
    row->set_job_id(std::to_string(r.job.id));
    row->set_label(r.job.study_label);
    row->set_state(StateToProto(r.job.state));
    row->set_has_summary(r.has_summary);
    if (r.has_summary)
      for (double x : r.values) row->add_values(x);
    if (r.job.error_code != ErrorCode::kOk || !r.job.error_message.empty()) {
      row->mutable_error()->set_code(RpcCode(r.job.error_code));
      row->mutable_error()->set_message(r.job.error_message);
    }
    if (!t.speed_vs_error) continue;
    for (double e : r.errors) row->add_errors(e);
    row->set_score(r.score);
    row->set_pareto(r.pareto);
    row->set_is_reference(r.is_reference);
    row->set_reference_index(r.reference_index);
    row->set_cost_s(r.cost_s);
  }
  if (t.speed_vs_error)
    for (size_t k = 0; k < SpeedErrorMetrics().size(); ++k) {
      v1::StudyErrorMetric* e = out->add_error_metrics();
      e->set_name(SpeedErrorMetrics()[k].name);
      e->set_tolerance(SpeedErrorMetrics()[k].tolerance);
      e->set_scored(k < t.scored.size() && t.scored[k]);
    }
  for (size_t m = 0; m < metrics.size() && m < t.stats.size(); ++m) {
    v1::StudyMetricStats* s = out->add_stats();
    s->set_metric(metrics[m].column);
    s->set_n(t.stats[m].n);
    s->set_mean(t.stats[m].mean);
    s->set_stddev(t.stats[m].stddev);
    s->set_min(t.stats[m].min);
    s->set_max(t.stats[m].max);
  }
  out->set_csv(StudyCsv(t));
  if (!v.has_calibration) return;
  const CalibrationState& c = v.calibration;
  v1::CalibrationFit* fit = out->mutable_fit();
  CalibrationProgressToProto(c, fit->mutable_progress());
  if (c.best < 0) return;
  for (size_t k = 0; k < c.parameters.size() && k < c.best_x.size(); ++k) {
    v1::CalibrationFitParameter* p = fit->add_parameters();
    p->set_name(c.parameters[k]);
    p->set_value(c.best_x[k]);
  }
  for (const CalibrationState::Target& t : c.targets) {
    v1::CalibrationFitTarget* f = fit->add_targets();
    f->set_name(t.name);
    f->set_value(t.value);
    f->set_tolerance(t.tolerance);
    f->set_mean(t.mean);
    f->set_sd(t.sd);
    f->set_missing(t.missing);
    f->set_residual(t.residual);
    for (double seed : t.seeds) f->add_seeds(seed);
  }
}

}  // namespace mudcrack::server
