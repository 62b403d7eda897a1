// BuildColumnScene: a vertical soil column on a cubic lattice, hydraulics only, for verification of the
// particle flow scheme against the continuum (the analytic series solution of 1D diffusion).
//
// Geometry: soil particles of equal radius r = h/2 touch on a cubic lattice of spacing h, n × n across
// (n × 1 in 2D, the x–z plane) and N high, with N = round(height / h0), h0 = r_min + r_max at the
// case's resolution, then h = height / N so the column is exactly `height` tall; n = round(width / h)
// (at least 1). Fixed boundary particles of the same size line the four sides and the base, one lattice
// site out, each bonded to the soil particle it touches; the top is open. Every soil–soil and
// soil–boundary face neighbour is bonded (bonds have zero gap). So every soil particle has six
// contacts except those of the top layer (five): on the interior, Eq. 39 gives d_i = D h² and the pair
// flux is exactly the continuum flux D h² Δθ/h. Equivalent volumes are the lattice cells (V0 = h³,
// h² × 1 m in 2D), A_ss0 the column's cross-section. Positions never move (no mechanics); shrinkage
// still changes V, θ and the radii if the case's shrinkage coefficient is not 0.
#include <algorithm>
#include <cmath>
#include <vector>

#include "scenes/scenes.h"
#include "step/hydraulics.h"
#include "step/surfaces.h"

namespace mudcrack {

Status BuildColumnScene(const CaseSpec& c, Model* m, State* s) {
  *m = Model();
  *s = State();
  if (Status st = ModelParamsFromCase(c, m); !st.ok()) return st;
  m->scene = "column";
  m->run_hydraulics = true;
  m->run_mechanics = false;
  const bool flat = c.geometry.dimension == 2;
  const double height = c.geometry.height_mm * 1e-3;
  const double h0 = (c.geometry.r_min_mm + c.geometry.r_max_mm) * 1e-3 * RadiusScale(c);
  if (!(height > 0.0) || !(h0 > 0.0))
    return Status::InvalidArgument("geometry.height_mm, geometry.r_min_mm, geometry.r_max_mm: must be > 0");
  const int nz = std::max(1, static_cast<int>(std::lround(height / h0)));
  const double h = height / nz;
  const int n = std::max(1, static_cast<int>(std::lround(c.geometry.width_mm * 1e-3 / h)));
  const int ny = flat ? 1 : n;
  if (static_cast<int64_t>(n) * ny * nz > 20'000'000)
    return Status::InvalidArgument("resolution: the column would need more than 2e7 particles");

  // lattice sites: soil at (ix, iy, iz) ∈ [0,n)×[0,ny)×[0,nz); boundary one site outside the sides and base
  const int lo_y = flat ? 0 : -1, hi_y = flat ? 0 : ny;
  auto is_soil = [&](int ix, int iy, int iz) { return ix >= 0 && ix < n && iy >= 0 && iy < ny && iz >= 0 && iz < nz; };
  auto is_boundary = [&](int ix, int iy, int iz) {
    if (is_soil(ix, iy, iz) || iz >= nz || iz < -1) return false;
    const bool in_x = ix >= 0 && ix < n, in_y = iy >= 0 && iy < ny;
    if (iz == -1) return in_x && in_y;  // base
    return (in_y && (ix == -1 || ix == n)) || (!flat && in_x && (iy == -1 || iy == ny));  // sides
  };
  const int sx = n + 2, sy = flat ? 1 : ny + 2, sz = nz + 1;  // site box [−1, n] × [lo_y, hi_y] × [−1, nz)
  std::vector<int32_t> index(static_cast<size_t>(sx) * sy * sz, -1);
  auto site = [&](int ix, int iy, int iz) -> int32_t& {
    return index[(static_cast<size_t>(iz + 1) * sy + (iy - lo_y)) * sx + (ix + 1)];
  };
  std::vector<Vec3> pos;
  auto add = [&](int ix, int iy, int iz) {
    site(ix, iy, iz) = static_cast<int32_t>(pos.size());
    pos.emplace_back((ix + 0.5) * h, flat ? 0.0 : (iy + 0.5) * h, (iz + 0.5) * h);
  };
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < n; ++ix) add(ix, iy, iz);
  m->n_soil = static_cast<int32_t>(pos.size());
  for (int iz = -1; iz < nz; ++iz)
    for (int iy = lo_y; iy <= hi_y; ++iy)
      for (int ix = -1; ix <= n; ++ix)
        if (is_boundary(ix, iy, iz)) add(ix, iy, iz);
  m->n_particles = static_cast<int32_t>(pos.size());
  m->position0 = pos;
  m->radius0.assign(m->n_particles, 0.5 * h);
  m->prescribed_velocity.assign(m->n_particles, Vec3::Zero());

  // bonds: each soil particle to its +x, +y, +z soil neighbours and to every boundary face neighbour
  const int dirs[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < n; ++ix) {
        const int32_t a = site(ix, iy, iz);
        for (const auto& d : dirs) {
          if (flat && d[1] != 0) continue;
          const int jx = ix + d[0], jy = iy + d[1], jz = iz + d[2];
          if (is_soil(jx, jy, jz)) {
            const int32_t b = site(jx, jy, jz);
            if (b < a) continue;  // each soil pair once
            m->bond_i.push_back(a), m->bond_j.push_back(b), m->bond_type.push_back(BondType::kSoilSoil);
          } else if (is_boundary(jx, jy, jz)) {
            m->bond_i.push_back(a), m->bond_j.push_back(site(jx, jy, jz));
            m->bond_type.push_back(BondType::kSoilBoundary);
          }
        }
      }

  // equivalent volumes = lattice cells; solids of a saturated slurry at w0
  const double cell_volume = flat ? h * h : h * h * h;
  const double e0 = m->soil.w0 * m->soil.specific_gravity;
  const double n0 = e0 / (1.0 + e0);
  m->volume0.assign(m->n_soil, cell_volume);
  m->solid_volume.assign(m->n_soil, (1.0 - n0) * cell_volume);
  m->evaporation.top_area0 = flat ? n * h : n * h * n * h;
  m->box_lo = Vec3(0.0, 0.0, 0.0);
  m->box_hi = Vec3(n * h, flat ? 0.0 : n * h, height);
  m->particle_density = c.motion.density;

  // state: fixed geometry, saturated water, no mechanical history
  *s = MakeState(*m);
  InitHydraulics(*m, *s);
  FindSurfaces(*m, *s);
  return Status::Ok();
}

}  // namespace mudcrack

namespace mudcrack {

CaseSpec ColumnPreset() {
  // The verification column: linear diffusion (constant D = 1e-8 m²/s) under a constant top flux
  // through the rectangular samples' 12.4 mm, no shrinkage, so that θ(z, t) has the series solution of
  // tests/engine/scenes/column_test.cpp. A 1D check of the paper's hydraulics is the same column with
  // hydraulics.law = van-genuchten, soil.shrinkage_coefficient = 0.0056 and the sr1 evaporation table.
  CaseSpec c;
  c.preset = "column";
  c.scene = "column";
  c.geometry.mould = "rectangular";
  c.geometry.height_mm = 12.4;
  c.geometry.width_mm = 2.3;  // 2 × 2 particles across at resolution 1
  c.geometry.length_mm = 2.3;
  c.soil.w0_pct = 159.6;
  c.soil.shrinkage_coefficient = 0.0;
  c.hydraulics.law = "constant";
  c.hydraulics.constant_diffusivity_mm2_per_h = 36.0;
  c.evaporation.rate_mm_per_h = {{0.0}, {0.18}};
  c.coupling.mechanics = false;
  c.output.sample_every_h = 0.25;
  c.output.hdf5 = false;
  c.output.png = false;
  c.stop.end_time_h = 10.0;
  return c;
}

}  // namespace mudcrack
