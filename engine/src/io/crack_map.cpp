// Crack maps: the analyzer's top view drawn as an RGB picture (see crack_map.h).
#include "io/crack_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack {
namespace {

// Pixels per cell: small samples are scaled up so the picture is at least ~600 px on its long side.
int ScaleFor(int nx, int ny) { return std::clamp(600 / std::max(1, std::max(nx, ny)), 1, 8); }

void FillBlock(RgbImage* image, int px, int py, int scale, Rgb c) {
  for (int dy = 0; dy < scale; ++dy)
    for (int dx = 0; dx < scale; ++dx) image->Set(px + dx, py + dy, c);
}

// Water content of soil particle i [-] (the initial one when the state carries no water).
double ParticleW(const Model& m, const State& s, int32_t i) {
  if (static_cast<size_t>(i) < s.hydraulics.water.size() && static_cast<size_t>(i) < m.solid_volume.size() &&
      m.solid_volume[i] > 0 && m.soil.specific_gravity > 0)
    return s.hydraulics.water[i] / (m.soil.specific_gravity * m.solid_volume[i]);
  return m.soil.w0;
}

Rgb SoilColour(const Model& m, double w, double shade) {
  const double span = m.soil.w0 - m.soil.shrinkage_limit;
  const double t = span > 0 ? std::clamp((w - m.soil.shrinkage_limit) / span, 0.0, 1.0) : 1.0;
  Rgb c;
  for (int k = 0; k < 3; ++k) {
    const double base = kDrySoilColour[k] + t * (kWetSoilColour[k] - kDrySoilColour[k]);
    c[k] = static_cast<uint8_t>(std::clamp(std::lround(base * shade), 0L, 255L));
  }
  return c;
}

void RenderTopView(const Model& m, const State& s, const TopView& v, RgbImage* image) {
  const int scale = ScaleFor(v.nx, v.ny);
  image->Resize(v.nx * scale, v.ny * scale, kBackgroundColour);
  // light from the north-west, a little above the horizon; a flat surface gets shade 1
  const double lx = -1.0, ly = 1.0, lz = 1.5, ln = std::sqrt(lx * lx + ly * ly + lz * lz);
  const double flat = lz / ln;
  auto h_at = [&](int ix, int iy, double fallback) {
    if (ix < 0 || iy < 0 || ix >= v.nx || iy >= v.ny) return fallback;
    const double h = v.height[static_cast<size_t>(iy) * v.nx + ix];
    return std::isfinite(h) ? h : fallback;
  };
  for (int iy = 0; iy < v.ny; ++iy) {
    const double y = v.CellCentreY(iy);
    for (int ix = 0; ix < v.nx; ++ix) {
      const size_t c = static_cast<size_t>(iy) * v.nx + ix;
      const double x = v.CellCentreX(ix);
      Rgb colour = kBackgroundColour;
      if (v.in_mould[c] && v.cracked[c]) {
        colour = kCrackColour;
      } else if (v.in_mould[c]) {
        // relief shading from the height gradient, darker where one looks down into a hollow
        const double h = v.height[c];
        const double hx = (h_at(ix + 1, iy, h) - h_at(ix - 1, iy, h)) / (2 * v.cell);
        const double hy = (h_at(ix, iy + 1, h) - h_at(ix, iy - 1, h)) / (2 * v.cell);
        const double lambert = std::max(0.0, (-hx * lx - hy * ly + lz) / (ln * std::sqrt(hx * hx + hy * hy + 1.0)));
        double shade = std::clamp(0.75 + 0.25 * lambert / flat, 0.55, 1.1);
        if (v.crack_depth > 0) shade *= 1.0 - 0.3 * std::clamp((v.surface[c] - h) / v.crack_depth, 0.0, 1.0);
        colour = SoilColour(m, ParticleW(m, s, v.owner[c]), shade);
      } else {
        // outside the mould: its outline, 1.5 cells wide, else background
        double d;
        if (v.circular) {
          d = std::hypot(x - v.cx, y - v.cy) - v.radius;
        } else {
          const double dx = std::max({v.lo_x - x, 0.0, x - v.hi_x});
          const double dy = std::max({v.lo_y - y, 0.0, y - v.hi_y});
          d = std::hypot(dx, dy);
        }
        if (d <= 1.5 * v.cell) colour = kMouldColour;
      }
      FillBlock(image, ix * scale, (v.ny - 1 - iy) * scale, scale, colour);
    }
  }
}

// 2D slices: the x–z section, every disc drawn (boundary discs in the mould colour), voids inside
// the mould more than a grain radius below the local surface dark (the cusps between the top grains
// stay background).
void RenderSideView(const Model& m, const State& s, const TopView& v, RgbImage* image) {
  const int32_t n = std::min<int32_t>(m.n_particles, static_cast<int32_t>(s.particles.x.size()));
  const bool have_r = s.particles.radius.size() >= static_cast<size_t>(n);
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (int32_t i = 0; i < n; ++i) {
    const double r = have_r ? s.particles.radius[i] : m.radius0[i];
    z_lo = std::min(z_lo, s.particles.x[i].z() - r);
    z_hi = std::max(z_hi, s.particles.x[i].z() + r);
  }
  if (!(z_hi > z_lo)) {
    z_lo = 0;
    z_hi = v.cell;
  }
  const double cell = v.cell;
  const double margin = 2 * cell;
  const int nz = std::max(1, static_cast<int>(std::ceil((z_hi - z_lo + 2 * margin) / cell)));
  const double z0 = z_lo - margin;
  std::vector<int32_t> owner(static_cast<size_t>(v.nx) * nz, -1);
  // soil after boundary, so soil wins where they overlap
  for (int pass = 0; pass < 2; ++pass)
    for (int32_t i = pass == 0 ? m.n_soil : 0; i < (pass == 0 ? n : std::min(n, m.n_soil)); ++i) {
      const Vec3& p = s.particles.x[i];
      const double r = 1.15 * (have_r ? s.particles.radius[i] : m.radius0[i]);
      const int ix_lo = std::max(0, static_cast<int>(std::ceil((p.x() - r - v.x0) / cell - 0.5)));
      const int ix_hi = std::min(v.nx - 1, static_cast<int>(std::floor((p.x() + r - v.x0) / cell - 0.5)));
      const int iz_lo = std::max(0, static_cast<int>(std::ceil((p.z() - r - z0) / cell - 0.5)));
      const int iz_hi = std::min(nz - 1, static_cast<int>(std::floor((p.z() + r - z0) / cell - 0.5)));
      for (int iz = iz_lo; iz <= iz_hi; ++iz)
        for (int ix = ix_lo; ix <= ix_hi; ++ix) {
          const double dx = v.CellCentreX(ix) - p.x(), dz = z0 + (iz + 0.5) * cell - p.z();
          if (dx * dx + dz * dz <= r * r) owner[static_cast<size_t>(iz) * v.nx + ix] = i;
        }
    }
  const int scale = ScaleFor(v.nx, nz);
  image->Resize(v.nx * scale, nz * scale, kBackgroundColour);
  const double box_z_lo = m.box_hi.z() > m.box_lo.z() ? m.box_lo.z() : z_lo;
  // the local surface of the top line (its highest soil within the window); −inf: none near
  auto surface_of = [&](int ix) { return std::isfinite(v.surface[ix]) ? v.surface[ix] : z_hi; };
  for (int iz = 0; iz < nz; ++iz)
    for (int ix = 0; ix < v.nx; ++ix) {
      const int32_t o = owner[static_cast<size_t>(iz) * v.nx + ix];
      const double x = v.CellCentreX(ix), z = z0 + (iz + 0.5) * cell;
      Rgb colour = kBackgroundColour;
      if (o >= m.n_soil)
        colour = kMouldColour;
      else if (o >= 0)
        colour = SoilColour(m, ParticleW(m, s, o), 1.0);
      else if (x >= v.lo_x && x <= v.hi_x && z >= box_z_lo && z <= surface_of(ix) - 0.25 * v.crack_depth)
        colour = kCrackColour;  // a void more than a grain radius below the surface: crack or gap
      FillBlock(image, ix * scale, (nz - 1 - iz) * scale, scale, colour);
    }
}

}  // namespace

void RenderCrackMap(const Model& m, const State& s, CrackAnalyzer* analyzer, RgbImage* image) {
  const TopView& v = analyzer->RasterizeTopView(m, s);
  if (m.dimension == 2)
    RenderSideView(m, s, v, image);
  else
    RenderTopView(m, s, v, image);
}

Status WriteCrackMap(const std::string& path, const Model& m, const State& s, CrackAnalyzer* analyzer) {
  RgbImage image;
  RenderCrackMap(m, s, analyzer, &image);
  return WritePng(path, image);
}

}  // namespace mudcrack
