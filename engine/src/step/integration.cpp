// IntegrateMotion: gather through the CSR adjacency, local damping, leap-frog, next critical step,
// instability detection (design in integration.h).
#include "step/integration.h"

#include <algorithm>
#include <array>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "step/neighbor_search.h"
#include "step/threads.h"

namespace mudcrack {
namespace {

constexpr int32_t kBlock = 1024;  // fixed reduction block: sums do not depend on the thread count

enum Fault : int { kNoFault = 0, kForceNotFinite, kTorqueNotFinite, kVelocityNotFinite, kMovedTooFar };

struct BlockResult {
  double unbalanced = 0.0;  // Σ |F*| over free soil particles [N]
  double kinetic = 0.0;     // Σ ½ m v² + ½ I ω² (inertial masses) [J]
  int32_t n_free = 0;
  double min_dt2 = std::numeric_limits<double>::infinity();  // min m/k over particles [s²]
  double max_v2 = 0.0;      // max |v|² of this step [m²/s²] (max |v| Δt = √max_v2 · Δt: one root per step)
  int32_t bad = std::numeric_limits<int32_t>::max();
  int fault = kNoFault;
  double fault_value = 0.0;
  double fault_mass = 0.0, fault_k = 0.0;  // the faulty particle's inertial mass and stiffness this step
};

inline double Sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// Sums the forces, torques and stiffness of particle q's bonds and contacts, in entry order. Broken
// bonds carry zero force; the bonds' stiffness is the cached per-particle sum.
inline void Gather(const Model& m, const State& s, int32_t q, Vec3* f, Vec3* t, double* k, double* ks) {
  const MechanicsWork& w = s.mech;
  const BondState& b = s.bonds;
  const double rq = s.particles.radius[q];
  const double inv_ratio_b = 1.0 / m.bond.stiffness_ratio;
  Vec3 fs = Vec3::Zero(), ts = Vec3::Zero();
  const int32_t e_end = w.bond_intact_end.empty() ? w.bond_offset[q + 1] : w.bond_intact_end[q];
  for (int32_t e = w.bond_offset[q]; e < e_end; ++e) {
    const int32_t entry = w.bond_entry[e];
    const int32_t bi = entry >> 1;
    const Vec3& fb = b.force[bi];
    if (entry & 1) {
      fs -= fb;
    } else {
      fs += fb;
    }
    ts += b.normal[bi].cross(fb);
  }
  double ksum = w.bond_stiffness[q];
  double kssum = ksum * inv_ratio_b / (1.0 + inv_ratio_b);
  if (static_cast<int32_t>(w.contact_offset.size()) == m.n_particles + 1) {
    const ContactState& c = s.contacts;
    const double inv_ratio_c = 1.0 / m.friction.stiffness_ratio;
    for (int32_t e = w.contact_offset[q]; e < w.contact_offset[q + 1]; ++e) {
      const int32_t entry = w.contact_entry[e];
      const int32_t ci = entry >> 1;
      const Vec3& fc = c.force[ci];
      if (fc.x() == 0.0 && fc.y() == 0.0 && fc.z() == 0.0) continue;  // not touching
      if (entry & 1) {
        fs -= fc;
      } else {
        fs += fc;
      }
      ts += w.contact_normal[ci].cross(fc);
      const double kn = w.contact_kn[ci] * w.contact_area[ci];
      ksum += kn * (1.0 + inv_ratio_c);
      kssum += kn * inv_ratio_c;
    }
  }
  *f = fs;
  *t = rq * ts;  // torque arm r_q n on both sides: τ_i = r_i n × F_i, τ_j = (−r_j n) × (−F_i)
  *k = ksum;
  *ks = kssum;
}

// FIRE's state after P ≤ 0 or a restart: half the step, α back to its start.
inline void ResetFire(MechanicsWork& w) {
  w.fire_scale *= 0.5;
  w.fire_alpha = 0.1;
  w.fire_positive = 0;
}

inline double ParticleDt2(double mass, double inertia, double r, double k, double ks) {
  double dt2 = std::numeric_limits<double>::infinity();
  if (k > 0.0) dt2 = mass / k;
  if (ks > 0.0 && r > 0.0) dt2 = std::min(dt2, inertia / (ks * r * r));
  return dt2;
}

const char* FaultName(int f) {
  switch (f) {
    case kForceNotFinite: return "force is not finite";
    case kTorqueNotFinite: return "torque is not finite";
    case kVelocityNotFinite: return "velocity is not finite";
    case kMovedTooFar: return "moved more than half its radius in one step";
    default: return "unknown";
  }
}

}  // namespace

void RefreshBondStiffness(const Model& m, State& s, const std::vector<int32_t>* only) {
  MechanicsWork& w = s.mech;
  const int32_t n = m.n_particles;
  if (static_cast<int32_t>(w.bond_offset.size()) != n + 1) return;
  const BondState& b = s.bonds;
  const double factor = 1.0 + 1.0 / m.bond.stiffness_ratio;
  auto one = [&](int32_t q) {
    // intact entries first, keeping their ascending order (so the gather's sum order is the same
    // whether the list was partitioned break by break or rebuilt)
    const auto first = w.bond_entry.begin() + w.bond_offset[q], last = w.bond_entry.begin() + w.bond_offset[q + 1];
    const auto mid = std::stable_partition(first, last, [&](int32_t entry) { return !b.broken[entry >> 1]; });
    w.bond_intact_end[q] = static_cast<int32_t>(mid - w.bond_entry.begin());
    double k = 0.0;
    for (auto e = first; e != mid; ++e) {
      const int32_t bi = *e >> 1;
      k += b.kn[bi] * b.area[bi] * factor;
    }
    w.bond_stiffness[q] = k;
  };
  if (only != nullptr && static_cast<int32_t>(w.bond_stiffness.size()) == n &&
      static_cast<int32_t>(w.bond_intact_end.size()) == n) {
    for (int32_t bi : *only) {
      one(m.bond_i[bi]);
      one(m.bond_j[bi]);
    }
    return;
  }
  w.bond_stiffness.assign(n, 0.0);
  w.bond_intact_end.assign(n, 0);
  for (int32_t q = 0; q < n; ++q) one(q);
}

void ComputeParticleStiffness(const Model& m, State& s) {
  const int32_t n = m.n_particles;
  s.particles.stiffness.assign(n, 0.0);
  if (static_cast<int32_t>(s.mech.bond_offset.size()) != n + 1) return;
  if (static_cast<int32_t>(s.mech.bond_stiffness.size()) != n) RefreshBondStiffness(m, s, nullptr);
  for (int32_t q = 0; q < n; ++q) {
    Vec3 f, t;
    double k, ks;
    Gather(m, s, q, &f, &t, &k, &ks);
    // before the first step contact forces are zero: count bonds only, plus overlapping contacts
    s.particles.stiffness[q] = k;
  }
}

double CriticalTimeStep(const Model& m, const State& s) {
  const ParticleState& p = s.particles;
  const MechanicsWork& w = s.mech;
  double dt2 = std::numeric_limits<double>::infinity();
  const double inv_ratio = 1.0 / m.bond.stiffness_ratio;
  for (int32_t q = 0; q < m.n_particles; ++q) {
    if (q >= m.n_soil) continue;  // boundary particles do not integrate forces
    const double k = q < static_cast<int32_t>(p.stiffness.size()) ? p.stiffness[q] : 0.0;
    const double mass = q < static_cast<int32_t>(w.inertial_mass.size()) ? w.inertial_mass[q] : p.mass[q];
    const double inertia = q < static_cast<int32_t>(w.inertial_inertia.size()) ? w.inertial_inertia[q] : p.inertia[q];
    // k counts K_n + K_s = K_n (1 + 1/k*); its shear share bounds the rotational stiffness
    dt2 = std::min(dt2, ParticleDt2(mass, inertia, p.radius[q], k, k * inv_ratio / (1.0 + inv_ratio)));
  }
  if (!std::isfinite(dt2)) return 0.0;
  return m.motion.safety_factor * std::sqrt(dt2);
}

void RestartFire(const Model& m, State& s) {
  ParticleState& p = s.particles;
  const int32_t n = std::min<int32_t>(m.n_soil, static_cast<int32_t>(p.v.size()));
  for (int32_t q = 0; q < n; ++q) {
    p.v[q].setZero();
    p.omega[q].setZero();
  }
  ResetFire(s.mech);
  s.dt_mech *= 0.5;  // already set from the old scale at the end of the last step
}

double KineticEnergy(const Model& m, const State& s, const std::vector<Vec3>& v, const std::vector<Vec3>& omega) {
  double e = 0.0;
  for (int32_t q = 0; q < m.n_particles; ++q)
    e += 0.5 * s.particles.mass[q] * v[q].squaredNorm() + 0.5 * s.particles.inertia[q] * omega[q].squaredNorm();
  return e;
}

namespace {

// What the passes of one IntegrateMotion step share.
struct StepFrame {
  int32_t n = 0;        // particles
  int32_t n_moved = 0;  // particles gathered and moved: the soil, and the boundary with a prescribed motion
  int32_t nblocks = 0;  // reduction blocks over the moved particles
  double dt = 0.0;      // this step [s]
  bool has_presc = false, two_d = false;
  bool scaled = false;  // density-scaled inertial masses (MechanicsWork::inertial_mass)
  double base2 = 0.0;   // (Δt / the method's largest step)², for raising scaled masses (0: not scaled)
  Vec3 g = Vec3::Zero();
};

StepFrame FrameOf(const Model& m, const State& s) {
  StepFrame fr;
  fr.n = m.n_particles;
  fr.dt = s.dt_mech;
  fr.g = m.motion.gravity;
  fr.two_d = m.dimension == 2;
  fr.has_presc = static_cast<int32_t>(m.prescribed_velocity.size()) == fr.n;
  // fixed boundary particles never move and nothing reads their forces: only a prescribed motion (whose
  // reaction the loading driver measures) needs them gathered and moved
  fr.n_moved = fr.has_presc ? fr.n : std::min(fr.n, m.n_soil);
  fr.nblocks = (fr.n_moved + kBlock - 1) / kBlock;  // over the moved particles: static shares of real work
  fr.scaled = static_cast<int32_t>(s.mech.inertial_mass.size()) == fr.n;
  // Scaled masses are fictitious, set once per relaxation from the stiffness each particle had then (the
  // inertial masses of fire-scaled may sit far below the physical ones). A particle that meets so stiff
  // a contact or bond within the relaxation that this step would exceed the method's largest step
  // (motion.fire_max_step critical steps for FIRE, the safety factor otherwise) gets its inertial mass
  // and inertia raised to just allow it, m/k ≥ (Δt / largest)². Without that, Δt follows only after
  // the step, and a weakly held particle (m scaled down 500×) meeting a stiff contact moved 3.6
  // critical steps at once (sc1, resolution 0.5, 23 h). The equilibrium does not depend on the
  // inertial masses.
  const double largest = m.motion.integrator == Integrator::kFire
                             ? std::max(m.motion.safety_factor, m.motion.fire_max_step)
                             : m.motion.safety_factor;
  fr.base2 = fr.scaled && largest > 0.0 ? (fr.dt / largest) * (fr.dt / largest) : 0.0;
  return fr;
}

// Raises soil particle q's scaled inertial mass and inertia so that this step stays within the
// method's largest step for its stiffness k (ks rotational), as FrameOf explains.
inline void RaiseInertia(const Model& m, State& s, const StepFrame& fr, int32_t q, double k, double ks) {
  if (!fr.scaled || q >= m.n_soil) return;
  MechanicsWork& w = s.mech;
  const double r = s.particles.radius[q];
  const double f = std::max(k * fr.base2 / w.inertial_mass[q], ks * r * r * fr.base2 / w.inertial_inertia[q]);
  if (f > 1.0) {
    w.inertial_mass[q] *= f;
    w.inertial_inertia[q] *= f;
  }
}

// Gathers particle q and keeps its force, torque and stiffness in the state.
inline void GatherInto(const Model& m, State& s, int32_t q, Vec3* f, Vec3* t, double* k, double* ks) {
  Gather(m, s, q, f, t, k, ks);
  s.particles.force[q] = *f;
  s.particles.torque[q] = *t;
  s.particles.stiffness[q] = *k;
}

// Local damping: each particle gathered in the moving pass, F_d = F* − α |F*| sign(v) per component.
struct DampedStrategy {
  const Model& m;
  State& s;
  const StepFrame& fr;
  double alpha;
  void Load(int32_t q, Vec3* f, Vec3* t, double* k, double* ks) const {
    GatherInto(m, s, q, f, t, k, ks);
    RaiseInertia(m, s, fr, q, *k, *ks);
  }
  void Kick(const Vec3& fstar, const Vec3& t, double mi, double ii, Vec3& v, Vec3& om) const {
    for (int a = 0; a < 3; ++a) {
      v[a] += (fstar[a] - alpha * std::abs(fstar[a]) * Sign(v[a])) / mi * fr.dt;
      om[a] += (t[a] - alpha * std::abs(t[a]) * Sign(om[a])) / ii * fr.dt;
    }
  }
  double StepScale() const { return 1.0; }
};

// FIRE: the forces gathered by FirePower's pass; v ← mix_v v + mix_f F* (towards F*/m_i when scaled),
// or v = 0 after a step with P ≤ 0, then the plain kick.
struct FireStrategy {
  const Model& m;
  State& s;
  const StepFrame& fr;
  double mix_v = 0.0, mix_f = 0.0, mix_w = 0.0, mix_t = 0.0;  // v ← mix_v v + mix_f F*, ω likewise
  bool stop = false;
  void Load(int32_t q, Vec3* f, Vec3* t, double* k, double* ks) const {
    *f = s.particles.force[q];
    *t = s.particles.torque[q];
    *k = s.particles.stiffness[q];
    *ks = *k * (1.0 / m.bond.stiffness_ratio) / (1.0 + 1.0 / m.bond.stiffness_ratio);
  }
  void Kick(const Vec3& fstar, const Vec3& t, double mi, double ii, Vec3& v, Vec3& om) const {
    if (stop) {
      v.setZero();
      om.setZero();
    } else {
      v = mix_v * v + mix_f * (fr.scaled ? Vec3(fstar / mi) : fstar);
      om = mix_w * om + mix_t * (fr.scaled ? Vec3(t / ii) : t);
    }
    v += fstar / mi * fr.dt;
    om += t / ii * fr.dt;
  }
  double StepScale() const { return s.mech.fire_scale; }
};

// FIRE's first pass: gathers every moved particle, then from the global power P = F*·v + T·ω sets the
// mixing (P > 0) or the stop (P ≤ 0) and adapts the step scale and α.
FireStrategy FirePower(const Model& m, State& s, const StepFrame& fr) {
  ParticleState& p = s.particles;
  MechanicsWork& w = s.mech;
  FireStrategy fire{m, s, fr};
  thread_local std::vector<std::array<double, 5>> part_storage;  // P, |F*|², |v|², |T|², |ω|² per block
  std::vector<std::array<double, 5>>& part = part_storage;
  part.assign(fr.nblocks, {0, 0, 0, 0, 0});
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, fr.n))
  for (int32_t blk = 0; blk < fr.nblocks; ++blk) {
    std::array<double, 5> a{0, 0, 0, 0, 0};
    const int32_t q_end = std::min(fr.n_moved, (blk + 1) * kBlock);
    for (int32_t q = blk * kBlock; q < q_end; ++q) {
      Vec3 f, t;
      double k, ks;
      GatherInto(m, s, q, &f, &t, &k, &ks);
      if (q >= m.n_soil) continue;
      RaiseInertia(m, s, fr, q, k, ks);
      const Vec3 fstar = f + p.mass[q] * fr.g;
      a[0] += fstar.dot(p.v[q]) + t.dot(p.omega[q]);
      a[1] += fr.scaled ? (fstar / w.inertial_mass[q]).squaredNorm() : fstar.squaredNorm();
      a[2] += p.v[q].squaredNorm();
      a[3] += fr.scaled ? (t / w.inertial_inertia[q]).squaredNorm() : t.squaredNorm();
      a[4] += p.omega[q].squaredNorm();
    }
    part[blk] = a;
  }
  std::array<double, 5> sum{0, 0, 0, 0, 0};
  for (const auto& a : part)
    for (int c = 0; c < 5; ++c) sum[c] += a[c];
  // FIRE grows the step up to fire_max_step critical steps (Δt = safety · scale · √(m/k))
  const double scale_max = std::max(1.0, m.motion.fire_max_step / std::max(m.motion.safety_factor, 1e-12));
  if (sum[0] > 0.0) {
    const double a = w.fire_alpha;
    fire.mix_v = 1.0 - a;
    fire.mix_f = sum[1] > 0.0 ? a * std::sqrt(sum[2] / sum[1]) : 0.0;
    fire.mix_w = 1.0 - a;
    fire.mix_t = sum[3] > 0.0 ? a * std::sqrt(sum[4] / sum[3]) : 0.0;
    if (++w.fire_positive > 5) {
      w.fire_scale = std::min(w.fire_scale * 1.1, scale_max);
      w.fire_alpha *= 0.99;
    }
  } else {
    fire.stop = true;
    ResetFire(w);
  }
  return fire;
}

// Soil particle q with force f, torque t and stiffness k, ks: checks, the strategy's kick, the 2D
// constraint, the move-too-far check, the drift, and its share of the block's result.
template <class Strategy>
inline void MoveSoilParticle(const Model& m, State& s, const StepFrame& fr, const Strategy& st, int32_t q,
                             const Vec3& f, const Vec3& t, double k, double ks, BlockResult& r) {
  ParticleState& p = s.particles;
  const MechanicsWork& w = s.mech;
  const double dt = fr.dt;
  const double rq = p.radius[q];
  const Vec3 fstar = f + p.mass[q] * fr.g;
  if (!std::isfinite(fstar.squaredNorm())) {
    if (q < r.bad) { r.bad = q; r.fault = kForceNotFinite; r.fault_value = fstar.norm(); }
    return;
  }
  if (!std::isfinite(t.squaredNorm())) {
    if (q < r.bad) { r.bad = q; r.fault = kTorqueNotFinite; r.fault_value = t.norm(); }
    return;
  }
  r.unbalanced += fstar.norm();
  ++r.n_free;
  const double mi = fr.scaled ? w.inertial_mass[q] : p.mass[q];
  const double ii = fr.scaled ? w.inertial_inertia[q] : p.inertia[q];
  Vec3 v = p.v[q], om = p.omega[q];
  st.Kick(fstar, t, mi, ii, v, om);
  if (fr.two_d) {
    v.y() = 0.0;
    om.x() = 0.0;
    om.z() = 0.0;
  }
  const double v2 = v.squaredNorm();
  if (!std::isfinite(v2) || !std::isfinite(om.squaredNorm())) {
    if (q < r.bad) { r.bad = q; r.fault = kVelocityNotFinite; r.fault_value = std::sqrt(v2) * dt; }
    return;
  }
  // |v| Δt > r/2, tested exactly only past a looser bound on |v|² Δt², so no root per particle
  if (v2 * (dt * dt) > 0.2 * (rq * rq) && std::sqrt(v2) * dt > 0.5 * rq) {
    if (q < r.bad) {
      r.bad = q;
      r.fault = kMovedTooFar;
      r.fault_value = std::sqrt(v2) * dt;
      r.fault_mass = mi;
      r.fault_k = k;
    }
    return;
  }
  p.v[q] = v;
  p.omega[q] = om;
  p.x[q] += v * dt;
  r.max_v2 = std::max(r.max_v2, v2);
  r.kinetic += 0.5 * mi * v.squaredNorm() + 0.5 * ii * om.squaredNorm();
  r.min_dt2 = std::min(r.min_dt2, ParticleDt2(mi, ii, rq, k, ks));
}

// The moving pass both integrators share, block by block: the strategy loads each particle's force,
// boundary particles follow their prescribed velocity (or stay), soil particles are kicked and drift.
template <class Strategy>
void MoveParticles(const Model& m, State& s, const StepFrame& fr, const Strategy& st, std::vector<BlockResult>& res) {
  ParticleState& p = s.particles;
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, fr.n))
  for (int32_t blk = 0; blk < fr.nblocks; ++blk) {
    BlockResult r;
    const int32_t q_end = std::min(fr.n_moved, (blk + 1) * kBlock);
    for (int32_t q = blk * kBlock; q < q_end; ++q) {
      Vec3 f, t;
      double k, ks;
      st.Load(q, &f, &t, &k, &ks);
      if (q >= m.n_soil) {  // boundary: fixed or prescribed velocity
        const Vec3 v = fr.has_presc ? m.prescribed_velocity[q] : Vec3::Zero();
        p.v[q] = v;
        p.omega[q].setZero();
        p.x[q] += v * fr.dt;
        r.max_v2 = std::max(r.max_v2, v.squaredNorm());
      } else {
        MoveSoilParticle(m, s, fr, st, q, f, t, k, ks, r);
      }
    }
    res[blk] = r;
  }
}

// Sums the blocks in order; the unbalanced ratio and kinetic energy into the state.
BlockResult ReduceBlocks(const std::vector<BlockResult>& res) {
  BlockResult total;
  for (const BlockResult& r : res) {
    total.unbalanced += r.unbalanced;
    total.kinetic += r.kinetic;
    total.n_free += r.n_free;
    total.min_dt2 = std::min(total.min_dt2, r.min_dt2);
    total.max_v2 = std::max(total.max_v2, r.max_v2);
    if (r.bad < total.bad) {
      total.bad = r.bad;
      total.fault = r.fault;
      total.fault_value = r.fault_value;
      total.fault_mass = r.fault_mass;
      total.fault_k = r.fault_k;
    }
  }
  return total;
}

// Status::Unstable naming the step, the faulty particle and the quantity.
Status UnstableStatus(const State& s, const BlockResult& total, double dt) {
  char buf[480];
  std::string stiffness;  // a step too large for the particle shows as √(m/k) below Δt
  if (total.fault == kMovedTooFar && total.fault_k > 0.0) {
    char kb[160];
    std::snprintf(kb, sizeof(kb), "; its inertial mass %.3g kg and stiffness %.3g N/m this step, √(m/k) = %.3g s",
                  total.fault_mass, total.fault_k, std::sqrt(total.fault_mass / total.fault_k));
    stiffness = kb;
  }
  std::snprintf(buf, sizeof(buf),
                "mechanical step %lld: particle %d (radius %.3g m): %s (value %.3g, dt = %.3g s%s); "
                "the time step is too large for the stiffness or the model blew up",
                static_cast<long long>(s.counters.mechanical_steps), total.bad, s.particles.radius[total.bad],
                FaultName(total.fault), total.fault_value, dt, stiffness.c_str());
  return Status::Unstable(buf);
}

// One step with the given strategy: the moving pass, the reduction, the next step and the rebuild flag.
template <class Strategy>
Status Advance(const Model& m, State& s, const StepFrame& fr, const Strategy& st) {
  // reused storage (no allocation per step), bound here on the calling thread: a thread_local named
  // inside the parallel region would be each worker's own
  thread_local std::vector<BlockResult> res_storage;
  std::vector<BlockResult>& res = res_storage;
  res.assign(fr.nblocks, BlockResult());
  MoveParticles(m, s, fr, st, res);
  const BlockResult total = ReduceBlocks(res);
  MechanicsWork& w = s.mech;
  w.kinetic_energy = total.kinetic;
  w.unbalanced = total.n_free > 0 && s.force_scale > 0.0 ? total.unbalanced / (total.n_free * s.force_scale) : 0.0;
  if (total.fault != kNoFault) return UnstableStatus(s, total, fr.dt);
  if (std::isfinite(total.min_dt2)) s.dt_mech = m.motion.safety_factor * std::sqrt(total.min_dt2) * st.StepScale();
  // √ and × Δt are monotone, so this is the largest |v| Δt, to the bit
  UpdateRebuildFlag(m, s, std::sqrt(total.max_v2) * fr.dt);
  return Status::Ok();
}

}  // namespace

Status IntegrateMotion(const Model& m, State& s) {
  const int32_t n = m.n_particles;
  if (static_cast<int32_t>(s.mech.bond_stiffness.size()) != n) RefreshBondStiffness(m, s, nullptr);
  const StepFrame fr = FrameOf(m, s);
  s.particles.force.resize(n);
  s.particles.torque.resize(n);
  s.particles.stiffness.resize(n);
  switch (m.motion.integrator) {
    case Integrator::kFire:
      return Advance(m, s, fr, FirePower(m, s, fr));
    case Integrator::kLocalDamping:
      break;
  }
  return Advance(m, s, fr, DampedStrategy{m, s, fr, m.motion.local_damping});
}

}  // namespace mudcrack
