// ComputeBondForces: per-bond kinematics, the bond law, and breakage events.
#include "step/bond_forces.h"

#include <Eigen/Geometry>

#include <cmath>

#include "contact/cohesive_frictional.h"
#include "mudcrack/contact_law.h"
#include "step/mechanics_init.h"

namespace mudcrack {
namespace {

// Projects v onto the plane normal to n, keeping its length (the rotation of a small step).
inline Vec3 RotateIntoPlane(const Vec3& v, const Vec3& n) {
  const double len2 = v.squaredNorm();
  if (len2 == 0.0) return v;
  const Vec3 p = v - v.dot(n) * n;
  const double p2 = p.squaredNorm();
  return p2 > 0.0 ? Vec3(p * std::sqrt(len2 / p2)) : Vec3::Zero();
}

}  // namespace

BreakMode ClassifyBreak(double plastic_n, double plastic_s) {
  const double total = plastic_n + plastic_s;
  if (!(total > 0.0)) return BreakMode::kTensile;
  const double f = plastic_n / total;
  if (f >= 0.75) return BreakMode::kTensile;
  if (f <= 0.25) return BreakMode::kShear;
  return BreakMode::kMixed;
}

void ComputeBondForces(const Model& m, State& s) {
  const int32_t nb = m.n_bonds0();
  const ContactLaw* law = m.bond_law != nullptr ? m.bond_law : CohesiveFrictionalLaw::Instance();
  const ParticleState& p = s.particles;
  BondState& b = s.bonds;
  const double dt = s.dt_mech;
  int64_t newly_broken = 0;
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m)) reduction(+ : newly_broken)
  for (int32_t k = 0; k < nb; ++k) {
    if (b.broken[k]) continue;
    const int32_t i = m.bond_i[k], j = m.bond_j[k];
    const Vec3 d = p.x[j] - p.x[i];
    const double dist = d.norm();
    const Vec3 n = dist > 0.0 ? Vec3(d / dist) : b.normal[k];
    const double ri = p.radius[i], rj = p.radius[j];
    // relative velocity of j's contact point with respect to i's, tangential part over the step
    const Vec3 vi = p.v[i] + p.omega[i].cross(ri * n);
    const Vec3 vj = p.v[j] - p.omega[j].cross(rj * n);
    const Vec3 vr = vj - vi;
    ContactInput in;
    in.un = dist - ri - rj - b.gap0[k];
    in.dus = (vr - vr.dot(n) * n) * dt;
    in.normal = n;
    in.pair.kn = b.kn[k];
    in.pair.area = b.area[k];
    in.pair.strength = b.strength[k];
    in.pair.softening = b.softening[k];
    in.bond = &m.bond;
    in.friction = &m.friction;
    ContactHistory h;
    h.un_plastic = b.un_plastic[k];
    h.us = RotateIntoPlane(b.us[k], n);
    h.us_plastic = RotateIntoPlane(b.us_plastic[k], n);
    h.plastic_n = b.plastic_n[k];
    h.plastic_s = b.plastic_s[k];
    h.damage = b.damage[k];
    const ContactForce f = law->Compute(in, h);
    b.un_plastic[k] = h.un_plastic;
    b.us[k] = h.us;
    b.us_plastic[k] = h.us_plastic;
    b.plastic_n[k] = h.plastic_n;
    b.plastic_s[k] = h.plastic_s;
    b.damage[k] = h.damage;
    b.normal[k] = n;
    b.normal_stress[k] = f.sigma_n;
    if (f.broken) {
      b.broken[k] = 2;  // recorded below, then 1
      b.force[k].setZero();
      ++newly_broken;
    } else {
      b.force[k] = f.force;
    }
  }
  if (newly_broken == 0) return;

  // events in bond order; the sample mean w once per step with breaks
  double w_sum = 0.0;
  for (int32_t i = 0; i < m.n_soil; ++i) w_sum += ParticleWaterContent(m, s, i);
  const double w_mean = m.n_soil > 0 ? w_sum / m.n_soil : 0.0;
  for (int32_t k = 0; k < nb; ++k) {
    if (b.broken[k] != 2) continue;
    b.broken[k] = 1;
    BreakEvent e;
    e.bond = k;
    e.i = m.bond_i[k];
    e.j = m.bond_j[k];
    e.type = m.bond_type[k];
    e.mode = ClassifyBreak(b.plastic_n[k], b.plastic_s[k]);
    e.time = s.time;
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
  s.mech.rebuild_contacts = true;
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
