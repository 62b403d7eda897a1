// InitMechanics: the mechanical part of a freshly built state (velocities, bond history and gaps,
// parameters, adjacency, neighbour list, critical step and the relaxation's force scale).
#include <vector>

#include "step/adjacency.h"
#include "step/integration.h"
#include "step/mass_properties.h"
#include "step/mechanics.h"
#include "step/neighbor_search.h"

namespace mudcrack {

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

  // fixed force scale of the relaxation criterion (docs/model.md §6): the mean soil particle weight, or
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
