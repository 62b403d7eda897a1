// UpdateHydraulics and its helpers: Eq. 39 micro-diffusivities, Eq. 38 harmonic pair diffusivities,
// the Eq. 40 step, and the conservative explicit update of the water volumes with the residual limiter.
#include "step/hydraulics.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mudcrack/hydraulic_law.h"

namespace mudcrack {

namespace {

// Below this many soil particles the loops run on one thread (fork/join would cost more than the work).
constexpr int32_t kParallelMin = 4096;

// The other end of bond b seen from particle i.
inline int32_t Other(const Model& m, int32_t b, int32_t i) { return m.bond_i[b] == i ? m.bond_j[b] : m.bond_i[b]; }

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
  const int32_t nb = m.n_bonds0();
  const HydraulicLaw& law = *m.hydraulic_law;
  const HydraulicParams& hp = m.hydraulics;
  const std::vector<Vec3>& x = s.particles.x;
  const std::vector<double>& r = s.particles.radius;
  std::vector<double>& c = h.conductance;  // holds ±L_ij first (negative: not in contact), then d_ij/L_ij
  const bool par = n > kParallelMin;

  // centre distances, once per bond
#pragma omp parallel for schedule(static) if (par)
  for (int32_t b = 0; b < nb; ++b) {
    const double l = (x[m.bond_j[b]] - x[m.bond_i[b]]).norm();
    c[b] = BondInContact(m, s, b) ? l : -l;
  }

  // θ_i, the micro-diffusivity d_i = 3 D(θ_i) V_i / Σ_c l_ic (Eq. 39) and the diffusion limit of Eq. 40
  double dt_diffusion = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(min : dt_diffusion) if (par)
  for (int32_t i = 0; i < n; ++i) {
    const double v = ContinuumVolume(m, s, i);
    const double theta = h.water[i] / v;
    h.theta[i] = theta;
    double sum_l = 0.0;
    for (int32_t k = h.bond_offset[i]; k < h.bond_offset[i + 1]; ++k) {
      const int32_t b = h.bond_list[k];
      if (c[b] < 0.0) continue;
      sum_l += 0.5 * (c[b] + r[i] - r[Other(m, b, i)]);
    }
    const double d = law.Diffusivity(theta, hp);
    h.micro_diffusivity[i] = sum_l > 0.0 ? 3.0 * d * v / sum_l : 0.0;
    if (d > 0.0) dt_diffusion = std::min(dt_diffusion, 4.0 * r[i] * r[i] / d);
  }

  // pair conductance d_ij / L_ij (Eq. 38), soil–soil pairs in contact only
#pragma omp parallel for schedule(static) if (par)
  for (int32_t b = 0; b < nb; ++b) {
    const int32_t i = m.bond_i[b], j = m.bond_j[b];
    double cb = 0.0;
    if (j < n && c[b] > 0.0) {
      const double di = h.micro_diffusivity[i], dj = h.micro_diffusivity[j];
      if (di + dj > 0.0) cb = 2.0 * di * dj / (di + dj) / c[b];
    }
    c[b] = cb;
  }

  // positivity (stability) limit of Eq. 40, then the global minimum (min is exact in any order)
  double dt_positivity = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(min : dt_positivity) if (par)
  for (int32_t i = 0; i < n; ++i) {
    double sum_c = 0.0;
    for (int32_t k = h.bond_offset[i]; k < h.bond_offset[i + 1]; ++k) sum_c += c[h.bond_list[k]];
    if (sum_c > 0.0) dt_positivity = std::min(dt_positivity, ContinuumVolume(m, s, i) / sum_c);
  }
  return hp.fourier_number * std::min(dt_diffusion, dt_positivity);
}

void UpdateHydraulics(const Model& m, State& s, double dt) {
  HydraulicState& h = s.hydraulics;
  const int32_t n = m.n_soil;
  const double theta_r = m.hydraulics.theta_r;

  // W* = W + Δt Σ_j Q_ij; bond b contributes c(θ_j − θ_i) to i and exactly its negative to j.
  // The residual limiter then caps the evaporation at the water above θr V.
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int32_t i = 0; i < n; ++i) {
    double q = 0.0;
    for (int32_t k = h.bond_offset[i]; k < h.bond_offset[i + 1]; ++k) {
      const int32_t b = h.bond_list[k];
      const double c = h.conductance[b];
      if (c == 0.0) continue;
      q += c * (h.theta[Other(m, b, i)] - h.theta[i]);
    }
    const double w_star = h.water[i] + dt * q;
    const double w_floor = theta_r * ContinuumVolume(m, s, i);
    const double wanted = h.demand[i] * dt;
    double w_new = w_star - wanted;
    if (wanted > 0.0 && w_new < w_floor) w_new = std::min(w_star, w_floor);
    h.evap_rate[i] = w_star - w_new;  // the volume removed, exact (Sterbenz); a rate below
    h.water[i] = w_new;
  }

  // serial sums: delivered and missing volumes of this step
  double delivered = 0.0, wanted = 0.0;
  for (int32_t i = 0; i < n; ++i) {
    delivered += h.evap_rate[i];
    wanted += h.demand[i] * dt;
    h.evap_rate[i] /= dt;
  }
  h.evaporated += delivered;
  h.shortfall += wanted - delivered;
  h.last_dt = dt;
  s.counters.hydraulic_steps += 1;
}

}  // namespace mudcrack
