// Tests for engine/src/scenes/drying.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "mudcrack/scene.h"
#include "free_shrink_run.h"
#include "scenes/scenes.h"
#include "step/hydraulics.h"
#include "step/shrinkage.h"
#include "step/surfaces.h"
#include "water_only_run.h"

namespace mudcrack {
namespace {

class DryingSceneTest : public ::testing::Test {
 protected:
  static CaseSpec Preset(const std::string& name) {
    CaseSpec c;
    EXPECT_TRUE(GetPreset(name, &c).ok()) << name;
    return c;
  }
  // Mean w [%] at time t_h [h] when the table's evaporation is delivered in full: the solids are
  // (1 − n0) A_ss0 H, so Δw = ∫E dt · (1 + w0 Gs) / (Gs H).
  static double PrescribedW(const CaseSpec& c, double t_h) {
    Model m;
    EXPECT_TRUE(ModelParamsFromCase(c, &m).ok());
    const double h = c.geometry.height_mm * 1e-3, gs = m.soil.specific_gravity;
    const double water = m.evaporation.rate.Integral(0.0, t_h * 3600.0);  // [m]
    return 100.0 * (m.soil.w0 - water * (1.0 + m.soil.w0 * gs) / (gs * h));
  }
};

TEST_F(DryingSceneTest, RectangularEvaporationReproducesThePapersWaterContents) {
  const CaseSpec c = Preset("sr1");
  EXPECT_NEAR(PrescribedW(c, 3.7), 149.4, 0.05);
  EXPECT_NEAR(PrescribedW(c, 5.8), 143.6, 0.05);
  EXPECT_NEAR(PrescribedW(c, 20.0), 100.7, 0.05);
  EXPECT_NEAR(PrescribedW(c, 46.1), 41.5, 0.05);
  // then a held late demand: the run ends where the delivered water reaches the late-stage 18.9 %, and
  // the demand alone would go well past it by 90 h (room for the dried top's shortfall)
  EXPECT_EQ(c.stop.end_w_pct, 18.9);
  EXPECT_GT(c.stop.end_time_h, 90.0);
  EXPECT_LT(PrescribedW(c, 90.0), 18.9 - 10.0);
  EXPECT_GT(c.evaporation.rate_mm_per_h.y.back(), 0.0) << "the late demand is held, not ended";
  // SR2 starts 1.1 % wetter on the same table
  EXPECT_NEAR(PrescribedW(Preset("sr2"), 20.0), 101.5, 0.1);
}

TEST_F(DryingSceneTest, CircularEvaporationReproducesThePapersWaterContents) {
  const CaseSpec c = Preset("sc1");
  EXPECT_NEAR(PrescribedW(c, 3.4), 135.0, 0.05);
  EXPECT_NEAR(PrescribedW(c, 20.0), 47.0, 0.05);
  EXPECT_NEAR(PrescribedW(c, 40.0), 15.1, 0.05);
}

TEST_F(DryingSceneTest, PresetsCarryThePapersGeometryAndInitialWater) {
  const CaseSpec sr1 = Preset("sr1"), sr2 = Preset("sr2"), sc1 = Preset("sc1"), sc2 = Preset("sc2");
  const CaseSpec free = Preset("free-shrink");
  EXPECT_EQ(sr1.geometry.mould, "rectangular");
  EXPECT_EQ(sr1.geometry.length_mm, 251.0);
  EXPECT_EQ(sr1.geometry.width_mm, 25.0);
  EXPECT_EQ(sr1.geometry.height_mm, 12.4);
  EXPECT_EQ(sc1.geometry.mould, "circular");
  EXPECT_EQ(sc1.geometry.diameter_mm, 140.0);
  EXPECT_EQ(sc1.geometry.height_mm, 5.0);
  EXPECT_EQ(sr1.soil.w0_pct, 159.6);
  EXPECT_EQ(sr2.soil.w0_pct, 160.7);
  EXPECT_EQ(sc1.soil.w0_pct, 156.7);
  EXPECT_EQ(sc2.soil.w0_pct, 158.3);
  EXPECT_EQ(free.soil.w0_pct, 155.3);
  EXPECT_EQ(free.bond.mould_strength_factor, 0.0);
  EXPECT_EQ(free.contact.mould_friction, 0.0);
  EXPECT_EQ(sr1.geometry.r_min_mm, 0.45);
  EXPECT_EQ(sr1.geometry.r_max_mm, 0.70);
  // the bond tables are docs/parameters.md §3.3's with the SR1 calibration's factors (docs/calibration.md):
  // σt0(127 %) = 20.8 × 1.21 kPa on average over the bonds (Weibull CoV 0.8), E*(127 %) = 0.201 MPa (not
  // calibrated), u0(127 %) = 3.75 × 63.5 µm, and the soil–mould strength factor 0.25
  Model m;
  ASSERT_TRUE(ModelParamsFromCase(sr1, &m).ok());
  EXPECT_NEAR(m.bond.tensile_strength.At(1.27), 20.8 * 1210.0, 1e-9);
  EXPECT_NEAR(m.bond.young_modulus.At(1.27), 201e3, 1e-6);
  EXPECT_NEAR(m.bond.softening.At(1.27), 3.75 * 63.5e-6, 1e-15);
  EXPECT_EQ(sr1.bond.mould_strength_factor, 0.25);
  EXPECT_EQ(sr1.bond.strength_cov, 0.8);
}

TEST_F(DryingSceneTest, EveryPresetIsValidAndUnknownNamesAreListed) {
  for (const PresetInfo& p : Presets()) {
    CaseSpec c;
    ASSERT_TRUE(GetPreset(p.name, &c).ok()) << p.name;
    EXPECT_EQ(c.preset, p.name);
    for (const FieldViolation& v : ValidateCase(c)) ADD_FAILURE() << p.name << ": " << v.field << ": " << v.description;
  }
  CaseSpec c;
  const Status st = GetPreset("sr3", &c);
  EXPECT_EQ(st.code(), Status::Code::kNotFound);
  EXPECT_NE(st.message().find("sr1"), std::string::npos);
  EXPECT_NE(st.message().find("demo"), std::string::npos);
}

TEST_F(DryingSceneTest, FidelityQuickensOrRefinesTheUpdatesTheRampTheToleranceTheStepCapAndTheWaterStep) {
  CaseSpec c = Preset("sr1");
  Model base, quick, reference;
  ASSERT_TRUE(ModelParamsFromCase(c, &base).ok());
  c.fidelity = "quick";
  ASSERT_TRUE(ModelParamsFromCase(c, &quick).ok());
  c.fidelity = "reference";
  ASSERT_TRUE(ModelParamsFromCase(c, &reference).ok());
  EXPECT_DOUBLE_EQ(base.coupling.radius_threshold, 1.6e-2);
  EXPECT_EQ(base.motion.integrator, Integrator::kFire) << "fire-scaled";
  EXPECT_EQ(base.motion.mass_scaling, MassScaling::kMatchMedian);
  EXPECT_DOUBLE_EQ(base.motion.fire_max_step, 1.3);
  EXPECT_DOUBLE_EQ(quick.coupling.radius_threshold, 2.4e-2);
  EXPECT_DOUBLE_EQ(reference.coupling.radius_threshold, 4e-3);
  // quick: 4× the radius change per DEM step; reference: the default's rate over a quarter of the change
  EXPECT_EQ(base.coupling.radius_ramp_steps, 400);
  EXPECT_EQ(quick.coupling.radius_ramp_steps, 100);
  EXPECT_EQ(reference.coupling.radius_ramp_steps, 100);
  EXPECT_DOUBLE_EQ(quick.motion.relax_tolerance, 3.0 * base.motion.relax_tolerance);
  EXPECT_DOUBLE_EQ(reference.motion.relax_tolerance, 0.1 * base.motion.relax_tolerance);
  EXPECT_EQ(base.hydraulics.scheme, HydraulicScheme::kImplicit);
  EXPECT_EQ(quick.hydraulics.scheme, HydraulicScheme::kImplicit);
  EXPECT_EQ(reference.hydraulics.scheme, HydraulicScheme::kExplicit);
  // quick doubles the implicit water step
  EXPECT_DOUBLE_EQ(quick.hydraulics.max_step, 2.0 * base.hydraulics.max_step);
  EXPECT_DOUBLE_EQ(reference.hydraulics.max_step, base.hydraulics.max_step);
  // the presets cap a relaxation at 1000 DEM steps; quick at 500; reference lets it run to the tolerance
  EXPECT_EQ(base.motion.relax_max_steps, 1000);
  EXPECT_EQ(quick.motion.relax_max_steps, 500);
  EXPECT_EQ(reference.motion.relax_max_steps, 20000);
  // only quick restarts a stalled FIRE, and a case's own setting wins over it
  EXPECT_EQ(base.motion.fire_restart_steps, 0);
  EXPECT_EQ(quick.motion.fire_restart_steps, 20);
  EXPECT_EQ(reference.motion.fire_restart_steps, 0);
  c.fidelity = "quick";
  c.motion.fire_restart_steps = 50;
  ASSERT_TRUE(ModelParamsFromCase(c, &quick).ok());
  EXPECT_EQ(quick.motion.fire_restart_steps, 50);
}

TEST_F(DryingSceneTest, SceneVolumesSolidsAndBondsFollowTheCase) {
  CaseSpec c = Preset("demo");
  c.geometry.length_mm = 16.0;
  c.geometry.width_mm = 6.0;
  c.geometry.height_mm = 3.0;
  Model m;
  State s;
  ASSERT_TRUE(BuildDryingScene(c, &m, &s).ok());
  ASSERT_GT(m.n_soil, 20);
  double v0 = 0.0, vs = 0.0;
  for (int32_t i = 0; i < m.n_soil; ++i) v0 += m.volume0[i], vs += m.solid_volume[i];
  EXPECT_NEAR(v0 / (16e-3 * 6e-3 * 3e-3), 1.0, 1e-12);            // Σ V0 = the mould interior
  const double e0 = 1.596 * 2.66;
  EXPECT_NEAR(vs / v0, 1.0 / (1.0 + e0), 1e-12);                   // saturated slurry at w0
  EXPECT_NEAR(TotalWater(s) / v0, e0 / (1.0 + e0), 1e-12);          // θ0 = n0 ≈ 0.81
  EXPECT_NEAR(m.evaporation.top_area0, 16e-3 * 6e-3, 1e-18);
  const double r_lo = 0.45e-3 / 0.8, r_hi = 0.7e-3 / 0.8;          // radii ÷ resolution
  for (int32_t i = 0; i < m.n_particles; ++i) {
    EXPECT_GE(m.radius0[i], r_lo * (1 - 1e-12));
    EXPECT_LE(m.radius0[i], r_hi * (1 + 1e-12));
  }
  int64_t mould_bonds = std::count(m.bond_type.begin(), m.bond_type.end(), BondType::kSoilBoundary);
  EXPECT_GT(mould_bonds, 0);
  int tops = 0;
  for (uint8_t k : s.hydraulics.surface) tops += k == 1;
  EXPECT_GT(tops, 0);
  EXPECT_LT(tops, m.n_soil);

  // a greased mould has no soil–mould bond at all
  c.bond.mould_strength_factor = 0.0;
  ASSERT_TRUE(BuildDryingScene(c, &m, &s).ok());
  EXPECT_EQ(std::count(m.bond_type.begin(), m.bond_type.end(), BondType::kSoilBoundary), 0);
}

TEST_F(DryingSceneTest, OneDimensionalColumnOfTheRectangularSampleDeliversThePapersEvaporationToTwentyHours) {
  // docs/model.md §7: the sr1 hydraulics through 12.4 mm (van Genuchten, α in 1/m, shrinkage on) in 1D
  // keep up with E(t) to about 20 h and fall short later, when the top reaches residual water content.
  CaseSpec c = ColumnPreset();
  const CaseSpec sr1 = Preset("sr1");
  c.hydraulics = sr1.hydraulics;
  c.soil = sr1.soil;
  c.evaporation = sr1.evaporation;
  c.geometry.width_mm = 0.1;  // one particle across
  Model m;
  State s;
  ASSERT_TRUE(BuildColumnScene(c, &m, &s).ok());
  double t = 0.0;
  std::vector<double> report;
  for (double target_h : {3.7, 5.8, 20.0, 46.1}) {
    const double target = target_h * 3600.0;
    RunWaterOnlyUntil(m, s, &t, target);
    double w = 0.0, solids = 0.0;
    for (int32_t i = 0; i < m.n_soil; ++i) w += s.hydraulics.water[i], solids += m.solid_volume[i];
    report.push_back(100.0 * w / (m.soil.specific_gravity * solids));
    std::printf("1D sr1 column: t = %.1f h, w = %.1f %% (prescribed %.1f %%), shortfall %.1f %% of the evaporated\n",
                target_h, report.back(), PrescribedW(sr1, target_h),
                100.0 * s.hydraulics.shortfall / s.hydraulics.evaporated);
  }
  EXPECT_NEAR(report[0], 149.4, 0.5);
  EXPECT_NEAR(report[1], 143.6, 0.5);
  EXPECT_LT(report[2], 106.0);  // docs/model.md §7's 1D estimate: ≈ 102 % (paper 100.7 %)
  EXPECT_GT(report[3], 41.5 + 5.0);  // falls short late: the crack faces must take over in 3D
  EXPECT_GT(s.hydraulics.shortfall, 0.0);
}

TEST_F(DryingSceneTest, FreeShrinkSampleShrinksByAlphaTimesWaterLostWithoutCracking) {
  // Δw ≈ 10 % here; drying_slow_test.cpp goes to 20 % and compares mechanical-update thresholds
  const FreeShrinkResult r = RunFreeShrink(145.0, 1e-3);
  PrintFreeShrink(r);
  EXPECT_NEAR(r.bulk / r.expected, 1.0, 0.02);
  EXPECT_NEAR(r.whole / r.expected, 1.0, 0.05);
  EXPECT_EQ(r.broken_sb, 0);                  // no soil–mould bond exists
  EXPECT_LE(r.broken_ss, r.ss_bonds / 100);   // (almost) no soil–soil break
  EXPECT_EQ(r.blocks, 1);
}

}  // namespace
}  // namespace mudcrack
