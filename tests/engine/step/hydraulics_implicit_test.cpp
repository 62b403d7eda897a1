// Tests for engine/src/step/hydraulics_implicit.cpp.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "hydraulic_column.h"
#include "scenes/scenes.h"
#include "step/hydraulics.h"
#include "step/shrinkage.h"
#include "step/surfaces.h"

namespace mudcrack {
namespace {

class HydraulicsImplicitTest : public ::testing::Test {
 protected:
  // The lattice column of hydraulic_column.h under the implicit scheme.
  static CaseSpec LatticeCase(int across, int high, const char* law = "constant") {
    CaseSpec c = LatticeColumnCase(across, high, law);
    c.hydraulics.scheme = "implicit";
    return c;
  }
  void Build(const CaseSpec& c) {
    ASSERT_TRUE(BuildColumnScene(c, &m_, &s_).ok());
    time_ = 0.0;
  }
  void SetTheta(double (*theta)(const Vec3&)) {
    for (int32_t i = 0; i < m_.n_soil; ++i) s_.hydraulics.water[i] = theta(s_.particles.x[i]) * ContinuumVolume(m_, s_, i);
    s_.hydraulics.water_initial = TotalWater(s_);
  }
  // One implicit step of dt as the drying driver takes it; returns the explicit limit of Eq. 40.
  double Step(double dt) {
    const double dt_explicit = PrepareHydraulicStep(m_, s_);
    ComputeEvaporationDemand(m_, s_, time_, dt);
    const Status st = UpdateHydraulicsImplicit(m_, s_, dt);
    EXPECT_TRUE(st.ok()) << st.ToString();
    ApplyShrinkage(m_, s_);
    time_ += dt;
    return dt_explicit;
  }
  double Theta(int32_t i) const { return s_.hydraulics.water[i] / ContinuumVolume(m_, s_, i); }

  // θ(t) of V dθ/dt = −L θ − E from the current θ, with L the Laplacian of the current conductances and
  // E the current demand (constant in time), by the eigenmodes of S = V^-½ L V^-½ (cyclic Jacobi):
  // y = V^½ θ, each mode a_k' = −λ_k a_k − f_k.
  std::vector<double> ExactLinearSolution(double t) const {
    const int32_t n = m_.n_soil;
    std::vector<double> a(static_cast<size_t>(n) * n, 0.0), v(static_cast<size_t>(n) * n, 0.0), sq(n);
    auto at = [n](std::vector<double>& mtx, int32_t i, int32_t j) -> double& { return mtx[static_cast<size_t>(i) * n + j]; };
    for (int32_t i = 0; i < n; ++i) sq[i] = std::sqrt(ContinuumVolume(m_, s_, i)), at(v, i, i) = 1.0;
    for (int32_t b = 0; b < m_.n_bonds0(); ++b) {
      const int32_t i = m_.bond_i[b], j = m_.bond_j[b];
      const double cb = s_.hydraulics.conductance[b];
      if (j >= n || cb == 0.0) continue;
      at(a, i, i) += cb / (sq[i] * sq[i]);
      at(a, j, j) += cb / (sq[j] * sq[j]);
      at(a, i, j) -= cb / (sq[i] * sq[j]);
      at(a, j, i) -= cb / (sq[i] * sq[j]);
    }
    for (int sweep = 0; sweep < 100; ++sweep) {
      double off = 0.0, diag = 0.0;
      for (int32_t i = 0; i < n; ++i)
        for (int32_t j = 0; j < n; ++j) (i == j ? diag : off) += at(a, i, j) * at(a, i, j);
      if (off <= 1e-30 * diag) break;
      for (int32_t p = 0; p < n; ++p)
        for (int32_t q = p + 1; q < n; ++q) {
          const double apq = at(a, p, q);
          if (apq == 0.0) continue;
          const double tau = (at(a, q, q) - at(a, p, p)) / (2.0 * apq);
          const double tn = (tau >= 0.0 ? 1.0 : -1.0) / (std::abs(tau) + std::sqrt(1.0 + tau * tau));
          const double cs = 1.0 / std::sqrt(1.0 + tn * tn), sn = tn * cs;
          for (int32_t k = 0; k < n; ++k) {  // A ← A J (columns p, q), V ← V J
            const double akp = at(a, k, p), akq = at(a, k, q);
            at(a, k, p) = cs * akp - sn * akq;
            at(a, k, q) = sn * akp + cs * akq;
            const double vkp = at(v, k, p), vkq = at(v, k, q);
            at(v, k, p) = cs * vkp - sn * vkq;
            at(v, k, q) = sn * vkp + cs * vkq;
          }
          for (int32_t k = 0; k < n; ++k) {  // A ← Jᵀ A (rows p, q)
            const double apk = at(a, p, k), aqk = at(a, q, k);
            at(a, p, k) = cs * apk - sn * aqk;
            at(a, q, k) = sn * apk + cs * aqk;
          }
        }
    }
    std::vector<double> y(n, 0.0);
    for (int32_t k = 0; k < n; ++k) {  // mode k: column k of V, eigenvalue A_kk
      double a0 = 0.0, f = 0.0;
      for (int32_t i = 0; i < n; ++i) {
        a0 += at(v, i, k) * sq[i] * Theta(i);
        f += at(v, i, k) * s_.hydraulics.demand[i] / sq[i];
      }
      const double lambda = std::max(at(a, k, k), 0.0);
      const double decay = std::exp(-lambda * t);
      const double ak = a0 * decay - f * (lambda * t > 1e-12 ? (1.0 - decay) / lambda : t);
      for (int32_t i = 0; i < n; ++i) y[i] += ak * at(v, i, k);
    }
    for (int32_t i = 0; i < n; ++i) y[i] /= sq[i];
    return y;
  }
  Model m_;
  State s_;
  double time_ = 0.0;
};

TEST_F(HydraulicsImplicitTest, WaterIsConservedToRoundOffOverManyLargeStepsWhileEvaporating) {
  Build(LatticeCase(3, 8, "van-genuchten"));
  SetTheta([](const Vec3& x) { return 0.6 + 0.15 * std::sin(3e3 * x.x() + 7e3 * x.z()); });
  const double dt = 50.0 * PrepareHydraulicStep(m_, s_);
  for (int k = 0; k < 300; ++k) Step(dt);
  ASSERT_GT(s_.hydraulics.evaporated, 0.0);
  EXPECT_EQ(s_.counters.hydraulic_steps, 300);
  EXPECT_EQ(s_.hydraulics.last_dt, dt);
  const double lost = s_.hydraulics.water_initial - TotalWater(s_);
  EXPECT_LE(std::abs(lost - s_.hydraulics.evaporated) / s_.hydraulics.water_initial, 1e-12);
  EXPECT_NEAR(s_.hydraulics.evaporated + s_.hydraulics.shortfall, m_.evaporation.rate.Integral(0.0, time_) * m_.evaporation.top_area0,
              1e-12 * s_.hydraulics.evaporated);
  // W/V is the solved θⁿ⁺¹ to the solver's tolerance
  EXPECT_LE(s_.hydraulics.solver.residual, 1e-10);
  for (int32_t i = 0; i < m_.n_soil; ++i) EXPECT_NEAR(Theta(i), s_.hydraulics.solver.x[i], 1e-10) << i;
}

TEST_F(HydraulicsImplicitTest, TimeErrorAgainstTheExactLatticeSolutionFallsAtFirstOrderInTheStep) {
  // the verification column (12.4 mm, D = 1e-8 m²/s, 0.18 mm/h at the top) one particle wide at 4×
  // resolution. Its lattice equations V dθ/dt = −L θ − E are linear with constant coefficients here,
  // solved exactly by the eigenmodes of L; that solution is the series solution of the continuum to
  // its spatial error, and the implicit steps' error against it is the time error alone.
  CaseSpec c = ColumnPreset();
  c.resolution = 4.0;
  c.geometry.width_mm = 0.1;
  c.hydraulics.scheme = "implicit";
  const double t_end = 3.0 * 3600.0;
  Build(c);
  const int32_t n = m_.n_soil;
  const double dt_explicit = PrepareHydraulicStep(m_, s_);
  ComputeEvaporationDemand(m_, s_, 0.0, t_end);
  std::vector<double> exact = ExactLinearSolution(t_end);
  {
    const double q = 0.18e-3 / 3600.0, d = 36e-6 / 3600.0, l = c.geometry.height_mm * 1e-3, theta0 = Theta(0);
    double err = 0.0, norm = 0.0;
    for (int32_t i = 0; i < n; ++i) {
      const double series = ColumnSeriesSolution(s_.particles.x[i].z(), t_end, theta0, q, d, l);
      err += (exact[i] - series) * (exact[i] - series);
      norm += (theta0 - series) * (theta0 - series);
    }
    EXPECT_LT(std::sqrt(err / norm), 2e-3) << "the lattice solution is the continuum one to its spatial error";
  }
  std::vector<double> errors;
  for (double dt : {240.0, 120.0, 60.0}) {
    Build(c);
    while (time_ < t_end - 1e-9) Step(dt);
    double err = 0.0;
    for (int32_t i = 0; i < n; ++i) err += (Theta(i) - exact[i]) * (Theta(i) - exact[i]);
    errors.push_back(std::sqrt(err / n));
  }
  std::printf("implicit column, %d high, explicit limit %.2f s: RMS θ error at 3 h %.3g (240 s), %.3g (120 s), "
              "%.3g (60 s); ratios %.3f, %.3f\n",
              n, dt_explicit, errors[0], errors[1], errors[2], errors[0] / errors[1], errors[1] / errors[2]);
  EXPECT_GT(60.0 / dt_explicit, 25.0);  // every step here is > 25× the explicit limit
  // first order: the ratios approach 2 as Δt falls (from above: 240 s is ≈ 0.15 of the slowest mode's time)
  EXPECT_NEAR(errors[0] / errors[1], 2.0, 0.25);
  EXPECT_NEAR(errors[1] / errors[2], 2.0, 0.12);
  EXPECT_LT(std::abs(errors[1] / errors[2] - 2.0), std::abs(errors[0] / errors[1] - 2.0));
}

TEST_F(HydraulicsImplicitTest, AHundredTimesTheExplicitLimitStaysBoundedAndMonotone) {
  // an odd–even checkerboard (the mode an explicit step amplifies first) decays without overshoot
  CaseSpec c = LatticeCase(4, 8);
  c.evaporation.enabled = false;
  Build(c);
  SetTheta(CheckerboardTheta);
  const double dt = 100.0 * PrepareHydraulicStep(m_, s_);
  double spread = 0.2;
  for (int k = 0; k < 20; ++k) {
    Step(dt);
    double lo = 1.0, hi = 0.0;
    for (int32_t i = 0; i < m_.n_soil; ++i) lo = std::min(lo, Theta(i)), hi = std::max(hi, Theta(i));
    EXPECT_GE(lo, 0.5 - 1e-10);
    EXPECT_LE(hi, 0.7 + 1e-10);
    EXPECT_LE(hi - lo, spread + 3e-10);  // down to the solver's tolerance
    spread = hi - lo;
  }
  EXPECT_LT(spread, 1e-3);
  // and the evaporating column's profile stays monotone in height (drier upwards), no wiggle
  Build(LatticeCase(1, 20));
  const double big = 100.0 * PrepareHydraulicStep(m_, s_);
  for (int k = 0; k < 10; ++k) Step(big);
  std::vector<std::pair<double, double>> profile;  // (z, θ)
  for (int32_t i = 0; i < m_.n_soil; ++i) profile.emplace_back(s_.particles.x[i].z(), Theta(i));
  std::sort(profile.begin(), profile.end());
  for (size_t k = 1; k < profile.size(); ++k) EXPECT_LT(profile[k].second, profile[k - 1].second) << k;
}

TEST_F(HydraulicsImplicitTest, StrongEvaporationAtAHugeStepKeepsWaterAboveResidualAndRecordsTheShortfall) {
  CaseSpec c = LatticeCase(2, 6);
  c.hydraulics.constant_diffusivity_mm2_per_h = 0.36;  // slow: the top cannot be fed
  c.evaporation.rate_mm_per_h = {{0.0}, {1.8}};        // 10× the paper's 0.18 mm/h
  Build(c);
  const double dt = 2e5;  // ≈ 55 h
  EXPECT_GT(dt / PrepareHydraulicStep(m_, s_), 100.0);
  const double theta_r = m_.hydraulics.theta_r;
  ASSERT_EQ(theta_r, 0.06);
  SetTheta([](const Vec3& x) { return 0.061 + 0.02 * x.z() / 6e-3; });  // just above θr, wetter below
  double lowest = 1.0;
  for (int k = 0; k < 20; ++k) {
    Step(dt);
    for (int32_t i = 0; i < m_.n_soil; ++i) {
      ASSERT_GE(Theta(i), theta_r - 2e-10) << "step " << k << " particle " << i;  // θr to the solver's tolerance
      lowest = std::min(lowest, Theta(i));
    }
  }
  EXPECT_LT(lowest, theta_r + 1e-3);  // the limiter did act: the top is emptied to θr each step
  const double prescribed = m_.evaporation.rate.Integral(0.0, time_) * m_.evaporation.top_area0;
  EXPECT_GT(s_.hydraulics.shortfall, 0.5 * prescribed);
  EXPECT_NEAR((s_.hydraulics.evaporated + s_.hydraulics.shortfall) / prescribed, 1.0, 1e-12);
  EXPECT_NEAR((s_.hydraulics.water_initial - TotalWater(s_)) / s_.hydraulics.evaporated, 1.0, 1e-12);
}

TEST_F(HydraulicsImplicitTest, SmallStepsAgreeWithTheExplicitScheme) {
  // at the explicit limit both are first-order approximations of the same ODE: they differ by O(Δt)
  auto run = [&](bool implicit) {
    Build(LatticeCase(3, 8, "van-genuchten"));
    SetTheta([](const Vec3& x) { return 0.6 + 0.15 * std::sin(3e3 * x.x() + 7e3 * x.z()); });
    for (int k = 0; k < 200; ++k) {
      const double dt = PrepareHydraulicStep(m_, s_);
      ComputeEvaporationDemand(m_, s_, time_, dt);
      if (implicit)
        EXPECT_TRUE(UpdateHydraulicsImplicit(m_, s_, dt).ok());
      else
        UpdateHydraulics(m_, s_, dt);
      ApplyShrinkage(m_, s_);
      time_ += dt;
    }
    std::vector<double> theta(m_.n_soil);
    for (int32_t i = 0; i < m_.n_soil; ++i) theta[i] = Theta(i);
    return theta;
  };
  const std::vector<double> ex = run(false), im = run(true);
  double diff = 0.0, change = 0.0;
  for (size_t i = 0; i < ex.size(); ++i) {
    diff = std::max(diff, std::abs(ex[i] - im[i]));
    change = std::max(change, std::abs(ex[i] - (0.6 + 0.15 * std::sin(3e3 * s_.particles.x[i].x() + 7e3 * s_.particles.x[i].z()))));
  }
  EXPECT_GT(change, 0.05);
  EXPECT_LT(diff, 0.05 * change);
}

TEST_F(HydraulicsImplicitTest, ResultsAreBitIdenticalForOneAndTwoThreads) {
  auto run = [&](int threads, int64_t* iterations) {
    omp_set_num_threads(threads);
    Build(LatticeCase(20, 12, "van-genuchten"));  // 4800 particles: above the serial cut-off
    const double dt = 30.0 * PrepareHydraulicStep(m_, s_);
    *iterations = 0;
    for (int k = 0; k < 8; ++k) {
      Step(dt);
      *iterations += s_.hydraulics.solver.iterations;
    }
    return s_.hydraulics.water;
  };
  int64_t it1 = 0, it2 = 0;
  const std::vector<double> one = run(1, &it1), two = run(2, &it2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GT(it1, 8);
  EXPECT_EQ(it1, it2);
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << i;
}

TEST_F(HydraulicsImplicitTest, ANonFiniteStateIsUnstableNamingTheStepAndLeavesTheWaterUntouched) {
  Build(LatticeCase(2, 4));
  PrepareHydraulicStep(m_, s_);
  s_.hydraulics.theta[3] = std::nan("");  // what a corrupted state would hand the solver
  ComputeEvaporationDemand(m_, s_, 0.0, 60.0);
  const std::vector<double> before = s_.hydraulics.water;
  const Status st = UpdateHydraulicsImplicit(m_, s_, 60.0);
  EXPECT_EQ(st.code(), Status::Code::kUnstable);
  EXPECT_NE(st.message().find("hydraulic step 0"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("max |r|/V"), std::string::npos) << st.message();
  EXPECT_EQ(s_.hydraulics.water, before);
  EXPECT_EQ(s_.counters.hydraulic_steps, 0);
  EXPECT_EQ(s_.hydraulics.evaporated, 0.0);
}

}  // namespace
}  // namespace mudcrack
