// UpdateHydraulics and its helpers: Eq. 39 micro-diffusivities, Eq. 38 harmonic pair diffusivities,
// the Eq. 40 step, and the conservative explicit update of the water volumes with the residual limiter.
//
// Layout of the hot loops: everything is gathered per soil particle over its CSR adjacency
// (bond_offset/bond_list); the other end of an entry is bond_i ^ bond_j ^ i (no branch), and each
// bond is owned by its lower-index end (boundary particles are numbered last, so a soil–boundary bond
// is owned by its soil end), which alone writes its slot of h.conductance. A centre distance is
// computed from both ends bit-identically (same operands up to sign), the conductance once, by the
// owner. PrepareHydraulicStep is one parallel region of three phases: (1) θ, D(θ) in one batch call of
// the law, the distances (the owner stores ±L in conductance), Σ l_ic and d_i | (2) the owner turns ±L
// into d_ij/L_ij | (3) Σ_j d_ij/L_ij; UpdateHydraulics is one parallel loop. Each thread takes a fixed
// contiguous block of particles, and the only reductions are minima (exact in any order), so the
// results do not depend on the thread count; every value is computed with the operations, in the
// order, of the straight per-bond evaluation (tests/engine/step/hydraulics_test.cpp checks it bit
// for bit).
#include "step/hydraulics.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mudcrack/hydraulic_law.h"
#include "step/hydraulic_kernels.h"

namespace mudcrack {

namespace {

// The block [*lo, *hi) of n items that thread t of nt takes (contiguous, in order).
inline void ThreadBlock(int32_t n, int32_t* lo, int32_t* hi) {
  const int64_t nt = omp_get_num_threads(), t = omp_get_thread_num();
  *lo = static_cast<int32_t>(n * t / nt);
  *hi = static_cast<int32_t>(n * (t + 1) / nt);
}

}  // namespace

void EnsureHydraulicWork(const Model& m, State& s) {
  HydraulicState& h = s.hydraulics;
  const int32_t n = m.n_soil;
  const int32_t nb = m.n_bonds0();
  h.theta.resize(n, 0.0);
  h.micro_diffusivity.resize(n, 0.0);
  h.demand.resize(n, 0.0);
  h.evap_rate.resize(n, 0.0);
  h.surface.resize(n, 0);
  h.conductance.resize(nb, 0.0);
  if (static_cast<int32_t>(h.bond_offset.size()) == n + 1 && h.bond_offset[n] == static_cast<int32_t>(h.bond_list.size()))
    return;
  // counting sort of the bonds by soil end: each particle's list ascends in bond index
  h.bond_offset.assign(n + 1, 0);
  for (int32_t b = 0; b < nb; ++b) {
    if (m.bond_i[b] < n) ++h.bond_offset[m.bond_i[b] + 1];
    if (m.bond_j[b] < n) ++h.bond_offset[m.bond_j[b] + 1];
  }
  for (int32_t i = 0; i < n; ++i) h.bond_offset[i + 1] += h.bond_offset[i];
  h.bond_list.assign(h.bond_offset[n], 0);
  std::vector<int32_t> fill(h.bond_offset.begin(), h.bond_offset.end() - 1);
  for (int32_t b = 0; b < nb; ++b) {
    if (m.bond_i[b] < n) h.bond_list[fill[m.bond_i[b]]++] = b;
    if (m.bond_j[b] < n) h.bond_list[fill[m.bond_j[b]]++] = b;
  }
  // bonds with no soil end are in no list: no owner writes their conductance
  for (int32_t b = 0; b < nb; ++b)
    if (m.bond_i[b] >= n && m.bond_j[b] >= n) h.conductance[b] = 0.0;
}

void InitHydraulics(const Model& m, State& s) {
  const int32_t n = m.n_soil;
  HydraulicState& h = s.hydraulics;
  h.water.assign(n, 0.0);
  for (int32_t i = 0; i < n; ++i) h.water[i] = m.soil.w0 * m.soil.specific_gravity * m.solid_volume[i];
  h.evap_rate.assign(n, 0.0);
  h.surface.assign(n, 0);
  h.evaporated = 0.0;
  h.shortfall = 0.0;
  h.water_initial = TotalWater(s);
  h.last_dt = 0.0;
  s.shrink.strain.assign(n, 0.0);
  s.shrink.radius_at_update.assign(s.particles.radius.begin(), s.particles.radius.begin() + n);
  s.shrink.water_at_update = h.water;
  s.shrink.time_at_update = s.time;
  h.bond_offset.clear();
  h.bond_list.clear();
  EnsureHydraulicWork(m, s);
}

double TotalWater(const State& s) {
  double sum = 0.0;
  for (double w : s.hydraulics.water) sum += w;
  return sum;
}

double BondOpening(const Model& m, const State& s, int32_t b) {
  const int32_t i = m.bond_i[b], j = m.bond_j[b];
  const double gap = (s.particles.x[j] - s.particles.x[i]).norm() - s.particles.radius[i] - s.particles.radius[j];
  const double gap0 = s.bonds.gap0.empty() ? 0.0 : s.bonds.gap0[b];
  return gap - gap0;
}

bool BondInContact(const Model& m, const State& s, int32_t b) {
  if (s.bonds.broken.empty() || s.bonds.broken[b] == 0) return true;
  return BondOpening(m, s, b) <= m.evaporation.crack_open_gap;
}

double PrepareHydraulicStep(const Model& m, State& s) {
  EnsureHydraulicWork(m, s);
  HydraulicState& h = s.hydraulics;
  const int32_t n = m.n_soil;
  const HydraulicLaw& law = *m.hydraulic_law;
  const HydraulicParams& hp = m.hydraulics;
  const Vec3* x = s.particles.x.data();
  const double* r = s.particles.radius.data();
  const double* v0 = m.volume0.data();
  const double* strain = s.shrink.strain.data();
  const double* water = h.water.data();
  const int32_t* bond_i = m.bond_i.data();
  const int32_t* bond_j = m.bond_j.data();
  const int32_t* offset = h.bond_offset.data();
  const int32_t* list = h.bond_list.data();
  const uint8_t* broken = s.bonds.broken.empty() ? nullptr : s.bonds.broken.data();
  const double* gap0 = s.bonds.gap0.empty() ? nullptr : s.bonds.gap0.data();
  const double open_gap = m.evaporation.crack_open_gap;
  double* theta = h.theta.data();
  double* micro = h.micro_diffusivity.data();  // D(θ_i) first, then d_i
  double* c = h.conductance.data();            // ±L_ij after phase 1 (negative: not in contact), then d_ij/L_ij
  double dt_diffusion = std::numeric_limits<double>::infinity();
  double dt_positivity = std::numeric_limits<double>::infinity();

#pragma omp parallel if (n > kHydraulicParallelMin) reduction(min : dt_diffusion, dt_positivity)
  {
    int32_t lo, hi;
    ThreadBlock(n, &lo, &hi);
    // phase 1: θ_i, D(θ_i), the centre distances and contact flags of i's bonds, and the
    // micro-diffusivity d_i = 3 D(θ_i) V_i / Σ_c l_ic (Eq. 39) with the diffusion limit of Eq. 40
    for (int32_t i = lo; i < hi; ++i) theta[i] = water[i] / (v0[i] * (1.0 - strain[i]));
    if (hi > lo) law.Diffusivities(theta + lo, micro + lo, hi - lo, hp);
    for (int32_t i = lo; i < hi; ++i) {
      const Vec3 xi = x[i];
      const double ri = r[i];
      double sum_l = 0.0;
      for (int32_t k = offset[i]; k < offset[i + 1]; ++k) {
        const int32_t b = list[k];
        const int32_t j = OtherEnd(bond_i, bond_j, b, i);
        const double l = (x[j] - xi).norm();  // = |x_j − x_i| from either end, bit for bit
        bool touching = true;
        if (broken != nullptr && broken[b] != 0) {
          // BondOpening ≤ crack_open_gap, evaluated in the bond's own order as BondInContact does
          const double opening = l - r[bond_i[b]] - r[bond_j[b]] - (gap0 != nullptr ? gap0[b] : 0.0);
          touching = opening <= open_gap;
        }
        const double signed_l = touching ? l : -l;
        if (j > i) c[b] = signed_l;  // the owner
        if (!(signed_l < 0.0)) sum_l += 0.5 * (signed_l + ri - r[j]);
      }
      const double d = micro[i];
      const double v = v0[i] * (1.0 - strain[i]);
      micro[i] = sum_l > 0.0 ? 3.0 * d * v / sum_l : 0.0;
      if (d > 0.0) dt_diffusion = std::min(dt_diffusion, 4.0 * ri * ri / d);
    }
#pragma omp barrier
    // phase 2: pair conductance d_ij / L_ij (Eq. 38) of the bonds i owns, soil–soil pairs in contact only
    for (int32_t i = lo; i < hi; ++i) {
      const double di = micro[i];
      for (int32_t k = offset[i]; k < offset[i + 1]; ++k) {
        const int32_t b = list[k];
        const int32_t j = OtherEnd(bond_i, bond_j, b, i);
        if (j < i) continue;
        double cb = 0.0;
        if (j < n && c[b] > 0.0) {
          const double dj = micro[j];
          if (di + dj > 0.0) cb = 2.0 * di * dj / (di + dj) / c[b];  // symmetric in i, j bit for bit
        }
        c[b] = cb;
      }
    }
#pragma omp barrier
    // phase 3: the positivity (stability) limit of Eq. 40
    for (int32_t i = lo; i < hi; ++i) {
      double sum_c = 0.0;
      for (int32_t k = offset[i]; k < offset[i + 1]; ++k) sum_c += c[list[k]];
      if (sum_c > 0.0) dt_positivity = std::min(dt_positivity, v0[i] * (1.0 - strain[i]) / sum_c);
    }
  }
  return hp.fourier_number * std::min(dt_diffusion, dt_positivity);
}

void UpdateHydraulics(const Model& m, State& s, double dt) {
  HydraulicState& h = s.hydraulics;
  const int32_t n = m.n_soil;
  const double theta_r = m.hydraulics.theta_r;
  const double* v0 = m.volume0.data();
  const double* strain = s.shrink.strain.data();
  const int32_t* offset = h.bond_offset.data();
  const int32_t* list = h.bond_list.data();
  const int32_t* bond_i = m.bond_i.data();
  const int32_t* bond_j = m.bond_j.data();
  const double* conductance = h.conductance.data();
  const double* theta = h.theta.data();
  const double* demand = h.demand.data();
  double* water = h.water.data();
  double* evap = h.evap_rate.data();

  // W* = W + Δt Σ_j Q_ij; bond b contributes c(θ_j − θ_i) to i and exactly its negative to j.
  // The residual limiter then caps the evaporation at the water above θr V.
#pragma omp parallel if (n > kHydraulicParallelMin)
  {
    int32_t lo, hi;
    ThreadBlock(n, &lo, &hi);
    for (int32_t i = lo; i < hi; ++i) {
      const double th = theta[i];
      double q = 0.0;
      for (int32_t k = offset[i]; k < offset[i + 1]; ++k) {
        const int32_t b = list[k];
        const double c = conductance[b];
        if (c == 0.0) continue;  // also every soil–boundary bond (θ has soil entries only)
        q += c * (theta[OtherEnd(bond_i, bond_j, b, i)] - th);
      }
      const double w_star = water[i] + dt * q;
      const double w_floor = theta_r * (v0[i] * (1.0 - strain[i]));
      const double w_new = WaterAfterEvaporation(w_star, demand[i] * dt, w_floor);
      evap[i] = w_star - w_new;  // the volume removed, exact (Sterbenz); a rate below
      water[i] = w_new;
    }
  }

  FinishHydraulicStep(m, s, dt);
}

void FinishHydraulicStep(const Model& m, State& s, double dt) {
  HydraulicState& h = s.hydraulics;
  const double* demand = h.demand.data();
  double* evap = h.evap_rate.data();
  // serial sums: delivered and missing volumes of this step
  double delivered = 0.0, wanted = 0.0;
  for (int32_t i = 0; i < m.n_soil; ++i) {
    delivered += evap[i];
    wanted += demand[i] * dt;
    evap[i] /= dt;
  }
  h.evaporated += delivered;
  h.shortfall += wanted - delivered;
  h.last_dt = dt;
  s.counters.hydraulic_steps += 1;
}

}  // namespace mudcrack
