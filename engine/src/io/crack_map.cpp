// Crack maps: the continuum top view drawn as an RGB picture, with its legend (see crack_map.h).
#include "io/crack_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "step/observables.h"

namespace mudcrack {
namespace {

// Pixels per cell: small samples are scaled up so the picture is at least ~600 px on its long side.
int ScaleFor(int nx, int ny) { return std::clamp(600 / std::max(1, std::max(nx, ny)), 1, 8); }

// Height of the legend band under a top view `width` pixels wide [px].
int LegendBandPx(int width) { return width >= 500 ? 28 : 20; }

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

// --- labels: a 5 × 7 pixel font for the scale bar and the water content ---
struct Glyph {
  char c;
  const char* rows[7];
};
constexpr Glyph kGlyphs[] = {
    {'0', {" ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### "}},
    {'1', {"  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "}},
    {'2', {" ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####"}},
    {'3', {"#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### "}},
    {'4', {"   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # "}},
    {'5', {"#####", "#    ", "#### ", "    #", "    #", "#   #", " ### "}},
    {'6', {"  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### "}},
    {'7', {"#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   "}},
    {'8', {" ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### "}},
    {'9', {" ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  "}},
    {'.', {"     ", "     ", "     ", "     ", "     ", " ##  ", " ##  "}},
    {'%', {"##   ", "##  #", "   # ", "  #  ", " #   ", "#  ##", "   ##"}},
    {'=', {"     ", "     ", "#####", "     ", "#####", "     ", "     "}},
    {'m', {"     ", "     ", "## # ", "# # #", "# # #", "#   #", "#   #"}},
    {'w', {"     ", "     ", "#   #", "#   #", "# # #", "# # #", " # # "}},
    {'t', {"  #  ", "  #  ", "#####", "  #  ", "  #  ", "  #  ", "   ##"}},
    {'h', {"#    ", "#    ", "# ## ", "##  #", "#   #", "#   #", "#   #"}},
};

// Draws `text` with its top-left corner at (x, y), each font pixel k × k; returns the width drawn [px].
int DrawText(RgbImage* image, int x, int y, int k, const std::string& text, Rgb colour) {
  int cx = x;
  for (char ch : text) {
    for (const Glyph& g : kGlyphs)
      if (g.c == ch)
        for (int r = 0; r < 7; ++r)
          for (int c = 0; c < 5; ++c)
            if (g.rows[r][c] == '#')
              for (int dy = 0; dy < k; ++dy)
                for (int dx = 0; dx < k; ++dx) {
                  const int px = cx + c * k + dx, py = y + r * k + dy;
                  if (px >= 0 && py >= 0 && px < image->width && py < image->height) image->Set(px, py, colour);
                }
    cx += 6 * k;
  }
  return cx - x;
}

// The scale bar's length: the largest of 1, 2, 5 × 10^n mm not over a quarter of the picture's width.
double ScaleBarMm(double width_mm) {
  double best = 0.1;
  for (double decade = 0.1; decade <= 1000.0; decade *= 10.0)
    for (double f : {1.0, 2.0, 5.0})
      if (f * decade <= 0.25 * width_mm) best = f * decade;
  return best;
}

std::string Fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// The band under the map: a scale bar with its length, and the mean water content and time.
void DrawLegend(const Model& m, const State& s, double cell, int scale, int band_top, RgbImage* image) {
  const int k = image->width >= 500 ? 2 : 1;  // font pixel
  const int y = band_top + 6;
  const double bar_mm = ScaleBarMm(image->width / static_cast<double>(scale) * cell * 1e3);
  const int bar_px = std::max(1, static_cast<int>(std::lround(bar_mm * 1e-3 / cell * scale)));
  for (int dy = 0; dy < 3 * k; ++dy)
    for (int dx = 0; dx < bar_px; ++dx)
      if (8 + dx < image->width) image->Set(8 + dx, y + 2 * k + dy, kLabelColour);
  DrawText(image, 8 + bar_px + 4 * k, y, k, Fixed(bar_mm, bar_mm < 1.0 ? 1 : 0) + " mm", kLabelColour);
  const std::string label = "w = " + Fixed(100.0 * MeanWaterContent(m, s), 1) + " %   t = " + Fixed(s.time / 3600.0, 1) + " h";
  const int width = static_cast<int>(label.size()) * 6 * k;
  DrawText(image, std::max(0, image->width - width - 8), y, k, label, kLabelColour);
}

// The map's own top view: cells of at most kMapCell, for a 1 mm crack to span several.
constexpr double kMapCell = 0.25e-3;  // [m]

void RenderTopView(const Model& m, const State& s, const CrackAnalyzer& analyzer, RgbImage* image) {
  CrackAnalysisOptions o = analyzer.options();
  double r_min = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < m.n_soil && i < static_cast<int32_t>(m.radius0.size()); ++i) r_min = std::min(r_min, m.radius0[i]);
  if (std::isfinite(r_min) && r_min > 0) o.cell_radii = std::min(o.cell_radii, kMapCell / r_min);
  CrackAnalyzer fine(o);
  const TopView& v = fine.RasterizeTopView(m, s);
  TopView continuum;
  std::vector<int32_t> soil;
  ContinuumTopView(m, s, v, &continuum, &soil);
  const int scale = ScaleFor(v.nx, v.ny);
  const int band = LegendBandPx(v.nx * scale);
  image->Resize(v.nx * scale, v.ny * scale + band, kBackgroundColour);
  for (int iy = 0; iy < v.ny; ++iy) {
    const double y = v.CellCentreY(iy);
    for (int ix = 0; ix < v.nx; ++ix) {
      const size_t c = static_cast<size_t>(iy) * v.nx + ix;
      const double x = v.CellCentreX(ix);
      Rgb colour = kBackgroundColour;
      if (v.in_mould[c] && soil[c] != -1) {
        colour = SoilColour(m, soil[c] >= 0 ? ParticleW(m, s, soil[c]) : MeanWaterContent(m, s), 1.0);
      } else if (v.in_mould[c]) {
        colour = kCrackColour;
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
  DrawLegend(m, s, v.cell, scale, v.ny * scale, image);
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
  if (m.dimension == 2)
    RenderSideView(m, s, analyzer->RasterizeTopView(m, s), image);
  else
    RenderTopView(m, s, *analyzer, image);
}

Status WriteCrackMap(const std::string& path, const Model& m, const State& s, CrackAnalyzer* analyzer) {
  RgbImage image;
  RenderCrackMap(m, s, analyzer, &image);
  return WritePng(path, image);
}

}  // namespace mudcrack
