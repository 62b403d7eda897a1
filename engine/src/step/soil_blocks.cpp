// Soil blocks: the block network (the soil in the upper part of the layer, by initial height) and its
// connected components by union-find over the intact soil–soil bonds, for the current bond flags or
// for a prefix of the break list, and the bisection that pins a block rise to its break (definitions
// in crack_analysis.h).
#include "step/crack_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack {
namespace {

constexpr int64_t kNotBroken = std::numeric_limits<int64_t>::max();

}  // namespace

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

}  // namespace mudcrack
