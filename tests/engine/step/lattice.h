// Test helper: small bonded models (simple cubic lattices, packings) built directly, without a scene.
#ifndef MUDCRACK_TESTS_ENGINE_STEP_LATTICE_H_
#define MUDCRACK_TESTS_ENGINE_STEP_LATTICE_H_

#include <cmath>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "sample/packing.h"
#include "step/mechanics.h"

namespace mudcrack {
namespace testing_lattice {

// Werribee-like bond tables at one water content: E* [Pa], σt [Pa], u0 [m].
inline void SetConstantBondTables(Model* m, double e, double sigma_t, double u0) {
  m->bond.young_modulus = Table{{0.0, 1.0}, {e, e}};
  m->bond.tensile_strength = Table{{0.0, 1.0}, {sigma_t, sigma_t}};
  m->bond.softening = Table{{0.0, 1.0}, {u0, u0}};
}

// A simple cubic lattice nx × ny × nz of radius r touching spheres (spacing 2r), bonded to its 6
// neighbours; the bottom layer is boundary (fixed) when `fixed_base`. 2D (dim 2): nx × nz discs, y = 0.
inline void BuildLattice(int nx, int ny, int nz, double r, bool fixed_base, int dim, Model* m) {
  *m = Model();
  m->dimension = dim;
  m->run_hydraulics = false;
  m->particle_density = 2000.0;
  std::vector<Vec3> soil, bnd;
  std::vector<int> soil_id, bnd_id;
  if (dim == 2) ny = 1;
  auto id = [&](int ix, int iy, int iz) { return (iz * ny + iy) * nx + ix; };
  std::vector<int> index(nx * ny * nz);
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const Vec3 x(2 * r * ix, dim == 2 ? 0.0 : 2 * r * iy, 2 * r * iz);
        if (fixed_base && iz == 0) {
          bnd.push_back(x);
          bnd_id.push_back(id(ix, iy, iz));
        } else {
          soil.push_back(x);
          soil_id.push_back(id(ix, iy, iz));
        }
      }
  m->n_soil = static_cast<int32_t>(soil.size());
  m->n_particles = static_cast<int32_t>(soil.size() + bnd.size());
  for (size_t k = 0; k < soil.size(); ++k) index[soil_id[k]] = static_cast<int>(k);
  for (size_t k = 0; k < bnd.size(); ++k) index[bnd_id[k]] = static_cast<int>(soil.size() + k);
  m->position0 = soil;
  m->position0.insert(m->position0.end(), bnd.begin(), bnd.end());
  m->radius0.assign(m->n_particles, r);
  m->prescribed_velocity.assign(m->n_particles, Vec3::Zero());
  BondPairs pairs;
  FindBondPairs(m->position0, m->radius0, m->n_soil, 0.05, &pairs);
  m->bond_i = pairs.i;
  m->bond_j = pairs.j;
  m->bond_type = pairs.type;
  m->box_lo = Vec3::Zero();
  m->box_hi = Vec3(2 * r * (nx - 1), 2 * r * (ny - 1), 2 * r * (nz - 1));
  m->loading.water_content = 21.3 / 100.0;
  m->threads = 1;
}

}  // namespace testing_lattice
}  // namespace mudcrack

#endif  // MUDCRACK_TESTS_ENGINE_STEP_LATTICE_H_
