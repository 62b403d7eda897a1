// BuildThreePointBendingScene and its preset: a notched bonded beam on two supports, loaded at mid-span
// by a plate moving down at a constant pseudo-rate (the paper's calibration test, Fig. 8; Amarasiri et
// al. 2011). Mechanics only.
//
// Geometry (x along the beam, y across, z up; 3D, or a 2D x–z slice of discs 1 m thick):
//   beam [0, length] × [0, width] × [0, height] from geometry.length_mm/width_mm/height_mm (preset
//   140 × 30 × 30 mm), a dense random packing of radii [r_min, r_max] ÷ resolution (sample/packing.h),
//   every pair within bond.bond_gap_tolerance bonded (soil–soil);
//   notch: the particles whose centre lies in a slot max(2 mm, 2.5 r_max) wide at mid-span and below
//   z = loading.notch_mm are removed;
//   only the largest bond-connected piece is kept (loose grains of the packing would fall off);
//   supports: two fixed lines of boundary particles of radius r_max under the beam at x = L/2 ± span/2
//   (loading.span_mm), each just touching the lowest beam particle above it; plate: two lines of
//   boundary particles at x = L/2 ± r_max just touching the highest beam particle under them, moving at
//   −loading.rate_mm_per_s along z. Supports and plate only touch the beam
//   (frictional contact law, with the soil–mould stiffness factor), they are not bonded.
// Bond tables are evaluated at loading.water_content_pct. RunLoading reports the plate force and travel
// as Sample::load and Sample::displacement.
//
// Resolution: radii are the geometry's r_min/r_max ÷ resolution (scenes.h RadiusScale): resolution 1 is
// the paper's 0.45–0.70 mm (~99k particles for the 3D beam), 0.25 gives 4× larger particles (~1.6k).
#include <algorithm>
#include <cmath>
#include <vector>

#include "sample/bond_disorder.h"
#include "sample/packing.h"
#include "scenes/scenes.h"
#include "step/mechanics.h"

namespace mudcrack {

Status BuildThreePointBendingScene(const CaseSpec& c, Model* m, State* s) {
  if (Status st = StartLoadingScene(c, "three-point-bending", m, s); !st.ok()) return st;

  const GeometrySpec& g = c.geometry;
  const double length = g.length_mm * 1e-3, width = g.width_mm * 1e-3, height = g.height_mm * 1e-3;
  const double notch = c.loading.notch_mm * 1e-3, span = c.loading.span_mm * 1e-3;
  if (!(span > 0.0 && span < length))
    return Status::InvalidArgument("loading.span_mm must be in (0, geometry.length_mm) for three-point bending");
  if (!(notch >= 0.0 && notch < height))
    return Status::InvalidArgument("loading.notch_mm must be in [0, geometry.height_mm) for three-point bending");
  PackingSpec spec;
  spec.shape = MouldShape::kBox;
  spec.dimension = g.dimension;
  spec.length = length;
  spec.width = width;
  spec.height = height;
  spec.r_min = g.r_min_mm * 1e-3 * RadiusScale(c);
  spec.r_max = g.r_max_mm * 1e-3 * RadiusScale(c);
  spec.boundary_layers = 0.0;
  spec.base = spec.walls = false;
  spec.seed = c.seed;
  spec.threads = c.threads;
  Packing p;
  if (Status st = GenerateOrLoadPacking(spec, &p); !st.ok()) return st;

  // beam particles outside the notch slot
  const double rmax = spec.r_max;
  const double slot = std::max(2e-3, 2.5 * rmax);
  const double xc = 0.5 * length;
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int32_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.position[i].x() - xc) < 0.5 * slot && p.position[i].z() < notch) continue;
    x.push_back(p.position[i]);
    r.push_back(p.radius[i]);
  }
  {
    // keep the largest bond-connected piece (loose grains and small clusters would fall off)
    BondPairs pairs;
    FindBondPairs(x, r, static_cast<int32_t>(x.size()), c.bond.bond_gap_tolerance, &pairs);
    std::vector<int32_t> parent(x.size());
    for (size_t i = 0; i < x.size(); ++i) parent[i] = static_cast<int32_t>(i);
    auto find = [&](int32_t a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    for (size_t k = 0; k < pairs.i.size(); ++k) {
      const int32_t a = find(pairs.i[k]), b = find(pairs.j[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
    std::vector<int32_t> size(x.size(), 0);
    for (size_t i = 0; i < x.size(); ++i) ++size[find(static_cast<int32_t>(i))];
    const int32_t root = static_cast<int32_t>(std::max_element(size.begin(), size.end()) - size.begin());
    size_t kept = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      if (find(static_cast<int32_t>(i)) != root) continue;
      x[kept] = x[i];
      r[kept++] = r[i];
    }
    x.resize(kept);
    r.resize(kept);
  }
  const int32_t n_soil = static_cast<int32_t>(x.size());
  if (n_soil < 10) return Status::InvalidArgument("resolution: the beam has fewer than 10 particles");

  // supports and plate: lines of radius-r_max particles along y (one particle in 2D), each line placed
  // so that it just touches the beam (the highest particle under the plate, the lowest over a support)
  std::vector<Vec3> v(n_soil, Vec3::Zero());
  const bool flat = g.dimension == 2;
  const int ny = flat ? 1 : std::max(1, static_cast<int>(std::ceil(width / (2.0 * rmax))));
  const double rate = c.loading.rate_mm_per_s * 1e-3;
  auto line_y = [&](int k) { return flat ? 0.0 : (ny == 1 ? 0.5 * width : width * k / (ny - 1)); };
  // contact height of a line at xl: above (sign +1) or below (−1) the beam
  auto touch_z = [&](const std::vector<double>& xls, double sign) {
    double best = sign > 0 ? -1e300 : 1e300;
    for (double xl : xls)
      for (int k = 0; k < ny; ++k)
        for (int32_t i = 0; i < n_soil; ++i) {
          const double dx = x[i].x() - xl, dy = x[i].y() - line_y(k), reach = r[i] + rmax;
          const double h2 = reach * reach - dx * dx - dy * dy;
          if (h2 <= 0.0) continue;
          const double z = x[i].z() + sign * std::sqrt(h2);
          best = sign > 0 ? std::max(best, z) : std::min(best, z);
        }
    return best;
  };
  auto line = [&](double xl, double zl, const Vec3& vel) {
    for (int k = 0; k < ny; ++k) {
      x.push_back(Vec3(xl, line_y(k), zl));
      r.push_back(rmax);
      v.push_back(vel);
    }
  };
  for (double xs : {xc - 0.5 * span, xc + 0.5 * span}) {
    const double z = touch_z({xs}, -1.0);
    if (!(z < 1e299)) return Status::InvalidArgument("loading.span_mm: a support is not under the beam");
    line(xs, z, Vec3::Zero());
  }
  const double zp = touch_z({xc - rmax, xc + rmax}, +1.0);
  line(xc - rmax, zp, Vec3(0, 0, -rate));
  line(xc + rmax, zp, Vec3(0, 0, -rate));

  m->n_particles = static_cast<int32_t>(x.size());
  m->n_soil = n_soil;
  m->position0 = x;
  m->radius0 = r;
  m->prescribed_velocity = v;
  m->box_lo = Vec3(0, 0, 0);
  m->box_hi = Vec3(length, flat ? 0.0 : width, height);
  BondPairs pairs;
  FindBondPairs(x, r, n_soil, c.bond.bond_gap_tolerance, &pairs);
  for (size_t k = 0; k < pairs.i.size(); ++k) {
    if (pairs.type[k] != BondType::kSoilSoil) continue;  // supports and plate only touch
    m->bond_i.push_back(pairs.i[k]);
    m->bond_j.push_back(pairs.j[k]);
    m->bond_type.push_back(pairs.type[k]);
  }
  AssignBondStrengthDisorder(c, m);
  *s = MakeState(*m);
  InitMechanics(*m, *s);
  return Status::Ok();
}

CaseSpec ThreePointBendingPreset() {
  CaseSpec c;
  c.preset = "three-point-bending";
  c.scene = "three-point-bending";
  SetWerribeeClaySpecimen(140.0, 30.0, 30.0, &c);  // the beam of Amarasiri et al. (2011)
  c.loading.notch_mm = 10.0;
  c.loading.span_mm = 100.0;
  c.loading.max_displacement_mm = 0.6;
  c.output.sample_every_h = 0.25;
  c.output.hdf5 = true;
  return c;
}

}  // namespace mudcrack
