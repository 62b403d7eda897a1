// MeasureForceNetwork: the fabric tensor of the intact soil–soil bonds' normal forces, for tension and
// for compression, overall, near crack lips and in block interiors (definitions in observables.h).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "step/observables.h"

namespace mudcrack {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Accumulates one sign's Σ|f| n n and finishes into a ForceFabric.
struct FabricSum {
  int64_t bonds = 0;
  double sum_f = 0.0;
  std::array<double, 6> t{};  // xx, yy, zz, xy, xz, yz
  void Add(const Vec3& n, double f) {
    ++bonds;
    sum_f += f;
    t[0] += f * n.x() * n.x();
    t[1] += f * n.y() * n.y();
    t[2] += f * n.z() * n.z();
    t[3] += f * n.x() * n.y();
    t[4] += f * n.x() * n.z();
    t[5] += f * n.y() * n.z();
  }
  void Finish(int64_t intact, bool two_d, ForceFabric* out) const {
    *out = ForceFabric();
    out->bonds = bonds;
    out->fraction = intact > 0 ? static_cast<double>(bonds) / static_cast<double>(intact) : 0.0;
    out->mean_force = bonds > 0 ? sum_f / static_cast<double>(bonds) : 0.0;
    if (!(sum_f > 0.0)) return;
    for (int k = 0; k < 6; ++k) out->tensor[k] = t[k] / sum_f;
    // the plane: x–y, or x–z for a 2D slice
    const double a = out->tensor[0], b = two_d ? out->tensor[2] : out->tensor[1];
    const double c = two_d ? out->tensor[4] : out->tensor[3];
    const double half_diff = 0.5 * (a - b), radius = std::hypot(half_diff, c), mean = 0.5 * (a + b);
    out->anisotropy = mean > 0.0 ? radius / mean : 0.0;
    double angle = 0.5 * std::atan2(2.0 * c, a - b) * kRadToDeg;  // (−90, 90]
    if (angle <= -90.0) angle += 180.0;
    out->angle_deg = radius > 0.0 ? angle : 0.0;
  }
};

struct GroupSum {
  int64_t intact = 0;
  FabricSum tension, compression;
  void Add(const Vec3& n, double signed_f) {
    ++intact;
    if (signed_f > 0.0)
      tension.Add(n, signed_f);
    else if (signed_f < 0.0)
      compression.Add(n, -signed_f);
  }
  void Finish(bool two_d, ForceGroup* out) const {
    out->intact = intact;
    tension.Finish(intact, two_d, &out->tension);
    compression.Finish(intact, two_d, &out->compression);
  }
};

// Cells within `d` of a cracked cell of the view (a square window of ±⌈d / cell⌉ cells): separable
// running maxima of the cracked mask, along x then along y.
std::vector<uint8_t> LipMask(const TopView& v, double d) {
  const int nx = v.nx, ny = v.ny;
  const size_t n = static_cast<size_t>(nx) * ny;
  std::vector<uint8_t> a(n, 0), b(n, 0);
  if (v.cracked.size() != n || v.in_mould.size() != n || !(v.cell > 0)) return a;
  for (size_t c = 0; c < n; ++c) a[c] = v.in_mould[c] && v.cracked[c];
  const int k = std::max(0, static_cast<int>(std::ceil(d / v.cell)));
  auto sweep = [&](const std::vector<uint8_t>& in, std::vector<uint8_t>* out, bool along_x) {
    const int len = along_x ? nx : ny, lines = along_x ? ny : nx;
    for (int l = 0; l < lines; ++l) {
      auto at = [&](int i) { return along_x ? static_cast<size_t>(l) * nx + i : static_cast<size_t>(i) * nx + l; };
      int last = -1000000000;  // index of the last set cell at or before i
      for (int i = 0; i < len; ++i) {
        if (in[at(i)]) last = i;
        (*out)[at(i)] = i - last <= k;
      }
      last = 1000000000;
      for (int i = len - 1; i >= 0; --i) {
        if (in[at(i)]) last = i;
        if (last - i <= k) (*out)[at(i)] = 1;
      }
    }
  };
  sweep(a, &b, true);
  if (ny > 1) sweep(b, &a, false);
  else a = b;
  return a;
}

}  // namespace

double DefaultLipDistance(const Model& m) {
  double sum = 0.0;
  const int32_t n = std::min<int32_t>(m.n_soil, static_cast<int32_t>(m.radius0.size()));
  for (int32_t i = 0; i < n; ++i) sum += m.radius0[i];
  return n > 0 ? 4.0 * sum / n : 0.0;
}

void FabricOf(const std::vector<Vec3>& n, const std::vector<double>& f, bool two_d, ForceFabric* tension,
              ForceFabric* compression) {
  GroupSum g;
  for (size_t k = 0; k < n.size() && k < f.size(); ++k) g.Add(n[k], f[k]);
  ForceGroup out;
  g.Finish(two_d, &out);
  *tension = out.tension;
  *compression = out.compression;
}

void MeasureForceNetwork(const Model& m, const State& s, const TopView& view, double lip_distance, ForceNetwork* out,
                         std::vector<uint8_t>* near_lip) {
  *out = ForceNetwork();
  out->lip_distance = lip_distance;
  const size_t nb = m.bond_i.size();
  const BondState& b = s.bonds;
  if (near_lip != nullptr) near_lip->assign(nb, 2);
  if (b.normal_stress.size() != nb || b.force.size() != nb || b.normal.size() != nb) return;
  const bool two_d = m.dimension == 2;
  const std::vector<uint8_t> lips = LipMask(view, lip_distance);
  auto near = [&](const Vec3& q) {
    const int ix = static_cast<int>(std::floor((q.x() - view.x0) / view.cell));
    const int iy = view.ny == 1 ? 0 : static_cast<int>(std::floor((q.y() - view.y0) / view.cell));
    return ix >= 0 && iy >= 0 && ix < view.nx && iy < view.ny && lips[static_cast<size_t>(iy) * view.nx + ix];
  };
  GroupSum all, lip, interior;
  for (size_t c = 0; c < nb; ++c) {
    if ((c < b.broken.size() && b.broken[c]) || m.bond_type[c] != BondType::kSoilSoil) continue;
    const double sn = b.normal_stress[c];
    const double f = sn == 0.0 ? 0.0 : std::copysign(std::abs(b.force[c].dot(b.normal[c])), sn);
    all.Add(b.normal[c], f);
    const bool at_lip = !lips.empty() && near(0.5 * (s.particles.x[m.bond_i[c]] + s.particles.x[m.bond_j[c]]));
    (at_lip ? lip : interior).Add(b.normal[c], f);
    if (near_lip != nullptr) (*near_lip)[c] = at_lip ? 1 : 0;
  }
  all.Finish(two_d, &out->all);
  lip.Finish(two_d, &out->lip);
  interior.Finish(two_d, &out->interior);
}

}  // namespace mudcrack
