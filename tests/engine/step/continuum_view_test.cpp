// Tests for engine/src/step/continuum_view.cpp.
#include "step/observables.h"

#include <gtest/gtest.h>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {

using testing::BondsCrossingX;
using testing::BreakBond;
using testing::MakeLattice;
using testing::ShiftBeyondX;

class ContinuumViewTest : public testing::CrackLatticeTest {};

TEST_F(ContinuumViewTest, AnOpenedCutIsOpenAcrossItsBrokenBondsAndNowhereElse) {
  for (int32_t b : BondsCrossingX(m_, 20 * kH)) BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
  ShiftBeyondX(m_, &s_, 20 * kH, 2 * kH);
  CrackAnalyzer a;
  const TopView& v = a.RasterizeTopView(m_, s_);
  TopView c;
  ContinuumTopView(m_, s_, v, &c);
  EXPECT_GT(c.cracked_cells, 0);
  // the open cells are the gap between the halves' stamped discs, across the strip
  const double lo = 19.5 * kH + 1.15 * 0.75 * kH, hi = 22.5 * kH - 1.15 * 0.75 * kH;
  int64_t in_gap_cells = 0;
  for (int iy = 0; iy < c.ny; ++iy)
    for (int ix = 0; ix < c.nx; ++ix) {
      const size_t k = static_cast<size_t>(iy) * c.nx + ix;
      const double x = c.CellCentreX(ix);
      if (c.cracked[k]) {
        EXPECT_GT(x, lo - c.cell);
        EXPECT_LT(x, hi + c.cell);
      }
      if (c.in_mould[k] && x > lo + c.cell && x < hi - c.cell) {
        ++in_gap_cells;
        EXPECT_EQ(c.cracked[k], 1) << ix << "," << iy;
      }
    }
  EXPECT_GT(in_gap_cells, 0);
}

TEST_F(ContinuumViewTest, GapsBetweenBondedGrainsAreSoilAndTheSameGapsUnbondedAreOpen) {
  Model m;
  State s;
  MakeLattice(40, 6, 1, kH, 0.75 * kH, &m, &s);
  for (int32_t i = 0; i < m.n_soil; ++i) s.particles.radius[i] = 0.2 * kH;
  CrackAnalyzer a;
  TopView c;
  ContinuumTopView(m, s, a.RasterizeTopView(m, s), &c);
  EXPECT_EQ(c.cracked_cells, 0) << "every grain bonded: one continuum";
  // break every soil–soil bond: the gaps are open now (all under broken bonds' bridges)
  for (int32_t b = 0; b < m.n_bonds0(); ++b)
    if (m.bond_type[b] == BondType::kSoilSoil) BreakBond(m, &s, b, 1.0, BreakMode::kTensile);
  ContinuumTopView(m, s, a.RasterizeTopView(m, s), &c);
  EXPECT_GT(c.cracked_cells, c.mould_cells / 4);
}

}  // namespace
}  // namespace mudcrack
