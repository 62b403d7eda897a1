// Tests for engine/src/step/soil_blocks.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {

using testing::BondsCrossingX;
using testing::BreakBond;
using testing::Lattice;
using testing::MakeLattice;

class SoilBlocksTest : public testing::CrackLatticeTest {};

TEST_F(SoilBlocksTest, ChainSplitsIntoOneBlockPerCutPlusOne) {
  Model m;
  State s;
  MakeChain(10, &m, &s);
  CrackAnalysisOptions all;
  all.min_block_fraction = 0.0;
  all.min_block_grains = 0;
  CrackAnalyzer a(all);
  EXPECT_EQ(a.CountBlocks(m, s), 1);
  s.bonds.broken[2] = 1;
  s.bonds.broken[6] = 1;
  EXPECT_EQ(a.CountBlocks(m, s), 3);
  s.bonds.broken[7] = 1;  // isolates particle 7 as its own component
  EXPECT_EQ(a.CountBlocks(m, s), 4);
}

TEST_F(SoilBlocksTest, SoilBoundaryBondsDoNotJoinBlocks) {
  // two soil particles each bonded to the same boundary particle, not to each other: two blocks
  Model m;
  State s;
  m.n_soil = 2;
  m.n_particles = 3;
  m.bond_i = {0, 1};
  m.bond_j = {2, 2};
  m.bond_type = {BondType::kSoilBoundary, BondType::kSoilBoundary};
  s.bonds.broken = {0, 0};
  CrackAnalysisOptions all;
  all.min_block_fraction = 0.0;
  all.min_block_grains = 0;
  CrackAnalyzer a(all);
  EXPECT_EQ(a.CountBlocks(m, s), 2);
}

TEST_F(SoilBlocksTest, IntactLatticeIsOneBlockAndAPlanarCutMakesTwo) {
  CrackAnalyzer a;
  EXPECT_EQ(a.CountBlocks(m_, s_), 1);
  const std::vector<int32_t> cut = BondsCrossingX(m_, 20 * kH);
  ASSERT_EQ(cut.size(), 6u * 4u);
  for (size_t k = 0; k + 1 < cut.size(); ++k) BreakBond(m_, &s_, cut[k], 100.0, BreakMode::kTensile);
  EXPECT_EQ(a.CountBlocks(m_, s_), 1) << "one bond still holds the halves together";
  BreakBond(m_, &s_, cut.back(), 100.0, BreakMode::kTensile);
  EXPECT_EQ(a.CountBlocks(m_, s_), 2);
  CrackAnalyzer fresh;
  EXPECT_EQ(fresh.CountBlocks(m_, s_), 2) << "the incremental cache agrees with a fresh count";
}

TEST_F(SoilBlocksTest, DetachedGrainIsDebrisNotABlock) {
  // cut out one (top) corner particle: 480 of the 960 soil particles are in the upper half, the
  // minimum block is max(1 % = 5, 20) particles
  const int32_t corner = lat_.Soil(0, 0, lat_.nz - 1);
  for (int32_t b = 0; b < m_.n_bonds0(); ++b)
    if (m_.bond_i[b] == corner || m_.bond_j[b] == corner) BreakBond(m_, &s_, b, 1.0, BreakMode::kShear);
  CrackAnalyzer a;
  EXPECT_EQ(a.MinBlockSize(m_), 20);
  EXPECT_EQ(a.CountBlocks(m_, s_), 1);
  CrackAnalysisOptions all;
  all.min_block_fraction = 0.0;
  all.min_block_grains = 0;
  CrackAnalyzer raw(all);
  EXPECT_EQ(raw.CountBlocks(m_, s_), 2);
}

TEST_F(SoilBlocksTest, MinimumBlockIsOnePercentButAtLeastTwentyGrains) {
  Model chain, big;
  State s1, s2;
  CrackAnalyzer a;
  MakeChain(10, &chain, &s1);
  EXPECT_EQ(a.MinBlockSize(chain), 10) << "a sample smaller than 20 grains: all of it";
  MakeLattice(50, 20, 10, kH, 0.75 * kH, &big, &s2);
  CrackAnalyzer whole(WholeDepth());
  EXPECT_EQ(whole.MinBlockSize(big), 100) << "1 % of 10 000";
  EXPECT_EQ(a.NetworkSize(big), 5000) << "the upper five of ten layers";
  EXPECT_EQ(a.MinBlockSize(big), 50) << "1 % of the 5 000 in the upper half";
}

TEST_F(SoilBlocksTest, BlockNetworkIsTheUpperFractionOfTheLayerByInitialHeight) {
  // ten layers, centres 1.5 h … 10.5 h: the upper half (z0 ≥ 6 h) holds layers 5–9
  Model m;
  State s;
  const Lattice L = MakeLattice(20, 4, 10, kH, 0.75 * kH, &m, &s);
  CrackAnalyzer a;
  const std::vector<uint8_t>& net = a.Network(m);
  ASSERT_EQ(net.size(), 800u);
  EXPECT_EQ(net[L.Soil(3, 2, 4)], 0);
  EXPECT_EQ(net[L.Soil(3, 2, 5)], 1);
  EXPECT_EQ(a.NetworkSize(m), 400);
  CrackAnalysisOptions top_fifth;
  top_fifth.macro_depth_fraction = 0.2;  // z0 ≥ 10.5 h − 1.8 h = 8.7 h: layers 8 and 9 (layer 7 is at 8.5 h)
  EXPECT_EQ(CrackAnalyzer(top_fifth).NetworkSize(m), 160);
  EXPECT_EQ(CrackAnalyzer(WholeDepth()).NetworkSize(m), 800);
  // the current positions do not matter: the layer settling by 3 h changes nothing
  for (int32_t i = 0; i < m.n_soil; ++i) s.particles.x[i].z() -= 3 * kH;
  CrackAnalyzer b;
  EXPECT_EQ(b.NetworkSize(m), 400);
  EXPECT_EQ(b.CountBlocks(m, s), 1);
}

TEST_F(SoilBlocksTest, CrackThroughTheTopSeventyPercentMakesTwoBlocksButNotOverTheWholeDepth) {
  // ten layers; break every bond across x = 10 h in layers 3–9 (centres ≥ 4.5 h, the top 70 %)
  Model m;
  State s;
  MakeLattice(20, 4, 10, kH, 0.75 * kH, &m, &s);
  const std::vector<int32_t> cut = BondsCrossingXFromTheTop(m, 10 * kH, 4.5 * kH - 1e-9);
  ASSERT_EQ(cut.size(), 7u * 4u);
  for (int32_t b : cut) BreakBond(m, &s, b, 1.0, BreakMode::kTensile);
  CrackAnalyzer a;
  EXPECT_EQ(a.CountBlocks(m, s), 2) << "the upper half is cut through";
  CrackAnalyzer whole(WholeDepth());
  EXPECT_EQ(whole.CountBlocks(m, s), 1) << "the bottom three layers still hold the halves together";
  Sample sample;
  AnalyzeCracks(m, s, &sample);
  EXPECT_EQ(sample.blocks, 2);
}

TEST_F(SoilBlocksTest, CrackThroughTheTopThirtyPercentOnlyIsNoMacroCrack) {
  // layers 7–9 (centres ≥ 8.5 h) cut, layers 5 and 6 of the upper half intact
  Model m;
  State s;
  MakeLattice(20, 4, 10, kH, 0.75 * kH, &m, &s);
  const std::vector<int32_t> cut = BondsCrossingXFromTheTop(m, 10 * kH, 8.5 * kH - 1e-9);
  ASSERT_EQ(cut.size(), 3u * 4u);
  for (int32_t b : cut) BreakBond(m, &s, b, 1.0, BreakMode::kTensile);
  CrackAnalyzer a;
  EXPECT_EQ(a.CountBlocks(m, s), 1);
  EXPECT_EQ(a.CountBlocksAfterBreaks(m, s.breaks, s.breaks.size()), 1);
  CrackAnalysisOptions top_fifth;
  top_fifth.macro_depth_fraction = 0.2;  // layers 8–9 only: this shallow crack cuts them
  EXPECT_EQ(CrackAnalyzer(top_fifth).CountBlocks(m, s), 2);
}

TEST_F(SoilBlocksTest, FirstMacroCrackIsTheBreakThatCompletesTheCutThroughTheUpperHalf) {
  // a crack growing down from the surface across x = 10 h, layer by layer (4 bonds each), after
  // one unrelated break; the upper half (layers 9 … 5) is cut through after 1 + 5 × 4 breaks, the
  // whole depth after 1 + 10 × 4
  Model m;
  State s;
  const Lattice L = MakeLattice(20, 4, 10, kH, 0.75 * kH, &m, &s);
  for (int32_t b = 0; b < m.n_bonds0(); ++b)
    if (m.bond_i[b] == L.Soil(3, 1, 9) && m.bond_j[b] == L.Soil(4, 1, 9)) BreakBond(m, &s, b, 1.0, BreakMode::kShear);
  ASSERT_EQ(s.breaks.size(), 1u);
  const std::vector<int32_t> cut = BondsCrossingXFromTheTop(m, 10 * kH, 0.0);
  ASSERT_EQ(cut.size(), 10u * 4u);
  for (size_t k = 0; k < cut.size(); ++k) BreakBond(m, &s, cut[k], 2.0 + k, BreakMode::kTensile);
  const size_t upper_half = 1 + 5 * 4, whole_depth = 1 + 10 * 4;
  CrackAnalyzer a;
  EXPECT_EQ(a.CountBlocksAfterBreaks(m, s.breaks, 0), 1);
  EXPECT_EQ(a.CountBlocksAfterBreaks(m, s.breaks, upper_half - 1), 1);
  EXPECT_EQ(a.CountBlocksAfterBreaks(m, s.breaks, upper_half), 2);
  const size_t k = a.FirstBreakRaisingBlocks(m, s.breaks, 0, s.breaks.size(), 1);
  EXPECT_EQ(k, upper_half);
  EXPECT_NEAR(m.position0[s.breaks[k - 1].i].z(), 6.5 * kH, 1e-12) << "completed in the deepest layer of the upper half";
  CrackAnalyzer whole(WholeDepth());
  EXPECT_EQ(whole.FirstBreakRaisingBlocks(m, s.breaks, 0, s.breaks.size(), 1), whole_depth);
}

TEST_F(SoilBlocksTest, FirstBreakRaisingBlocksIsTheBondThatCompletesTheCut) {
  // first some breaks that disconnect nothing (vertical bonds in the middle of the left half) ...
  int n_before = 0;
  for (int32_t b = 0; b < m_.n_bonds0() && n_before < 7; ++b) {
    const Vec3 d = m_.position0[m_.bond_j[b]] - m_.position0[m_.bond_i[b]];
    if (m_.bond_type[b] == BondType::kSoilSoil && d.z() > 0 && m_.position0[m_.bond_i[b]].x() > 5 * kH &&
        m_.position0[m_.bond_i[b]].x() < 15 * kH) {
      BreakBond(m_, &s_, b, 10.0 + n_before, BreakMode::kMixed);
      ++n_before;
    }
  }
  // ... then the cut, then more breaks after it
  const std::vector<int32_t> cut = BondsCrossingX(m_, 30 * kH);
  for (int32_t b : cut) BreakBond(m_, &s_, b, 50.0, BreakMode::kTensile);
  const size_t completed = s_.breaks.size();  // the cut is complete after this many breaks
  for (int32_t b : BondsCrossingX(m_, 35 * kH)) BreakBond(m_, &s_, b, 60.0, BreakMode::kTensile);
  CrackAnalyzer a;
  EXPECT_EQ(a.CountBlocksAfterBreaks(m_, s_.breaks, 0), 1);
  EXPECT_EQ(a.CountBlocksAfterBreaks(m_, s_.breaks, completed - 1), 1);
  EXPECT_EQ(a.CountBlocksAfterBreaks(m_, s_.breaks, completed), 2);
  EXPECT_EQ(a.CountBlocksAfterBreaks(m_, s_.breaks, s_.breaks.size()), 3);
  EXPECT_EQ(a.FirstBreakRaisingBlocks(m_, s_.breaks, 0, s_.breaks.size(), 1), completed);
  EXPECT_EQ(a.FirstBreakRaisingBlocks(m_, s_.breaks, completed, s_.breaks.size(), 2), s_.breaks.size());
}

}  // namespace
}  // namespace mudcrack
