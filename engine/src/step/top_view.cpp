// The top view: the soil rasterised on a grid of cells seen from above, each cell holding the height of
// the highest soil cap over it, and the cracked cells that give the crack intensity factor (definitions
// in crack_analysis.h). Built in four steps: lay out the grid, mask the mould, stamp the caps, mark the
// cracks.
#include <algorithm>
#include <cmath>
#include <limits>

#include "step/crack_analysis.h"
#include "step/crack_metrics.h"

namespace mudcrack {
namespace {

using crack_metrics::MouldShape;

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Running maximum over a window of 2k+1 (van Herk / Gil–Werman: three comparisons per element).
// in and out have n elements at stride `stride`; buf holds ≥ 3(n + 2k) doubles.
void WindowMax(const double* in, double* out, int n, int stride, int k, double* buf) {
  const int w = 2 * k + 1;
  const int np = n + 2 * k;
  double* f = buf;
  double* g = buf + np;
  double* h = buf + 2 * np;
  for (int i = 0; i < np; ++i) {
    const int src = i - k;
    f[i] = (src >= 0 && src < n) ? in[static_cast<ptrdiff_t>(src) * stride] : kNegInf;
  }
  for (int i = 0; i < np; ++i) g[i] = (i % w == 0) ? f[i] : std::max(g[i - 1], f[i]);
  for (int i = np - 1; i >= 0; --i)
    h[i] = (i % w == w - 1 || i == np - 1) ? f[i] : std::max(h[i + 1], f[i]);
  for (int i = 0; i < n; ++i) out[static_cast<ptrdiff_t>(i) * stride] = std::max(h[i], g[i + w - 1]);
}

// Binary erosion (all of the (2k+1)² square set) or dilation (any set) of `in` into `out` (which may
// be `in`), through tmp; cells beyond the grid count as unset. Separable: rows, then columns.
void ErodeOrDilate(const uint8_t* in, uint8_t* tmp, uint8_t* out, int nx, int ny, int k, bool erode) {
  for (int iy = 0; iy < ny; ++iy) {
    const uint8_t* row = in + static_cast<size_t>(iy) * nx;
    uint8_t* t = tmp + static_cast<size_t>(iy) * nx;
    for (int ix = 0; ix < nx; ++ix) {
      uint8_t acc = erode ? 1 : 0;
      for (int d = -k; d <= k; ++d) {
        const int jx = ix + d;
        const uint8_t val = (jx >= 0 && jx < nx) ? row[jx] : 0;
        acc = erode ? (acc & val) : (acc | val);
      }
      t[ix] = acc;
    }
  }
  const int kz = ny > 1 ? k : 0;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      uint8_t acc = erode ? 1 : 0;
      for (int d = -kz; d <= kz; ++d) {
        const int jy = iy + d;
        const uint8_t val = (jy >= 0 && jy < ny) ? tmp[static_cast<size_t>(jy) * nx + ix] : 0;
        acc = erode ? (acc & val) : (acc | val);
      }
      out[static_cast<size_t>(iy) * nx + ix] = acc;
    }
}

// The grid over the mould and a margin: square cells of cell_radii · r_min (coarser where a side would
// need more than max_cells_per_side), the mould's outline, and the per-cell arrays sized.
void LayOutGrid(const MouldShape& g, bool two_d, double r_min, const CrackAnalysisOptions& o, TopView* view) {
  TopView& v = *view;
  // grid
  const double lx = g.hi_x - g.lo_x, ly = g.hi_y - g.lo_y;
  const double margin = o.margin_fraction * std::max(lx, ly);
  const double span_x = lx + 2 * margin, span_y = two_d ? 0.0 : ly + 2 * margin;
  double cell = std::isfinite(r_min) && r_min > 0 ? o.cell_radii * r_min : 0.0;
  const int max_cells = std::max(16, o.max_cells_per_side);
  if (!(cell > 0.0) || std::max(span_x, span_y) / cell > max_cells) cell = std::max(span_x, span_y) / max_cells;
  if (!(cell > 0.0)) cell = 1.0;
  v.cell = cell;
  v.nx = std::max(1, static_cast<int>(std::ceil(span_x / cell)));
  v.ny = two_d ? 1 : std::max(1, static_cast<int>(std::ceil(span_y / cell)));
  v.x0 = g.cx - 0.5 * v.nx * cell;
  v.y0 = two_d ? -0.5 * cell : g.cy - 0.5 * v.ny * cell;
  v.circular = g.circular;
  v.cx = g.cx;
  v.cy = g.cy;
  v.radius = g.radius;
  v.lo_x = g.lo_x;
  v.lo_y = g.lo_y;
  v.hi_x = g.hi_x;
  v.hi_y = g.hi_y;
  const size_t cells = static_cast<size_t>(v.nx) * v.ny;
  v.height.assign(cells, kNegInf);
  v.owner.assign(cells, -1);
  v.in_mould.resize(cells);
  v.cracked.resize(cells);
}

// in_mould: 1 where the cell centre lies inside the initial mould interior.
void MaskMould(const MouldShape& g, bool two_d, TopView* view) {
  TopView& v = *view;
  for (int iy = 0; iy < v.ny; ++iy) {
    const double y = v.CellCentreY(iy);
    for (int ix = 0; ix < v.nx; ++ix) {
      const double x = v.CellCentreX(ix);
      bool in;
      if (two_d)
        in = x >= g.lo_x && x <= g.hi_x;
      else if (g.circular)
        in = (x - g.cx) * (x - g.cx) + (y - g.cy) * (y - g.cy) <= g.radius * g.radius;
      else
        in = x >= g.lo_x && x <= g.hi_x && y >= g.lo_y && y <= g.hi_y;
      v.in_mould[static_cast<size_t>(iy) * v.nx + ix] = in ? 1 : 0;
    }
  }
}

// height and owner: every soil sphere's cap height over the cells its enlarged disc covers.
void StampCaps(const Model& m, const State& s, int32_t n_soil, bool have_radius, bool two_d,
               double coverage_radius_factor, std::vector<int32_t>* order_out, std::vector<int32_t>* bin_start_out,
               TopView* view) {
  TopView& v = *view;
  std::vector<int32_t>& order = *order_out;
  std::vector<int32_t>& bin_start = *bin_start_out;
  const double cell = v.cell;
  // stamp every soil sphere's cap height over the cells its enlarged disc covers, highest spheres
  // first (a counting sort by top height), so that most lower caps fail the cheap z + r test
  const double grow = std::max(1.0, coverage_radius_factor);
  double top_hi = -std::numeric_limits<double>::infinity(), top_lo = -top_hi;
  for (int32_t i = 0; i < n_soil; ++i) {
    const double top = s.particles.x[i].z() + (have_radius ? s.particles.radius[i] : m.radius0[i]);
    if (std::isfinite(top)) {
      top_hi = std::max(top_hi, top);
      top_lo = std::min(top_lo, top);
    }
  }
  constexpr int kBins = 256;
  const double bin_scale = top_hi > top_lo ? (kBins - 1) / (top_hi - top_lo) : 0.0;
  auto bin_of = [&](int32_t i) {
    const double top = s.particles.x[i].z() + (have_radius ? s.particles.radius[i] : m.radius0[i]);
    return std::isfinite(top) ? std::clamp(static_cast<int>((top_hi - top) * bin_scale), 0, kBins - 1) : kBins - 1;
  };
  bin_start.assign(kBins + 1, 0);
  for (int32_t i = 0; i < n_soil; ++i) ++bin_start[bin_of(i) + 1];
  for (int b = 0; b < kBins; ++b) bin_start[b + 1] += bin_start[b];
  order.resize(n_soil);
  for (int32_t i = 0; i < n_soil; ++i) order[bin_start[bin_of(i)]++] = i;
  const int nx = v.nx, ny = v.ny;
  const double x0 = v.x0, y0 = v.y0;
  double* height = v.height.data();
  int32_t* owner = v.owner.data();
  for (int32_t k = 0; k < n_soil; ++k) {
    const int32_t i = order[k];
    const Vec3& p = s.particles.x[i];
    const double r = have_radius ? s.particles.radius[i] : m.radius0[i];
    if (!(r > 0.0) || !p.allFinite()) continue;
    const double rc = grow * r, rc2 = rc * rc, r2 = r * r, top = p.z() + r;
    const int ix_lo = std::max(0, static_cast<int>(std::ceil((p.x() - rc - x0) / cell - 0.5)));
    const int ix_hi = std::min(nx - 1, static_cast<int>(std::floor((p.x() + rc - x0) / cell - 0.5)));
    int iy_lo = 0, iy_hi = 0;
    if (!two_d) {
      iy_lo = std::max(0, static_cast<int>(std::ceil((p.y() - rc - y0) / cell - 0.5)));
      iy_hi = std::min(ny - 1, static_cast<int>(std::floor((p.y() + rc - y0) / cell - 0.5)));
    }
    const double dx0 = x0 + (ix_lo + 0.5) * cell - p.x();
    for (int iy = iy_lo; iy <= iy_hi; ++iy) {
      const double dy = two_d ? 0.0 : y0 + (iy + 0.5) * cell - p.y();
      double* hrow = height + static_cast<size_t>(iy) * nx;
      int32_t* orow = owner + static_cast<size_t>(iy) * nx;
      for (int ix = ix_lo; ix <= ix_hi; ++ix) {
        if (top <= hrow[ix]) continue;  // this cap cannot rise above what is there
        const double dx = dx0 + (ix - ix_lo) * cell;
        const double d2 = dx * dx + dy * dy;
        if (d2 > rc2) continue;
        const double h = p.z() + std::sqrt(std::max(0.0, r2 - d2));
        if (h > hrow[ix]) {
          hrow[ix] = h;
          orow[ix] = i;
        }
      }
    }
  }
}

// surface, cracked and the cell counts: the local surface, the candidates below it, their opening.
void MarkCracks(const CrackAnalysisOptions& o, double r_max, double r_mean, std::vector<double>* scratch_out,
                std::vector<uint8_t>* opened_out, std::vector<uint8_t>* open_tmp_out, TopView* view) {
  TopView& v = *view;
  std::vector<double>& scratch = *scratch_out;
  std::vector<uint8_t>& opened = *opened_out;
  std::vector<uint8_t>& open_tmp = *open_tmp_out;
  const size_t cells = static_cast<size_t>(v.nx) * v.ny;
  const double cell = v.cell;
  // local surface: the highest soil within the window; cracked where one sees deeper than the depth
  const int k = std::max(1, static_cast<int>(std::ceil(o.surface_window_radii * r_max / cell)));
  v.surface.resize(cells);
  scratch.resize(3 * static_cast<size_t>(std::max(v.nx, v.ny) + 2 * k));
  for (int iy = 0; iy < v.ny; ++iy)
    WindowMax(&v.height[static_cast<size_t>(iy) * v.nx], &v.surface[static_cast<size_t>(iy) * v.nx], v.nx, 1, k,
              scratch.data());
  if (v.ny > 1)
    for (int ix = 0; ix < v.nx; ++ix) WindowMax(&v.surface[ix], &v.surface[ix], v.ny, v.nx, k, scratch.data());
  const double depth = o.crack_depth_radii * r_mean;
  v.crack_depth = depth;
  // candidates: mould cells with no soil, or soil deeper than the depth below the local surface
  for (size_t c = 0; c < cells; ++c)
    v.cracked[c] = v.in_mould[c] && (v.owner[c] < 0 || v.height[c] < v.surface[c] - depth) ? 1 : 0;
  // morphological opening (erode, then dilate within the candidates) with a (2k+1)² square: pores
  // between grains narrower than that are not cracks
  const int ko = std::max(0, o.crack_opening_cells);
  if (ko > 0) {
    opened.assign(cells, 0);
    open_tmp.resize(cells);
    ErodeOrDilate(v.cracked.data(), open_tmp.data(), opened.data(), v.nx, v.ny, ko, true);
    ErodeOrDilate(opened.data(), open_tmp.data(), opened.data(), v.nx, v.ny, ko, false);
    for (size_t c = 0; c < cells; ++c) v.cracked[c] = v.cracked[c] & opened[c];
  }
  v.mould_cells = 0;
  v.cracked_cells = 0;
  for (size_t c = 0; c < cells; ++c) {
    v.mould_cells += v.in_mould[c];
    v.cracked_cells += v.cracked[c];
  }
}

}  // namespace

const TopView& CrackAnalyzer::RasterizeTopView(const Model& m, const State& s) {
  const MouldShape g = crack_metrics::FindMould(m);
  const bool two_d = m.dimension == 2;
  const int32_t n_soil = std::min<int32_t>(m.n_soil, static_cast<int32_t>(s.particles.x.size()));
  const bool have_radius = s.particles.radius.size() >= static_cast<size_t>(n_soil);

  // radii: initial smallest and largest (grid and window), current mean (crack depth)
  double r_min = std::numeric_limits<double>::infinity(), r_max = 0.0, r_sum = 0.0;
  for (int32_t i = 0; i < m.n_soil && i < static_cast<int32_t>(m.radius0.size()); ++i) {
    r_min = std::min(r_min, m.radius0[i]);
    r_max = std::max(r_max, m.radius0[i]);
  }
  for (int32_t i = 0; i < n_soil; ++i) r_sum += have_radius ? s.particles.radius[i] : m.radius0[i];
  const double r_mean = n_soil > 0 ? r_sum / n_soil : 0.0;

  LayOutGrid(g, two_d, r_min, options_, &view_);
  MaskMould(g, two_d, &view_);
  StampCaps(m, s, n_soil, have_radius, two_d, options_.coverage_radius_factor, &order_, &bin_start_, &view_);
  MarkCracks(options_, r_max, r_mean, &scratch_, &opened_, &open_tmp_, &view_);
  return view_;
}

}  // namespace mudcrack
