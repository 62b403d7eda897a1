// ComputeContactForces: per-contact kinematics and the frictional law.
#include "step/contact_forces.h"

#include <Eigen/Geometry>

#include <cmath>

#include "mudcrack/contact_law.h"
#include "step/threads.h"

namespace mudcrack {

void ComputeContactForces(const Model& m, State& s) {
  ContactState& c = s.contacts;
  MechanicsWork& w = s.mech;
  const ContactLaw* law = m.friction_law != nullptr ? m.friction_law : DefaultFrictionLaw();
  const ParticleState& p = s.particles;
  const double dt = s.dt_mech;
  const int32_t nc = static_cast<int32_t>(c.i.size());
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, nc))
  for (int32_t k = 0; k < nc; ++k) {
    const int32_t i = c.i[k], j = c.j[k];
    const Vec3 d = p.x[j] - p.x[i];
    const double ri = p.radius[i], rj = p.radius[j];
    const double dist2 = d.squaredNorm();
    const double rs = ri + rj;
    if (dist2 >= rs * rs) {  // apart: the common case, no law call
      c.force[k].setZero();
      c.shear[k].setZero();
      continue;
    }
    const double dist = std::sqrt(dist2);
    const Vec3 n = dist > 0.0 ? Vec3(d / dist) : w.contact_normal[k];
    const Vec3 vr = (p.v[j] - p.omega[j].cross(rj * n)) - (p.v[i] + p.omega[i].cross(ri * n));
    ContactInput in;
    in.un = dist - rs;
    in.dus = (vr - vr.dot(n) * n) * dt;
    in.normal = n;
    in.pair.kn = w.contact_kn[k];
    in.pair.area = w.contact_area[k];
    in.pair.friction = w.contact_friction[k];
    in.bond = &m.bond;
    in.friction = &m.friction;
    ContactHistory h;
    Vec3 us = c.shear[k];
    us -= us.dot(n) * n;  // into the current plane (a spring, so no length restoration)
    h.us = us;
    const ContactForce f = law->Compute(in, h);
    c.shear[k] = h.us;
    c.force[k] = f.force;
    w.contact_normal[k] = n;
  }
}

double ContactElasticEnergy(const Model& m, const State& s) {
  const ContactState& c = s.contacts;
  const MechanicsWork& w = s.mech;
  double e = 0.0;
  for (size_t k = 0; k < c.i.size(); ++k) {
    const double kn = w.contact_kn[k] * w.contact_area[k];
    if (!(kn > 0.0)) continue;
    const Vec3& n = w.contact_normal[k];
    const double fn = c.force[k].dot(n);
    const Vec3 fs = c.force[k] - fn * n;
    e += 0.5 * fn * fn / kn + 0.5 * fs.squaredNorm() / (kn / m.friction.stiffness_ratio);
  }
  return e;
}

}  // namespace mudcrack
