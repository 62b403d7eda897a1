// ContinuumView: the top view as the continuum each particle stands for — soil wherever a surface
// grain is seen or an intact bond joins two surface grains, open (dark) only where bonds broke or the
// layer opened — and which of the top view's cracked cells lie across broken or intact bonds
// (definitions in observables.h, "continuum view").
#include <algorithm>
#include <cmath>

#include "step/observables.h"

namespace mudcrack {
namespace {

constexpr double kBandWidth = 0.55;  // a bridge's half-width per unit of the pair's plan distance [-]

// A soil particle is at the surface when its top reaches within the crack depth of the local surface
// over its centre.
bool AtSurface(const TopView& v, const State& s, int32_t i) {
  const Vec3& p = s.particles.x[i];
  const int ix = static_cast<int>(std::floor((p.x() - v.x0) / v.cell));
  const int iy = v.ny == 1 ? 0 : static_cast<int>(std::floor((p.y() - v.y0) / v.cell));
  if (ix < 0 || iy < 0 || ix >= v.nx || iy >= v.ny) return false;
  const double surface = v.surface[static_cast<size_t>(iy) * v.nx + ix];
  return std::isfinite(surface) && p.z() + s.particles.radius[i] >= surface - v.crack_depth;
}

// Calls f(cell) for every cell whose centre projects onto the plan segment a–b (not beyond its ends)
// within `half` of it: the band between the two grains (the grains themselves are the top view's).
template <class F>
void ForCapsule(const TopView& v, const Vec3& a, const Vec3& b, double half, F&& f) {
  const double two_d = v.ny == 1;
  const double lo_x = std::min(a.x(), b.x()) - half, hi_x = std::max(a.x(), b.x()) + half;
  const double lo_y = two_d ? 0.0 : std::min(a.y(), b.y()) - half, hi_y = two_d ? 0.0 : std::max(a.y(), b.y()) + half;
  const int ix0 = std::max(0, static_cast<int>(std::ceil((lo_x - v.x0) / v.cell - 0.5)));
  const int ix1 = std::min(v.nx - 1, static_cast<int>(std::floor((hi_x - v.x0) / v.cell - 0.5)));
  const int iy0 = two_d ? 0 : std::max(0, static_cast<int>(std::ceil((lo_y - v.y0) / v.cell - 0.5)));
  const int iy1 = two_d ? 0 : std::min(v.ny - 1, static_cast<int>(std::floor((hi_y - v.y0) / v.cell - 0.5)));
  const double dx = b.x() - a.x(), dy = two_d ? 0.0 : b.y() - a.y(), len2 = dx * dx + dy * dy;
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double px = v.CellCentreX(ix) - a.x(), py = two_d ? 0.0 : v.CellCentreY(iy) - a.y();
      const double t = len2 > 0 ? (px * dx + py * dy) / len2 : 0.0;
      if (t < 0.0 || t > 1.0) continue;
      const double ex = px - t * dx, ey = py - t * dy;
      if (ex * ex + ey * ey <= half * half) f(static_cast<size_t>(iy) * v.nx + ix);
    }
}

}  // namespace

void CoverBonds(const Model& m, const State& s, const TopView& v, BondCover* out) {
  const size_t cells = static_cast<size_t>(v.nx) * v.ny;
  out->intact_owner.assign(cells, -1);
  out->broken.assign(cells, 0);
  const int32_t n_soil = std::min<int32_t>(m.n_soil, static_cast<int32_t>(s.particles.x.size()));
  if (s.particles.radius.size() < static_cast<size_t>(n_soil) || v.surface.size() != cells) return;
  std::vector<int8_t> surface(n_soil, -1);  // −1 not yet asked, 0 no, 1 yes
  auto at_surface = [&](int32_t i) {
    if (surface[i] < 0) surface[i] = AtSurface(v, s, i) ? 1 : 0;
    return surface[i] == 1;
  };
  const size_t nb = m.bond_i.size();
  for (size_t b = 0; b < nb; ++b) {
    if (m.bond_type[b] != BondType::kSoilSoil) continue;
    const int32_t i = m.bond_i[b], j = m.bond_j[b];
    if (i >= n_soil || j >= n_soil || !at_surface(i) || !at_surface(j)) continue;
    const double ri = s.particles.radius[i], rj = s.particles.radius[j];
    const bool broken = b < s.bonds.broken.size() && s.bonds.broken[b];
    const Vec3 d = s.particles.x[j] - s.particles.x[i];
    const double plan = v.ny == 1 ? std::abs(d.x()) : std::hypot(d.x(), d.y());
    const double half = broken ? kBandWidth * (ri + rj) : std::max(std::min(ri, rj), kBandWidth * plan);
    const int32_t owner = s.particles.x[i].z() + s.particles.radius[i] >= s.particles.x[j].z() + s.particles.radius[j] ? i : j;
    ForCapsule(v, s.particles.x[i], s.particles.x[j], half, [&](size_t c) {
      if (broken)
        out->broken[c] = 1;
      else if (out->intact_owner[c] < 0)
        out->intact_owner[c] = owner;
    });
  }
}

void ContinuumSoil(const TopView& v, const BondCover& cover, int64_t min_wall_gap_cells, std::vector<int32_t>* soil_owner) {
  const int nx = v.nx, ny = v.ny;
  const size_t cells = static_cast<size_t>(nx) * ny;
  std::vector<int32_t>& soil = *soil_owner;
  soil.assign(cells, -1);
  for (size_t c = 0; c < cells; ++c) {
    if (!v.in_mould[c]) continue;
    if (v.owner[c] >= 0 && v.height[c] >= v.surface[c] - v.crack_depth)
      soil[c] = v.owner[c];
    else if (cover.intact_owner[c] >= 0)
      soil[c] = cover.intact_owner[c];
  }
  // the open regions (8-connected): a gap at the mould's edge of at least min_wall_gap_cells stays
  // open whole (the layer left the wall); elsewhere only the cells under a broken bond's bridge are
  // open (the crack), the rest are pores of the continuum
  auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < nx && y < ny; };
  std::vector<uint8_t> seen(cells, 0);
  std::vector<size_t> region, stack;
  for (size_t c0 = 0; c0 < cells; ++c0) {
    if (seen[c0] || !v.in_mould[c0] || soil[c0] >= 0) continue;
    region.clear();
    stack.assign(1, c0);
    seen[c0] = 1;
    bool at_edge = false;
    while (!stack.empty()) {
      const size_t c = stack.back();
      stack.pop_back();
      region.push_back(c);
      const int x = static_cast<int>(c % nx), y = static_cast<int>(c / nx);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          if (!in(x + dx, y + dy)) {
            at_edge = true;
            continue;
          }
          const size_t d = static_cast<size_t>(y + dy) * nx + x + dx;
          if (!v.in_mould[d]) {
            at_edge = true;
          } else if (!seen[d] && soil[d] < 0) {
            seen[d] = 1;
            stack.push_back(d);
          }
        }
    }
    if (at_edge && static_cast<int64_t>(region.size()) >= min_wall_gap_cells) continue;
    for (size_t c : region)
      if (!cover.broken[c]) soil[c] = kPoreCell;
  }
  // pores take the colour of the grain before them in their row (or after, at a row's start)
  for (int y = 0; y < ny; ++y) {
    int32_t last = -1;
    for (int pass = 0; pass < 2; ++pass)
      for (int x = 0; x < nx; ++x) {
        int32_t& o = soil[static_cast<size_t>(y) * nx + x];
        if (o >= 0)
          last = o;
        else if (o == kPoreCell && last >= 0)
          o = last;
      }
  }
}

int64_t GrainFootprintCells(const Model& m, const TopView& v) {
  double r_mean = 0.0;
  const int32_t n = std::min<int32_t>(m.n_soil, static_cast<int32_t>(m.radius0.size()));
  for (int32_t i = 0; i < n; ++i) r_mean += m.radius0[i];
  r_mean = n > 0 ? r_mean / n : 0.0;
  return v.cell > 0 ? static_cast<int64_t>(std::ceil(4.0 * r_mean * r_mean / (v.cell * v.cell))) : 1;
}

void ContinuumTopView(const Model& m, const State& s, const TopView& v, TopView* out,
                      std::vector<int32_t>* soil_owner) {
  BondCover cover;
  CoverBonds(m, s, v, &cover);
  ContinuumTopView(m, v, cover, out, soil_owner);
}

void ContinuumTopView(const Model& m, const TopView& v, const BondCover& cover, TopView* out,
                      std::vector<int32_t>* soil_owner) {
  std::vector<int32_t> local;
  std::vector<int32_t>& soil = soil_owner != nullptr ? *soil_owner : local;
  ContinuumSoil(v, cover, GrainFootprintCells(m, v), &soil);
  *out = v;
  out->cracked_cells = 0;
  for (size_t c = 0; c < out->cracked.size(); ++c) {
    out->cracked[c] = v.in_mould[c] && soil[c] == -1 ? 1 : 0;
    out->cracked_cells += out->cracked[c];
  }
}

void ShareOfCrackedCells(const TopView& v, const BondCover& cover, double* across_broken, double* across_intact) {
  int64_t cracked = 0, broken = 0, intact = 0;
  for (size_t c = 0; c < v.cracked.size(); ++c) {
    if (!(v.in_mould[c] && v.cracked[c])) continue;
    ++cracked;
    broken += cover.broken[c] != 0;
    intact += cover.intact_owner[c] >= 0;
  }
  *across_broken = cracked > 0 ? static_cast<double>(broken) / static_cast<double>(cracked) : 0.0;
  *across_intact = cracked > 0 ? static_cast<double>(intact) / static_cast<double>(cracked) : 0.0;
}

}  // namespace mudcrack
