// UpdateMassProperties (physical masses and inertia from radii, solids and water) and
// RefreshInertialMasses (the relaxation method's mass scaling).
#include "step/mass_properties.h"

#include <algorithm>
#include <numbers>
#include <vector>

#include "step/mechanics.h"
#include "step/water_content.h"

namespace mudcrack {
namespace {

double ParticleVolume(const Model& m, double r) {
  using std::numbers::pi;
  return m.dimension == 2 ? pi * r * r * 1.0 : 4.0 / 3.0 * pi * r * r * r;  // 2D: discs 1 m thick
}

}  // namespace

void RefreshInertialMasses(const Model& m, State& s) {
  const int32_t n = m.n_particles;
  MechanicsWork& w = s.mech;
  // without density scaling the inertial masses are the physical ones: no copy is kept
  w.inertial_mass.clear();
  w.inertial_inertia.clear();
  w.inertial_mass.shrink_to_fit();
  w.inertial_inertia.shrink_to_fit();
  const bool both_ways = m.motion.mass_scaling == MassScaling::kMatchMedian;
  if (m.motion.mass_scaling == MassScaling::kNone || static_cast<int32_t>(s.particles.stiffness.size()) != n) return;
  w.inertial_mass = s.particles.mass;
  w.inertial_inertia = s.particles.inertia;
  std::vector<double> t;
  t.reserve(m.n_soil);
  for (int32_t i = 0; i < m.n_soil; ++i)
    if (s.particles.stiffness[i] > 0.0) t.push_back(s.particles.mass[i] / s.particles.stiffness[i]);
  if (t.empty()) return;
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  const double t2 = t[t.size() / 2];  // median of m/k = (critical step)²
  for (int32_t i = 0; i < m.n_soil; ++i) {
    const double k = s.particles.stiffness[i];
    if (!(k > 0.0)) continue;
    const double scaled = k * t2;
    if (scaled > s.particles.mass[i] || both_ways) {
      const double f = scaled / s.particles.mass[i];
      w.inertial_mass[i] = scaled;
      w.inertial_inertia[i] = s.particles.inertia[i] * f;
    }
  }
}

void UpdateMassProperties(const Model& m, State& s) {
  const int32_t n = m.n_particles;
  ParticleState& p = s.particles;
  p.mass.resize(n);
  p.inertia.resize(n);
  const bool water = HasWater(m, s);
  const double rho_w = m.soil.water_density;
  const double rho_s = m.soil.specific_gravity * rho_w;
  const double rho = m.particle_density;
  const double shape = m.dimension == 2 ? 0.5 : 0.4;  // disc ½ m r², sphere ⅖ m r²
  for (int32_t i = 0; i < n; ++i) {
    const double r = p.radius[i];
    double mass = rho * ParticleVolume(m, r);
    if (water && i < m.n_soil) mass = m.solid_volume[i] * rho_s + s.hydraulics.water[i] * rho_w;
    p.mass[i] = mass;
    p.inertia[i] = shape * mass * r * r;
  }
  if (s.mech.valid) RefreshInertialMasses(m, s);
}

}  // namespace mudcrack
