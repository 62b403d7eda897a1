// AnalyzeCracks and CrackAnalyzer: micro-crack tallies, soil blocks (union-find over intact soil–soil
// bonds in the upper part of the layer), the rasterised top view and its crack intensity factor, bond
// tension statistics, water content of the top and bottom halves, and edge curling. Definitions in
// crack_analysis.h.
#include "step/crack_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace mudcrack {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr int64_t kNotBroken = std::numeric_limits<int64_t>::max();

// Mould interior in x–y (z ignored), from the model's box, or the soil's initial extent if unset.
struct MouldShape {
  bool circular = false;
  double lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;  // [m]
  double cx = 0, cy = 0, radius = 0;              // [m]
};

MouldShape FindMould(const Model& m) {
  MouldShape g;
  g.lo_x = m.box_lo.x();
  g.lo_y = m.box_lo.y();
  g.hi_x = m.box_hi.x();
  g.hi_y = m.box_hi.y();
  const bool two_d = m.dimension == 2;
  if (!(g.hi_x > g.lo_x) || (!two_d && !(g.hi_y > g.lo_y))) {
    g.lo_x = g.lo_y = std::numeric_limits<double>::infinity();
    g.hi_x = g.hi_y = -std::numeric_limits<double>::infinity();
    const int32_t n = std::min<int32_t>(m.n_soil, static_cast<int32_t>(m.position0.size()));
    for (int32_t i = 0; i < n; ++i) {
      const double r = i < static_cast<int32_t>(m.radius0.size()) ? m.radius0[i] : 0.0;
      g.lo_x = std::min(g.lo_x, m.position0[i].x() - r);
      g.hi_x = std::max(g.hi_x, m.position0[i].x() + r);
      g.lo_y = std::min(g.lo_y, m.position0[i].y() - r);
      g.hi_y = std::max(g.hi_y, m.position0[i].y() + r);
    }
    if (n == 0) g.lo_x = g.lo_y = g.hi_x = g.hi_y = 0.0;
  }
  if (two_d) g.lo_y = g.hi_y = 0.0;
  g.circular = !two_d && m.source.geometry.mould == "circular";
  g.cx = 0.5 * (g.lo_x + g.hi_x);
  g.cy = 0.5 * (g.lo_y + g.hi_y);
  g.radius = 0.5 * std::min(g.hi_x - g.lo_x, g.hi_y - g.lo_y);
  return g;
}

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

}  // namespace

double MeanWaterContent(const Model& m, const State& s) {
  const size_t n = static_cast<size_t>(m.n_soil);
  if (n == 0 || s.hydraulics.water.size() < n || m.solid_volume.size() < n || !(m.soil.specific_gravity > 0))
    return m.soil.w0;
  double w = 0, vs = 0;
  for (size_t i = 0; i < n; ++i) {
    w += s.hydraulics.water[i];
    vs += m.solid_volume[i];
  }
  return vs > 0 ? w / (m.soil.specific_gravity * vs) : m.soil.w0;
}

BreakMode ClassifyBreakMode(double mode_angle) {
  if (!(mode_angle >= 0.0 && mode_angle <= std::numbers::pi + 1e-12)) return BreakMode::kNone;
  if (mode_angle < kTensileModeAngle) return BreakMode::kTensile;
  if (mode_angle > kShearModeAngle) return BreakMode::kShear;
  return BreakMode::kMixed;
}

const char* BreakModeRule() {
  return "where on the yield surface the bond lost its strength: theta = damage-weighted mean over its yield "
         "steps of atan2(shear stress / shear strength, normal stress / tensile strength), weights the "
         "increments of -ln(1 - D); tensile: theta < 30 deg (tension cap); shear: theta > 60 deg (frictional "
         "branch, compression included); else mixed";
}

BreakMode EffectiveBreakMode(const State& s, const BreakEvent& e) {
  if (e.mode != BreakMode::kNone) return e.mode;
  const BondState& b = s.bonds;
  const size_t nb = b.mode_angle.size();
  if (e.bond < 0 || static_cast<size_t>(e.bond) >= nb) return BreakMode::kNone;
  // a bond without plastic flow has no yield history to tell the mode
  const size_t k = static_cast<size_t>(e.bond);
  const bool yielded =
      (k < b.plastic_n.size() && b.plastic_n[k] > 0.0) || (k < b.plastic_s.size() && b.plastic_s[k] > 0.0);
  return yielded ? ClassifyBreakMode(b.mode_angle[k]) : BreakMode::kNone;
}

const char* BreakModeName(BreakMode mode) {
  switch (mode) {
    case BreakMode::kTensile: return "tensile";
    case BreakMode::kShear: return "shear";
    case BreakMode::kMixed: return "mixed";
    case BreakMode::kNone: break;
  }
  return "none";
}

const char* BondTypeName(BondType type) {
  return type == BondType::kSoilBoundary ? "soil-boundary" : "soil-soil";
}

int64_t MicrocrackTally::ByType(BondType t) const {
  int64_t n = 0;
  for (int64_t c : count[static_cast<int>(t)]) n += c;
  return n;
}

int64_t MicrocrackTally::ByMode(BreakMode mode) const {
  return count[0][static_cast<int>(mode)] + count[1][static_cast<int>(mode)];
}

int64_t MicrocrackTally::Total() const { return ByType(BondType::kSoilSoil) + ByType(BondType::kSoilBoundary); }

CrackAnalyzer::CrackAnalyzer(const CrackAnalysisOptions& options) : options_(options) {}

void CrackAnalyzer::Reset() {
  tally_state_ = nullptr;
  tally_cursor_ = 0;
  tally_ = MicrocrackTally();
  blocks_state_ = nullptr;
  blocks_broken_ss_ = -1;
  blocks_network_version_ = -1;
  blocks_ = 0;
  network_model_ = nullptr;
  network_n_soil_ = -1;
}

const std::vector<uint8_t>& CrackAnalyzer::Network(const Model& m) const {
  const int32_t n = std::max<int32_t>(0, m.n_soil);
  if (network_model_ == &m && network_n_soil_ == n && network_positions_ == m.position0.data() &&
      network_positions_size_ == m.position0.size())
    return in_network_;
  // the layer's extent from the initial soil centres (z up)
  const int32_t np = std::min<int32_t>(n, static_cast<int32_t>(m.position0.size()));
  double z_top = -std::numeric_limits<double>::infinity(), z_bottom = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < np; ++i) {
    const double z = m.position0[i].z();
    if (!std::isfinite(z)) continue;
    z_top = std::max(z_top, z);
    z_bottom = std::min(z_bottom, z);
  }
  const double f = options_.macro_depth_fraction;
  in_network_.assign(n, 1);
  network_size_ = n;
  if (f > 0.0 && f < 1.0 && np == n && z_top > z_bottom) {
    const double depth = z_top - z_bottom;
    const double z_cut = z_top - f * depth - 1e-9 * depth;
    network_size_ = 0;
    for (int32_t i = 0; i < n; ++i) {
      in_network_[i] = m.position0[i].z() >= z_cut ? 1 : 0;
      network_size_ += in_network_[i];
    }
  }
  network_model_ = &m;
  network_n_soil_ = n;
  network_positions_ = m.position0.data();
  network_positions_size_ = m.position0.size();
  ++network_version_;
  return in_network_;
}

int64_t CrackAnalyzer::NetworkSize(const Model& m) const {
  Network(m);
  return network_size_;
}

int64_t CrackAnalyzer::MinBlockSize(const Model& m) const {
  const int64_t n_net = NetworkSize(m);
  const double f = std::max(0.0, options_.min_block_fraction);
  const int64_t by_fraction = static_cast<int64_t>(std::ceil(f * static_cast<double>(n_net) - 1e-9));
  const int64_t grains = std::min<int64_t>(std::max<int64_t>(0, options_.min_block_grains), n_net);
  return std::max<int64_t>({1, by_fraction, grains});
}

int32_t CrackAnalyzer::Find(int32_t a) {
  // path halving
  while (parent_[a] != a) {
    parent_[a] = parent_[parent_[a]];
    a = parent_[a];
  }
  return a;
}

int64_t CrackAnalyzer::CountComponents(const Model& m, const uint8_t* broken, const std::vector<int64_t>* rank,
                                       size_t k) {
  const int32_t n = m.n_soil;
  const uint8_t* net = Network(m).data();
  parent_.resize(n);
  size_.resize(n);
  for (int32_t i = 0; i < n; ++i) {
    parent_[i] = i;
    size_[i] = 1;
  }
  // union by size over the intact soil–soil bonds
  const int32_t nb = std::min({m.n_bonds0(), static_cast<int32_t>(m.bond_j.size()),
                               static_cast<int32_t>(m.bond_type.size())});
  const int64_t kk = static_cast<int64_t>(k);
  for (int32_t b = 0; b < nb; ++b) {
    if (m.bond_type[b] != BondType::kSoilSoil) continue;
    if (broken != nullptr && broken[b]) continue;
    if (rank != nullptr && (*rank)[b] < kk) continue;
    const int32_t i = m.bond_i[b], j = m.bond_j[b];
    if (i < 0 || j < 0 || i >= n || j >= n || !net[i] || !net[j]) continue;
    int32_t ri = Find(i), rj = Find(j);
    if (ri == rj) continue;
    if (size_[ri] < size_[rj] || (size_[ri] == size_[rj] && rj < ri)) std::swap(ri, rj);
    parent_[rj] = ri;
    size_[ri] += size_[rj];
  }
  const int64_t min_size = MinBlockSize(m);
  int64_t blocks = 0;
  for (int32_t i = 0; i < n; ++i)
    if (net[i] && parent_[i] == i && size_[i] >= min_size) ++blocks;
  return blocks;
}

int64_t CrackAnalyzer::CountBlocks(const Model& m, const State& s) {
  const int32_t nb = m.n_bonds0();
  const bool have_flags = static_cast<int32_t>(s.bonds.broken.size()) == nb;
  // the network only loses bonds during a run, so the number broken identifies it
  int64_t broken_ss = 0;
  if (have_flags)
    for (int32_t b = 0; b < nb; ++b) broken_ss += (s.bonds.broken[b] != 0 && m.bond_type[b] == BondType::kSoilSoil);
  Network(m);  // may rebuild (another model), which invalidates the cached count
  if (blocks_state_ == &s && blocks_broken_ss_ == broken_ss && blocks_network_version_ == network_version_)
    return blocks_;
  blocks_ = CountComponents(m, have_flags ? s.bonds.broken.data() : nullptr, nullptr, 0);
  blocks_state_ = &s;
  blocks_broken_ss_ = broken_ss;
  blocks_network_version_ = network_version_;
  return blocks_;
}

int64_t CrackAnalyzer::CountBlocksAfterBreaks(const Model& m, const std::vector<BreakEvent>& breaks, size_t k) {
  const int32_t nb = m.n_bonds0();
  break_rank_.assign(nb, kNotBroken);
  for (size_t e = 0; e < breaks.size(); ++e) {
    const int32_t b = breaks[e].bond;
    if (b >= 0 && b < nb) break_rank_[b] = std::min<int64_t>(break_rank_[b], static_cast<int64_t>(e));
  }
  return CountComponents(m, nullptr, &break_rank_, k);
}

size_t CrackAnalyzer::FirstBreakRaisingBlocks(const Model& m, const std::vector<BreakEvent>& breaks, size_t lo,
                                              size_t hi, int64_t base) {
  hi = std::min(hi, breaks.size());
  if (lo >= hi) return hi;
  CountBlocksAfterBreaks(m, breaks, hi);  // fills break_rank_
  // invariant: count(lo) ≤ base (assumed), count(hi) > base
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    if (CountComponents(m, nullptr, &break_rank_, mid) > base)
      hi = mid;
    else
      lo = mid;
  }
  return hi;
}

const MicrocrackTally& CrackAnalyzer::TallyBreaks(const State& s) {
  if (tally_state_ != &s || s.breaks.size() < tally_cursor_) {
    tally_ = MicrocrackTally();
    tally_cursor_ = 0;
    tally_state_ = &s;
  }
  for (size_t e = tally_cursor_; e < s.breaks.size(); ++e) {
    const BreakEvent& ev = s.breaks[e];
    const BreakMode mode = EffectiveBreakMode(s, ev);
    const int t = ev.type == BondType::kSoilBoundary ? 1 : 0;
    const int md = std::clamp(static_cast<int>(mode), 0, 3);
    ++tally_.count[t][md];
  }
  tally_cursor_ = s.breaks.size();
  return tally_;
}

const TopView& CrackAnalyzer::RasterizeTopView(const Model& m, const State& s) {
  TopView& v = view_;
  const MouldShape g = FindMould(m);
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

  // grid
  const double lx = g.hi_x - g.lo_x, ly = g.hi_y - g.lo_y;
  const double margin = options_.margin_fraction * std::max(lx, ly);
  const double span_x = lx + 2 * margin, span_y = two_d ? 0.0 : ly + 2 * margin;
  double cell = std::isfinite(r_min) && r_min > 0 ? options_.cell_radii * r_min : 0.0;
  const int max_cells = std::max(16, options_.max_cells_per_side);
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

  // mould mask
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

  // stamp every soil sphere's cap height over the cells its enlarged disc covers, highest spheres
  // first (a counting sort by top height), so that most lower caps fail the cheap z + r test
  const double grow = std::max(1.0, options_.coverage_radius_factor);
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
  bin_start_.assign(kBins + 1, 0);
  for (int32_t i = 0; i < n_soil; ++i) ++bin_start_[bin_of(i) + 1];
  for (int b = 0; b < kBins; ++b) bin_start_[b + 1] += bin_start_[b];
  order_.resize(n_soil);
  for (int32_t i = 0; i < n_soil; ++i) order_[bin_start_[bin_of(i)]++] = i;
  const int nx = v.nx, ny = v.ny;
  const double x0 = v.x0, y0 = v.y0;
  double* height = v.height.data();
  int32_t* owner = v.owner.data();
  for (int32_t k = 0; k < n_soil; ++k) {
    const int32_t i = order_[k];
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

  // local surface: the highest soil within the window; cracked where one sees deeper than the depth
  const int k = std::max(1, static_cast<int>(std::ceil(options_.surface_window_radii * r_max / cell)));
  v.surface.resize(cells);
  scratch_.resize(3 * static_cast<size_t>(std::max(v.nx, v.ny) + 2 * k));
  for (int iy = 0; iy < v.ny; ++iy)
    WindowMax(&v.height[static_cast<size_t>(iy) * v.nx], &v.surface[static_cast<size_t>(iy) * v.nx], v.nx, 1, k,
              scratch_.data());
  if (v.ny > 1)
    for (int ix = 0; ix < v.nx; ++ix) WindowMax(&v.surface[ix], &v.surface[ix], v.ny, v.nx, k, scratch_.data());
  const double depth = options_.crack_depth_radii * r_mean;
  v.crack_depth = depth;
  // candidates: mould cells with no soil, or soil deeper than the depth below the local surface
  for (size_t c = 0; c < cells; ++c)
    v.cracked[c] = v.in_mould[c] && (v.owner[c] < 0 || v.height[c] < v.surface[c] - depth) ? 1 : 0;
  // morphological opening (erode, then dilate within the candidates) with a (2k+1)² square: pores
  // between grains narrower than that are not cracks
  const int ko = std::max(0, options_.crack_opening_cells);
  if (ko > 0) {
    opened_.assign(cells, 0);
    open_tmp_.resize(cells);
    ErodeOrDilate(v.cracked.data(), open_tmp_.data(), opened_.data(), v.nx, v.ny, ko, true);
    ErodeOrDilate(opened_.data(), open_tmp_.data(), opened_.data(), v.nx, v.ny, ko, false);
    for (size_t c = 0; c < cells; ++c) v.cracked[c] = v.cracked[c] & opened_[c];
  }
  v.mould_cells = 0;
  v.cracked_cells = 0;
  for (size_t c = 0; c < cells; ++c) {
    v.mould_cells += v.in_mould[c];
    v.cracked_cells += v.cracked[c];
  }
  return v;
}

void CrackAnalyzer::Analyze(const Model& m, const State& s, Sample* out) {
  const int32_t n_soil = m.n_soil;
  const double gs = m.soil.specific_gravity;

  // water content: solids-weighted means, overall and by initial half of the layer
  const bool have_water = s.hydraulics.water.size() >= static_cast<size_t>(n_soil) &&
                          m.solid_volume.size() >= static_cast<size_t>(n_soil) && gs > 0 && n_soil > 0;
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < n_soil && i < static_cast<int32_t>(m.position0.size()); ++i) {
    const double r = i < static_cast<int32_t>(m.radius0.size()) ? m.radius0[i] : 0.0;
    z_lo = std::min(z_lo, m.position0[i].z() - r);
    z_hi = std::max(z_hi, m.position0[i].z() + r);
  }
  const double z_mid = 0.5 * (z_lo + z_hi);
  if (have_water) {
    double w_all = 0, vs_all = 0, w_top = 0, vs_top = 0, w_bot = 0, vs_bot = 0;
    for (int32_t i = 0; i < n_soil; ++i) {
      const double wv = s.hydraulics.water[i], vs = m.solid_volume[i];
      w_all += wv;
      vs_all += vs;
      if (m.position0[i].z() >= z_mid) {
        w_top += wv;
        vs_top += vs;
      } else {
        w_bot += wv;
        vs_bot += vs;
      }
    }
    out->w_mean = vs_all > 0 ? w_all / (gs * vs_all) : 0.0;
    out->w_top = vs_top > 0 ? w_top / (gs * vs_top) : out->w_mean;
    out->w_bottom = vs_bot > 0 ? w_bot / (gs * vs_bot) : out->w_mean;
  } else {
    out->w_mean = out->w_top = out->w_bottom = m.soil.w0;
  }

  // micro-cracks and blocks
  const MicrocrackTally& tally = TallyBreaks(s);
  out->microcracks_soil_soil = tally.ByType(BondType::kSoilSoil);
  out->microcracks_soil_boundary = tally.ByType(BondType::kSoilBoundary);
  out->blocks = CountBlocks(m, s);

  // top view
  const TopView& view = RasterizeTopView(m, s);
  out->crack_intensity =
      view.mould_cells > 0 ? static_cast<double>(view.cracked_cells) / static_cast<double>(view.mould_cells) : 0.0;

  // bond tension over intact bonds
  const size_t nb = static_cast<size_t>(m.n_bonds0());
  const BondState& b = s.bonds;
  const bool have_stress = b.normal_stress.size() == nb;
  const bool have_force = b.force.size() == nb && b.normal.size() == nb;
  const bool have_area = b.area.size() == nb;
  const bool have_broken = b.broken.size() == nb;
  int64_t intact = 0, n_tension = 0, n_compression = 0;
  double f_tension = 0.0, f_compression = 0.0;
  if (have_stress) {
    for (size_t c = 0; c < nb; ++c) {
      if (have_broken && b.broken[c]) continue;
      ++intact;
      const double sn = b.normal_stress[c];
      if (sn == 0.0) continue;
      const double fn = have_force ? std::abs(b.force[c].dot(b.normal[c])) : (have_area ? std::abs(sn) * b.area[c] : 0.0);
      if (sn > 0.0) {
        ++n_tension;
        f_tension += fn;
      } else {
        ++n_compression;
        f_compression += fn;
      }
    }
  }
  out->tension_fraction = intact > 0 ? static_cast<double>(n_tension) / static_cast<double>(intact) : 0.0;
  out->mean_tensile_force = n_tension > 0 ? f_tension / static_cast<double>(n_tension) : 0.0;
  out->mean_compressive_force = n_compression > 0 ? f_compression / static_cast<double>(n_compression) : 0.0;

  // curling: edge band minus centre region, vertical displacement since the start
  const MouldShape g = FindMould(m);
  const bool two_d = m.dimension == 2;
  const bool along_x = two_d || (g.hi_x - g.lo_x) >= (g.hi_y - g.lo_y);
  const double half = 0.5 * (along_x ? g.hi_x - g.lo_x : g.hi_y - g.lo_y);
  double dz_edge = 0, dz_centre = 0;
  int64_t n_edge = 0, n_centre = 0;
  const int32_t n_pos = std::min<int32_t>(n_soil, static_cast<int32_t>(s.particles.x.size()));
  for (int32_t i = 0; i < n_pos; ++i) {
    const Vec3& p0 = m.position0[i];
    double rho;
    if (g.circular)
      rho = g.radius > 0 ? std::hypot(p0.x() - g.cx, p0.y() - g.cy) / g.radius : 0.0;
    else
      rho = half > 0 ? std::abs(along_x ? p0.x() - g.cx : p0.y() - g.cy) / half : 0.0;
    const double dz = s.particles.x[i].z() - p0.z();
    if (rho >= options_.edge_band) {
      dz_edge += dz;
      ++n_edge;
    } else if (rho <= options_.centre_band) {
      dz_centre += dz;
      ++n_centre;
    }
  }
  out->curling = (n_edge > 0 && n_centre > 0) ? dz_edge / n_edge - dz_centre / n_centre : 0.0;

  out->evaporated = s.hydraulics.evaporated;
  out->evaporation_shortfall = s.hydraulics.shortfall;
}

void AnalyzeCracks(const Model& m, const State& s, Sample* sample) {
  thread_local CrackAnalyzer analyzer;
  analyzer.Reset();
  analyzer.Analyze(m, s, sample);
}

}  // namespace mudcrack
