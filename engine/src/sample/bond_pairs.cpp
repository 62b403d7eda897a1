// FindBondPairs (which pairs of a packing get bonded: gap below a tolerance of the pair's mean radius,
// found in O(N) with a uniform cell grid) and SortSpatially (Morton order for cache locality).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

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

namespace {

// Spreads the low 21 bits of v over every third bit.
uint64_t Spread3(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

}  // namespace

void SortSpatially(Packing* p) {
  const int32_t n = p->size();
  if (n == 0) return;
  double rmax = 0.0;
  Vec3 lo = p->position[0];
  for (int32_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p->radius[i]);
    lo = lo.cwiseMin(p->position[i]);
  }
  const double cell = rmax > 0.0 ? 2.0 * rmax : 1.0;
  std::vector<uint64_t> key(n);
  for (int32_t i = 0; i < n; ++i) {
    uint64_t c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = static_cast<uint64_t>(std::min(2097151.0, std::max(0.0, (p->position[i][d] - lo[d]) / cell)));
    key[i] = Spread3(c[0]) | Spread3(c[1]) << 1 | Spread3(c[2]) << 2;
  }
  std::vector<int32_t> order(n);
  for (int32_t i = 0; i < n; ++i) order[i] = i;
  // soil group first, each group by Morton key, ties by the old index (a total order: deterministic)
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    const bool ba = a >= p->n_soil, bb = b >= p->n_soil;
    if (ba != bb) return !ba;
    if (key[a] != key[b]) return key[a] < key[b];
    return a < b;
  });
  Packing q = *p;
  for (int32_t k = 0; k < n; ++k) {
    q.position[k] = p->position[order[k]];
    q.radius[k] = p->radius[order[k]];
    q.boundary[k] = p->boundary[order[k]];
  }
  *p = std::move(q);
}

}  // namespace mudcrack
