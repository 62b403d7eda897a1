// Tests for engine/src/step/crack_pattern.cpp, on hand-drawn top views whose pattern is known.
#include "step/observables.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace mudcrack {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A top view of nx × ny cells of `cell` metres with the mould [0, nx cell] × [0, ny cell] (or the
// inscribed circle), cracked where `cut(x, y)` says so.
TopView Draw(int nx, int ny, double cell, bool circular, const std::function<bool(double, double)>& cut) {
  TopView v;
  v.nx = nx;
  v.ny = ny;
  v.cell = cell;
  v.lo_x = v.lo_y = 0.0;
  v.hi_x = nx * cell;
  v.hi_y = ny * cell;
  v.circular = circular;
  v.cx = 0.5 * v.hi_x;
  v.cy = 0.5 * v.hi_y;
  v.radius = 0.5 * std::min(v.hi_x, v.hi_y);
  const size_t n = static_cast<size_t>(nx) * ny;
  v.in_mould.assign(n, 0);
  v.cracked.assign(n, 0);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double x = v.CellCentreX(ix), y = v.CellCentreY(iy);
      const size_t c = static_cast<size_t>(iy) * nx + ix;
      v.in_mould[c] = !circular || std::hypot(x - v.cx, y - v.cy) <= v.radius;
      v.cracked[c] = v.in_mould[c] && cut(x, y);
      v.mould_cells += v.in_mould[c];
      v.cracked_cells += v.cracked[c];
    }
  return v;
}

// Distance from (x, y) to the segment from (ax, ay) to (bx, by).
double ToSegment(double x, double y, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double t = std::clamp(((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(x - ax - t * dx, y - ay - t * dy);
}

TEST(CrackPattern, CountsTwoCracksInACutStripWithTheirSpacingOrientationAndWidth) {
  // a 200 × 20 mm strip of 1 mm cells, cut straight across 3 mm wide at x = 60 and 140 mm
  const double mm = 1e-3;
  const TopView v = Draw(200, 20, mm, false, [&](double x, double) {
    return std::abs(x - 60.5 * mm) < 1.6 * mm || std::abs(x - 140.5 * mm) < 1.6 * mm;
  });
  CrackPattern p;
  MeasureCrackPattern(v, CrackPatternOptions(), 10, true, &p);
  EXPECT_TRUE(p.strip);
  EXPECT_FALSE(p.long_axis_y);
  ASSERT_EQ(p.cracks.size(), 2u);
  EXPECT_NEAR(p.cracks[0].position, 60.5 * mm, 1e-12);
  EXPECT_NEAR(p.cracks[1].position, 140.5 * mm, 1e-12);
  ASSERT_EQ(p.spacing.size(), 1u);
  EXPECT_NEAR(p.spacing[0], 80 * mm, 1e-12);
  for (const StripCrack& c : p.cracks) {
    EXPECT_NEAR(c.angle_deg, 90.0, 1e-9);
    EXPECT_NEAR(c.width, 3 * mm, 1e-12);
  }
  // three soil cells of 59, 77 and 58 mm × 20 mm (cells 0–58, 62–138, 142–199)
  ASSERT_EQ(p.cell_area.size(), 3u);
  EXPECT_NEAR(p.cell_area[0], 77 * 20 * mm * mm, 1e-12);
  EXPECT_NEAR(p.cell_area[1], 59 * 20 * mm * mm, 1e-12);
  EXPECT_NEAR(p.cell_area[2], 58 * 20 * mm * mm, 1e-12);
  // 2A/P: two 3 × 20 mm bands with 40 mm of edge each
  EXPECT_NEAR(p.mean_width, 3 * mm, 1e-12);
  EXPECT_EQ(p.junctions, 0);
}

TEST(CrackPattern, AnObliqueCutHasItsAngleAndItsPerpendicularWidth) {
  // a band 4 mm wide (perpendicular) at 45° to the strip's axis, through (100, 20) mm
  const double mm = 0.5e-3;  // 0.5 mm cells
  const double s = std::sqrt(0.5);
  const TopView v = Draw(400, 40, mm, false, [&](double x, double y) {
    return std::abs(((x - 100 * mm) - (y - 20 * mm)) * s) < 4 * mm;  // band half-width 4 cells = 2 mm
  });
  CrackPattern p;
  MeasureCrackPattern(v, CrackPatternOptions(), 10, false, &p);
  ASSERT_EQ(p.cracks.size(), 1u);
  EXPECT_NEAR(p.cracks[0].angle_deg, 45.0, 1.5);
  EXPECT_NEAR(p.cracks[0].width, 8 * mm, 1.5 * mm);  // one cell of raster error
  EXPECT_NEAR(p.cracks[0].position, 100 * mm, 1.0 * mm);
}

TEST(CrackPattern, GapsAtTheEndWallsAndAShortNotchAreNotCrossingCracks) {
  const double mm = 1e-3;
  const TopView v = Draw(200, 20, mm, false, [&](double x, double y) {
    return x < 2 * mm || x > 198 * mm || (std::abs(x - 100.5 * mm) < 1.6 * mm && y > 12 * mm);
  });
  CrackPattern p;
  MeasureCrackPattern(v, CrackPatternOptions(), 10, false, &p);
  EXPECT_TRUE(p.cracks.empty());
  EXPECT_EQ(p.cell_area.size(), 1u);
}

TEST(CrackPattern, ACrossCutDiscHasFourCellsAndFourRightAngles) {
  // a Ø200-cell disc cut by two perpendicular 3-cell bands through its centre
  const double cell = 1e-3;
  const TopView v = Draw(201, 201, cell, true, [&](double x, double y) {
    return std::abs(x - 100.5 * cell) < 1.6 * cell || std::abs(y - 100.5 * cell) < 1.6 * cell;
  });
  CrackPattern p;
  MeasureCrackPattern(v, CrackPatternOptions(), 30, true, &p);
  EXPECT_FALSE(p.strip);
  ASSERT_EQ(p.cell_area.size(), 4u);
  const double quarter = 0.25 * v.mould_cells * cell * cell;
  for (double a : p.cell_area) EXPECT_NEAR(a, quarter, 0.05 * quarter);
  EXPECT_EQ(p.junctions, 1);
  ASSERT_EQ(p.intersection_angles_deg.size(), 4u);
  for (double a : p.intersection_angles_deg) EXPECT_NEAR(a, 90.0, 5.0);
  EXPECT_NEAR(p.mean_width, 3 * cell, 0.2 * cell);
}

TEST(CrackPattern, AThreeWayJunctionHasThreeAnglesOf120Degrees) {
  const double cell = 1e-3;
  const double c = 100.5 * cell, len = 110 * cell;  // to beyond the disc's edge
  const TopView v = Draw(201, 201, cell, true, [&](double x, double y) {
    bool on = false;
    for (double deg : {90.0, 210.0, 330.0}) {
      const double t = deg * kPi / 180.0;
      on = on || ToSegment(x, y, c, c, c + len * std::cos(t), c + len * std::sin(t)) < 1.6 * cell;
    }
    return on;
  });
  CrackPattern p;
  MeasureCrackPattern(v, CrackPatternOptions(), 30, true, &p);
  EXPECT_EQ(p.cell_area.size(), 3u);
  EXPECT_EQ(p.junctions, 1);
  ASSERT_EQ(p.intersection_angles_deg.size(), 3u);
  for (double a : p.intersection_angles_deg) EXPECT_NEAR(a, 120.0, 5.0);
}

TEST(CrackPattern, ATJunctionHasTwoRightAnglesAndAStraightOne) {
  const double cell = 1e-3;
  const TopView v = Draw(201, 201, cell, true, [&](double x, double y) {
    return std::abs(y - 100.5 * cell) < 1.6 * cell || (std::abs(x - 100.5 * cell) < 1.6 * cell && y > 100 * cell);
  });
  CrackPattern p;
  MeasureCrackPattern(v, CrackPatternOptions(), 30, true, &p);
  EXPECT_EQ(p.cell_area.size(), 3u);
  EXPECT_EQ(p.junctions, 1);
  std::vector<double> a = p.intersection_angles_deg;
  ASSERT_EQ(a.size(), 3u);
  std::sort(a.begin(), a.end());
  EXPECT_NEAR(a[0], 90.0, 5.0);
  EXPECT_NEAR(a[1], 90.0, 5.0);
  EXPECT_NEAR(a[2], 180.0, 5.0);
}

TEST(CrackPattern, CrumbsBelowTheMinimumCellAreaAreNotCells) {
  // a 200 × 200 square with a ring-shaped crack around a 4 × 4-cell crumb: the crumb is 0.04 % of the area
  const double cell = 1e-3;
  const TopView v = Draw(200, 200, cell, false, [&](double x, double y) {
    const double d = std::max(std::abs(x - 100 * cell), std::abs(y - 100 * cell));
    return d > 2 * cell && d < 4 * cell;
  });
  CrackPattern p;
  MeasureCrackPattern(v, CrackPatternOptions(), 30, false, &p);
  EXPECT_FALSE(p.strip);
  EXPECT_EQ(p.cell_area.size(), 1u);
}

}  // namespace
}  // namespace mudcrack
