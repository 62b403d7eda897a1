// Tests for engine/src/step/hydraulics.cpp.
#include "step/hydraulics.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hydraulic_column.h"
#include "mudcrack/hydraulic_law.h"
#include "scenes/scenes.h"
#include "step/shrinkage.h"
#include "step/surfaces.h"

namespace mudcrack {
namespace {

class HydraulicsTest : public ::testing::Test {
 protected:
  static CaseSpec LatticeCase(int across, int high, const char* law = "constant") {
    return LatticeColumnCase(across, high, law);
  }
  void Build(const CaseSpec& c) { ASSERT_TRUE(BuildColumnScene(c, &m_, &s_).ok()); }
  void SetTheta(double (*theta)(const Vec3&)) {
    for (int32_t i = 0; i < m_.n_soil; ++i) s_.hydraulics.water[i] = theta(s_.particles.x[i]) * ContinuumVolume(m_, s_, i);
  }
  double Step() {
    const double dt = std::min(PrepareHydraulicStep(m_, s_), m_.hydraulics.max_step);
    ComputeEvaporationDemand(m_, s_, time_, dt);
    UpdateHydraulics(m_, s_, dt);
    ApplyShrinkage(m_, s_);
    time_ += dt;
    return dt;
  }
  int32_t SoilAt(double x, double y, double z) const {
    for (int32_t i = 0; i < m_.n_soil; ++i)
      if ((s_.particles.x[i] - Vec3(x, y, z)).norm() < 1e-9) return i;
    return -1;
  }
  double NetFlux(int32_t i) const {  // Σ_j Q_ij [m³/s] from the last PrepareHydraulicStep
    double q = 0.0;
    for (int32_t b = 0; b < m_.n_bonds0(); ++b) {
      if (m_.bond_i[b] == i) q += s_.hydraulics.conductance[b] * (s_.hydraulics.theta[m_.bond_j[b]] - s_.hydraulics.theta[i]);
      if (m_.bond_j[b] == i) q += s_.hydraulics.conductance[b] * (s_.hydraulics.theta[m_.bond_i[b]] - s_.hydraulics.theta[i]);
    }
    return q;
  }
  Model m_;
  State s_;
  double time_ = 0.0;
};

TEST_F(HydraulicsTest, CubicLatticeParticleFluxEqualsTheContinuumFlux) {
  Build(LatticeCase(5, 5));
  const double h = 1e-3, d = 1e-8;
  SetTheta([](const Vec3& x) { return 0.5 + 40.0 * x.x() + 2e4 * x.y() * x.y(); });
  PrepareHydraulicStep(m_, s_);
  const int32_t c = SoilAt(2.5e-3, 2.5e-3, 2.5e-3), east = SoilAt(3.5e-3, 2.5e-3, 2.5e-3);
  ASSERT_GE(c, 0);
  ASSERT_GE(east, 0);
  EXPECT_NEAR(s_.hydraulics.micro_diffusivity[c] / (d * h * h), 1.0, 1e-12);  // Eq. 39: d_i = D h²
  // face flux = D · ∂θ/∂x · h² (the continuum flux through the face between the two cells)
  for (int32_t b = 0; b < m_.n_bonds0(); ++b)
    if (m_.bond_i[b] == c && m_.bond_j[b] == east) {
      const double q = s_.hydraulics.conductance[b] * (s_.hydraulics.theta[east] - s_.hydraulics.theta[c]);
      EXPECT_NEAR(q / (d * 40.0 * h * h), 1.0, 1e-9);
    }
  // net inflow = D ∇²θ V = D · 4e4 · h³ (linear part cancels, the quadratic one is exact on the lattice)
  EXPECT_NEAR(NetFlux(c) / (d * 4e4 * h * h * h), 1.0, 1e-9);
}

TEST_F(HydraulicsTest, WaterIsConservedToRoundOffWhileEvaporating) {
  Build(LatticeCase(3, 8, "van-genuchten"));
  SetTheta([](const Vec3& x) { return 0.6 + 0.15 * std::sin(3e3 * x.x() + 7e3 * x.z()); });
  s_.hydraulics.water_initial = TotalWater(s_);
  for (int k = 0; k < 500; ++k) Step();
  ASSERT_GT(s_.hydraulics.evaporated, 0.0);
  const double lost = s_.hydraulics.water_initial - TotalWater(s_);
  EXPECT_LT(std::abs(lost - s_.hydraulics.evaporated) / s_.hydraulics.water_initial, 1e-13);
  EXPECT_NEAR(s_.hydraulics.evaporated + s_.hydraulics.shortfall, m_.evaporation.rate.Integral(0.0, time_) * m_.evaporation.top_area0,
              1e-12 * s_.hydraulics.evaporated);
}

TEST_F(HydraulicsTest, ResidualLimiterKeepsWaterAboveResidualAndRecordsTheShortfall) {
  CaseSpec c = LatticeCase(2, 6);
  c.hydraulics.constant_diffusivity_mm2_per_h = 0.36;  // far too slow to feed 50 mm/h
  c.evaporation.rate_mm_per_h = {{0.0}, {50.0}};
  Build(c);
  for (int k = 0; k < 2000; ++k) Step();
  const double theta_r = m_.hydraulics.theta_r;
  for (int32_t i = 0; i < m_.n_soil; ++i)
    EXPECT_GE(s_.hydraulics.water[i], theta_r * ContinuumVolume(m_, s_, i) * (1.0 - 1e-14)) << i;
  const double prescribed = m_.evaporation.rate.Integral(0.0, time_) * m_.evaporation.top_area0;
  EXPECT_GT(s_.hydraulics.shortfall, 0.5 * prescribed);
  EXPECT_NEAR((s_.hydraulics.evaporated + s_.hydraulics.shortfall) / prescribed, 1.0, 1e-12);
  EXPECT_NEAR((s_.hydraulics.water_initial - TotalWater(s_)) / s_.hydraulics.evaporated, 1.0, 1e-12);
}

TEST_F(HydraulicsTest, SaturatedStartGivesAFiniteStepAndNoInfOrNaN) {
  CaseSpec c = LatticeCase(3, 6, "van-genuchten");
  c.soil.w0_pct = 200.0;  // θ = e/(1+e) = 0.842 > θs: Se = 1 everywhere
  c.soil.shrinkage_coefficient = 0.0056;
  Build(c);
  const double dt = PrepareHydraulicStep(m_, s_);
  EXPECT_TRUE(std::isfinite(dt));
  EXPECT_GT(dt, 0.0);
  for (int k = 0; k < 300; ++k) Step();
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    EXPECT_TRUE(std::isfinite(s_.hydraulics.water[i]));
    EXPECT_TRUE(std::isfinite(s_.particles.radius[i]));
    EXPECT_GE(s_.hydraulics.water[i], m_.hydraulics.theta_r * ContinuumVolume(m_, s_, i));
  }
}

TEST_F(HydraulicsTest, StepOfEquation40KeepsTheUpdateMonotone) {
  // an odd–even checkerboard, the mode an explicit step amplifies first, must decay without overshoot
  CaseSpec c = LatticeCase(4, 8);
  c.evaporation.enabled = false;
  Build(c);
  SetTheta(CheckerboardTheta);
  double spread = 0.2;
  for (int k = 0; k < 50; ++k) {
    Step();
    double lo = 1.0, hi = 0.0;
    for (int32_t i = 0; i < m_.n_soil; ++i) {
      const double th = s_.hydraulics.water[i] / ContinuumVolume(m_, s_, i);
      lo = std::min(lo, th), hi = std::max(hi, th);
    }
    EXPECT_GE(lo, 0.5 - 1e-12);
    EXPECT_LE(hi, 0.7 + 1e-12);
    EXPECT_LE(hi - lo, spread + 1e-15);
    spread = hi - lo;
  }
  EXPECT_LT(spread, 0.01);
}

TEST_F(HydraulicsTest, OpenedCrackCarriesNoWaterButATouchingBrokenBondDoes) {
  Build(LatticeCase(4, 2));
  SetTheta([](const Vec3& x) { return 0.4 + 100.0 * x.x(); });
  PrepareHydraulicStep(m_, s_);
  const std::vector<double> intact = s_.hydraulics.conductance;
  // break every bond across the plane x = 2 mm: first closed, then opened by 0.3 mm
  std::vector<int32_t> cut;
  for (int32_t b = 0; b < m_.n_bonds0(); ++b)
    if (m_.bond_j[b] < m_.n_soil && (s_.particles.x[m_.bond_i[b]].x() < 2e-3) != (s_.particles.x[m_.bond_j[b]].x() < 2e-3))
      cut.push_back(b);
  ASSERT_EQ(cut.size(), 4u * 2u);
  for (int32_t b : cut) s_.bonds.broken[b] = 1;
  PrepareHydraulicStep(m_, s_);
  for (int32_t b : cut) EXPECT_EQ(s_.hydraulics.conductance[b], intact[b]);
  for (int32_t i = 0; i < m_.n_particles; ++i)
    if (s_.particles.x[i].x() > 2e-3) s_.particles.x[i].x() += 0.3e-3;
  PrepareHydraulicStep(m_, s_);
  for (int32_t b : cut) EXPECT_EQ(s_.hydraulics.conductance[b], 0.0);
}

TEST_F(HydraulicsTest, PreparedStepIsBitIdenticalToTheStraightPerBondEvaluation) {
  // non-uniform water and radii (after shrinkage), some bonds broken but touching, some opened: the
  // per-particle CSR loops must give exactly what Eqs. 38–40 evaluated bond by bond give
  CaseSpec c = LatticeCase(6, 5, "van-genuchten");
  c.soil.shrinkage_coefficient = 0.56;
  Build(c);
  SetTheta([](const Vec3& x) { return 0.45 + 0.3 * std::sin(2e3 * x.x() + 1e3 * x.y()) * std::cos(3e3 * x.z()); });
  ApplyShrinkage(m_, s_);
  int broken = 0, opened = 0;
  for (int32_t b = 0; b < m_.n_bonds0(); b += 5) {
    s_.bonds.broken[b] = 1;
    ++broken;
    // bonded gap = the current gap (opening 0: touching), or 0.2 mm less (opened)
    s_.bonds.gap0[b] = 0.0;
    s_.bonds.gap0[b] = BondOpening(m_, s_, b);
    if (b % 3 == 0 && m_.bond_j[b] < m_.n_soil) {
      s_.bonds.gap0[b] -= 0.2e-3;
      ++opened;
    }
  }
  ASSERT_GT(opened, 0);
  const double dt = PrepareHydraulicStep(m_, s_);
  const HydraulicLaw& law = *m_.hydraulic_law;
  const int32_t n = m_.n_soil, nb = m_.n_bonds0();
  const std::vector<double>& r = s_.particles.radius;
  std::vector<double> length(nb), theta(n), d(n), micro(n), cond(nb, 0.0), sum_l(n, 0.0), sum_c(n, 0.0);
  for (int32_t b = 0; b < nb; ++b) {
    const double l = (s_.particles.x[m_.bond_j[b]] - s_.particles.x[m_.bond_i[b]]).norm();
    length[b] = BondInContact(m_, s_, b) ? l : -l;
    const int32_t i = m_.bond_i[b], j = m_.bond_j[b];
    if (length[b] < 0.0) continue;
    if (i < n) sum_l[i] += 0.5 * (length[b] + r[i] - r[j]);
    if (j < n) sum_l[j] += 0.5 * (length[b] + r[j] - r[i]);
  }
  double dt_ref = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < n; ++i) {
    theta[i] = s_.hydraulics.water[i] / ContinuumVolume(m_, s_, i);
    d[i] = law.Diffusivity(theta[i], m_.hydraulics);
    micro[i] = sum_l[i] > 0.0 ? 3.0 * d[i] * ContinuumVolume(m_, s_, i) / sum_l[i] : 0.0;
    if (d[i] > 0.0) dt_ref = std::min(dt_ref, 4.0 * r[i] * r[i] / d[i]);
  }
  for (int32_t b = 0; b < nb; ++b) {
    const int32_t i = m_.bond_i[b], j = m_.bond_j[b];
    if (j < n && length[b] > 0.0 && micro[i] + micro[j] > 0.0)
      cond[b] = 2.0 * micro[i] * micro[j] / (micro[i] + micro[j]) / length[b];
  }
  for (int32_t i = 0; i < n; ++i) {
    const std::vector<int32_t>& off = s_.hydraulics.bond_offset;
    for (int32_t k = off[i]; k < off[i + 1]; ++k) sum_c[i] += cond[s_.hydraulics.bond_list[k]];
    if (sum_c[i] > 0.0) dt_ref = std::min(dt_ref, ContinuumVolume(m_, s_, i) / sum_c[i]);
  }
  dt_ref *= m_.hydraulics.fourier_number;
  EXPECT_EQ(dt, dt_ref);
  int zero = 0;
  for (int32_t i = 0; i < n; ++i) {
    ASSERT_EQ(s_.hydraulics.theta[i], theta[i]) << i;
    ASSERT_EQ(s_.hydraulics.micro_diffusivity[i], micro[i]) << i;
  }
  for (int32_t b = 0; b < nb; ++b) {
    ASSERT_EQ(s_.hydraulics.conductance[b], cond[b]) << b;
    zero += m_.bond_j[b] < n && cond[b] == 0.0;
  }
  EXPECT_GT(zero, 0);  // the opened cracks are cut
  EXPECT_GT(broken, opened);
}

TEST_F(HydraulicsTest, ResultsAreBitIdenticalForOneAndTwoThreads) {
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Build(LatticeCase(20, 12, "van-genuchten"));  // 4800 particles: above the serial cut-off
    time_ = 0.0;
    for (int k = 0; k < 40; ++k) Step();
    return s_.hydraulics.water;
  };
  const std::vector<double> one = run(1), two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << i;
}

}  // namespace
}  // namespace mudcrack
