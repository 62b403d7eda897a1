// Tests for engine/src/driver/drying_driver.cpp: the hard cases. Each runs the demo as a small 2D slice
// (x–z discs, a hundred particles) pushed to an extreme, and expects the run to finish correctly or to
// stop with a clear error: never inf/NaN in the state, never water below θr·V, never a hang.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hard_case_run.h"

namespace mudcrack {
namespace {

class DryingDriverHardCasesTest : public HardCaseRun {};

TEST_F(DryingDriverHardCasesTest, SaturatedAndOversaturatedStartsRunWithoutInfOrNaN) {
  for (double w0 : {159.6, 170.0}) {  // Se = 1 exactly (n0 = θs), and wetter than θs (Se clamped to 1)
    CaseSpec c = Slice();
    c.soil.w0_pct = w0;
    c.stop.end_w_pct = w0 - 10.0;
    ASSERT_TRUE(Build(c).ok()) << w0;
    ASSERT_TRUE(Run().ok()) << w0;
    ExpectSoundState();
    EXPECT_LE(MeanW(), (w0 - 10.0) / 100.0 + 1e-9) << w0;
  }
}

TEST_F(DryingDriverHardCasesTest, EvaporationFasterThanTheSoilCanDeliverStopsAtResidualAndRecordsTheShortfall) {
  CaseSpec c = Slice();
  c.evaporation.rate_mm_per_h = {{0.0}, {100.0}};  // ~500× the paper's
  c.stop.end_w_pct = 100.0;
  c.stop.end_time_h = 0.5;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  ExpectSoundState();
  EXPECT_GT(s_.hydraulics.shortfall, 0.0);
  // some top particle sits at the residual water content
  double min_excess = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < m_.n_soil; ++i)
    min_excess = std::min(min_excess, s_.hydraulics.water[i] / ContinuumVolume(m_, s_, i) - m_.hydraulics.theta_r);
  EXPECT_LT(min_excess, 1e-9);
}

TEST_F(DryingDriverHardCasesTest, TenTimesThePapersEvaporationDriesTheSliceToTheEndWaterContent) {
  CaseSpec c = Slice();
  c.evaporation.rate_mm_per_h = {{0.0}, {1.8}};  // 10 × 0.18 mm/h
  c.stop.end_w_pct = 110.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  ExpectSoundState();
  EXPECT_LE(MeanW(), 1.10 + 1e-9);
  EXPECT_GT(s_.counters.broken_soil_soil + s_.counters.broken_soil_boundary, 0);
}

TEST_F(DryingDriverHardCasesTest, ParticlesThatLoseEveryBondFallWithoutPassingThroughTheMould) {
  CaseSpec c = Slice();
  // bonds a millionth as strong and a thousandth as ductile: every one breaks in the first relaxations
  for (double& t : c.bond.tensile_strength_kpa.y) t *= 1e-6;
  for (double& u : c.bond.softening_um.y) u *= 1e-3;
  c.stop.end_w_pct = 155.0;
  ASSERT_TRUE(Build(c).ok());
  double base_top = -std::numeric_limits<double>::infinity();
  for (int32_t i = m_.n_soil; i < m_.n_particles; ++i)
    if (m_.position0[i].x() > 0.25 * c.geometry.length_mm * 1e-3 && m_.position0[i].x() < 0.75 * c.geometry.length_mm * 1e-3)
      base_top = std::max(base_top, m_.position0[i].z() + m_.radius0[i]);
  ASSERT_TRUE(Run().ok());
  ExpectSoundState();
  // most bonds broke (compressed ones at the base may hold), and some particles lost every bond
  EXPECT_GT(s_.counters.broken_soil_soil + s_.counters.broken_soil_boundary, m_.n_bonds0() / 2);
  std::vector<int> intact(m_.n_particles, 0);
  for (int32_t b = 0; b < m_.n_bonds0(); ++b)
    if (s_.bonds.broken[b] == 0) ++intact[m_.bond_i[b]], ++intact[m_.bond_j[b]];
  int free_particles = 0;
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    if (intact[i] > 0) continue;
    ++free_particles;
    // a free particle rests on others or on the mould: nothing fell through the base or flew off
    EXPECT_GT(s_.particles.x[i].z(), base_top - s_.particles.radius[i]) << i;
    EXPECT_LT(s_.particles.v[i].norm(), 1.0) << i;
  }
  EXPECT_GT(free_particles, 0);
}

TEST_F(DryingDriverHardCasesTest, LargeInitialOverlapsAreRelaxedWithoutBlowingUp) {
  CaseSpec c = Slice();
  c.stop.end_w_pct = 158.0;
  ASSERT_TRUE(Build(c).ok());
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.radius[i] *= 1.15;  // overlaps of ~15 % of a radius
  const Status st = Run();
  // either it relaxes and dries on, or it stops with a clear error; the state stays finite either way
  if (!st.ok()) {
    EXPECT_NE(st.message().find("step"), std::string::npos) << st.ToString();
  }
  ExpectSoundState();
}

TEST_F(DryingDriverHardCasesTest, ALayerOneParticleThickDriesToItsStopWaterContentWithASoundState) {
  CaseSpec c = Slice();
  c.geometry.height_mm = 1.8;  // radii 0.56–0.88 mm at the demo's resolution: one particle thick
  c.stop.end_w_pct = 130.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  ExpectSoundState();
  EXPECT_LE(MeanW(), 1.30 + 1e-9);
}

TEST_F(DryingDriverHardCasesTest, RadiusRatioFiveDries) {
  CaseSpec c = Slice();
  c.geometry.r_min_mm = 0.2;
  c.geometry.r_max_mm = 1.0;
  ASSERT_TRUE(Build(c).ok());
  ASSERT_TRUE(Run().ok());
  ExpectSoundState();
  EXPECT_LE(MeanW(), 1.40 + 1e-9);
}

TEST_F(DryingDriverHardCasesTest, AZeroStrengthMouldHoldsNoSoilBoundaryBondsAndNoneBreak) {
  CaseSpec c = Slice();
  c.bond.mould_strength_factor = 0.0;
  c.contact.mould_friction = 0.0;
  ASSERT_TRUE(Build(c).ok());
  EXPECT_EQ(std::count(m_.bond_type.begin(), m_.bond_type.end(), BondType::kSoilBoundary), 0);
  ASSERT_TRUE(Run().ok());
  ExpectSoundState();
  EXPECT_EQ(s_.counters.broken_soil_boundary, 0);
}

}  // namespace
}  // namespace mudcrack
