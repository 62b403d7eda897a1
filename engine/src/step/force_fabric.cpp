// MeasureForceNetwork: the fabric tensor of the intact soil–soil bonds' normal forces, for tension and
// for compression, overall, near crack lips and in block interiors (definitions in observables.h).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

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

// Lip particles (soil that lost a soil–soil bond) hashed on a grid of `cell`, for "within d of one".
class LipGrid {
 public:
  LipGrid(const Model& m, const State& s, double d) : d2_(d * d), cell_(d > 0 ? d : 1.0) {
    const size_t nb = m.bond_i.size();
    for (size_t b = 0; b < nb; ++b) {
      if (b >= s.bonds.broken.size() || !s.bonds.broken[b] || m.bond_type[b] != BondType::kSoilSoil) continue;
      for (int32_t p : {m.bond_i[b], m.bond_j[b]})
        if (p < static_cast<int32_t>(s.particles.x.size())) grid_[Key(s.particles.x[p])].push_back(p);
    }
    // a particle may be listed twice (two broken bonds): harmless for a distance test
  }
  bool Empty() const { return grid_.empty(); }
  bool Near(const State& s, const Vec3& q) const {
    const int64_t cx = Index(q.x()), cy = Index(q.y()), cz = Index(q.z());
    for (int64_t dz = -1; dz <= 1; ++dz)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = grid_.find(Pack(cx + dx, cy + dy, cz + dz));
          if (it == grid_.end()) continue;
          for (int32_t p : it->second)
            if ((s.particles.x[p] - q).squaredNorm() <= d2_) return true;
        }
    return false;
  }

 private:
  int64_t Index(double v) const { return static_cast<int64_t>(std::floor(v / cell_)); }
  static uint64_t Pack(int64_t x, int64_t y, int64_t z) {
    const uint64_t m = (1u << 21) - 1;
    return (static_cast<uint64_t>(x) & m) | ((static_cast<uint64_t>(y) & m) << 21) | ((static_cast<uint64_t>(z) & m) << 42);
  }
  uint64_t Key(const Vec3& q) const { return Pack(Index(q.x()), Index(q.y()), Index(q.z())); }
  double d2_, cell_;
  std::unordered_map<uint64_t, std::vector<int32_t>> grid_;
};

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

void MeasureForceNetwork(const Model& m, const State& s, double lip_distance, ForceNetwork* out,
                         std::vector<uint8_t>* near_lip) {
  *out = ForceNetwork();
  out->lip_distance = lip_distance;
  const size_t nb = m.bond_i.size();
  const BondState& b = s.bonds;
  if (near_lip != nullptr) near_lip->assign(nb, 2);
  if (b.normal_stress.size() != nb || b.force.size() != nb || b.normal.size() != nb) return;
  const bool two_d = m.dimension == 2;
  const LipGrid lips(m, s, lip_distance);
  GroupSum all, lip, interior;
  for (size_t c = 0; c < nb; ++c) {
    if ((c < b.broken.size() && b.broken[c]) || m.bond_type[c] != BondType::kSoilSoil) continue;
    const double sn = b.normal_stress[c];
    const double f = sn == 0.0 ? 0.0 : std::copysign(std::abs(b.force[c].dot(b.normal[c])), sn);
    all.Add(b.normal[c], f);
    const bool near =
        !lips.Empty() && lips.Near(s, 0.5 * (s.particles.x[m.bond_i[c]] + s.particles.x[m.bond_j[c]]));
    (near ? lip : interior).Add(b.normal[c], f);
    if (near_lip != nullptr) (*near_lip)[c] = near ? 1 : 0;
  }
  all.Finish(two_d, &out->all);
  lip.Finish(two_d, &out->lip);
  interior.Finish(two_d, &out->interior);
}

}  // namespace mudcrack
