// UpdateHydraulicsImplicit: the linearly implicit (backward Euler) hydraulic step of step/hydraulics.h —
// the pre-limited evaporation, the system (diag(V) + Δt L) θⁿ⁺¹ = W − Δt E' solved by matrix-free
// Jacobi-preconditioned conjugate gradients, and the conservative flux-form update of the water.
//
// Layout: one parallel region; every pass runs over fixed blocks of kBlock particles (omp for, static),
// each block's partial dot product (or maximum) written to its slot of solver.block_sums, and every
// thread then adds the slots serially in block order, so each thread holds the same scalars and the
// results do not depend on the thread count. The slots of p·q and of r·z / max |r|/V are written in
// different passes, each read only between that pass's barrier and the next pass, so no slot is
// rewritten while a thread may still read it. The CSR entries are flattened once per step into
// (Δt c, neighbour) pairs, so that each product A p streams two arrays instead of gathering the bond
// ends and conductances.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "step/hydraulics.h"

namespace mudcrack {

namespace {

// Below this many soil particles the solver runs on one thread (as in hydraulics.cpp).
constexpr int32_t kParallelMin = 4096;
// Fixed reduction block: sums do not depend on the thread count.
constexpr int32_t kBlock = 1024;
// Stop when max_i |r_i|/V_i ≤ this. A = diag(V) + Δt L is an M-matrix with A·1 = V, so
// |θ − θ_exact| ≤ A⁻¹|r| ≤ max_i (|r_i|/V_i) · 1: this is the largest error of θⁿ⁺¹ [-], far below the
// scheme's O(Δt) error (≈ 1e-4 in θ near the surface for a 60 s step) and ≈ 1e6 above the round-off
// of r (ε · (1 + Δt/Δt_Eq40) · θ).
constexpr double kTolerance = 1e-10;
// Iteration cap: ~ √κ ln(2/tol)/2 iterations are needed with κ ≈ 2 (1 + Δt Σc/V); 10000 covers a step
// 1e6 times the explicit limit.
constexpr int64_t kMaxIterations = 10000;

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

inline int32_t OtherEnd(const int32_t* bond_i, const int32_t* bond_j, int32_t b, int32_t i) {
  return bond_i[b] ^ bond_j[b] ^ i;
}

}  // namespace

Status UpdateHydraulicsImplicit(const Model& m, State& s, double dt) {
  HydraulicState& h = s.hydraulics;
  HydraulicSolverWork& w = h.solver;
  const int32_t n = m.n_soil;
  const int32_t n_entries = n > 0 ? h.bond_offset[n] : 0;
  const int32_t n_blocks = (n + kBlock - 1) / kBlock;
  // sized once (a resize to the same size allocates nothing)
  for (std::vector<double>* v : {&w.x, &w.r, &w.p, &w.q, &w.rhs, &w.volume, &w.inv_diag}) v->resize(n);
  w.entry_conductance.resize(n_entries);
  w.entry_neighbor.resize(n_entries);
  w.block_sums.resize(3 * static_cast<size_t>(n_blocks));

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
  double* x = w.x.data();
  double* r = w.r.data();
  double* p = w.p.data();
  double* q = w.q.data();
  double* rhs = w.rhs.data();
  double* vol = w.volume.data();
  double* inv_diag = w.inv_diag.data();
  double* ec = w.entry_conductance.data();
  int32_t* ej = w.entry_neighbor.data();
  double* sums = w.block_sums.data();

  int64_t iterations = 0;
  double residual = 0.0;
  bool converged = false;

  // (A v)_i = V_i v_i + Σ_k Δt c_k (v_i − v_j): the difference form keeps the round-off of A v at the
  // size of the differences when Δt Σ c ≫ V
  auto apply = [&](const double* v, int32_t i) {
    const double vi = v[i];
    double a = 0.0;
    for (int32_t k = offset[i]; k < offset[i + 1]; ++k) a += ec[k] * (vi - v[ej[k]]);
    return vol[i] * vi + a;
  };

#pragma omp parallel if (n > kParallelMin)
  {
    // the block sums of slot `slot`, added in block order (every thread gets the same value)
    auto sum_of = [&](int slot) {
      double t = 0.0;
      for (int32_t blk = 0; blk < n_blocks; ++blk) t += sums[3 * blk + slot];
      return t;
    };
    auto max_of = [&](int slot) {
      double t = 0.0;
      for (int32_t blk = 0; blk < n_blocks; ++blk) {
        const double e = sums[3 * blk + slot];
        t = (e > t || std::isnan(e)) ? e : t;  // a NaN stays
      }
      return t;
    };
    // r = b − A x, p = z = r / diag, and the blocks' r·z and max |r|/V (NaN propagates into the max)
    auto true_residual = [&]() {
#pragma omp for schedule(static)
      for (int32_t blk = 0; blk < n_blocks; ++blk) {
        double rz = 0.0, rmax = 0.0;
        const int32_t end = std::min(n, (blk + 1) * kBlock);
        for (int32_t i = blk * kBlock; i < end; ++i) {
          const double ri = rhs[i] - apply(x, i);
          const double zi = ri * inv_diag[i];
          r[i] = ri;
          p[i] = zi;
          rz += ri * zi;
          const double e = std::abs(ri) / vol[i];
          rmax = (e > rmax || std::isnan(e)) ? e : rmax;
        }
        sums[3 * blk + 1] = rz;
        sums[3 * blk + 2] = rmax;
      }
    };

    // setup: V, the pre-limited evaporation (b = W − Δt E', as UpdateHydraulics limits W* − wanted),
    // the flattened entries, the preconditioner, and x = θⁿ
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < n_blocks; ++blk) {
      const int32_t end = std::min(n, (blk + 1) * kBlock);
      for (int32_t i = blk * kBlock; i < end; ++i) {
        const double v = v0[i] * (1.0 - strain[i]);
        const double w_floor = theta_r * v;
        const double wanted = demand[i] * dt;
        double b = water[i] - wanted;
        if (wanted > 0.0 && b < w_floor) b = std::min(water[i], w_floor);
        rhs[i] = b;
        vol[i] = v;
        double sum_c = 0.0;
        for (int32_t k = offset[i]; k < offset[i + 1]; ++k) {
          const int32_t bond = list[k];
          const double c = conductance[bond];  // 0 for every soil–boundary bond
          ec[k] = dt * c;
          ej[k] = c != 0.0 ? OtherEnd(bond_i, bond_j, bond, i) : i;
          sum_c += ec[k];
        }
        inv_diag[i] = 1.0 / (v + sum_c);
        x[i] = theta[i];
      }
    }
    true_residual();
    double rz = sum_of(1), rmax = max_of(2);
    bool fresh = true;  // r is the true residual of x
    bool done = false;  // the same on every thread: all decide from the same scalars
    int64_t k = 0;
    while (true) {
      if (!(rmax > kTolerance)) {  // also NaN: stops below, unconverged
        if (std::isnan(rmax)) break;
        if (fresh) {
          done = true;
          break;
        }
        // the recursive residual says converged: confirm on the true one, restarting CG from x if not
        true_residual();
        rz = sum_of(1), rmax = max_of(2);
        fresh = true;
        continue;
      }
      if (k >= kMaxIterations) break;
      // q = A p and p·q
#pragma omp for schedule(static)
      for (int32_t blk = 0; blk < n_blocks; ++blk) {
        double pq = 0.0;
        const int32_t end = std::min(n, (blk + 1) * kBlock);
        for (int32_t i = blk * kBlock; i < end; ++i) {
          const double qi = apply(p, i);
          q[i] = qi;
          pq += p[i] * qi;
        }
        sums[3 * blk] = pq;
      }
      const double pq = sum_of(0);
      if (!(pq > 0.0) || !std::isfinite(pq)) {  // A is SPD: only a non-finite state gets here
        rmax = std::numeric_limits<double>::quiet_NaN();
        break;
      }
      const double alpha = rz / pq;
      // x += α p, r −= α q, and the blocks' r·z, max |r|/V
#pragma omp for schedule(static)
      for (int32_t blk = 0; blk < n_blocks; ++blk) {
        double rzb = 0.0, rmb = 0.0;
        const int32_t end = std::min(n, (blk + 1) * kBlock);
        for (int32_t i = blk * kBlock; i < end; ++i) {
          x[i] += alpha * p[i];
          const double ri = r[i] - alpha * q[i];
          r[i] = ri;
          rzb += ri * (ri * inv_diag[i]);
          const double e = std::abs(ri) / vol[i];
          rmb = (e > rmb || std::isnan(e)) ? e : rmb;
        }
        sums[3 * blk + 1] = rzb;
        sums[3 * blk + 2] = rmb;
      }
      const double rz_new = sum_of(1);
      rmax = max_of(2);
      const double beta = rz > 0.0 ? rz_new / rz : 0.0;
      rz = rz_new;
      ++k;
      fresh = false;
      if (!(rmax > kTolerance)) continue;  // p is not needed when the check above stops or restarts
      // p = z + β p
#pragma omp for schedule(static)
      for (int32_t blk = 0; blk < n_blocks; ++blk) {
        const int32_t end = std::min(n, (blk + 1) * kBlock);
        for (int32_t i = blk * kBlock; i < end; ++i) p[i] = r[i] * inv_diag[i] + beta * p[i];
      }
    }

    if (done) {
      // the flux form with θⁿ⁺¹: bond b contributes c(x_j − x_i) to i and exactly its negative to j
#pragma omp for schedule(static)
      for (int32_t blk = 0; blk < n_blocks; ++blk) {
        const int32_t end = std::min(n, (blk + 1) * kBlock);
        for (int32_t i = blk * kBlock; i < end; ++i) {
          const double xi = x[i];
          double qi = 0.0;
          for (int32_t e = offset[i]; e < offset[i + 1]; ++e) {
            const int32_t b = list[e];
            const double c = conductance[b];
            if (c == 0.0) continue;
            qi += c * (x[OtherEnd(bond_i, bond_j, b, i)] - xi);
          }
          evap[i] = water[i] - rhs[i];  // the volume removed; a rate below
          water[i] = rhs[i] + dt * qi;
        }
      }
    }
#pragma omp master
    {
      iterations = k;
      residual = rmax;
      converged = done;
    }
  }

  w.iterations = iterations;
  w.residual = residual;
  if (!converged)
    return Status::Unstable(
        "hydraulic step " + std::to_string(s.counters.hydraulic_steps) + " (implicit, Δt = " + Sci(dt) +
        " s): conjugate gradients stopped after " + std::to_string(iterations) + " iterations with max |r|/V = " +
        Sci(residual) + " (tolerance " + Sci(kTolerance) +
        "); lower hydraulics.max_step_s or use hydraulics.scheme \"explicit\"");

  FinishHydraulicStep(m, s, dt);
  return Status::Ok();
}

}  // namespace mudcrack
