// FindBondPairs and PartitionBoundaryLast helpers: which pairs of a packing get bonded (gap below a
// tolerance of the pair's mean radius), found in O(N) with a uniform cell grid.
#include <algorithm>
#include <cmath>

#include "sample/packing.h"

namespace mudcrack {

void FindBondPairs(const std::vector<Vec3>& position, const std::vector<double>& radius, int32_t n_soil,
                   double tolerance, BondPairs* out) {
  out->i.clear();
  out->j.clear();
  out->type.clear();
  const int32_t n = static_cast<int32_t>(radius.size());
  if (n == 0) return;
  double rmax = 0.0;
  Vec3 lo = position[0], hi = position[0];
  for (int32_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, radius[i]);
    lo = lo.cwiseMin(position[i]);
    hi = hi.cwiseMax(position[i]);
  }
  const double tol = std::max(0.0, tolerance);
  const double cell = 2.0 * rmax * (1.0 + 0.5 * tol) * (1.0 + 1e-12) + 1e-300;
  int nc[3];
  for (int c = 0; c < 3; ++c)
    nc[c] = std::max(1, std::min(1 << 20, static_cast<int>((hi[c] - lo[c]) / cell) + 1));
  auto cell_of = [&](const Vec3& p, int c) {
    return std::clamp(static_cast<int>((p[c] - lo[c]) / cell), 0, nc[c] - 1);
  };
  const size_t ncells = static_cast<size_t>(nc[0]) * nc[1] * nc[2];
  std::vector<int32_t> start(ncells + 1, 0), cid(n), list(n);
  for (int32_t i = 0; i < n; ++i) {
    cid[i] = (cell_of(position[i], 2) * nc[1] + cell_of(position[i], 1)) * nc[0] + cell_of(position[i], 0);
    ++start[cid[i] + 1];
  }
  for (size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
  {
    std::vector<int32_t> fill(start.begin(), start.end() - 1);
    for (int32_t i = 0; i < n; ++i) list[fill[cid[i]]++] = i;
  }
  std::vector<int32_t> mine;
  for (int32_t i = 0; i < n; ++i) {
    if (i >= n_soil) break;  // boundary–boundary pairs are never bonded; soil is numbered first
    mine.clear();
    const int cx = cell_of(position[i], 0), cy = cell_of(position[i], 1), cz = cell_of(position[i], 2);
    for (int z = std::max(0, cz - 1); z <= std::min(nc[2] - 1, cz + 1); ++z)
      for (int y = std::max(0, cy - 1); y <= std::min(nc[1] - 1, cy + 1); ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(nc[0] - 1, cx + 1); ++x) {
          const int c = (z * nc[1] + y) * nc[0] + x;
          for (int32_t k = start[c]; k < start[c + 1]; ++k) {
            const int32_t j = list[k];
            if (j <= i) continue;
            const double rs = radius[i] + radius[j];
            const double cut = rs + tol * 0.5 * rs;
            if ((position[j] - position[i]).squaredNorm() < cut * cut) mine.push_back(j);
          }
        }
    std::sort(mine.begin(), mine.end());
    for (int32_t j : mine) {
      out->i.push_back(i);
      out->j.push_back(j);
      out->type.push_back(j < n_soil ? BondType::kSoilSoil : BondType::kSoilBoundary);
    }
  }
}

}  // namespace mudcrack
