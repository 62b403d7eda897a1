// InitMechanics, UpdateMassProperties, UpdateBondParameters and the shared helpers of the mechanical
// stages (water content per pair, contact areas, adjacency, inertial masses).
#include "step/mechanics_init.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "contact/cohesive_frictional.h"
#include "contact/linear_coulomb.h"
#include "step/integration.h"
#include "step/mechanics.h"
#include "step/neighbor_search.h"

namespace mudcrack {
namespace {

constexpr double kPi = 3.14159265358979323846;

double ParticleVolume(const Model& m, double r) {
  return m.dimension == 2 ? kPi * r * r * 1.0 : 4.0 / 3.0 * kPi * r * r * r;  // 2D: discs 1 m thick
}

bool HasWater(const Model& m, const State& s) {
  return m.run_hydraulics && static_cast<int32_t>(s.hydraulics.water.size()) == m.n_soil &&
         static_cast<int32_t>(m.solid_volume.size()) == m.n_soil;
}

}  // namespace

int MechanicsThreads(const Model& m, int64_t work) {
  if (work < 1024) return 1;
  return m.source.threads > 0 ? m.source.threads : omp_get_max_threads();
}

double ParticleWaterContent(const Model& m, const State& s, int32_t i) {
  if (HasWater(m, s) && i < m.n_soil) {
    const double vs = m.solid_volume[i];
    return vs > 0.0 ? s.hydraulics.water[i] / (vs * m.soil.specific_gravity) : 0.0;
  }
  return m.source.loading.water_content_pct / 100.0;
}

double PairWaterContent(const Model& m, const State& s, int32_t i, int32_t j) {
  const bool si = i < m.n_soil, sj = j < m.n_soil;
  if (si && sj) return 0.5 * (ParticleWaterContent(m, s, i) + ParticleWaterContent(m, s, j));
  if (si) return ParticleWaterContent(m, s, i);
  if (sj) return ParticleWaterContent(m, s, j);
  return m.source.loading.water_content_pct / 100.0;
}

double ContactArea(const Model& m, double ri, double rj) {
  const double r = std::min(ri, rj);
  return m.dimension == 2 ? 2.0 * r * 1.0 : kPi * r * r;
}

void EnsureMechanicsWork(const Model& m, State& s) {
  MechanicsWork& w = s.mech;
  const int32_t n = m.n_particles;
  const int32_t nb = m.n_bonds0();
  const bool sized = static_cast<int32_t>(w.bond_offset.size()) == n + 1 &&
                     static_cast<int32_t>(w.bond_entry.size()) == 2 * nb;
  if (w.valid && sized) return;
  // bond adjacency: counts, prefix sums, then entries in ascending bond order
  w.bond_offset.assign(n + 1, 0);
  for (int32_t b = 0; b < nb; ++b) {
    ++w.bond_offset[m.bond_i[b] + 1];
    ++w.bond_offset[m.bond_j[b] + 1];
  }
  for (int32_t p = 0; p < n; ++p) w.bond_offset[p + 1] += w.bond_offset[p];
  w.bond_entry.assign(2 * static_cast<size_t>(nb), 0);
  std::vector<int32_t> fill(w.bond_offset.begin(), w.bond_offset.end() - 1);
  for (int32_t b = 0; b < nb; ++b) {
    w.bond_entry[fill[m.bond_i[b]]++] = 2 * b;
    w.bond_entry[fill[m.bond_j[b]]++] = 2 * b + 1;
  }
  w.valid = true;
  w.rebuild_contacts = true;
  RefreshBondStiffness(m, s, nullptr);
  if (static_cast<int32_t>(s.particles.stiffness.size()) != n) ComputeParticleStiffness(m, s);
  RefreshInertialMasses(m, s);
}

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
  const double rho = m.particle_density > 0.0 ? m.particle_density : m.source.motion.density;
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

void UpdateBondParameters(const Model& m, State& s) {
  const int32_t nb = m.n_bonds0();
  BondState& b = s.bonds;
  b.kn.resize(nb);
  b.strength.resize(nb);
  b.softening.resize(nb);
  b.area.resize(nb);
  const BondParams& bp = m.bond;
  const bool tables = !bp.young_modulus.empty() && !bp.tensile_strength.empty() && !bp.softening.empty();
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, nb))
  for (int32_t k = 0; k < nb; ++k) {
    const int32_t i = m.bond_i[k], j = m.bond_j[k];
    const double ri = s.particles.radius[i], rj = s.particles.radius[j];
    const double w = PairWaterContent(m, s, i, j);
    double e = tables ? bp.young_modulus.At(w) : 0.0;
    double st = tables ? bp.tensile_strength.At(w) : 0.0;
    double u0 = tables ? bp.softening.At(w) : 0.0;
    if (m.bond_type[k] == BondType::kSoilBoundary) {
      e *= bp.mould_stiffness_factor;
      st *= bp.mould_strength_factor;
      u0 *= bp.mould_softening_factor;
    }
    b.kn[k] = e / (ri + rj);
    b.strength[k] = st;
    b.softening[k] = u0;
    b.area[k] = ContactArea(m, ri, rj);
  }
  UpdateContactParameters(m, s);
  if (s.mech.valid && static_cast<int32_t>(s.particles.stiffness.size()) == m.n_particles) {
    RefreshBondStiffness(m, s, nullptr);
    ComputeParticleStiffness(m, s);
    RefreshInertialMasses(m, s);
  }
}

void UpdateContactParameters(const Model& m, State& s) {
  const ContactState& c = s.contacts;
  MechanicsWork& w = s.mech;
  const int32_t nc = static_cast<int32_t>(c.i.size());
  w.contact_kn.resize(nc);
  w.contact_area.resize(nc);
  w.contact_friction.resize(nc);
  const BondParams& bp = m.bond;
  const FrictionParams& fp = m.friction;
  const bool table = !bp.young_modulus.empty();
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, nc))
  for (int32_t k = 0; k < nc; ++k) {
    const int32_t i = c.i[k], j = c.j[k];
    const double ri = s.particles.radius[i], rj = s.particles.radius[j];
    const bool mould = !(i < m.n_soil && j < m.n_soil);
    double e = table ? bp.young_modulus.At(PairWaterContent(m, s, i, j)) : 0.0;
    if (mould) e *= bp.mould_stiffness_factor;
    w.contact_kn[k] = fp.normal_stiffness_factor * e / (ri + rj);
    w.contact_area[k] = ContactArea(m, ri, rj);
    w.contact_friction[k] = mould ? fp.mould_friction : fp.friction;
  }
}

void InitMechanics(const Model& m, State& s) {
  const int32_t n = m.n_particles;
  const int32_t nb = m.n_bonds0();
  ParticleState& p = s.particles;
  if (static_cast<int32_t>(p.x.size()) != n) p.x = m.position0;
  if (static_cast<int32_t>(p.radius.size()) != n) p.radius = m.radius0;
  p.v.assign(n, Vec3::Zero());
  p.omega.assign(n, Vec3::Zero());
  p.force.assign(n, Vec3::Zero());
  p.torque.assign(n, Vec3::Zero());
  p.stiffness.assign(n, 0.0);
  UpdateMassProperties(m, s);

  BondState& b = s.bonds;
  b.broken.assign(nb, 0);
  b.gap0.resize(nb);
  b.normal.resize(nb);
  for (int32_t k = 0; k < nb; ++k) {
    const Vec3 d = p.x[m.bond_j[k]] - p.x[m.bond_i[k]];
    const double dist = d.norm();
    b.gap0[k] = dist - p.radius[m.bond_i[k]] - p.radius[m.bond_j[k]];
    b.normal[k] = dist > 0.0 ? Vec3(d / dist) : Vec3::UnitZ();
  }
  b.un_plastic.assign(nb, 0.0);
  b.us.assign(nb, Vec3::Zero());
  b.us_plastic.assign(nb, Vec3::Zero());
  b.plastic_n.assign(nb, 0.0);
  b.plastic_s.assign(nb, 0.0);
  b.damage.assign(nb, 0.0);
  b.mode_angle.assign(nb, 0.0);
  b.normal_stress.assign(nb, 0.0);
  b.force.assign(nb, Vec3::Zero());

  s.contacts = ContactState();
  s.contacts.skin = DefaultSkin(m, s);
  s.mech = MechanicsWork();
  UpdateBondParameters(m, s);
  EnsureMechanicsWork(m, s);
  BuildNeighborList(m, s);
  ComputeParticleStiffness(m, s);
  RefreshInertialMasses(m, s);
  s.dt_mech = CriticalTimeStep(m, s);

  // fixed force scale of the relaxation criterion (physics.md §6): the mean soil particle weight, or
  // without gravity the mean tensile capacity σt·A_c of the bonds
  if (s.force_scale <= 0.0) {
    double weight = 0.0, capacity = 0.0;
    const double g = m.motion.gravity.norm();
    for (int32_t i = 0; i < m.n_soil; ++i) weight += p.mass[i] * g;
    for (int32_t k = 0; k < nb; ++k) capacity += b.strength[k] * b.area[k];
    if (m.n_soil > 0 && weight > 0.0) {
      s.force_scale = weight / m.n_soil;
    } else if (nb > 0 && capacity > 0.0) {
      s.force_scale = capacity / nb;
    } else {
      s.force_scale = 1.0;
    }
  }
}

}  // namespace mudcrack
