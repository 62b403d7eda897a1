// RunDrying: the coupled drying driver (docs/model.md §6). Physical time advances by hydraulic steps;
// the mechanics relax to equilibrium only when the particles' radii have changed enough.
//
// One pass of the loop, the only place where the stages are ordered:
//
//   1. UpdateHydraulics   Δt = min(Eq. 40, max_step, next sample − t, end time − t); evaporation demand
//                         from the current surfaces (Eqs. 43–44), fluxes, residual limiter. Under
//                         hydraulics.scheme "implicit": UpdateHydraulicsImplicit, Δt = min(max_step, the
//                         marks) (Eq. 40 does not apply); an unconverged solve stops the run (Unstable).
//   2. ApplyShrinkage     εsk and radii from the new water (Eqs. 42, 23).
//   3. when max Δr/r since the last mechanical update > coupling.radius_threshold:
//        mechanics scenes: UpdateMassProperties, UpdateBondParameters (E*, σt, u0 from w: only here),
//                          RelaxToEquilibrium, which with coupling.radius_ramp_steps > 0 moves the radii
//                          from those of the last update to the new ones over its first steps; new bond
//                          breaks stamped with t, the bond's w and the sample's mean w (a break within
//                          the ramp at the time and water its radii stand for, see StampNewBreaks), and
//                          reported by OnBreak;
//        then FindSurfaces (the geometry or the bonds changed: only here) and the new reference radii,
//        water and time (MarkRadiusUpdate).
//   4. at every output.sample_every: AnalyzeCracks and RecordCrackHistory → Observer::OnSample.
//
// So nothing is recomputed that did not change: no relaxation while no radius changed by more than the
// threshold, bond parameters only with a relaxation, surfaces only after the geometry moved. Between
// mechanical updates the radii still follow the water, which the hydraulics use (Δz, Σ l_ic, A_i).
//
// A fresh run (t = 0, nothing done yet) first settles the bonded sample under gravity (one relaxation)
// and samples t = 0. Scenes that run no hydraulics only settle. The stop criteria are the case's end
// time, end mean w and wall-time budget, plus cancellation (Cancelled) and RunUntil's bound (which
// stops at the first step boundary at or past it, without shortening a step, so that a run resumed
// from a checkpoint taken there continues bit-identically to one that never stopped).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "driver/eta_estimate.h"
#include "driver/run_context.h"
#include "mudcrack/simulation.h"
#include "step/crack_analysis.h"
#include "step/crack_history.h"
#include "step/hydraulics.h"
#include "step/mechanics.h"
#include "step/shrinkage.h"
#include "step/surfaces.h"
#include "step/water_content.h"
#include "util/stage_timer.h"

namespace mudcrack {

namespace {

// Mean w from the conserved total: (W0 − evaporated) / (Gs Σ Vs), O(1) given solids = Σ Vs.
double MeanWFromTotals(const Model& m, const State& s, double solids) {
  return solids > 0.0 ? (s.hydraulics.water_initial - s.hydraulics.evaporated) / (m.soil.specific_gravity * solids) : 0.0;
}

double SolidVolume(const Model& m) {
  double solids = 0.0;
  for (int32_t i = 0; i < m.n_soil; ++i) solids += m.solid_volume[i];
  return solids;
}

// The first of the case's stop criteria that holds, in this order: end time, end mean w, wall time.
const char* MetStopCriterion(const Model& m, const State& s, double solids, double wall_s) {
  const CouplingParams& c = m.coupling;
  if (c.end_time > 0.0 && s.time >= c.end_time) return "end_time_h";
  if (c.end_w > 0.0 && HasWater(m, s) && MeanWFromTotals(m, s, solids) <= c.end_w) return "end_w_pct";
  if (c.max_wall > 0.0 && wall_s >= c.max_wall) return "max_wall_s";
  return "";
}

class DryingRun {
 public:
  DryingRun(const Model& m, State& s, RunContext& ctx) : m_(m), s_(s), ctx_(ctx), solids_(SolidVolume(m)), eta_(m) {
    // sample k is at k · every exactly (a product, never a running sum, so that a resumed run lands
    // on the same times as one that never stopped)
    const double every = m.coupling.sample_every;
    next_index_ = every > 0.0 ? std::floor(s.time / every + 1e-9) + 1.0 : 0.0;
    next_sample_ = every > 0.0 ? next_index_ * every : kNever;
    eta_.Update(s.time, EtaW(), ctx_.WallSeconds());  // where this attempt's pace is measured from
  }

  Status Run();

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  double MeanW() const { return MeanWFromTotals(m_, s_, solids_); }
  // The mean w the ETA follows: the stop criterion's (w0 throughout without hydraulic water: no drying)
  double EtaW() const { return HasWater() ? MeanW() : m_.soil.w0; }
  bool HasWater() const { return mudcrack::HasWater(m_, s_); }
  double Progress() const;
  bool StopCriterionMet() const;
  Status Relax(bool ramp);
  // Stamps the breaks from index `first` on (all of the relaxation begun at mechanical step start_step)
  // with time and water contents and tells the observers. With a radius ramp of N steps, a break at the
  // relaxation's step k < N happened with the radii (k + 1) / N of the way from the last update's to the
  // new ones: it is stamped that fraction of the way from the last update's time and water to now
  // (linear in time between updates, as the radii are); a break after the ramp, or without one, now.
  void StampNewBreaks(size_t first, int64_t start_step, int64_t ramp_steps);
  void EmitSample();
  Status Finish(const Status& st);

  const Model& m_;
  State& s_;
  RunContext& ctx_;
  const double solids_;  // Σ solid volume of the soil [m³]
  double next_index_ = 0.0;
  double next_sample_ = kNever;
  double last_sample_time_ = -1.0;
  EtaEstimator eta_;  // the samples' eta_seconds
};

double DryingRun::Progress() const {
  const CouplingParams& c = m_.coupling;
  double p = 0.0;
  if (c.end_time > 0.0) p = std::max(p, s_.time / c.end_time);
  if (c.end_w > 0.0 && HasWater() && m_.soil.w0 > c.end_w) p = std::max(p, (m_.soil.w0 - MeanW()) / (m_.soil.w0 - c.end_w));
  if (c.max_wall > 0.0) p = std::max(p, ctx_.WallSeconds() / c.max_wall);
  return std::clamp(p, 0.0, 1.0);
}

bool DryingRun::StopCriterionMet() const { return *MetStopCriterion(m_, s_, solids_, ctx_.WallSeconds()) != '\0'; }

void DryingRun::StampNewBreaks(size_t first, int64_t start_step, int64_t ramp_steps) {
  if (first >= s_.breaks.size()) return;
  const double gs = m_.soil.specific_gravity;
  const std::vector<double>& now = s_.hydraulics.water;
  const std::vector<double>& then = s_.shrink.water_at_update;
  const bool interpolate = ramp_steps > 0 && HasWater() && then.size() == static_cast<size_t>(m_.n_soil);
  const double w_mean = HasWater() ? MeanWaterContent(m_, s_) : m_.soil.w0;
  double w_mean_then = w_mean;
  if (interpolate) {
    double sum = 0.0;
    for (int32_t i = 0; i < m_.n_soil; ++i) sum += then[i];
    w_mean_then = solids_ > 0.0 ? sum / (gs * solids_) : w_mean;
  }
  for (size_t k = first; k < s_.breaks.size(); ++k) {
    BreakEvent& e = s_.breaks[k];
    // the fraction of the way from the last update to now at which the radii stood when e broke
    const double f =
        interpolate ? std::clamp(static_cast<double>(e.step - start_step + 1) / static_cast<double>(ramp_steps), 0.0, 1.0)
                    : 1.0;
    auto w_of = [&](int32_t i) {
      const double water = interpolate ? then[i] + f * (now[i] - then[i]) : now[i];
      return water / (gs * m_.solid_volume[i]);
    };
    e.time = interpolate ? s_.shrink.time_at_update + f * (s_.time - s_.shrink.time_at_update) : s_.time;
    e.w_mean = w_mean_then + f * (w_mean - w_mean_then);
    if (HasWater() && e.bond >= 0) {
      const int32_t i = m_.bond_i[e.bond], j = m_.bond_j[e.bond];
      e.w = m_.IsSoil(j) ? 0.5 * (w_of(i) + w_of(j)) : w_of(i);
    } else {
      e.w = e.w_mean;
    }
    for (Observer* o : ctx_.observers) o->OnBreak(m_, s_, e);
  }
}

Status DryingRun::Relax(bool ramp) {
  const bool ramped = ramp && HasWater() && m_.coupling.radius_ramp_steps > 0;
  BondParameterSet bonds_then;  // a ramp moves the bond parameters from those of the last update
  if (ramped) bonds_then = {s_.bonds.kn, s_.bonds.strength, s_.bonds.softening, s_.bonds.area};
  {
    StageTimer t(ctx_.profile, StageType::kApplyShrinkage);
    UpdateMassProperties(m_, s_);
    UpdateBondParameters(m_, s_);
  }
  const size_t first = s_.breaks.size();
  const int64_t start_step = s_.counters.mechanical_steps;
  RelaxReport report;
  // masses are those of the new radii and water from the first step on
  const RadiusRamp from_last_update{&s_.shrink.radius_at_update, m_.coupling.radius_ramp_steps, &bonds_then};
  Status st = RelaxToEquilibrium(m_, s_, ctx_.profile, &report, ctx_.cancel, ramped ? &from_last_update : nullptr);
  StampNewBreaks(first, start_step, report.ramp_steps);
  return st;
}

void DryingRun::EmitSample() {
  Sample sample;
  {
    StageTimer t(ctx_.profile, StageType::kAnalyzeCracks);
    ctx_.analyzer.Analyze(m_, s_, &sample);
    RecordCrackHistory(m_, s_, &ctx_.analyzer);
  }
  sample.time = s_.time;
  sample.mechanical_steps = s_.counters.mechanical_steps;
  sample.hydraulic_steps = s_.counters.hydraulic_steps;
  sample.wall_seconds = ctx_.WallSeconds();
  sample.progress = Progress();
  sample.eta_seconds = eta_.Update(s_.time, EtaW(), sample.wall_seconds);
  last_sample_time_ = s_.time;
  StageTimer t(ctx_.profile, StageType::kWriteOutput);
  for (Observer* o : ctx_.observers) o->OnSample(m_, s_, sample);
}

Status DryingRun::Finish(const Status& st) {
  if (st.ok() && last_sample_time_ != s_.time) EmitSample();
  RecordCrackHistory(m_, s_, &ctx_.analyzer);
  ctx_.finished = true;
  for (Observer* o : ctx_.observers) o->OnFinish(m_, s_, st);
  return st;
}

Status DryingRun::Run() {
  const CouplingParams& c = m_.coupling;
  if (ctx_.finished) return Status::Ok();
  if (!ctx_.started) {
    ctx_.started = true;
    RecordCrackHistory(m_, s_, &ctx_.analyzer);
    for (Observer* o : ctx_.observers) o->OnStart(m_, s_);
  }
  if (HasWater()) EnsureHydraulicWork(m_, s_);

  // a fresh run settles the bonded sample under gravity, finds its surfaces and samples t = 0
  const bool fresh = s_.time == 0.0 && s_.counters.hydraulic_steps == 0 && s_.counters.relaxations == 0;
  if (fresh) {
    if (m_.run_mechanics) {
      if (Status st = Relax(false); !st.ok()) return Finish(st);  // settling: no radius change to ramp
      if (HasWater()) MarkRadiusUpdate(m_, s_);
    }
    if (HasWater()) {
      StageTimer t(ctx_.profile, StageType::kFindSurfaces);
      FindSurfaces(m_, s_);
    }
    EmitSample();
  }
  if (!m_.run_hydraulics) return Finish(Status::Ok());
  if (c.end_time <= 0.0 && c.end_w <= 0.0 && c.max_wall <= 0.0)
    return Finish(Status::InvalidArgument("stop: a drying run needs end_time_h, end_w_pct or max_wall_s"));

  while (true) {
    if (ctx_.Cancelled()) return Finish(Status::Cancelled("cancelled at t = " + std::to_string(s_.time) + " s"));
    if (StopCriterionMet()) return Finish(Status::Ok());
    if (s_.time >= ctx_.until_time) return Status::Ok();

    // 1. hydraulics
    {
      StageTimer t(ctx_.profile, StageType::kUpdateHydraulics);
      const bool implicit = ImplicitHydraulics(m_);
      const double dt_explicit = PrepareHydraulicStep(m_, s_);  // also the conductances of either scheme
      double dt = implicit ? m_.hydraulics.max_step : std::min(dt_explicit, m_.hydraulics.max_step);
      if (!(dt > 0.0) || !std::isfinite(dt))
        return Finish(Status::Unstable("hydraulic step " + std::to_string(s_.counters.hydraulic_steps) +
                                       ": Eq. 40 gave Δt = " + std::to_string(dt) + " s"));
      double t_next = s_.time + dt;
      for (double mark : {next_sample_, c.end_time > 0.0 ? c.end_time : kNever}) {
        if (mark > s_.time && t_next >= mark) {
          dt = mark - s_.time;
          t_next = mark;  // land exactly on output and end times
        }
      }
      ComputeEvaporationDemand(m_, s_, s_.time, dt);
      if (implicit) {
        if (Status st = UpdateHydraulicsImplicit(m_, s_, dt); !st.ok())
          return Finish(Status::Unstable(st.message() + " at t = " + std::to_string(s_.time) + " s"));
      } else {
        UpdateHydraulics(m_, s_, dt);
      }
      s_.time = t_next;
    }
    // 2. shrinkage
    double change = 0.0;
    {
      StageTimer t(ctx_.profile, StageType::kApplyShrinkage);
      change = ApplyShrinkageAndMeasureChange(m_, s_);  // ApplyShrinkage + MaxRadiusChangeSinceUpdate in one pass
    }
    // 3. mechanical update and surfaces, only when the radii moved enough
    if (change > c.radius_threshold) {
      if (m_.run_mechanics)
        if (Status st = Relax(true); !st.ok()) return Finish(st);
      MarkRadiusUpdate(m_, s_);
      StageTimer t(ctx_.profile, StageType::kFindSurfaces);
      FindSurfaces(m_, s_);
    }
    // 4. samples
    if (s_.time >= next_sample_) {
      if (!std::isfinite(s_.hydraulics.evaporated) || !std::isfinite(TotalWater(s_)))
        return Finish(Status::Unstable("hydraulics: water became non-finite by t = " + std::to_string(s_.time) + " s"));
      EmitSample();
      next_index_ += 1.0;
      next_sample_ = next_index_ * c.sample_every;
    }
  }
}

}  // namespace

std::string StopCriterionReached(const Model& m, const State& s) {
  if (!m.run_hydraulics) return "";
  // after the run: a wall-time limit counts as reached when nothing else is
  return MetStopCriterion(m, s, SolidVolume(m), std::numeric_limits<double>::infinity());
}

Status RunDrying(const Model& m, State& s, RunContext& ctx) {
  DryingRun run(m, s, ctx);
  return run.Run();
}

}  // namespace mudcrack
