// Tests for engine/src/scenes/three_point_bending.cpp (slow: the 3D beam).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "driver/run_context.h"
#include "recording_observer.h"
#include "scenes/scenes.h"

namespace mudcrack {
namespace {

class ThreePointBendingSlowTest : public ::testing::Test {};

TEST_F(ThreePointBendingSlowTest, SphereBeamCracksFromTheNotchTipUpward) {
  // the 3D beam at resolution 0.3 (radii 1.5–2.3 mm, ~3k spheres)
  CaseSpec c = ThreePointBendingPreset();
  c.resolution = 0.3;
  // past the peak (10.2 N at 1.57 mm with the build of 0b3c12e; the 1.2 mm this test once used no longer
  // reach it, and the beam then had 2 breaks)
  c.loading.max_displacement_mm = 2.4;
  c.loading.rate_mm_per_s = 25.0;
  Model m;
  State s;
  ASSERT_TRUE(BuildThreePointBendingScene(c, &m, &s).ok());
  RecordingObserver col;
  RunContext ctx;
  ctx.observers.push_back(&col);
  ASSERT_TRUE(RunLoading(m, s, ctx).ok());
  const double xc = 70e-3, notch = 10e-3, rmax = 0.7e-3 / 0.3;
  ASSERT_GE(col.breaks.size(), 10u);
  double peak = 0.0;
  for (const Sample& smp : col.samples) peak = std::max(peak, smp.load);
  // the first tenth of the tensile breaks sit at the notch tip, and the crack then climbs (the plate
  // may crush a bond under it first: a mixed-mode break at the top, not the flexural crack)
  std::vector<const BreakEvent*> tensile;
  for (const BreakEvent& e : col.breaks)
    if (e.mode == BreakMode::kTensile) tensile.push_back(&e);
  ASSERT_GE(tensile.size(), 10u);
  const size_t early = std::max<size_t>(1, tensile.size() / 10);
  for (size_t k = 0; k < early; ++k) {
    EXPECT_LT(std::abs(tensile[k]->position.x() - xc), 3.0 * rmax) << k;
    EXPECT_LT(tensile[k]->position.z(), notch + 3.0 * rmax) << k;
  }
  double zmax = 0.0;
  int central = 0;
  for (const BreakEvent& e : col.breaks) {
    zmax = std::max(zmax, e.position.z());
    central += std::abs(e.position.x() - xc) < 4.0 * rmax;
  }
  EXPECT_GT(zmax, notch + 5e-3);
  EXPECT_GE(central, 0.8 * col.breaks.size());
  EXPECT_LT(col.samples.back().load, 0.6 * peak);
}

}  // namespace
}  // namespace mudcrack
