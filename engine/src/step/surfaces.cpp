// FindSurfaces (ray-up test on a column grid, crack faces from opened broken bonds) and the
// evaporation demand of Eqs. 43–44.
#include "step/surfaces.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "step/hydraulics.h"

namespace mudcrack {

namespace {

// Radius of the "ray" as a fraction of the particle's radius. A mathematical line threads through the
// pores of a random packing and reports buried particles as exposed; a ray half as thick as the
// particle does not (tests/engine/step/surfaces_test.cpp), and on a lattice it still sees the top
// layer only.
constexpr double kRayRadius = 0.5;

}  // namespace

double EvaporativeArea(const Model& m, const State& s, int32_t i) {
  const double r = s.particles.radius[i];
  return m.dimension == 2 ? 2.0 * r : std::numbers::pi * r * r;
}

void FindSurfaces(const Model& m, State& s) {
  EnsureHydraulicWork(m, s);
  const int32_t n = m.n_soil;
  if (n == 0) return;
  const std::vector<Vec3>& x = s.particles.x;
  const std::vector<double>& r = s.particles.radius;
  const bool flat = m.dimension == 2;  // 2D: the column grid is one row along x

  // column grid over the soil's horizontal extent, cell ≈ smallest radius (coarsened past ~4 cells/particle)
  double lo_x = x[0].x(), hi_x = lo_x, lo_y = x[0].y(), hi_y = lo_y, r_lo = r[0], r_hi = r[0];
  for (int32_t i = 1; i < n; ++i) {
    lo_x = std::min(lo_x, x[i].x()), hi_x = std::max(hi_x, x[i].x());
    lo_y = std::min(lo_y, x[i].y()), hi_y = std::max(hi_y, x[i].y());
    r_lo = std::min(r_lo, r[i]), r_hi = std::max(r_hi, r[i]);
  }
  if (flat) lo_y = hi_y = 0.0;
  double cell = r_lo;
  auto cells_along = [&](double extent) { return std::max<int64_t>(1, static_cast<int64_t>(extent / cell) + 1); };
  while (cells_along(hi_x - lo_x) * cells_along(hi_y - lo_y) > 4 * static_cast<int64_t>(n) + 64) cell *= 1.5;
  const int64_t nx = cells_along(hi_x - lo_x), ny = flat ? 1 : cells_along(hi_y - lo_y);
  auto cell_of = [&](double v, double lo, int64_t count) {
    return std::clamp<int64_t>(static_cast<int64_t>((v - lo) / cell), 0, count - 1);
  };
  std::vector<int32_t> start(nx * ny + 1, 0), items(n);
  std::vector<int64_t> home(n);
  for (int32_t i = 0; i < n; ++i) {
    home[i] = cell_of(x[i].x(), lo_x, nx) + nx * (flat ? 0 : cell_of(x[i].y(), lo_y, ny));
    ++start[home[i] + 1];
  }
  for (int64_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  {
    std::vector<int32_t> fill(start.begin(), start.end() - 1);
    for (int32_t i = 0; i < n; ++i) items[fill[home[i]]++] = i;
  }
  const int64_t reach = static_cast<int64_t>(std::ceil((1.0 + kRayRadius) * r_hi / cell));

  HydraulicState& h = s.hydraulics;
#pragma omp parallel for schedule(static) if (n > 4096)
  for (int32_t i = 0; i < n; ++i) {
    // covered from above?
    const int64_t cx = home[i] % nx, cy = home[i] / nx;
    bool covered = false;
    for (int64_t gy = std::max<int64_t>(0, cy - reach); gy <= std::min(ny - 1, cy + reach) && !covered; ++gy) {
      for (int64_t gx = std::max<int64_t>(0, cx - reach); gx <= std::min(nx - 1, cx + reach) && !covered; ++gx) {
        const int64_t c = gx + nx * gy;
        for (int32_t k = start[c]; k < start[c + 1]; ++k) {
          const int32_t j = items[k];
          if (j == i || x[j].z() <= x[i].z()) continue;
          const double dx = x[j].x() - x[i].x(), dy = flat ? 0.0 : x[j].y() - x[i].y();
          const double reach_j = r[j] + kRayRadius * r[i];
          if (dx * dx + dy * dy < reach_j * reach_j) {
            covered = true;
            break;
          }
        }
      }
    }
    uint8_t kind = covered ? 0 : 1;
    if (covered) {
      for (int32_t k = h.bond_offset[i]; k < h.bond_offset[i + 1]; ++k) {
        if (!BondInContact(m, s, h.bond_list[k])) {
          kind = 2;
          break;
        }
      }
    }
    h.surface[i] = kind;
  }
}

void ComputeEvaporationDemand(const Model& m, State& s, double t0, double dt) {
  HydraulicState& h = s.hydraulics;
  const int32_t n = m.n_soil;
  const EvaporationParams& e = m.evaporation;
  std::fill(h.demand.begin(), h.demand.end(), 0.0);
  if (!e.enabled || e.rate.empty() || dt <= 0.0) return;
  const double rate = e.rate.Integral(t0, t0 + dt) / dt;  // mean E over the step [m/s]
  double a_top = 0.0, a_crack = 0.0;
  for (int32_t i = 0; i < n; ++i) {
    if (h.surface[i] == 1) a_top += EvaporativeArea(m, s, i);
    if (h.surface[i] == 2) a_crack += EvaporativeArea(m, s, i);
  }
  const double exposed = a_top + e.crack_flux_factor * a_crack;
  if (exposed <= 0.0) {
    h.shortfall += rate * e.top_area0 * dt;
    return;
  }
  const double q_top = rate * e.top_area0 / exposed;  // E_ss [m/s]
  const double q_crack = e.crack_flux_factor * q_top; // E_cs [m/s]
#pragma omp parallel for schedule(static) if (n > 4096)
  for (int32_t i = 0; i < n; ++i) {
    if (h.surface[i] == 1) h.demand[i] = q_top * EvaporativeArea(m, s, i);
    else if (h.surface[i] == 2) h.demand[i] = q_crack * EvaporativeArea(m, s, i);
  }
}

}  // namespace mudcrack
