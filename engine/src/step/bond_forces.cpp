// ComputeBondForces: per-bond kinematics, the bond law, and breakage events.
#include "step/bond_forces.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

#include "contact/cohesive_frictional.h"
#include "mudcrack/contact_law.h"
#include "step/crack_analysis.h"
#include "step/integration.h"
#include "step/mechanics_init.h"
#include "step/neighbor_search.h"

namespace mudcrack {
namespace {

// Projects v onto the plane normal to n: the rotation of the contact plane over one step (the length
// lost, 1 − cos of the step's rotation angle, is ~1e-12 per step).
inline Vec3 IntoPlane(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

// One step's view of the arrays the bond stage reads and writes: raw pointers, so that the compiler
// keeps them in registers instead of reloading every vector's data pointer after each store (it cannot
// prove a store into one array leaves the others' headers alone).
struct BondStep {
  const Model* m;
  BondState* b;
  const ContactLaw* law;
  bool fast;  // the paper's law: elastic steps take the inlined trial (and the 4-bond lanes below)
  double dt, inv_ratio, tan_phi, tol;
  const int32_t* bond_i;
  const int32_t* bond_j;
  const Vec3* x;
  const Vec3* v;
  const Vec3* omega;
  const double* radius;
  uint8_t* broken;
  const double* gap0;
  const double* kn;
  const double* strength;
  const double* area;
  double* damage;
  double* un_plastic;
  double* normal_stress;
  Vec3* us;
  Vec3* us_plastic;
  Vec3* normal;
  Vec3* force;
};

// Bond k on its own: the elastic fast path, else the law's return mapping. Returns 1 when it broke
// (marked 2 in b.broken, recorded by the caller), else 0.
int64_t ComputeOneBond(const BondStep& a, int32_t k) {
  const int32_t* __restrict bond_i = a.bond_i;
  const int32_t* __restrict bond_j = a.bond_j;
  const Vec3* __restrict x = a.x;
  const Vec3* __restrict v = a.v;
  const Vec3* __restrict omega = a.omega;
  const double* __restrict radius = a.radius;
  uint8_t* __restrict broken = a.broken;
  double* __restrict damage_of = a.damage;
  double* __restrict un_plastic = a.un_plastic;
  Vec3* __restrict us_of = a.us;
  Vec3* __restrict us_plastic = a.us_plastic;
  Vec3* __restrict normal = a.normal;
  Vec3* __restrict force = a.force;
  BondState& b = *a.b;
  if (broken[k]) return 0;
  const int32_t i = bond_i[k], j = bond_j[k];
  const Vec3 d = x[j] - x[i];
  const double dist = d.norm();
  const Vec3 n = dist > 0.0 ? Vec3(d / dist) : normal[k];
  const double ri = radius[i], rj = radius[j];
  // relative velocity of j's contact point with respect to i's, tangential part over the step
  const Vec3 vr = (v[j] - omega[j].cross(rj * n)) - (v[i] + omega[i].cross(ri * n));
  const Vec3 dus = (vr - vr.dot(n) * n) * a.dt;
  const double un = dist - ri - rj - a.gap0[k];
  const Vec3 us = IntoPlane(us_of[k], n) + dus;
  const Vec3& usp_old = us_plastic[k];
  const bool plastic_shear = usp_old.x() != 0.0 || usp_old.y() != 0.0 || usp_old.z() != 0.0;
  if (a.fast) {
    const Vec3 usp = plastic_shear ? IntoPlane(usp_old, n) : usp_old;
    const Vec3 es = us - usp;
    const double kn = a.kn[k], ks = kn * a.inv_ratio, damage = damage_of[k];
    double sigma_n;
    if (CohesiveFrictionalLaw::ElasticTrial(kn, ks, a.strength[k], a.tan_phi, a.tol, damage,
                                            un - un_plastic[k], es.squaredNorm(), &sigma_n)) {
      us_of[k] = us;
      if (plastic_shear) us_plastic[k] = usp;
      normal[k] = n;
      a.normal_stress[k] = sigma_n;
      force[k] = a.area[k] * (sigma_n * n + ((1.0 - damage) * ks) * es);
      return 0;
    }
  }
  ContactInput in;
  in.un = un;
  in.dus = dus;
  in.normal = n;
  in.pair.kn = a.kn[k];
  in.pair.area = a.area[k];
  in.pair.strength = a.strength[k];
  in.pair.softening = b.softening[k];
  in.bond = &a.m->bond;
  in.friction = &a.m->friction;
  ContactHistory h;
  h.un_plastic = un_plastic[k];
  h.us = us - dus;  // the law adds this step's increment
  h.us_plastic = plastic_shear ? IntoPlane(usp_old, n) : usp_old;
  h.plastic_n = b.plastic_n[k];
  h.plastic_s = b.plastic_s[k];
  h.damage = damage_of[k];
  h.mode_angle = b.mode_angle[k];
  const ContactForce f = a.law->Compute(in, h);
  un_plastic[k] = h.un_plastic;
  us_of[k] = h.us;
  us_plastic[k] = h.us_plastic;
  b.plastic_n[k] = h.plastic_n;
  b.plastic_s[k] = h.plastic_s;
  damage_of[k] = h.damage;
  b.mode_angle[k] = h.mode_angle;
  normal[k] = n;
  a.normal_stress[k] = f.sigma_n;
  if (f.broken) {
    broken[k] = 2;  // recorded by ComputeBondForces, then 1
    force[k].setZero();
    return 1;
  }
  force[k] = f.force;
  return 0;
}

// Four bonds k0..k0+3 in the lanes of one vector: the same arithmetic as ComputeOneBond's elastic path,
// operation for operation (Eigen's 3-vector dot products sum left to right; no FMA), so the results are
// the same to the bit. Writes the lanes whose trial is elastic and returns the mask of the intact lanes
// that are not (bit l for bond k0 + l), which the caller passes to ComputeOneBond.
using Lanes = double __attribute__((vector_size(32)));
using LaneMask = int64_t __attribute__((vector_size(32)));

__attribute__((always_inline)) inline unsigned ElasticLanes(const BondStep& a, int32_t k0) {
  const uint8_t* __restrict broken = a.broken + k0;
  unsigned intact = 0;
  for (int l = 0; l < 4; ++l) intact |= broken[l] == 0 ? 1u << l : 0u;
  if (intact == 0) return 0;
  const int32_t* __restrict bi = a.bond_i + k0;
  const int32_t* __restrict bj = a.bond_j + k0;
  const Vec3* __restrict x = a.x;
  const Vec3* __restrict v = a.v;
  const Vec3* __restrict omega = a.omega;
  const double* __restrict radius = a.radius;
  const int32_t i0 = bi[0], i1 = bi[1], i2 = bi[2], i3 = bi[3];
  const int32_t j0 = bj[0], j1 = bj[1], j2 = bj[2], j3 = bj[3];
  // the lanes' particle and bond vectors, component by component
  Lanes pos_i[3], pos_j[3], vi[3], vj[3], wi[3], wj[3], n_old[3], us_old[3], usp_old[3];
  for (int c = 0; c < 3; ++c) {
    pos_i[c] = Lanes{x[i0][c], x[i1][c], x[i2][c], x[i3][c]};
    pos_j[c] = Lanes{x[j0][c], x[j1][c], x[j2][c], x[j3][c]};
    vi[c] = Lanes{v[i0][c], v[i1][c], v[i2][c], v[i3][c]};
    vj[c] = Lanes{v[j0][c], v[j1][c], v[j2][c], v[j3][c]};
    wi[c] = Lanes{omega[i0][c], omega[i1][c], omega[i2][c], omega[i3][c]};
    wj[c] = Lanes{omega[j0][c], omega[j1][c], omega[j2][c], omega[j3][c]};
    n_old[c] = Lanes{a.normal[k0][c], a.normal[k0 + 1][c], a.normal[k0 + 2][c], a.normal[k0 + 3][c]};
    us_old[c] = Lanes{a.us[k0][c], a.us[k0 + 1][c], a.us[k0 + 2][c], a.us[k0 + 3][c]};
    usp_old[c] = Lanes{a.us_plastic[k0][c], a.us_plastic[k0 + 1][c], a.us_plastic[k0 + 2][c], a.us_plastic[k0 + 3][c]};
  }
#define MUDCRACK_BOND_LANES(p) Lanes{(p)[k0], (p)[k0 + 1], (p)[k0 + 2], (p)[k0 + 3]}
  const Lanes zero = {0.0, 0.0, 0.0, 0.0}, one = {1.0, 1.0, 1.0, 1.0};

  const Lanes dx = pos_j[0] - pos_i[0], dy = pos_j[1] - pos_i[1], dz = pos_j[2] - pos_i[2];
  const Lanes d2 = dx * dx + dy * dy + dz * dz;
  Lanes dist;
  for (int l = 0; l < 4; ++l) dist[l] = std::sqrt(d2[l]);
  const LaneMask apart = dist > zero;
  const Lanes nx = apart ? dx / dist : n_old[0];
  const Lanes ny = apart ? dy / dist : n_old[1];
  const Lanes nz = apart ? dz / dist : n_old[2];
  const Lanes ri = Lanes{radius[i0], radius[i1], radius[i2], radius[i3]};
  const Lanes rj = Lanes{radius[j0], radius[j1], radius[j2], radius[j3]};
  // vr = (v_j − ω_j × r_j n) − (v_i + ω_i × r_i n)
  Lanes vr[3];
  {
    const Lanes ax = rj * nx, ay = rj * ny, az = rj * nz;
    const Lanes wx = wj[0], wy = wj[1], wz = wj[2];
    const Lanes bx = ri * nx, by = ri * ny, bz = ri * nz;
    const Lanes ux = wi[0], uy = wi[1], uz = wi[2];
    vr[0] = (vj[0] - (wy * az - wz * ay)) - (vi[0] + (uy * bz - uz * by));
    vr[1] = (vj[1] - (wz * ax - wx * az)) - (vi[1] + (uz * bx - ux * bz));
    vr[2] = (vj[2] - (wx * ay - wy * ax)) - (vi[2] + (ux * by - uy * bx));
  }
  const Lanes vn = vr[0] * nx + vr[1] * ny + vr[2] * nz;
  const Lanes dusx = (vr[0] - vn * nx) * a.dt, dusy = (vr[1] - vn * ny) * a.dt, dusz = (vr[2] - vn * nz) * a.dt;
  const Lanes un = dist - ri - rj - MUDCRACK_BOND_LANES(a.gap0);
  const Lanes ox = us_old[0], oy = us_old[1], oz = us_old[2];
  const Lanes on = ox * nx + oy * ny + oz * nz;
  const Lanes usx = (ox - on * nx) + dusx, usy = (oy - on * ny) + dusy, usz = (oz - on * nz) + dusz;
  const Lanes px = usp_old[0], py = usp_old[1], pz = usp_old[2];
  const LaneMask plastic = (px != zero) | (py != zero) | (pz != zero);
  const Lanes pn = px * nx + py * ny + pz * nz;
  const Lanes uspx = plastic ? px - pn * nx : px, uspy = plastic ? py - pn * ny : py,
              uspz = plastic ? pz - pn * nz : pz;
  const Lanes esx = usx - uspx, esy = usy - uspy, esz = usz - uspz;
  const Lanes es2 = esx * esx + esy * esy + esz * esz;
  // CohesiveFrictionalLaw::ElasticTrial, both branches (a lane-wise copy of it: BondForcesTest fails if the
  // two drift apart)
  const Lanes kn = MUDCRACK_BOND_LANES(a.kn), ks = kn * a.inv_ratio, damage = MUDCRACK_BOND_LANES(a.damage);
  const Lanes en = un - MUDCRACK_BOND_LANES(a.un_plastic);
  const Lanes c = MUDCRACK_BOND_LANES(a.strength);
  const Lanes cut = c - c * a.tan_phi;
  const Lanes tol = a.tol * c * c;
  const Lanes sbn = kn * en;
  const Lanes taub2 = ks * ks * es2;
  const Lanes m_raw = c - sbn * a.tan_phi;
  const Lanes mm = m_raw > zero ? m_raw : zero;
  const Lanes xi = one - damage;
  const Lanes ca = c * xi - sbn * a.tan_phi, cb = xi * cut;
  const LaneMask tension = en > zero;
  const LaneMask yield = tension ? (taub2 - mm * mm + cut * cut > tol) : (xi * xi * taub2 - ca * ca + cb * cb > tol);
  const Lanes sigma = tension ? xi * sbn : sbn;
  const Lanes g = xi * ks;
  const Lanes area = MUDCRACK_BOND_LANES(a.area);
  const Lanes fx = area * (sigma * nx + g * esx), fy = area * (sigma * ny + g * esy),
              fz = area * (sigma * nz + g * esz);
#undef MUDCRACK_BOND_LANES
  unsigned redo = 0;
  for (int l = 0; l < 4; ++l) {
    if (!(intact >> l & 1u)) continue;
    if (yield[l]) {
      redo |= 1u << l;
      continue;
    }
    const int32_t k = k0 + l;
    a.us[k] = Vec3(usx[l], usy[l], usz[l]);
    if (plastic[l]) a.us_plastic[k] = Vec3(uspx[l], uspy[l], uspz[l]);
    a.normal[k] = Vec3(nx[l], ny[l], nz[l]);
    a.normal_stress[k] = sigma[l];
    a.force[k] = Vec3(fx[l], fy[l], fz[l]);
  }
  return redo;
}

// Bonds [k0, k1): in lanes of four while the paper's law applies, the rest (and the lanes that may
// yield) one by one. Compiled for AVX2 and for the baseline, picked at load time; both give the same
// bits. Returns the number of bonds that broke.
__attribute__((target_clones("avx2", "default"))) int64_t ComputeBondRange(const BondStep& a, int32_t k0,
                                                                         int32_t k1) {
  int64_t newly_broken = 0;
  int32_t k = k0;
  if (a.fast) {
    for (; k + 4 <= k1; k += 4) {
      const unsigned redo = ElasticLanes(a, k);
      for (int l = 0; l < 4; ++l)
        if (redo >> l & 1u) newly_broken += ComputeOneBond(a, k + l);
    }
  }
  for (; k < k1; ++k) newly_broken += ComputeOneBond(a, k);
  return newly_broken;
}

constexpr int32_t kBondChunk = 512;  // bonds per call of ComputeBondRange (a multiple of 4)

}  // namespace

void ComputeBondForces(const Model& m, State& s) {
  const int32_t nb = m.n_bonds0();
  const ContactLaw* law = m.bond_law != nullptr ? m.bond_law : CohesiveFrictionalLaw::Instance();
  const ParticleState& p = s.particles;
  BondState& b = s.bonds;
  // a state built before the field existed (a scene or test that sizes the bond arrays itself)
  if (b.mode_angle.size() != static_cast<size_t>(nb)) b.mode_angle.assign(nb, 0.0);
  // the paper's law gets the inlined elastic fast path; a step that may yield goes through Compute
  const BondStep a{&m, &b, law, law == CohesiveFrictionalLaw::Instance(), s.dt_mech, 1.0 / m.bond.stiffness_ratio,
                   m.bond.tan_friction, m.bond.yield_tolerance, m.bond_i.data(), m.bond_j.data(), p.x.data(),
                   p.v.data(), p.omega.data(), p.radius.data(), b.broken.data(), b.gap0.data(), b.kn.data(),
                   b.strength.data(), b.area.data(), b.damage.data(), b.un_plastic.data(),
                   b.normal_stress.data(), b.us.data(), b.us_plastic.data(), b.normal.data(), b.force.data()};
  const int32_t chunks = (nb + kBondChunk - 1) / kBondChunk;
  int64_t newly_broken = 0;
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, nb)) reduction(+ : newly_broken)
  for (int32_t c = 0; c < chunks; ++c)
    newly_broken += ComputeBondRange(a, c * kBondChunk, std::min(nb, (c + 1) * kBondChunk));
  if (newly_broken == 0) return;

  // events in bond order; the sample mean w once per step with breaks
  double w_sum = 0.0;
  for (int32_t i = 0; i < m.n_soil; ++i) w_sum += ParticleWaterContent(m, s, i);
  const double w_mean = m.n_soil > 0 ? w_sum / m.n_soil : 0.0;
  std::vector<int32_t> fresh;
  for (int32_t k = 0; k < nb; ++k) {
    if (b.broken[k] != 2) continue;
    b.broken[k] = 1;
    fresh.push_back(k);
    BreakEvent e;
    e.bond = k;
    e.i = m.bond_i[k];
    e.j = m.bond_j[k];
    e.type = m.bond_type[k];
    e.mode = ClassifyBreakMode(b.mode_angle[k]);
    e.time = s.time;
    e.step = s.counters.mechanical_steps;
    e.w = PairWaterContent(m, s, e.i, e.j);
    e.w_mean = w_mean;
    const double ri = p.radius[e.i], rj = p.radius[e.j];
    const double dist = (p.x[e.j] - p.x[e.i]).norm();
    e.position = p.x[e.i] + (ri + 0.5 * (dist - ri - rj)) * b.normal[k];
    s.breaks.push_back(e);
    if (e.type == BondType::kSoilSoil) {
      ++s.counters.broken_soil_soil;
    } else {
      ++s.counters.broken_soil_boundary;
    }
  }
  AddBrokenBondContacts(m, s, fresh);
  RefreshBondStiffness(m, s, &fresh);
}

double BondElasticEnergy(const Model& m, const State& s) {
  const BondState& b = s.bonds;
  double e = 0.0;
  for (int32_t k = 0; k < m.n_bonds0(); ++k) {
    if (b.broken[k] || !(b.kn[k] > 0.0)) continue;
    // from the stresses of the last evaluation: ½ A σ²/k_eff for the normal and the shear part
    const double xi = 1.0 - b.damage[k];
    const double sn = b.normal_stress[k];
    const double kn_eff = sn > 0.0 ? xi * b.kn[k] : b.kn[k];
    const double ks_eff = xi * b.kn[k] / m.bond.stiffness_ratio;
    const Vec3 fs = b.force[k] - b.force[k].dot(b.normal[k]) * b.normal[k];
    const double ss = fs.norm() / b.area[k];
    if (kn_eff > 0.0) e += 0.5 * b.area[k] * sn * sn / kn_eff;
    if (ks_eff > 0.0) e += 0.5 * b.area[k] * ss * ss / ks_eff;
  }
  return e;
}

}  // namespace mudcrack
