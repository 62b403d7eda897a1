// CohesiveFrictionalLaw::ComputeBonds: the paper's bond law's batched kernel. Elastic steps run four
// bonds at a time in the lanes of one vector (AVX2 where the CPU has it), the same to the bit as bond
// by bond; a lane whose trial may yield, and the bonds past the last whole four, take the scalar path:
// the elastic trial inline, else the law's return mapping through Compute.
#include <cmath>

#include "contact/cohesive_frictional.h"
#include "step/bond_batch.h"

namespace mudcrack {
namespace {

// Intact bond k on its own: the elastic trial inline, else Compute. Returns 1 when it broke, else 0.
int64_t ComputeOneBond(const BondBatch& a, int32_t k) {
  const BondKinematics kin = BondKinematicsOf(a, k);
  const Vec3 es = kin.us - kin.usp;
  const double kn = a.kn[k], ks = kn * a.inv_ratio, damage = a.damage[k];
  double sigma_n;
  if (CohesiveFrictionalLaw::ElasticTrial(kn, ks, a.strength[k], a.tan_phi, a.tol, damage, kin.un - a.un_plastic[k],
                                          es.squaredNorm(), &sigma_n)) {
    a.us[k] = kin.us;
    if (kin.plastic_shear) a.us_plastic[k] = kin.usp;
    a.normal[k] = kin.n;
    a.normal_stress[k] = sigma_n;
    a.force[k] = a.area[k] * (sigma_n * kin.n + ((1.0 - damage) * ks) * es);
    return 0;
  }
  return ComputeBondThroughLaw(a, k, kin);
}

// Four bonds k0..k0+3 in the lanes of one vector: the same arithmetic as ComputeOneBond's elastic path,
// operation for operation (Eigen's 3-vector dot products sum left to right; no FMA), so the results are
// the same to the bit. Writes the lanes whose trial is elastic and returns the mask of the intact lanes
// that are not (bit l for bond k0 + l), which the caller passes to ComputeOneBond.
using Lanes = double __attribute__((vector_size(32)));
using LaneMask = int64_t __attribute__((vector_size(32)));

__attribute__((always_inline)) inline unsigned ElasticLanes(const BondBatch& a, int32_t k0) {
  const uint8_t* __restrict broken = a.broken + k0;
  unsigned intact = 0;
  for (int l = 0; l < 4; ++l) intact |= broken[l] == 0 ? 1u << l : 0u;
  if (intact == 0) return 0;
  const int32_t* __restrict bi = a.bond_i + k0;
  const int32_t* __restrict bj = a.bond_j + k0;
  const Vec3* __restrict x = a.x;
  const Vec3* __restrict v = a.v;
  const Vec3* __restrict omega = a.omega;
  const double* __restrict radius = a.radius;
  const int32_t i0 = bi[0], i1 = bi[1], i2 = bi[2], i3 = bi[3];
  const int32_t j0 = bj[0], j1 = bj[1], j2 = bj[2], j3 = bj[3];
  // the lanes' particle and bond vectors, component by component
  Lanes pos_i[3], pos_j[3], vi[3], vj[3], wi[3], wj[3], n_old[3], us_old[3], usp_old[3];
  for (int c = 0; c < 3; ++c) {
    pos_i[c] = Lanes{x[i0][c], x[i1][c], x[i2][c], x[i3][c]};
    pos_j[c] = Lanes{x[j0][c], x[j1][c], x[j2][c], x[j3][c]};
    vi[c] = Lanes{v[i0][c], v[i1][c], v[i2][c], v[i3][c]};
    vj[c] = Lanes{v[j0][c], v[j1][c], v[j2][c], v[j3][c]};
    wi[c] = Lanes{omega[i0][c], omega[i1][c], omega[i2][c], omega[i3][c]};
    wj[c] = Lanes{omega[j0][c], omega[j1][c], omega[j2][c], omega[j3][c]};
    n_old[c] = Lanes{a.normal[k0][c], a.normal[k0 + 1][c], a.normal[k0 + 2][c], a.normal[k0 + 3][c]};
    us_old[c] = Lanes{a.us[k0][c], a.us[k0 + 1][c], a.us[k0 + 2][c], a.us[k0 + 3][c]};
    usp_old[c] = Lanes{a.us_plastic[k0][c], a.us_plastic[k0 + 1][c], a.us_plastic[k0 + 2][c], a.us_plastic[k0 + 3][c]};
  }
#define MUDCRACK_BOND_LANES(p) Lanes{(p)[k0], (p)[k0 + 1], (p)[k0 + 2], (p)[k0 + 3]}
  const Lanes zero = {0.0, 0.0, 0.0, 0.0};

  const Lanes dx = pos_j[0] - pos_i[0], dy = pos_j[1] - pos_i[1], dz = pos_j[2] - pos_i[2];
  const Lanes d2 = dx * dx + dy * dy + dz * dz;
  Lanes dist;
  for (int l = 0; l < 4; ++l) dist[l] = std::sqrt(d2[l]);
  const LaneMask apart = dist > zero;
  const Lanes nx = apart ? dx / dist : n_old[0];
  const Lanes ny = apart ? dy / dist : n_old[1];
  const Lanes nz = apart ? dz / dist : n_old[2];
  const Lanes ri = Lanes{radius[i0], radius[i1], radius[i2], radius[i3]};
  const Lanes rj = Lanes{radius[j0], radius[j1], radius[j2], radius[j3]};
  // vr = (v_j − ω_j × r_j n) − (v_i + ω_i × r_i n)
  Lanes vr[3];
  {
    const Lanes ax = rj * nx, ay = rj * ny, az = rj * nz;
    const Lanes wx = wj[0], wy = wj[1], wz = wj[2];
    const Lanes bx = ri * nx, by = ri * ny, bz = ri * nz;
    const Lanes ux = wi[0], uy = wi[1], uz = wi[2];
    vr[0] = (vj[0] - (wy * az - wz * ay)) - (vi[0] + (uy * bz - uz * by));
    vr[1] = (vj[1] - (wz * ax - wx * az)) - (vi[1] + (uz * bx - ux * bz));
    vr[2] = (vj[2] - (wx * ay - wy * ax)) - (vi[2] + (ux * by - uy * bx));
  }
  const Lanes vn = vr[0] * nx + vr[1] * ny + vr[2] * nz;
  const Lanes dusx = (vr[0] - vn * nx) * a.dt, dusy = (vr[1] - vn * ny) * a.dt, dusz = (vr[2] - vn * nz) * a.dt;
  const Lanes un = dist - ri - rj - MUDCRACK_BOND_LANES(a.gap0);
  const Lanes ox = us_old[0], oy = us_old[1], oz = us_old[2];
  const Lanes on = ox * nx + oy * ny + oz * nz;
  const Lanes usx = (ox - on * nx) + dusx, usy = (oy - on * ny) + dusy, usz = (oz - on * nz) + dusz;
  const Lanes px = usp_old[0], py = usp_old[1], pz = usp_old[2];
  const LaneMask plastic = (px != zero) | (py != zero) | (pz != zero);
  const Lanes pn = px * nx + py * ny + pz * nz;
  const Lanes uspx = plastic ? px - pn * nx : px, uspy = plastic ? py - pn * ny : py,
              uspz = plastic ? pz - pn * nz : pz;
  const Lanes esx = usx - uspx, esy = usy - uspy, esz = usz - uspz;
  const Lanes es2 = esx * esx + esy * esy + esz * esz;
  const Lanes kn = MUDCRACK_BOND_LANES(a.kn), ks = kn * a.inv_ratio, damage = MUDCRACK_BOND_LANES(a.damage);
  const Lanes c = MUDCRACK_BOND_LANES(a.strength), en = un - MUDCRACK_BOND_LANES(a.un_plastic);
  Lanes sigma;
  LaneMask yield;
  CohesiveFrictionalLaw::ElasticTrialOf(kn, ks, c, a.tan_phi, a.tol, damage, en, es2, &sigma, &yield);
  const Lanes g = (1.0 - damage) * ks;
  const Lanes area = MUDCRACK_BOND_LANES(a.area);
  const Lanes fx = area * (sigma * nx + g * esx), fy = area * (sigma * ny + g * esy),
              fz = area * (sigma * nz + g * esz);
#undef MUDCRACK_BOND_LANES
  unsigned redo = 0;
  for (int l = 0; l < 4; ++l) {
    if (!(intact >> l & 1u)) continue;
    if (yield[l]) {
      redo |= 1u << l;
      continue;
    }
    const int32_t k = k0 + l;
    a.us[k] = Vec3(usx[l], usy[l], usz[l]);
    if (plastic[l]) a.us_plastic[k] = Vec3(uspx[l], uspy[l], uspz[l]);
    a.normal[k] = Vec3(nx[l], ny[l], nz[l]);
    a.normal_stress[k] = sigma[l];
    a.force[k] = Vec3(fx[l], fy[l], fz[l]);
  }
  return redo;
}

// Bonds [k0, k1): in lanes of four, the rest (and the lanes that may yield) one by one. Compiled for
// AVX2 and for the baseline, picked at load time; both give the same bits (no FMA: this file is built
// with -ffp-contract=off, engine/CMakeLists.txt). Returns the number of bonds that broke.
__attribute__((target_clones("avx2", "default"))) int64_t ComputeBondRange(const BondBatch& a, int32_t k0,
                                                                         int32_t k1) {
  int64_t newly_broken = 0;
  int32_t k = k0;
  for (; k + 4 <= k1; k += 4) {
    const unsigned redo = ElasticLanes(a, k);
    for (int l = 0; l < 4; ++l)
      if (redo >> l & 1u) newly_broken += ComputeOneBond(a, k + l);
  }
  for (; k < k1; ++k)
    if (!a.broken[k]) newly_broken += ComputeOneBond(a, k);
  return newly_broken;
}

}  // namespace

int64_t CohesiveFrictionalLaw::ComputeBonds(const BondBatch& batch, int32_t k0, int32_t k1) const {
  return ComputeBondRange(batch, k0, k1);
}

}  // namespace mudcrack
