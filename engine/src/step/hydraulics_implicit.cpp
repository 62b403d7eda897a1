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

#include "step/hydraulic_kernels.h"
#include "step/hydraulics.h"

namespace mudcrack {

namespace {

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

// One implicit step's system and conjugate-gradient passes. Each pass is an orphaned `omp for` over the
// fixed blocks, so it binds to the parallel region it is called from (or runs serially outside one);
// the scalars the passes return are the blocks' slots added in block order, the same on every thread.
class ImplicitSystem {
 public:
  ImplicitSystem(const Model& m, State& s, double dt)
      : dt_(dt),
        n_(m.n_soil),
        n_blocks_((n_ + kBlock - 1) / kBlock),
        theta_r_(m.hydraulics.theta_r),
        v0_(m.volume0.data()),
        strain_(s.shrink.strain.data()),
        offset_(s.hydraulics.bond_offset.data()),
        list_(s.hydraulics.bond_list.data()),
        bond_i_(m.bond_i.data()),
        bond_j_(m.bond_j.data()),
        conductance_(s.hydraulics.conductance.data()),
        theta_(s.hydraulics.theta.data()),
        demand_(s.hydraulics.demand.data()),
        water_(s.hydraulics.water.data()),
        evap_(s.hydraulics.evap_rate.data()) {
    HydraulicSolverWork& w = s.hydraulics.solver;
    const int32_t n_entries = n_ > 0 ? s.hydraulics.bond_offset[n_] : 0;
    // sized once (a resize to the same size allocates nothing)
    for (std::vector<double>* v : {&w.x, &w.r, &w.p, &w.q, &w.rhs, &w.volume, &w.inv_diag}) v->resize(n_);
    w.entry_conductance.resize(n_entries);
    w.entry_neighbor.resize(n_entries);
    w.block_sums.resize(3 * static_cast<size_t>(n_blocks_));
    x_ = w.x.data(), r_ = w.r.data(), p_ = w.p.data(), q_ = w.q.data(), rhs_ = w.rhs.data();
    vol_ = w.volume.data(), inv_diag_ = w.inv_diag.data();
    ec_ = w.entry_conductance.data(), ej_ = w.entry_neighbor.data(), sums_ = w.block_sums.data();
  }

  int32_t n() const { return n_; }

  // V, the pre-limited evaporation (b = W − Δt E', as UpdateHydraulics limits W* − wanted), the
  // flattened entries, the preconditioner, and x = θⁿ.
  void Setup() {
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < n_blocks_; ++blk) {
      for (int32_t i = blk * kBlock; i < End(blk); ++i) {
        const double v = v0_[i] * (1.0 - strain_[i]);
        const double w_floor = theta_r_ * v;
        rhs_[i] = WaterAfterEvaporation(water_[i], demand_[i] * dt_, w_floor);
        vol_[i] = v;
        double sum_c = 0.0;
        for (int32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
          const int32_t bond = list_[k];
          const double c = conductance_[bond];  // 0 for every soil–boundary bond
          ec_[k] = dt_ * c;
          ej_[k] = c != 0.0 ? OtherEnd(bond_i_, bond_j_, bond, i) : i;
          sum_c += ec_[k];
        }
        inv_diag_[i] = 1.0 / (v + sum_c);
        x_[i] = theta_[i];
      }
    }
  }

  // r = b − A x, p = z = r / diag, and the blocks' r·z and max |r|/V (NaN propagates into the max).
  void TrueResidual() {
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < n_blocks_; ++blk) {
      double rz = 0.0, rmax = 0.0;
      for (int32_t i = blk * kBlock; i < End(blk); ++i) {
        const double ri = rhs_[i] - Apply(x_, i);
        const double zi = ri * inv_diag_[i];
        r_[i] = ri;
        p_[i] = zi;
        rz += ri * zi;
        rmax = MaxKeepingNan(rmax, std::abs(ri) / vol_[i]);
      }
      sums_[3 * blk + 1] = rz;
      sums_[3 * blk + 2] = rmax;
    }
  }

  // q = A p; returns p·q.
  double ApplyToDirection() {
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < n_blocks_; ++blk) {
      double pq = 0.0;
      for (int32_t i = blk * kBlock; i < End(blk); ++i) {
        const double qi = Apply(p_, i);
        q_[i] = qi;
        pq += p_[i] * qi;
      }
      sums_[3 * blk] = pq;
    }
    return SumOf(0);
  }

  // x += α p, r −= α q, and the blocks' r·z, max |r|/V.
  void Advance(double alpha) {
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < n_blocks_; ++blk) {
      double rzb = 0.0, rmb = 0.0;
      for (int32_t i = blk * kBlock; i < End(blk); ++i) {
        x_[i] += alpha * p_[i];
        const double ri = r_[i] - alpha * q_[i];
        r_[i] = ri;
        rzb += ri * (ri * inv_diag_[i]);
        rmb = MaxKeepingNan(rmb, std::abs(ri) / vol_[i]);
      }
      sums_[3 * blk + 1] = rzb;
      sums_[3 * blk + 2] = rmb;
    }
  }

  // p = z + β p.
  void NewDirection(double beta) {
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < n_blocks_; ++blk)
      for (int32_t i = blk * kBlock; i < End(blk); ++i) p_[i] = r_[i] * inv_diag_[i] + beta * p_[i];
  }

  // The flux form with θⁿ⁺¹: bond b contributes c(x_j − x_i) to i and exactly its negative to j.
  void UpdateWater() {
#pragma omp for schedule(static)
    for (int32_t blk = 0; blk < n_blocks_; ++blk) {
      for (int32_t i = blk * kBlock; i < End(blk); ++i) {
        const double xi = x_[i];
        double qi = 0.0;
        for (int32_t e = offset_[i]; e < offset_[i + 1]; ++e) {
          const int32_t b = list_[e];
          const double c = conductance_[b];
          if (c == 0.0) continue;
          qi += c * (x_[OtherEnd(bond_i_, bond_j_, b, i)] - xi);
        }
        evap_[i] = water_[i] - rhs_[i];  // the volume removed; a rate below
        water_[i] = rhs_[i] + dt_ * qi;
      }
    }
  }

  // The blocks' slot `slot` added (r·z: 1) or maximised (max |r|/V: 2) in block order.
  double SumOf(int slot) const {
    double t = 0.0;
    for (int32_t blk = 0; blk < n_blocks_; ++blk) t += sums_[3 * blk + slot];
    return t;
  }
  double MaxOf(int slot) const {
    double t = 0.0;
    for (int32_t blk = 0; blk < n_blocks_; ++blk) t = MaxKeepingNan(t, sums_[3 * blk + slot]);
    return t;
  }

 private:
  static double MaxKeepingNan(double t, double e) { return (e > t || std::isnan(e)) ? e : t; }  // a NaN stays
  int32_t End(int32_t blk) const { return std::min(n_, (blk + 1) * kBlock); }
  // (A v)_i = V_i v_i + Σ_k Δt c_k (v_i − v_j): the difference form keeps the round-off of A v at the
  // size of the differences when Δt Σ c ≫ V
  double Apply(const double* v, int32_t i) const {
    const double vi = v[i];
    double a = 0.0;
    for (int32_t k = offset_[i]; k < offset_[i + 1]; ++k) a += ec_[k] * (vi - v[ej_[k]]);
    return vol_[i] * vi + a;
  }

  const double dt_;
  const int32_t n_, n_blocks_;
  const double theta_r_;
  const double* v0_;
  const double* strain_;
  const int32_t* offset_;
  const int32_t* list_;
  const int32_t* bond_i_;
  const int32_t* bond_j_;
  const double* conductance_;
  const double* theta_;
  const double* demand_;
  double* water_;
  double* evap_;
  double *x_, *r_, *p_, *q_, *rhs_, *vol_, *inv_diag_, *ec_, *sums_;
  int32_t* ej_;
};

// How a solve ended.
struct SolveResult {
  int64_t iterations = 0;
  double residual = 0.0;  // max |r|/V at the end (NaN for a non-finite state)
  bool converged = false;
};

// Jacobi-preconditioned CG from x = θⁿ, called by every thread of the parallel region: each holds the
// same scalars, so all take the same branches.
SolveResult Solve(ImplicitSystem& sys) {
  sys.TrueResidual();
  double rz = sys.SumOf(1), rmax = sys.MaxOf(2);
  bool fresh = true;  // r is the true residual of x
  int64_t k = 0;
  while (true) {
    if (!(rmax > kTolerance)) {  // also NaN: stops below, unconverged
      if (std::isnan(rmax)) return {k, rmax, false};
      if (fresh) return {k, rmax, true};
      // the recursive residual says converged: confirm on the true one, restarting CG from x if not
      sys.TrueResidual();
      rz = sys.SumOf(1), rmax = sys.MaxOf(2);
      fresh = true;
      continue;
    }
    if (k >= kMaxIterations) return {k, rmax, false};
    const double pq = sys.ApplyToDirection();
    if (!(pq > 0.0) || !std::isfinite(pq))  // A is SPD: only a non-finite state gets here
      return {k, std::numeric_limits<double>::quiet_NaN(), false};
    sys.Advance(rz / pq);
    const double rz_new = sys.SumOf(1);
    rmax = sys.MaxOf(2);
    const double beta = rz > 0.0 ? rz_new / rz : 0.0;
    rz = rz_new;
    ++k;
    fresh = false;
    if (!(rmax > kTolerance)) continue;  // p is not needed when the check above stops or restarts
    sys.NewDirection(beta);
  }
}

}  // namespace

Status UpdateHydraulicsImplicit(const Model& m, State& s, double dt) {
  ImplicitSystem sys(m, s, dt);
  SolveResult result;
#pragma omp parallel if (sys.n() > kHydraulicParallelMin)
  {
    sys.Setup();
    const SolveResult mine = Solve(sys);
    if (mine.converged) sys.UpdateWater();
#pragma omp master
    result = mine;
  }

  HydraulicSolverWork& w = s.hydraulics.solver;
  w.iterations = result.iterations;
  w.residual = result.residual;
  if (!result.converged)
    return Status::Unstable(
        "hydraulic step " + std::to_string(s.counters.hydraulic_steps) + " (implicit, Δt = " + Sci(dt) +
        " s): conjugate gradients stopped after " + std::to_string(result.iterations) +
        " iterations with max |r|/V = " + Sci(result.residual) + " (tolerance " + Sci(kTolerance) +
        "); lower hydraulics.max_step_s or use hydraulics.scheme \"explicit\"");

  FinishHydraulicStep(m, s, dt);
  return Status::Ok();
}

}  // namespace mudcrack
