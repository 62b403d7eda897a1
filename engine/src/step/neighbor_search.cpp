// BuildNeighborList: cell-list construction of the contact candidate list, history carry-over and the
// per-particle contact adjacency.
#include "step/neighbor_search.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "step/adjacency.h"
#include "step/bond_parameters.h"
#include "step/threads.h"

namespace mudcrack {
namespace {

// True when i and j share an intact bond (scan of i's few intact bond ends).
bool IntactBond(const Model& m, const State& s, int32_t i, int32_t j) {
  const MechanicsWork& w = s.mech;
  const int32_t end = w.bond_intact_end.empty() ? w.bond_offset[i + 1] : w.bond_intact_end[i];
  for (int32_t e = w.bond_offset[i]; e < end; ++e) {
    const int32_t b = w.bond_entry[e] >> 1;
    const int32_t other = (w.bond_entry[e] & 1) ? m.bond_i[b] : m.bond_j[b];
    if (other == j && !s.bonds.broken[b]) return true;
  }
  return false;
}

// Contact adjacency (CSR over particles), normals and pair parameters for the current contact list.
void RebuildContactAdjacency(const Model& m, State& s) {
  const ContactState& c = s.contacts;
  MechanicsWork& w = s.mech;
  const int32_t n = m.n_particles;
  const int32_t ncon = static_cast<int32_t>(c.i.size());
  w.contact_offset.assign(n + 1, 0);
  for (int32_t k = 0; k < ncon; ++k) {
    ++w.contact_offset[c.i[k] + 1];
    ++w.contact_offset[c.j[k] + 1];
  }
  for (int32_t p = 0; p < n; ++p) w.contact_offset[p + 1] += w.contact_offset[p];
  w.contact_entry.assign(2 * static_cast<size_t>(ncon), 0);
  std::vector<int32_t> fill(w.contact_offset.begin(), w.contact_offset.end() - 1);
  for (int32_t k = 0; k < ncon; ++k) {
    w.contact_entry[fill[c.i[k]]++] = 2 * k;
    w.contact_entry[fill[c.j[k]]++] = 2 * k + 1;
  }
  w.contact_normal.resize(ncon);
  for (int32_t k = 0; k < ncon; ++k) {
    const Vec3 d = s.particles.x[c.j[k]] - s.particles.x[c.i[k]];
    const double len = d.norm();
    w.contact_normal[k] = len > 0.0 ? Vec3(d / len) : Vec3::UnitZ();
  }
  UpdateContactParameters(m, s);
}

}  // namespace

void UpdateRebuildFlag(const Model& m, State& s, double step_max_move) {
  MechanicsWork& w = s.mech;
  const ContactState& c = s.contacts;
  const int32_t n = m.n_particles;
  w.travel_bound += step_max_move;
  const bool periodic = (s.counters.mechanical_steps & 63) == 63;
  if (w.travel_bound <= 0.5 * c.skin && !periodic) return;
  if (static_cast<int32_t>(c.x_at_build.size()) != n || static_cast<int32_t>(c.r_at_build.size()) != n) {
    w.rebuild_contacts = true;
    return;
  }
  double move2 = 0.0, grow = 0.0;
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, n)) reduction(max : move2, grow)
  for (int32_t i = 0; i < n; ++i) {
    move2 = std::max(move2, (s.particles.x[i] - c.x_at_build[i]).squaredNorm());
    grow = std::max(grow, s.particles.radius[i] - c.r_at_build[i]);
  }
  const double move = std::sqrt(move2);
  if (move > 0.5 * c.skin || grow > 0.25 * c.skin) {
    w.rebuild_contacts = true;
  } else {
    w.travel_bound = move;  // the exact distance so far: the bound restarts from it
  }
}

void AddBrokenBondContacts(const Model& m, State& s, const std::vector<int32_t>& bonds) {
  if (bonds.empty()) return;
  ContactState& c = s.contacts;
  std::vector<std::pair<int32_t, int32_t>> add;
  add.reserve(bonds.size());
  for (int32_t b : bonds) add.emplace_back(m.bond_i[b], m.bond_j[b]);
  std::sort(add.begin(), add.end());
  const size_t n0 = c.i.size();
  std::vector<int32_t> ni, nj;
  std::vector<Vec3> shear, force;
  ni.reserve(n0 + add.size());
  nj.reserve(n0 + add.size());
  shear.reserve(n0 + add.size());
  force.reserve(n0 + add.size());
  size_t a = 0;
  for (size_t k = 0; k <= n0; ++k) {
    // new pairs that sort before contact k (or all the rest at the end)
    while (a < add.size() && (k == n0 || add[a] < std::make_pair(c.i[k], c.j[k]))) {
      ni.push_back(add[a].first);
      nj.push_back(add[a].second);
      shear.push_back(Vec3::Zero());
      force.push_back(Vec3::Zero());
      ++a;
    }
    if (k == n0) break;
    if (a < add.size() && add[a] == std::make_pair(c.i[k], c.j[k])) ++a;  // already a candidate
    ni.push_back(c.i[k]);
    nj.push_back(c.j[k]);
    shear.push_back(k < c.shear.size() ? c.shear[k] : Vec3::Zero());
    force.push_back(k < c.force.size() ? c.force[k] : Vec3::Zero());
  }
  c.i = std::move(ni);
  c.j = std::move(nj);
  c.shear = std::move(shear);
  c.force = std::move(force);
  RebuildContactAdjacency(m, s);
}

double DefaultSkin(const Model& m, const State& s) {
  double sum = 0.0;
  const int32_t n = m.n_soil > 0 ? m.n_soil : m.n_particles;
  for (int32_t i = 0; i < n; ++i) sum += s.particles.radius[i];
  return n > 0 ? 0.1 * sum / n : 0.0;
}

bool NeighborListStale(const Model& m, const State& s) {
  const ContactState& c = s.contacts;
  return s.mech.rebuild_contacts || static_cast<int32_t>(c.x_at_build.size()) != m.n_particles ||
         static_cast<int32_t>(c.r_at_build.size()) != m.n_particles;
}

namespace {

// A cell grid over the particles' bounding box, cells of 2 r_max + skin (enlarged until there are at
// most 2N + 64), with the particles listed cell by cell and their positions and radii copied in that
// order, so that a scan reads each cell's particles contiguously.
struct CellGrid {
  Vec3 lo;
  double cell = 1.0;
  int nc[3] = {1, 1, 1};
  std::vector<int32_t> start;  // first entry of each cell in `list` (ncells + 1)
  std::vector<int32_t> list;   // particles in cell order (n)
  std::vector<Vec3> x_cell;    // their positions (n)
  std::vector<double> r_cell;  // their radii (n)

  int CellOf(const Vec3& p, int d) const { return std::clamp(static_cast<int>((p[d] - lo[d]) / cell), 0, nc[d] - 1); }
  int Index(int cx, int cy, int cz) const { return (cz * nc[1] + cy) * nc[0] + cx; }
};

CellGrid BuildCellGrid(const std::vector<Vec3>& x, const std::vector<double>& r, int32_t n, double skin) {
  CellGrid g;
  g.lo = n > 0 ? x[0] : Vec3::Zero();
  Vec3 hi = g.lo;
  double rmax = 0.0;
  for (int32_t i = 0; i < n; ++i) {
    g.lo = g.lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
    rmax = std::max(rmax, r[i]);
  }
  g.cell = 2.0 * rmax + skin;
  if (!(g.cell > 0.0)) g.cell = 1.0;
  for (;;) {
    double total = 1.0;
    for (int d = 0; d < 3; ++d) {
      g.nc[d] = std::max(1, static_cast<int>((hi[d] - g.lo[d]) / g.cell) + 1);
      total *= g.nc[d];
    }
    if (total <= 2.0 * n + 64) break;
    g.cell *= 1.26;
  }
  const size_t ncells = static_cast<size_t>(g.nc[0]) * g.nc[1] * g.nc[2];
  g.start.assign(ncells + 1, 0);
  g.list.resize(n);
  std::vector<int32_t> cid(n);
  for (int32_t i = 0; i < n; ++i) {
    cid[i] = g.Index(g.CellOf(x[i], 0), g.CellOf(x[i], 1), g.CellOf(x[i], 2));
    ++g.start[cid[i] + 1];
  }
  for (size_t k = 0; k < ncells; ++k) g.start[k + 1] += g.start[k];
  std::vector<int32_t> fill(g.start.begin(), g.start.end() - 1);
  for (int32_t i = 0; i < n; ++i) g.list[fill[cid[i]]++] = i;
  g.x_cell.resize(n);
  g.r_cell.resize(n);
  for (int32_t k = 0; k < n; ++k) {
    g.x_cell[k] = x[g.list[k]];
    g.r_cell[k] = r[g.list[k]];
  }
  return g;
}

// The candidate pairs (i, j > i, sorted by (i, j)) within the skin and not bonded, into ni, nj. Each
// chunk of particles (one thread) appends its pairs, sorted per i, to its own buffer; the buffers are
// then joined in chunk order (deterministic). A boundary particle has none: every j > i is boundary
// too (soil comes first), and boundary pairs never interact.
void FindCandidates(const Model& m, const State& s, const CellGrid& g, double skin, std::vector<int32_t>* ni,
                    std::vector<int32_t>* nj) {
  const int32_t n = m.n_particles;
  const std::vector<Vec3>& x = s.particles.x;
  const std::vector<double>& r = s.particles.radius;
  auto visit = [&](int32_t i, auto&& emit) {
    if (i >= m.n_soil) return;
    const int cx = g.CellOf(x[i], 0), cy = g.CellOf(x[i], 1), cz = g.CellOf(x[i], 2);
    const Vec3 xi = x[i];
    for (int z = std::max(0, cz - 1); z <= std::min(g.nc[2] - 1, cz + 1); ++z)
      for (int y = std::max(0, cy - 1); y <= std::min(g.nc[1] - 1, cy + 1); ++y)
        for (int xx = std::max(0, cx - 1); xx <= std::min(g.nc[0] - 1, cx + 1); ++xx) {
          const int cc = g.Index(xx, y, z);
          for (int32_t k = g.start[cc]; k < g.start[cc + 1]; ++k) {
            const int32_t j = g.list[k];
            if (j <= i) continue;
            const double cut = r[i] + g.r_cell[k] + skin;
            if ((g.x_cell[k] - xi).squaredNorm() >= cut * cut) continue;
            if (IntactBond(m, s, i, j)) continue;
            emit(j);
          }
        }
  };
  const int nt = MechanicsThreads(m, n);
  constexpr int32_t kChunk = 256;
  const int32_t nchunks = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<int32_t>> chunk_j(nchunks);
  std::vector<int32_t> count(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (int32_t ch = 0; ch < nchunks; ++ch) {
    std::vector<int32_t>& out = chunk_j[ch];
    out.reserve(8 * kChunk);
    for (int32_t i = ch * kChunk; i < std::min(n, (ch + 1) * kChunk); ++i) {
      const size_t first = out.size();
      visit(i, [&](int32_t j) { out.push_back(j); });
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
      count[i + 1] = static_cast<int32_t>(out.size() - first);
    }
  }
  for (int32_t i = 0; i < n; ++i) count[i + 1] += count[i];
  ni->assign(count[n], 0);
  nj->assign(count[n], 0);
#pragma omp parallel for schedule(static) num_threads(nt)
  for (int32_t ch = 0; ch < nchunks; ++ch) {
    int32_t k = count[ch * kChunk];
    std::copy(chunk_j[ch].begin(), chunk_j[ch].end(), nj->begin() + k);
    for (int32_t i = ch * kChunk; i < std::min(n, (ch + 1) * kChunk); ++i)
      for (int32_t e = count[i]; e < count[i + 1]; ++e) (*ni)[e] = i;
  }
}

// The tangential springs of the old list carried over to the same pairs of the new one (both sorted
// by (i, j)); new pairs start unsheared.
std::vector<Vec3> CarriedShear(const ContactState& c, const std::vector<int32_t>& ni, const std::vector<int32_t>& nj) {
  std::vector<Vec3> shear(ni.size(), Vec3::Zero());
  size_t a = 0;
  for (size_t k = 0; k < ni.size(); ++k) {
    while (a < c.i.size() && (c.i[a] < ni[k] || (c.i[a] == ni[k] && c.j[a] < nj[k]))) ++a;
    if (a < c.i.size() && c.i[a] == ni[k] && c.j[a] == nj[k] && a < c.shear.size()) shear[k] = c.shear[a];
  }
  return shear;
}

}  // namespace

void BuildNeighborList(const Model& m, State& s) {
  EnsureMechanicsWork(m, s);
  ContactState& c = s.contacts;
  if (c.skin <= 0.0) c.skin = DefaultSkin(m, s);
  const CellGrid grid = BuildCellGrid(s.particles.x, s.particles.radius, m.n_particles, c.skin);
  std::vector<int32_t> ni, nj;
  FindCandidates(m, s, grid, c.skin, &ni, &nj);
  c.shear = CarriedShear(c, ni, nj);
  c.i = std::move(ni);
  c.j = std::move(nj);
  c.force.assign(c.i.size(), Vec3::Zero());
  c.x_at_build = s.particles.x;
  c.r_at_build = s.particles.radius;
  ++c.rebuilds;

  RebuildContactAdjacency(m, s);
  s.mech.rebuild_contacts = false;
  s.mech.travel_bound = 0.0;
  s.mech.last_rebuild_step = s.counters.mechanical_steps;
}

}  // namespace mudcrack
