// GeneratePacking: dense random packings by seeding, frictionless DEM inflation and gravity settling.
//
// Design note. Every particle of the final sample, the mould's boundary layer included, is packed as one
// assembly inside rigid planar (or cylindrical) walls that enclose the interior plus the boundary layer,
// so that the soil touches the mould exactly as it touches itself (no seam, no gaps). Steps:
//   1. Draw N radii uniformly in [r_min, r_max], N sized so that a jammed packing (solid fraction ~0.64
//      for spheres, ~0.84 for discs) overfills the region up to `height` by a few percent.
//   2. Seed centres uniformly at random in a box taller than the target (solid fraction 0.5 / 0.72 at
//      full size), with every radius at half size: overlaps are rare and mild.
//   3. Inflate the radii linearly to full size while a frictionless, strongly damped (Cundall local
//      damping 0.7) DEM pushes overlapping particles apart; relax.
//   4. Remove the lid and settle under a pseudo-gravity sized so the overlap at the base is ~2e-3 r_max;
//      stop when the fastest particle is slower than 3 % of the free-fall scale sqrt(g r_max), or after
//      3× the free-fall time (frictionless piles creep slowly; bonding freezes the final positions).
//   5. Classify: centre inside the interior → soil; centre in the base or wall layer at or below
//      `height` → boundary; anything above `height` is trimmed. Soil first, then boundary.
// The DEM runs in units of r_max with unit spring stiffness and masses ∝ r^dim; contact lists are full
// Verlet lists (each particle owns all its neighbours), so forces are summed per particle in a fixed
// order: the result is bit-identical for any thread count. All stopping tests use maxima, never sums.
#include "sample/packing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>

#include <omp.h>

#include "sample/rng.h"

namespace mudcrack {
namespace {

using std::numbers::pi;

// Generation container in units of r_max.
struct Region {
  MouldShape shape = MouldShape::kBox;
  int dim = 3;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0, zlo = 0, zhi = 0;  // box walls (cylinder: bounding box)
  double cx = 0, cy = 0, radius = 0;                             // cylinder axis and wall radius
  bool lid = true;                                               // top wall active
};

class GenerationDem {
 public:
  GenerationDem(const Region& region, std::vector<Vec3> x, std::vector<double> r_full, int threads)
      : threads_(threads > 0 ? threads : omp_get_max_threads()), reg_(region), x_(std::move(x)), v_(x_.size(), Vec3::Zero()), f_(x_.size(), Vec3::Zero()),
        r_full_(std::move(r_full)), r_(r_full_), mass_(r_full_.size()), x_build_(x_.size()),
        r_build_(r_full_.size(), 0.0) {
    double m_min = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < r_full_.size(); ++i) {
      mass_[i] = std::pow(r_full_[i], reg_.dim);
      m_min = std::min(m_min, mass_[i]);
    }
    dt_ = 0.25 * std::sqrt(m_min);  // unit stiffness; ≤ 12 contacts keeps this inside the stability limit
  }

  int64_t steps() const { return steps_; }
  const std::vector<Vec3>& positions() const { return x_; }
  void SetScale(double s) {
    for (size_t i = 0; i < r_.size(); ++i) r_[i] = s * r_full_[i];
  }
  void SetGravity(double g) { gravity_ = g; }
  void SetLid(bool on) { reg_.lid = on; }
  double dt() const { return dt_; }

  // One damped, frictionless DEM step (forces from the current positions, then the update). Returns
  // the largest particle speed after the step.
  double Step() {
    MaybeRebuild();
    const int n = static_cast<int>(x_.size());
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < n; ++i) {
      Vec3 f = Vec3::Zero();
      const Vec3 xi = x_[i];
      const double ri = r_[i];
      for (int32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
        const int32_t j = nbr_[k];
        const Vec3 d = xi - x_[j];
        const double dist2 = d.squaredNorm();
        const double rs = ri + r_[j];
        if (dist2 >= rs * rs || dist2 <= 0.0) continue;
        const double dist = std::sqrt(dist2);
        f += (rs - dist) / dist * d;
      }
      f += WallForce(xi, ri);
      f.z() -= gravity_ * mass_[i];
      f_[i] = f;
    }
    double vmax = 0.0;
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(max : vmax)
    for (int i = 0; i < n; ++i) {
      // Cundall local damping per component
      const Vec3 f = f_[i];
      Vec3 v = v_[i];
      for (int c = 0; c < 3; ++c) {
        const double fd = f[c] - kDamping * std::abs(f[c]) * (v[c] > 0 ? 1.0 : (v[c] < 0 ? -1.0 : 0.0));
        v[c] += fd / mass_[i] * dt_;
      }
      if (reg_.dim == 2) v.y() = 0.0;
      v_[i] = v;
      x_[i] += v * dt_;
      vmax = std::max(vmax, v.norm());
    }
    ++steps_;
    return vmax;
  }

 private:
  static constexpr double kDamping = 0.7;
  static constexpr double kSkin = 0.3;  // Verlet skin [r_max]

  Vec3 WallForce(const Vec3& x, double r) const {
    Vec3 f = Vec3::Zero();
    if (reg_.shape == MouldShape::kBox) {
      f.x() += std::max(0.0, reg_.xlo + r - x.x()) - std::max(0.0, x.x() + r - reg_.xhi);
      if (reg_.dim == 3) f.y() += std::max(0.0, reg_.ylo + r - x.y()) - std::max(0.0, x.y() + r - reg_.yhi);
    } else {
      const double dx = x.x() - reg_.cx, dy = x.y() - reg_.cy;
      const double rho = std::sqrt(dx * dx + dy * dy);
      const double pen = rho + r - reg_.radius;
      if (pen > 0.0 && rho > 0.0) {
        f.x() -= pen * dx / rho;
        f.y() -= pen * dy / rho;
      }
    }
    f.z() += std::max(0.0, reg_.zlo + r - x.z());
    if (reg_.lid) f.z() -= std::max(0.0, x.z() + r - reg_.zhi);
    return f;
  }

  void MaybeRebuild() {
    const int n = static_cast<int>(x_.size());
    if (!nbr_start_.empty()) {
      double worst = 0.0;
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(max : worst)
      for (int i = 0; i < n; ++i)
        worst = std::max(worst, (x_[i] - x_build_[i]).norm() + (r_[i] - r_build_[i]));
      if (2.0 * worst < kSkin) return;
    }
    Rebuild();
  }

  void Rebuild() {
    const int n = static_cast<int>(x_.size());
    double rmax = 0.0;
    for (double r : r_) rmax = std::max(rmax, r);
    const double cell = 2.0 * rmax + kSkin;
    double lo[3] = {reg_.xlo, reg_.ylo, reg_.zlo};
    double hi[3] = {reg_.xhi, reg_.yhi, reg_.zhi};
    int nc[3];
    for (int c = 0; c < 3; ++c) {
      lo[c] -= cell;
      hi[c] += cell;
      nc[c] = std::max(1, static_cast<int>((hi[c] - lo[c]) / cell));
    }
    if (reg_.dim == 2) nc[1] = 1;
    auto cell_of = [&](const Vec3& p, int c) {
      const int k = static_cast<int>((p[c] - lo[c]) / cell);
      return std::clamp(k, 0, nc[c] - 1);
    };
    const size_t ncells = static_cast<size_t>(nc[0]) * nc[1] * nc[2];
    std::vector<int32_t> cell_start(ncells + 1, 0), cell_idx(n), cell_list(n);
    for (int i = 0; i < n; ++i) {
      const int cid = (cell_of(x_[i], 2) * nc[1] + cell_of(x_[i], 1)) * nc[0] + cell_of(x_[i], 0);
      cell_idx[i] = cid;
      ++cell_start[cid + 1];
    }
    for (size_t c = 0; c < ncells; ++c) cell_start[c + 1] += cell_start[c];
    {
      std::vector<int32_t> fill(cell_start.begin(), cell_start.end() - 1);
      for (int i = 0; i < n; ++i) cell_list[fill[cell_idx[i]]++] = i;
    }
    // two passes (count, fill) over the same deterministic traversal
    std::vector<int32_t> count(n + 1, 0);
    auto visit = [&](int i, auto&& emit) {
      const int cx = cell_of(x_[i], 0), cy = cell_of(x_[i], 1), cz = cell_of(x_[i], 2);
      for (int dz = -1; dz <= 1; ++dz) {
        const int z = cz + dz;
        if (z < 0 || z >= nc[2]) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int y = cy + dy;
          if (y < 0 || y >= nc[1]) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = cx + dx;
            if (xx < 0 || xx >= nc[0]) continue;
            const int cid = (z * nc[1] + y) * nc[0] + xx;
            for (int32_t k = cell_start[cid]; k < cell_start[cid + 1]; ++k) {
              const int32_t j = cell_list[k];
              if (j == i) continue;
              const double cut = r_[i] + r_[j] + kSkin;
              if ((x_[i] - x_[j]).squaredNorm() < cut * cut) emit(j);
            }
          }
        }
      }
    };
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < n; ++i) {
      int32_t c = 0;
      visit(i, [&](int32_t) { ++c; });
      count[i + 1] = c;
    }
    nbr_start_.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) nbr_start_[i + 1] = nbr_start_[i] + count[i + 1];
    nbr_.resize(nbr_start_[n]);
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < n; ++i) {
      int32_t k = nbr_start_[i];
      visit(i, [&](int32_t j) { nbr_[k++] = j; });
    }
    x_build_ = x_;
    r_build_ = r_;
  }

  int threads_;
  Region reg_;
  std::vector<Vec3> x_, v_, f_;
  std::vector<double> r_full_, r_, mass_;
  std::vector<Vec3> x_build_;
  std::vector<double> r_build_;
  std::vector<int32_t> nbr_start_, nbr_;
  double dt_ = 0.0;
  double gravity_ = 0.0;
  int64_t steps_ = 0;
};

Status ValidateSpec(const PackingSpec& s) {
  auto bad = [](const std::string& field, const std::string& what, double got) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), " (got %g)", got);
    return Status::InvalidArgument("packing." + field + " " + what + buf);
  };
  if (s.dimension != 2 && s.dimension != 3) return bad("dimension", "must be 2 or 3", s.dimension);
  if (!(s.r_min > 0.0)) return bad("r_min", "must be > 0", s.r_min);
  if (!(s.r_max >= s.r_min)) return bad("r_max", "must be >= r_min", s.r_max);
  if (!(s.boundary_layers >= 0.0) || s.boundary_layers > 10.0)
    return bad("boundary_layers", "must be in [0, 10]", s.boundary_layers);
  if (!(s.height >= 2.0 * s.r_max)) return bad("height", "must be >= 2 r_max", s.height);
  const bool box = s.shape == MouldShape::kBox || s.dimension == 2;
  const double len = s.shape == MouldShape::kBox ? s.length : s.diameter;
  if (!(len >= 2.0 * s.r_max))
    return bad(s.shape == MouldShape::kBox ? "length" : "diameter", "must be >= 2 r_max", len);
  if (box && s.dimension == 3 && s.shape == MouldShape::kBox && !(s.width >= 2.0 * s.r_max))
    return bad("width", "must be >= 2 r_max", s.width);
  // memory guard: ~10 million particles at most
  const double vol = (s.dimension == 3 ? (s.shape == MouldShape::kBox ? len * s.width : pi * len * len / 4) : len) *
                     (s.height + 2 * s.r_max * s.boundary_layers);
  const double per = s.dimension == 3 ? 4.0 / 3.0 * pi * std::pow(s.r_min, 3) : pi * s.r_min * s.r_min;
  if (vol / per > 2e7) return bad("r_min", "gives more than 2e7 particles for this geometry", s.r_min);
  return Status::Ok();
}

}  // namespace

Status GeneratePacking(const PackingSpec& spec_in, Packing* out) {
  Status st = ValidateSpec(spec_in);
  if (!st.ok()) return st;
  PackingSpec spec = spec_in;
  if (spec.dimension == 2 && spec.shape == MouldShape::kCylinder) {  // a 2D slice through a circular mould
    spec.shape = MouldShape::kBox;
    spec.length = spec.diameter;
  }
  const int dim = spec.dimension;
  const double scale = spec.r_max;  // generation length unit
  const double t = 2.0 * spec.boundary_layers;  // boundary layer thickness [r_max]
  const double tb = spec.base ? t : 0.0, tw = spec.walls ? t : 0.0;
  const double L = spec.length / scale, W = spec.width / scale, H = spec.height / scale;
  const double D = spec.diameter / scale;

  // region up to the target height and its volume
  Region reg;
  reg.shape = spec.shape;
  reg.dim = dim;
  if (spec.shape == MouldShape::kBox) {
    reg.xlo = -tw;
    reg.xhi = L + tw;
    reg.ylo = dim == 3 ? -tw : 0.0;
    reg.yhi = dim == 3 ? W + tw : 0.0;
  } else {
    reg.cx = reg.cy = D / 2;
    reg.radius = D / 2 + tw;
    reg.xlo = reg.ylo = -tw;
    reg.xhi = reg.yhi = D + tw;
  }
  reg.zlo = -tb;
  const double base_area = spec.shape == MouldShape::kBox
                               ? (reg.xhi - reg.xlo) * (dim == 3 ? (reg.yhi - reg.ylo) : 1.0)
                               : pi * reg.radius * reg.radius;
  const double vol_target = base_area * (H - reg.zlo);

  // radii, count and seeding box
  const double rlo = spec.r_min / scale, rhi = 1.0;
  const double mean_rd = dim == 3 ? (std::pow(rhi, 4) - std::pow(rlo, 4)) / (4.0 * std::max(rhi - rlo, 1e-300))
                                  : (std::pow(rhi, 3) - std::pow(rlo, 3)) / (3.0 * std::max(rhi - rlo, 1e-300));
  const double mean_rdim = rhi - rlo > 1e-12 ? mean_rd : std::pow(rhi, dim);
  const double v_mean = dim == 3 ? 4.0 / 3.0 * pi * mean_rdim : pi * mean_rdim;
  const double phi_fill = dim == 3 ? 0.68 : 0.88;  // a little above jamming: the excess is trimmed
  const double phi_seed = dim == 3 ? 0.50 : 0.72;
  const int64_t n = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(phi_fill * vol_target / v_mean)));
  reg.zhi = reg.zlo + (H - reg.zlo) * phi_fill / phi_seed;

  SplitMix64 rng(spec.seed * 0x2545F4914F6CDD1Dull + 0x1234567ull);
  std::vector<double> r(n);
  for (int64_t i = 0; i < n; ++i) r[i] = rhi - rlo > 1e-12 ? rng.Uniform(rlo, rhi) : rhi;
  std::vector<Vec3> x(n);
  const double s0 = 0.5;
  for (int64_t i = 0; i < n; ++i) {
    const double m = s0 * r[i];
    Vec3 p;
    for (;;) {
      p.x() = rng.Uniform(reg.xlo + m, reg.xhi - m);
      p.y() = dim == 3 ? rng.Uniform(reg.ylo + m, reg.yhi - m) : 0.0;
      p.z() = rng.Uniform(reg.zlo + m, reg.zhi - m);
      if (spec.shape == MouldShape::kBox) break;
      const double dx = p.x() - reg.cx, dy = p.y() - reg.cy;
      if (dx * dx + dy * dy <= (reg.radius - m) * (reg.radius - m)) break;
    }
    x[i] = p;
  }

  // small packings run serially: two barriers per step cost more than they save (results are identical)
  GenerationDem dem(reg, std::move(x), r, n < 20000 ? 1 : spec.threads);
  // inflation, then relaxation with the lid on
  const int inflate_steps = 1500, relax_steps = 500;
  for (int k = 0; k < inflate_steps; ++k) {
    dem.SetScale(s0 + (1.0 - s0) * (k + 1) / inflate_steps);
    dem.Step();
  }
  for (int k = 0; k < relax_steps; ++k) dem.Step();
  // settling under pseudo-gravity: overlap at the base ~2e-3 r_max
  const double r_mean = 0.5 * (rlo + rhi);
  const double layers = std::max(1.0, (H - reg.zlo) / (1.7 * r_mean));
  const double m_mean = std::pow(r_mean, dim);
  const double g = 2e-3 / (m_mean * layers);
  dem.SetLid(false);
  dem.SetGravity(g);
  const double fall = (reg.zhi - H) + 2.0;
  const int64_t min_settle = static_cast<int64_t>(std::sqrt(2.0 * fall / (0.3 * g)) / dem.dt());
  // frictionless piles creep for a long time: stop when the fastest particle is slow against the
  // free-fall scale sqrt(g r_max) (it then moves < 1e-4 r_max per step), or at the cap
  const int64_t max_settle = std::max<int64_t>(3 * min_settle, 6000);
  const double v_tol = 0.03 * std::sqrt(g);
  double vlast = 0.0;
  for (int64_t k = 0; k < max_settle; ++k) {
    vlast = dem.Step();
    if (k >= min_settle && vlast < v_tol) break;
  }
  if (std::getenv("MUDCRACK_PACKING_DEBUG") != nullptr)
    std::fprintf(stderr, "packing: n=%lld steps=%lld min_settle=%lld vmax/vtol=%g\n", static_cast<long long>(n),
                 static_cast<long long>(dem.steps()), static_cast<long long>(min_settle), vlast / v_tol);

  // classification and trimming (soil first)
  const auto& xs = dem.positions();
  const double eps = 1e-12;
  std::vector<int64_t> soil, bnd;
  for (int64_t i = 0; i < n; ++i) {
    const Vec3& p = xs[i];
    if (p.z() > H + eps) continue;
    bool inside;
    if (spec.shape == MouldShape::kBox) {
      inside = p.x() >= 0 && p.x() <= L && (dim == 2 || (p.y() >= 0 && p.y() <= W)) && p.z() >= 0;
    } else {
      const double dx = p.x() - reg.cx, dy = p.y() - reg.cy;
      inside = dx * dx + dy * dy <= (D / 2) * (D / 2) && p.z() >= 0;
    }
    (inside ? soil : bnd).push_back(i);
  }
  Packing pk;
  pk.dimension = dim;
  pk.n_soil = static_cast<int32_t>(soil.size());
  double solid = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int64_t i : pass == 0 ? soil : bnd) {
      pk.position.push_back(xs[i] * scale);
      if (dim == 2) pk.position.back().y() = 0.0;
      pk.radius.push_back(r[i] * scale);
      pk.boundary.push_back(static_cast<uint8_t>(pass));
      if (pass == 0) solid += dim == 3 ? 4.0 / 3.0 * pi * std::pow(r[i] * scale, 3) : pi * std::pow(r[i] * scale, 2);
    }
  }
  if (spec.shape == MouldShape::kBox) {
    pk.box_lo = Vec3(0, 0, 0);
    pk.box_hi = Vec3(spec.length, dim == 3 ? spec.width : 0.0, spec.height);
  } else {
    pk.box_lo = Vec3(0, 0, 0);
    pk.box_hi = Vec3(spec.diameter, spec.diameter, spec.height);
  }
  const double interior = spec.shape == MouldShape::kBox
                              ? spec.length * (dim == 3 ? spec.width : 1.0) * spec.height
                              : pi * spec.diameter * spec.diameter / 4 * spec.height;
  pk.solid_fraction = solid / interior;
  pk.dem_steps = dem.steps();
  SortSpatially(&pk);
  *out = std::move(pk);
  return Status::Ok();
}

void PartitionBoundaryLast(const std::vector<uint8_t>& is_boundary, Packing* p) {
  Packing q;
  q.dimension = p->dimension;
  q.box_lo = p->box_lo;
  q.box_hi = p->box_hi;
  q.solid_fraction = p->solid_fraction;
  q.dem_steps = p->dem_steps;
  for (int pass = 0; pass < 2; ++pass) {
    for (int32_t i = 0; i < p->size(); ++i) {
      if ((is_boundary[i] != 0) != (pass == 1)) continue;
      q.position.push_back(p->position[i]);
      q.radius.push_back(p->radius[i]);
      q.boundary.push_back(static_cast<uint8_t>(pass));
    }
    if (pass == 0) q.n_soil = q.size();
  }
  *p = std::move(q);
}

}  // namespace mudcrack
