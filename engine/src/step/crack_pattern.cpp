// MeasureCrackPattern: the crack pattern of a top view the way one measures a photograph — soil cells
// and their areas, the cracks crossing a strip (position, orientation, width, spacing), the mean crack
// width, and the angles at which cracks meet (definitions in observables.h).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "step/observables.h"

namespace mudcrack {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

struct Run {
  double lo = 0.0, hi = 0.0;  // along the long axis, from the mould's lower end [m]
  bool at_end = false;        // touches the first or last mould cell of the line
  double Mid() const { return 0.5 * (lo + hi); }
};

// The cracked runs of the line at fraction f of the strip's width, along its long axis.
std::vector<Run> LineRuns(const TopView& v, bool long_y, double f) {
  std::vector<Run> runs;
  const bool two_d = v.ny == 1;
  const double lo_u = long_y ? v.lo_y : v.lo_x;
  int fixed = 0, n_along = long_y ? v.ny : v.nx;
  if (!two_d) {
    const double across = long_y ? v.lo_x + f * (v.hi_x - v.lo_x) : v.lo_y + f * (v.hi_y - v.lo_y);
    const double origin = long_y ? v.x0 : v.y0;
    fixed = std::clamp(static_cast<int>(std::floor((across - origin) / v.cell)), 0, (long_y ? v.nx : v.ny) - 1);
  }
  auto at = [&](int k) { return long_y ? static_cast<size_t>(k) * v.nx + fixed : static_cast<size_t>(fixed) * v.nx + k; };
  auto coord = [&](int k) { return (long_y ? v.CellCentreY(k) : v.CellCentreX(k)) - lo_u; };
  int first = -1, last = -1;
  for (int k = 0; k < n_along; ++k)
    if (v.in_mould[at(k)]) {
      if (first < 0) first = k;
      last = k;
    }
  for (int k = first; k >= 0 && k <= last;) {
    if (!(v.in_mould[at(k)] && v.cracked[at(k)])) {
      ++k;
      continue;
    }
    int e = k;
    while (e + 1 <= last && v.in_mould[at(e + 1)] && v.cracked[at(e + 1)]) ++e;
    runs.push_back({coord(k) - 0.5 * v.cell, coord(e) + 0.5 * v.cell, k == first || e == last});
    k = e + 1;
  }
  return runs;
}

// The run of `runs` whose midpoint is nearest u, or nullptr when none lies within `within`.
const Run* Nearest(const std::vector<Run>& runs, double u, double within) {
  const Run* best = nullptr;
  for (const Run& r : runs)
    if (std::abs(r.Mid() - u) <= within && (best == nullptr || std::abs(r.Mid() - u) < std::abs(best->Mid() - u)))
      best = &r;
  return best;
}

void MeasureStrip(const TopView& v, CrackPattern* out) {
  const bool two_d = v.ny == 1;
  const bool long_y = out->long_axis_y;
  const double width = two_d ? 0.0 : (long_y ? v.hi_x - v.lo_x : v.hi_y - v.lo_y);
  const std::vector<Run> centre = LineRuns(v, long_y, 0.5);
  std::vector<Run> q1, q3;
  if (!two_d) {
    q1 = LineRuns(v, long_y, 0.25);
    q3 = LineRuns(v, long_y, 0.75);
  }
  for (const Run& c : centre) {
    if (c.at_end) continue;
    StripCrack k;
    k.position = c.Mid();
    k.width = c.hi - c.lo;
    if (!two_d) {
      const Run* a = Nearest(q1, c.Mid(), width);
      const Run* b = Nearest(q3, c.Mid(), width);
      if (a == nullptr || b == nullptr) continue;
      k.angle_deg = std::atan2(0.5 * width, std::abs(b->Mid() - a->Mid())) * kRadToDeg;
      k.width *= std::sin(k.angle_deg / kRadToDeg);
    }
    out->cracks.push_back(k);
  }
  for (size_t i = 1; i < out->cracks.size(); ++i)
    out->spacing.push_back(out->cracks[i].position - out->cracks[i - 1].position);
}

// Soil cells (4-connected uncracked mould cells) of at least min_cells cells, and the crack edges.
void MeasureCells(const TopView& v, double min_cells, CrackPattern* out) {
  const int nx = v.nx, ny = v.ny;
  const size_t n = static_cast<size_t>(nx) * ny;
  auto soil = [&](size_t c) { return v.in_mould[c] && !v.cracked[c]; };
  std::vector<uint8_t> seen(n, 0);
  std::vector<size_t> stack;
  const double cell_area = ny == 1 ? v.cell : v.cell * v.cell;
  for (size_t c0 = 0; c0 < n; ++c0) {
    if (seen[c0] || !soil(c0)) continue;
    int64_t count = 0;
    stack.assign(1, c0);
    seen[c0] = 1;
    while (!stack.empty()) {
      const size_t c = stack.back();
      stack.pop_back();
      ++count;
      const int ix = static_cast<int>(c % nx), iy = static_cast<int>(c / nx);
      const int nb[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
        const size_t d = static_cast<size_t>(q[1]) * nx + q[0];
        if (!seen[d] && soil(d)) {
          seen[d] = 1;
          stack.push_back(d);
        }
      }
    }
    if (static_cast<double>(count) >= min_cells) out->cell_area.push_back(static_cast<double>(count) * cell_area);
  }
  std::sort(out->cell_area.rbegin(), out->cell_area.rend());
  // cracked area and its edges against uncracked mould cells
  int64_t cracked = 0, edges = 0;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const size_t c = static_cast<size_t>(iy) * nx + ix;
      if (!(v.in_mould[c] && v.cracked[c])) continue;
      ++cracked;
      const int nb[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
      for (const auto& q : nb)
        if (q[0] >= 0 && q[1] >= 0 && q[0] < nx && q[1] < ny && soil(static_cast<size_t>(q[1]) * nx + q[0])) ++edges;
    }
  out->crack_area = static_cast<double>(cracked) * cell_area;
  out->crack_perimeter = static_cast<double>(edges) * (ny == 1 ? 1.0 : v.cell);  // 2D: the runs' ends
  out->mean_width = edges > 0 ? 2.0 * out->crack_area / out->crack_perimeter : 0.0;
}

// Zhang–Suen thinning of b (nx × ny, 1 = set) in place; cells beyond the grid are unset.
void Thin(std::vector<uint8_t>* img, int nx, int ny) {
  std::vector<uint8_t>& b = *img;
  auto px = [&](int x, int y) -> int { return x >= 0 && y >= 0 && x < nx && y < ny ? b[static_cast<size_t>(y) * nx + x] : 0; };
  std::vector<size_t> remove;
  for (bool changed = true; changed;) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      remove.clear();
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          if (!b[static_cast<size_t>(y) * nx + x]) continue;
          // P2..P9: N, NE, E, SE, S, SW, W, NW (y up)
          const int p[8] = {px(x, y + 1), px(x + 1, y + 1), px(x + 1, y),     px(x + 1, y - 1),
                            px(x, y - 1), px(x - 1, y - 1), px(x - 1, y), px(x - 1, y + 1)};
          int count = 0, transitions = 0;
          for (int k = 0; k < 8; ++k) {
            count += p[k];
            transitions += (p[k] == 0 && p[(k + 1) % 8] == 1);
          }
          if (count < 2 || count > 6 || transitions != 1) continue;
          const bool ok = pass == 0 ? (p[0] * p[2] * p[4] == 0 && p[2] * p[4] * p[6] == 0)
                                    : (p[0] * p[2] * p[6] == 0 && p[0] * p[4] * p[6] == 0);
          if (ok) remove.push_back(static_cast<size_t>(y) * nx + x);
        }
      for (size_t c : remove) b[c] = 0;
      changed = changed || !remove.empty();
    }
  }
}

void MeasureAngles(const TopView& v, int branch_cells, CrackPattern* out) {
  const int nx = v.nx, ny = v.ny;
  const size_t n = static_cast<size_t>(nx) * ny;
  std::vector<uint8_t> sk(n);
  for (size_t c = 0; c < n; ++c) sk[c] = v.in_mould[c] && v.cracked[c];
  Thin(&sk, nx, ny);
  const int dx8[8] = {0, 1, 1, 1, 0, -1, -1, -1}, dy8[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  auto set = [&](int x, int y) { return x >= 0 && y >= 0 && x < nx && y < ny && sk[static_cast<size_t>(y) * nx + x]; };
  // junction cells: three or more 0→1 transitions around them
  std::vector<uint8_t> junction(n, 0);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (!sk[static_cast<size_t>(y) * nx + x]) continue;
      int transitions = 0;
      for (int k = 0; k < 8; ++k)
        transitions += !set(x + dx8[k], y + dy8[k]) && set(x + dx8[(k + 1) % 8], y + dy8[(k + 1) % 8]);
      junction[static_cast<size_t>(y) * nx + x] = transitions >= 3;
    }
  std::vector<int32_t> cluster_of(n, -1), mark(n, -1);
  int32_t stamp = 0;
  std::vector<size_t> members, stack, starts;
  for (size_t c0 = 0; c0 < n; ++c0) {
    if (!junction[c0] || cluster_of[c0] >= 0) continue;
    // the cluster of touching junction cells
    const int32_t id = static_cast<int32_t>(c0);
    members.clear();
    stack.assign(1, c0);
    cluster_of[c0] = id;
    double sx = 0, sy = 0;
    while (!stack.empty()) {
      const size_t c = stack.back();
      stack.pop_back();
      members.push_back(c);
      const int x = static_cast<int>(c % nx), y = static_cast<int>(c / nx);
      sx += x;
      sy += y;
      for (int k = 0; k < 8; ++k) {
        if (!set(x + dx8[k], y + dy8[k])) continue;
        const size_t d = static_cast<size_t>(y + dy8[k]) * nx + x + dx8[k];
        if (junction[d] && cluster_of[d] < 0) {
          cluster_of[d] = id;
          stack.push_back(d);
        }
      }
    }
    const double cx = sx / members.size(), cy = sy / members.size();
    // branch starts: the skeleton cells next to the cluster, all marked so that no branch runs into
    // another's start (two starts on one branch: the second finds its way taken and is a spur)
    ++stamp;
    for (size_t c : members) mark[c] = stamp;
    starts.clear();
    for (size_t c : members) {
      const int x = static_cast<int>(c % nx), y = static_cast<int>(c / nx);
      for (int k = 0; k < 8; ++k) {
        if (!set(x + dx8[k], y + dy8[k])) continue;
        const size_t d = static_cast<size_t>(y + dy8[k]) * nx + x + dx8[k];
        if (mark[d] == stamp) continue;
        mark[d] = stamp;
        starts.push_back(d);
      }
    }
    // follow each branch
    std::vector<double> azimuth;
    for (size_t s0 : starts) {
      size_t cur = s0;
      int steps = 1;
      while (steps < branch_cells) {
        const int x = static_cast<int>(cur % nx), y = static_cast<int>(cur / nx);
        size_t next = n;
        for (int pass = 0; pass < 2 && next == n; ++pass)  // 4-neighbours first, then diagonals
          for (int k = pass; k < 8; k += 2) {
            if (!set(x + dx8[k], y + dy8[k])) continue;
            const size_t d = static_cast<size_t>(y + dy8[k]) * nx + x + dx8[k];
            if (mark[d] == stamp) continue;
            next = d;
            break;
          }
        if (next == n || (junction[next] && cluster_of[next] != id)) break;
        mark[next] = stamp;
        cur = next;
        ++steps;
      }
      if (2 * steps < branch_cells) continue;  // a spur
      azimuth.push_back(std::atan2(static_cast<double>(cur / nx) - cy, static_cast<double>(cur % nx) - cx));
    }
    if (azimuth.size() < 3) continue;
    std::sort(azimuth.begin(), azimuth.end());
    ++out->junctions;
    for (size_t k = 0; k < azimuth.size(); ++k) {
      const double next = k + 1 < azimuth.size() ? azimuth[k + 1] : azimuth[0] + 2 * 3.14159265358979323846;
      out->intersection_angles_deg.push_back((next - azimuth[k]) * kRadToDeg);
    }
  }
}

}  // namespace

void MeasureCrackPattern(const TopView& v, const CrackPatternOptions& o, int branch_cells, bool with_angles,
                         CrackPattern* out) {
  *out = CrackPattern();
  if (v.nx <= 0 || v.ny <= 0 || v.in_mould.size() != static_cast<size_t>(v.nx) * v.ny) return;
  const bool two_d = v.ny == 1;
  const double lx = v.hi_x - v.lo_x, ly = v.hi_y - v.lo_y;
  out->long_axis_y = !two_d && ly > lx;
  out->strip = two_d || (!v.circular && std::min(lx, ly) > 0 && std::max(lx, ly) >= o.strip_aspect * std::min(lx, ly));
  if (out->strip) MeasureStrip(v, out);
  MeasureCells(v, std::max(1.0, o.min_cell_fraction * static_cast<double>(v.mould_cells)), out);
  out->with_angles = with_angles && !two_d;
  if (out->with_angles) MeasureAngles(v, std::max(2, branch_cells), out);
}

}  // namespace mudcrack
