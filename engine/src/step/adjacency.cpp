// EnsureMechanicsWork: the CSR of bond ends per particle, in ascending bond order, and what depends on it.
#include "step/adjacency.h"

#include <vector>

#include "step/integration.h"
#include "step/mass_properties.h"

namespace mudcrack {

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

}  // namespace mudcrack
