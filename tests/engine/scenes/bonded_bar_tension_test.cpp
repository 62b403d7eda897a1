// Tests for engine/src/scenes/bonded_bar_tension.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "driver/run_context.h"
#include "recording_observer.h"
#include "scenes/scenes.h"

namespace mudcrack {
namespace {

struct Curve {
  double modulus = 0.0;   // secant modulus up to 30 % of the peak stress [Pa]
  double strength = 0.0;  // peak stress [Pa]
  double strain_at_peak = 0.0;
  int64_t breaks = 0;
};

class BondedBarTensionTest : public ::testing::Test {
 protected:
  // A small bar (resolution 0.5: radii 0.9–1.4 mm, ~400 particles), bond tables scaled by the given
  // factors, loaded to `max_strain`. The rate scales with the displacement scale so that every run takes
  // the same number of steps to the same point of its (self-similar) curve.
  static Curve Run(double e_factor, double strength_factor, double max_strain, double strength_cov = 0.0) {
    CaseSpec c = BondedBarTensionPreset();
    c.bond.strength_cov = strength_cov;
    c.geometry.length_mm = 30.0;
    c.resolution = 0.5;
    c.threads = 1;
    for (double& y : c.bond.young_modulus_kpa.y) y *= e_factor;
    for (double& y : c.bond.tensile_strength_kpa.y) y *= strength_factor;
    for (double& y : c.bond.softening_um.y) y *= strength_factor;
    c.loading.rate_mm_per_s *= strength_factor / std::sqrt(e_factor);
    c.loading.max_displacement_mm = max_strain * c.geometry.length_mm;
    Model m;
    State s;
    EXPECT_TRUE(BuildBondedBarTensionScene(c, &m, &s).ok());
    RecordingObserver col;
    RunContext ctx;
    ctx.observers.push_back(&col);
    EXPECT_TRUE(RunLoading(m, s, ctx).ok());
    const double area = c.geometry.width_mm * c.geometry.height_mm * 1e-6;
    Curve out;
    size_t ipeak = 0;
    for (size_t k = 0; k < col.samples.size(); ++k)
      if (col.samples[k].load > col.samples[ipeak].load) ipeak = k;
    out.strength = col.samples[ipeak].load / area;
    out.strain_at_peak = col.samples[ipeak].displacement / (c.geometry.length_mm * 1e-3);
    // least-squares slope through the origin of stress vs strain below 30 % of the peak
    double sxy = 0.0, sxx = 0.0;
    for (size_t k = 0; k <= ipeak; ++k) {
      const double stress = col.samples[k].load / area;
      const double strain = col.samples[k].displacement / (c.geometry.length_mm * 1e-3);
      if (stress > 0.3 * out.strength || strain <= 0.0) continue;
      sxy += stress * strain;
      sxx += strain * strain;
    }
    out.modulus = sxx > 0.0 ? sxy / sxx : 0.0;
    out.breaks = s.counters.broken_soil_soil;
    return out;
  }
};

TEST_F(BondedBarTensionTest, ModulusScalesLinearlyWithTheBondModulus) {
  const Curve a = Run(1.0, 1.0, 0.002), b = Run(2.0, 1.0, 0.002);
  ASSERT_GT(a.modulus, 0.0);
  EXPECT_NEAR(b.modulus / a.modulus, 2.0, 0.05);
  // and the assembly is a fraction of the bond modulus (a random packing, coordination ~6)
  EXPECT_GT(a.modulus, 0.05 * 24.8e6);
  EXPECT_LT(a.modulus, 2.0 * 24.8e6);
}

TEST_F(BondedBarTensionTest, StrengthScalesWithTheBondStrengthWhenSofteningScalesWithIt) {
  const Curve a = Run(1.0, 1.0, 0.012), b = Run(1.0, 2.0, 0.024);
  ASSERT_GT(a.breaks, 0);
  ASSERT_LT(a.strain_at_peak, 0.011) << "the peak must lie inside the run";
  EXPECT_NEAR(b.strength / a.strength, 2.0, 0.1);
  EXPECT_NEAR(b.strain_at_peak / a.strain_at_peak, 2.0, 0.2);
  // the assembly's strength is of the order of the bond strength σt = 149 kPa
  EXPECT_GT(a.strength, 0.1 * 149e3);
  EXPECT_LT(a.strength, 2.0 * 149e3);
}

TEST_F(BondedBarTensionTest, DisorderedBondStrengthsLeaveTheModulusAndWeakenTheBar) {
  // Weakest link: bonds of mean strength 1 × the table but CoV 0.5 break earlier at the weak ones, which
  // shed load onto their neighbours, so the bar's peak stress falls; the elastic modulus does not see
  // strengths at all.
  const Curve uniform = Run(1.0, 1.0, 0.012), disordered = Run(1.0, 1.0, 0.012, 0.5);
  ASSERT_GT(disordered.breaks, 0);
  EXPECT_NEAR(disordered.modulus / uniform.modulus, 1.0, 0.02);
  EXPECT_LT(disordered.strength, 0.95 * uniform.strength);
  EXPECT_GT(disordered.strength, 0.3 * uniform.strength);
}

TEST_F(BondedBarTensionTest, UnknownOrMismatchedLawsAreRejectedNamingTheField) {
  CaseSpec c = BondedBarTensionPreset();
  c.resolution = 0.3;
  Model m;
  State s;
  c.bond.law = "linear-coulomb";  // not a bond law
  Status st = BuildBondedBarTensionScene(c, &m, &s);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("bond.law"), std::string::npos);
  c = BondedBarTensionPreset();
  c.resolution = 0.3;
  c.contact.law = "nope";
  st = BuildBondedBarTensionScene(c, &m, &s);
  EXPECT_NE(st.message().find("contact.law"), std::string::npos);
  c = BondedBarTensionPreset();
  c.resolution = 0.3;
  c.geometry.length_mm = 5.0;  // no room for the grips
  st = BuildBondedBarTensionScene(c, &m, &s);
  EXPECT_NE(st.message().find("geometry.length_mm"), std::string::npos);
}

}  // namespace
}  // namespace mudcrack
