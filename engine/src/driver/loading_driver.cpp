// RunLoading: the driver of mechanics-only loading scenes (three-point bending, bar tension).
//
// The scene gives some boundary particles a prescribed velocity (the loading plate, the grips) and the
// rest of the boundary is fixed (supports). Time is DEM pseudo-time: every step advances s.time by the
// mechanical step, and the driven particles move by their velocity × step, so the case's
// loading.rate_mm_per_s is a speed per second of pseudo-time. It is quasi-static when the rate is small
// against the sample's wave speed √(E/ρ) (the presets keep it below ~1e-4 of it) — the Cundall damping
// removes the rest.
//
// Load and displacement, defined without knowing the scene: let V be the span of the prescribed
// velocities along the axis where that span is largest (fixed boundary particles count as zero), so V
// is the relative speed of the driving parts (plate vs supports, grip vs grip). The displacement is
// V·t and the load is the power-conjugate reaction P = −Σ_p F_p·v_p / V over the boundary particles
// (F_p: the force the sample exerts on p): the plate force for bending, the bar tension for grips.
//
// A fresh run first settles the sample under gravity with the driving parts held still, then moves
// them until the displacement reaches loading.max_displacement_mm, sampling ~400 times (every sample:
// AnalyzeCracks and RecordCrackHistory, then load, displacement, steps, progress and ETA → Observer::OnSample; every new bond
// break → Observer::OnBreak). Stops also on cancel (Cancelled), the wall budget (stop.max_wall_s, OK),
// RunUntil's bound (a pause: no OnFinish, the next call goes on) and an instability (Unstable, from
// StepMechanics).
#include <algorithm>
#include <cmath>
#include <limits>

#include "driver/run_context.h"
#include "step/crack_analysis.h"
#include "step/crack_history.h"
#include "step/mechanics.h"

namespace mudcrack {
namespace {

struct Drive {
  double speed = 0.0;  // V [m/s]
};

Drive FindDrive(const Model& m) {
  Drive d;
  if (static_cast<int32_t>(m.prescribed_velocity.size()) != m.n_particles) return d;
  for (int axis = 0; axis < 3; ++axis) {
    double lo = 0.0, hi = 0.0;
    for (int32_t p = m.n_soil; p < m.n_particles; ++p) {
      lo = std::min(lo, m.prescribed_velocity[p][axis]);
      hi = std::max(hi, m.prescribed_velocity[p][axis]);
    }
    d.speed = std::max(d.speed, hi - lo);
  }
  return d;
}

double Load(const Model& m, const State& s, const Drive& d) {
  if (!(d.speed > 0.0)) return 0.0;
  double power = 0.0;
  for (int32_t p = m.n_soil; p < m.n_particles; ++p) power += s.particles.force[p].dot(m.prescribed_velocity[p]);
  return -power / d.speed;
}

}  // namespace

Status RunLoading(const Model& m, State& s, RunContext& ctx) {
  const Drive drive = FindDrive(m);
  const double max_disp = m.loading.max_displacement;
  if (ctx.finished) return Status::Ok();
  if (!ctx.started) {
    ctx.started = true;
    RecordCrackHistory(m, s, &ctx.analyzer);
    for (Observer* o : ctx.observers) o->OnStart(m, s);
  }
  Status st;
  size_t reported = s.breaks.size();
  auto report_breaks = [&]() {
    for (; reported < s.breaks.size(); ++reported)
      for (Observer* o : ctx.observers) o->OnBreak(m, s, s.breaks[reported]);
  };
  auto sample = [&]() {
    Sample smp;
    ctx.analyzer.Analyze(m, s, &smp);
    RecordCrackHistory(m, s, &ctx.analyzer);
    smp.time = s.time;
    smp.load = Load(m, s, drive);
    smp.displacement = drive.speed * s.time;
    smp.mechanical_steps = s.counters.mechanical_steps;
    smp.hydraulic_steps = s.counters.hydraulic_steps;
    smp.wall_seconds = ctx.WallSeconds();
    smp.progress = max_disp > 0.0 ? std::clamp(smp.displacement / max_disp, 0.0, 1.0) : 1.0;
    smp.eta_seconds = smp.progress > 0.0 ? smp.wall_seconds * (1.0 - smp.progress) / smp.progress : -1.0;
    for (Observer* o : ctx.observers) o->OnSample(m, s, smp);
  };

  // a fresh run settles under gravity with the driving parts held still
  if (s.counters.mechanical_steps == 0 && m.motion.gravity.squaredNorm() > 0.0) {
    Model still = m;
    still.prescribed_velocity.assign(m.n_particles, Vec3::Zero());
    RelaxReport rep;
    st = RelaxToEquilibrium(still, s, ctx.profile, &rep, ctx.cancel);
    report_breaks();
  }
  if (st.ok() && s.time == 0.0) sample();

  // sample spacing from the expected number of steps
  const double dt0 = s.dt_mech > 0.0 ? s.dt_mech : 1.0;
  const double expected_steps = drive.speed > 0.0 ? max_disp / (drive.speed * dt0) : 0.0;
  const int64_t every = std::max<int64_t>(1, static_cast<int64_t>(expected_steps / 400.0));
  int64_t since = 0;
  while (st.ok()) {
    if (!(drive.speed > 0.0) || drive.speed * s.time >= max_disp) break;
    if (s.time >= ctx.until_time) {  // RunUntil's bound: pause, the run goes on at the next call
      if (since > 0) sample();
      return Status::Ok();
    }
    if (ctx.Cancelled()) {
      st = Status::Cancelled("run cancelled");
      break;
    }
    if (m.coupling.max_wall > 0.0 && ctx.WallSeconds() >= m.coupling.max_wall) break;
    const double dt = s.dt_mech;
    st = StepMechanics(m, s, ctx.profile);
    if (!st.ok()) break;
    s.time += dt;
    report_breaks();
    if (++since >= every) {
      since = 0;
      sample();
    }
  }
  if (st.ok() && since > 0) sample();
  RecordCrackHistory(m, s, &ctx.analyzer);
  ctx.finished = true;
  for (Observer* o : ctx.observers) o->OnFinish(m, s, st);
  return st;
}

}  // namespace mudcrack
