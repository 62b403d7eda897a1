// ComputeBondForces: per-bond kinematics, the bond law, and breakage events.
#include "step/bond_forces.h"

#include <Eigen/Geometry>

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

}  // namespace

void ComputeBondForces(const Model& m, State& s) {
  const int32_t nb = m.n_bonds0();
  const ContactLaw* law = m.bond_law != nullptr ? m.bond_law : CohesiveFrictionalLaw::Instance();
  // the paper's law gets an inlined elastic fast path; a step that may yield goes through Compute
  const bool fast = law == CohesiveFrictionalLaw::Instance();
  const ParticleState& p = s.particles;
  BondState& b = s.bonds;
  // a state built before the field existed (a scene or test that sizes the bond arrays itself)
  if (b.mode_angle.size() != static_cast<size_t>(nb)) b.mode_angle.assign(nb, 0.0);
  const double dt = s.dt_mech;
  const double inv_ratio = 1.0 / m.bond.stiffness_ratio;
  const double tan_phi = m.bond.tan_friction, tol = m.bond.yield_tolerance;
  // raw pointers, so that the compiler keeps them in registers instead of reloading every vector's data
  // pointer after each store (it cannot prove a store into one array leaves the others' headers alone)
  const int32_t* __restrict bond_i = m.bond_i.data();
  const int32_t* __restrict bond_j = m.bond_j.data();
  const Vec3* __restrict x = p.x.data();
  const Vec3* __restrict v = p.v.data();
  const Vec3* __restrict omega = p.omega.data();
  const double* __restrict radius = p.radius.data();
  uint8_t* __restrict broken = b.broken.data();
  const double* __restrict gap0 = b.gap0.data();
  const double* __restrict kn_of = b.kn.data();
  const double* __restrict strength = b.strength.data();
  const double* __restrict area = b.area.data();
  double* __restrict damage_of = b.damage.data();
  double* __restrict un_plastic = b.un_plastic.data();
  double* __restrict normal_stress = b.normal_stress.data();
  Vec3* __restrict us_of = b.us.data();
  Vec3* __restrict us_plastic = b.us_plastic.data();
  Vec3* __restrict normal = b.normal.data();
  Vec3* __restrict force = b.force.data();
  int64_t newly_broken = 0;
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, nb)) reduction(+ : newly_broken)
  for (int32_t k = 0; k < nb; ++k) {
    if (broken[k]) continue;
    const int32_t i = bond_i[k], j = bond_j[k];
    const Vec3 d = x[j] - x[i];
    const double dist = d.norm();
    const Vec3 n = dist > 0.0 ? Vec3(d / dist) : normal[k];
    const double ri = radius[i], rj = radius[j];
    // relative velocity of j's contact point with respect to i's, tangential part over the step
    const Vec3 vr = (v[j] - omega[j].cross(rj * n)) - (v[i] + omega[i].cross(ri * n));
    const Vec3 dus = (vr - vr.dot(n) * n) * dt;
    const double un = dist - ri - rj - gap0[k];
    const Vec3 us = IntoPlane(us_of[k], n) + dus;
    const Vec3& usp_old = us_plastic[k];
    const bool plastic_shear = usp_old.x() != 0.0 || usp_old.y() != 0.0 || usp_old.z() != 0.0;
    if (fast) {
      const Vec3 usp = plastic_shear ? IntoPlane(usp_old, n) : usp_old;
      const Vec3 es = us - usp;
      const double kn = kn_of[k], ks = kn * inv_ratio, damage = damage_of[k];
      double sigma_n;
      if (CohesiveFrictionalLaw::ElasticTrial(kn, ks, strength[k], tan_phi, tol, damage, un - un_plastic[k],
                                              es.squaredNorm(), &sigma_n)) {
        us_of[k] = us;
        if (plastic_shear) us_plastic[k] = usp;
        normal[k] = n;
        normal_stress[k] = sigma_n;
        force[k] = area[k] * (sigma_n * n + ((1.0 - damage) * ks) * es);
        continue;
      }
    }
    ContactInput in;
    in.un = un;
    in.dus = dus;
    in.normal = n;
    in.pair.kn = kn_of[k];
    in.pair.area = area[k];
    in.pair.strength = strength[k];
    in.pair.softening = b.softening[k];
    in.bond = &m.bond;
    in.friction = &m.friction;
    ContactHistory h;
    h.un_plastic = un_plastic[k];
    h.us = us - dus;  // the law adds this step's increment
    h.us_plastic = plastic_shear ? IntoPlane(usp_old, n) : usp_old;
    h.plastic_n = b.plastic_n[k];
    h.plastic_s = b.plastic_s[k];
    h.damage = damage_of[k];
    h.mode_angle = b.mode_angle[k];
    const ContactForce f = law->Compute(in, h);
    un_plastic[k] = h.un_plastic;
    us_of[k] = h.us;
    us_plastic[k] = h.us_plastic;
    b.plastic_n[k] = h.plastic_n;
    b.plastic_s[k] = h.plastic_s;
    damage_of[k] = h.damage;
    b.mode_angle[k] = h.mode_angle;
    normal[k] = n;
    normal_stress[k] = f.sigma_n;
    if (f.broken) {
      broken[k] = 2;  // recorded below, then 1
      force[k].setZero();
      ++newly_broken;
    } else {
      force[k] = f.force;
    }
  }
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
