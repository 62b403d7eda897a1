// Tests for engine/src/step/top_view.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {

using testing::BondsCrossingX;
using testing::BreakBond;
using testing::MakeLattice;
using testing::ShiftBeyondX;

class TopViewTest : public testing::CrackLatticeTest {};

TEST_F(TopViewTest, IntactTopViewHasNoCracks) {
  CrackAnalyzer a;
  const TopView& v = a.RasterizeTopView(m_, s_);
  EXPECT_GT(v.mould_cells, 1000);
  EXPECT_EQ(v.cracked_cells, 0);
  // a closed cut (bonds broken, nothing moved) is invisible from above
  for (int32_t b : BondsCrossingX(m_, 20 * kH)) BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
  EXPECT_EQ(a.RasterizeTopView(m_, s_).cracked_cells, 0);
}

TEST_F(TopViewTest, OpenedCutGivesTheGapsShareOfTheTopArea) {
  for (int32_t b : BondsCrossingX(m_, 20 * kH)) BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
  const double gap = 2.0 * kH;
  ShiftBeyondX(m_, &s_, 20 * kH, gap);
  Sample sample;
  CrackAnalyzer a;
  a.Analyze(m_, s_, &sample);
  // uncovered width between the halves' stamped discs (radius 1.15 × 0.75 h on either side)
  const double r_stamp = 1.15 * 0.75 * kH;
  const double width = (20.5 * kH + gap - r_stamp) - (19.5 * kH + r_stamp);
  const double expected = width / (40 * kH);
  const TopView& v = a.RasterizeTopView(m_, s_);
  EXPECT_NEAR(sample.crack_intensity, expected, v.cell / (40 * kH));
  EXPECT_GT(sample.crack_intensity, 0.0);
  // every cracked cell lies in the gap
  for (int iy = 0; iy < v.ny; ++iy)
    for (int ix = 0; ix < v.nx; ++ix)
      if (v.cracked[static_cast<size_t>(iy) * v.nx + ix]) {
        EXPECT_GT(v.CellCentreX(ix), 19.5 * kH + r_stamp - v.cell);
        EXPECT_LT(v.CellCentreX(ix), 20.5 * kH + gap - r_stamp + v.cell);
      }
}

TEST_F(TopViewTest, CrackOpenAboveAnIntactBottomLayerIsSeenWhenDeep) {
  // five layers; open the top four: looking into the gap one sees the bottom layer 4 h = 5.3 r deep
  Model m;
  State s;
  MakeLattice(40, 6, 5, kH, 0.75 * kH, &m, &s);
  for (int32_t i = 0; i < m.n_soil; ++i)
    if (m.position0[i].x() > 20 * kH && m.position0[i].z() > 2 * kH) s.particles.x[i].x() += 2 * kH;
  CrackAnalyzer a;
  EXPECT_GT(a.RasterizeTopView(m, s).cracked_cells, 0);
  // a shallow step (the top two layers opened, depth 2 h = 2.7 r < 4 r) is not a crack
  State shallow = s;
  shallow.particles.x = m.position0;
  for (int32_t i = 0; i < m.n_soil; ++i)
    if (m.position0[i].x() > 20 * kH && m.position0[i].z() > 4 * kH) shallow.particles.x[i].x() += 2 * kH;
  CrackAnalyzer b;
  EXPECT_EQ(b.RasterizeTopView(m, shallow).cracked_cells, 0);
}

TEST_F(TopViewTest, GapsNarrowerThanThreeCellsAreNotCracks) {
  // open the cut by just enough for a gap of ~2 cells: a candidate stripe, removed by the opening
  for (int32_t b : BondsCrossingX(m_, 20 * kH)) BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
  CrackAnalyzer probe;
  const double cell = probe.RasterizeTopView(m_, s_).cell;
  const double r_stamp = 1.15 * 0.75 * kH;
  ShiftBeyondX(m_, &s_, 20 * kH, 2 * r_stamp - kH + 2.0 * cell);
  CrackAnalyzer a;
  EXPECT_EQ(a.RasterizeTopView(m_, s_).cracked_cells, 0);
  CrackAnalysisOptions raw;
  raw.crack_opening_cells = 0;
  CrackAnalyzer b(raw);
  EXPECT_GT(b.RasterizeTopView(m_, s_).cracked_cells, 0);
}

TEST_F(TopViewTest, TwoDimensionalSliceUsesTheTopLine) {
  // a 2D slice: 40 × 4 discs in x–z, cut and opened at x = 20 h
  Model m;
  State s;
  MakeLattice(40, 1, 4, kH, 0.75 * kH, &m, &s);
  m.dimension = 2;
  for (Vec3& p : m.position0) p.y() = 0;
  s.particles.x = m.position0;
  m.box_lo = Vec3(0, 0, kH);
  m.box_hi = Vec3(40 * kH, 0, 5 * kH);
  CrackAnalyzer a;
  EXPECT_EQ(a.RasterizeTopView(m, s).ny, 1);
  EXPECT_EQ(a.RasterizeTopView(m, s).cracked_cells, 0);
  for (int32_t b : BondsCrossingX(m, 20 * kH)) BreakBond(m, &s, b, 1.0, BreakMode::kTensile);
  ShiftBeyondX(m, &s, 20 * kH, 2 * kH);
  Sample sample;
  a.Analyze(m, s, &sample);
  const double r_stamp = 1.15 * 0.75 * kH;
  EXPECT_NEAR(sample.crack_intensity, (kH + 2 * kH - 2 * r_stamp) / (40 * kH), a.RasterizeTopView(m, s).cell / (40 * kH));
  EXPECT_EQ(sample.blocks, 2);
}

}  // namespace
}  // namespace mudcrack
