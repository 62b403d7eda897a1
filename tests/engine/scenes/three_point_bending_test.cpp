// Tests for engine/src/scenes/three_point_bending.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "driver/run_context.h"
#include "recording_observer.h"
#include "scenes/scenes.h"

namespace mudcrack {
namespace {

class ThreePointBendingTest : public ::testing::Test {
 protected:
  void Run(int dim, double resolution, double max_disp_mm, double rate = 12.5) {
    CaseSpec c = ThreePointBendingPreset();
    c.geometry.dimension = dim;
    c.resolution = resolution;
    c.threads = 1;
    c.loading.max_displacement_mm = max_disp_mm;
    c.loading.rate_mm_per_s = rate;
    ASSERT_TRUE(BuildThreePointBendingScene(c, &m_, &s_).ok());
    RunContext ctx;
    ctx.observers.push_back(&col_);
    ASSERT_TRUE(RunLoading(m_, s_, ctx).ok());
  }
  Model m_;
  State s_;
  RecordingObserver col_;
};

TEST_F(ThreePointBendingTest, CrackGrowsFromTheNotchTipUpward) {
  // 2D slice at resolution 0.35 (radii 1.3–2 mm, ~400 discs); 1.5 mm of plate travel passes the peak
  Run(2, 0.35, 1.5, 25.0);
  const double xc = 70e-3, notch = 10e-3, depth = 30e-3;
  const double rmax = 0.7e-3 / 0.35;
  ASSERT_GE(col_.breaks.size(), 3u);
  // the first micro-crack opens at the notch tip
  const BreakEvent& first = col_.breaks.front();
  EXPECT_LT(std::abs(first.position.x() - xc), 3.0 * rmax);
  EXPECT_NEAR(first.position.z(), notch, 2.0 * rmax);
  // the crack runs upward: the breaks stay near mid-span and reach well above the notch
  double zmax = 0.0;
  int central = 0;
  for (const BreakEvent& e : col_.breaks) {
    zmax = std::max(zmax, e.position.z());
    central += std::abs(e.position.x() - xc) < 4.0 * rmax;
  }
  EXPECT_GT(zmax, notch + 0.25 * (depth - notch));
  EXPECT_GE(central, 0.8 * col_.breaks.size());
  // the load peaks and then falls: the beam has cracked through much of its ligament
  double peak = 0.0;
  for (const Sample& s : col_.samples) peak = std::max(peak, s.load);
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(col_.samples.back().load, 0.5 * peak);
  // the first break comes after some elastic loading, not at contact
  EXPECT_GT(col_.breaks.front().time, 0.0);
}

TEST_F(ThreePointBendingTest, PresetIsThePapersNotchedBeamWithUnbondedSupportsAndPlate) {
  const CaseSpec c = ThreePointBendingPreset();
  EXPECT_EQ(c.geometry.length_mm, 140.0);
  EXPECT_EQ(c.geometry.height_mm, 30.0);
  EXPECT_EQ(c.geometry.width_mm, 30.0);
  EXPECT_EQ(c.loading.notch_mm, 10.0);
  EXPECT_EQ(c.loading.span_mm, 100.0);
  CaseSpec small = c;
  small.resolution = 0.2;
  ASSERT_TRUE(BuildThreePointBendingScene(small, &m_, &s_).ok());
  EXPECT_FALSE(m_.run_hydraulics);
  EXPECT_GT(m_.n_particles, m_.n_soil);
  for (int32_t i = 0; i < m_.n_soil; ++i) {  // no soil particle in the notch slot
    const Vec3& x = m_.position0[i];
    EXPECT_FALSE(std::abs(x.x() - 70e-3) < 1e-3 && x.z() < 10e-3);
  }
  for (int32_t k = 0; k < m_.n_bonds0(); ++k) EXPECT_EQ(m_.bond_type[k], BondType::kSoilSoil);
}

}  // namespace
}  // namespace mudcrack
