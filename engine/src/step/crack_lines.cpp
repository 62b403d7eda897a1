// CrackLines: the lines of micro-cracks one sees on the surface — the cells under broken soil–soil
// bonds between surface grains, joined across gaps of up to a grain — and the longest one's length
// (definitions in observables.h, "crack lines").
#include <algorithm>
#include <cmath>
#include <limits>

#include "step/observables.h"

namespace mudcrack {
namespace {

// mask dilated by a (2 r + 1)² square: two separable passes of a running maximum.
std::vector<uint8_t> Dilate(const std::vector<uint8_t>& mask, int nx, int ny, int r) {
  std::vector<uint8_t> rows(mask.size(), 0), out(mask.size(), 0);
  for (int iy = 0; iy < ny; ++iy) {
    int last = std::numeric_limits<int>::min() / 2;  // the last set cell of the row up to ix + r
    for (int ix = -r; ix < nx; ++ix) {
      const int ahead = ix + r;
      if (ahead < nx && mask[static_cast<size_t>(iy) * nx + ahead]) last = ahead;
      if (ix >= 0 && ahead - last <= 2 * r) rows[static_cast<size_t>(iy) * nx + ix] = 1;
    }
  }
  for (int ix = 0; ix < nx; ++ix) {
    int last = std::numeric_limits<int>::min() / 2;
    for (int iy = -r; iy < ny; ++iy) {
      const int ahead = iy + r;
      if (ahead < ny && rows[static_cast<size_t>(ahead) * nx + ix]) last = ahead;
      if (iy >= 0 && ahead - last <= 2 * r) out[static_cast<size_t>(iy) * nx + ix] = 1;
    }
  }
  return out;
}

}  // namespace

int GrainDiameterCells(const Model& m, const TopView& v) {
  return std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(GrainFootprintCells(m, v))))));
}

void MeasureCrackLines(const TopView& v, const BondCover& cover, int join_cells, double min_length, CrackLines* out) {
  *out = CrackLines();
  const size_t cells = static_cast<size_t>(v.nx) * v.ny;
  if (cover.broken.size() != cells || cells == 0) return;
  std::vector<uint8_t> crack(cells, 0);
  bool any = false;
  for (size_t c = 0; c < cells; ++c) {
    crack[c] = cover.broken[c] && v.in_mould[c];
    any = any || crack[c];
  }
  if (!any) return;
  // components of the joined mask (8-connected); each line's extent over its own crack cells along
  // x, y and the two diagonals
  const std::vector<uint8_t> joined = Dilate(crack, v.nx, v.ny, std::max(0, join_cells / 2));
  std::vector<uint8_t> seen(cells, 0);
  std::vector<int32_t> stack;
  for (size_t seed = 0; seed < cells; ++seed) {
    if (!joined[seed] || seen[seed]) continue;
    double lo[4], hi[4];
    std::fill(lo, lo + 4, std::numeric_limits<double>::infinity());
    std::fill(hi, hi + 4, -std::numeric_limits<double>::infinity());
    seen[seed] = 1;
    stack.assign(1, static_cast<int32_t>(seed));
    while (!stack.empty()) {
      const size_t c = static_cast<size_t>(stack.back());
      stack.pop_back();
      const int ix = static_cast<int>(c % v.nx), iy = static_cast<int>(c / v.nx);
      if (crack[c]) {
        const double x = v.CellCentreX(ix), y = v.CellCentreY(iy);
        const double p[4] = {x, y, (x + y) / std::sqrt(2.0), (x - y) / std::sqrt(2.0)};
        for (int k = 0; k < 4; ++k) {
          lo[k] = std::min(lo[k], p[k]);
          hi[k] = std::max(hi[k], p[k]);
        }
      }
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = ix + dx, jy = iy + dy;
          if (jx < 0 || jy < 0 || jx >= v.nx || jy >= v.ny) continue;
          const size_t d = static_cast<size_t>(jy) * v.nx + jx;
          if (joined[d] && !seen[d]) {
            seen[d] = 1;
            stack.push_back(static_cast<int32_t>(d));
          }
        }
    }
    double length = 0.0;
    for (int k = 0; k < 4; ++k)
      if (hi[k] >= lo[k]) length = std::max(length, hi[k] - lo[k] + v.cell);
    out->longest = std::max(out->longest, length);
    if (length >= min_length) ++out->lines;
  }
}

}  // namespace mudcrack
