// Tests for engine/src/step/crack_analysis.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../io/lattice_sample.h"

namespace mudcrack {
namespace {

using testing::BondsCrossingX;
using testing::BreakBond;
using testing::Lattice;
using testing::MakeLattice;
using testing::ShiftBeyondX;

class CrackAnalysisTest : public ::testing::Test {
 protected:
  static constexpr double kH = 1e-3;  // lattice spacing [m]
  void SetUp() override { lat_ = MakeLattice(40, 6, 4, kH, 0.75 * kH, &m_, &s_); }
  // A chain of n soil particles along x, bonded to their neighbours (no boundary).
  static void MakeChain(int n, Model* m, State* s) {
    m->n_soil = m->n_particles = n;
    m->radius0.assign(n, 0.5 * kH);
    m->position0.clear();
    for (int i = 0; i < n; ++i) m->position0.emplace_back(i * kH, 0, 0);
    for (int i = 0; i + 1 < n; ++i) {
      m->bond_i.push_back(i);
      m->bond_j.push_back(i + 1);
      m->bond_type.push_back(BondType::kSoilSoil);
    }
    s->bonds.broken.assign(n - 1, 0);
    s->particles.x = m->position0;
    s->particles.radius = m->radius0;
  }
  // The soil–soil bonds crossing the plane x = x_cut between particles whose initial centre is at
  // or above z_min, the highest layer first (a crack growing down from the surface).
  static std::vector<int32_t> BondsCrossingXFromTheTop(const Model& m, double x_cut, double z_min) {
    std::vector<int32_t> out;
    for (int32_t b : BondsCrossingX(m, x_cut))
      if (m.position0[m.bond_i[b]].z() >= z_min && m.position0[m.bond_j[b]].z() >= z_min) out.push_back(b);
    std::stable_sort(out.begin(), out.end(), [&](int32_t a, int32_t b) {
      return m.position0[m.bond_i[a]].z() > m.position0[m.bond_i[b]].z();
    });
    return out;
  }
  // An analyzer whose block network is the whole depth (the definition before macro_depth_fraction).
  static CrackAnalysisOptions WholeDepth() {
    CrackAnalysisOptions o;
    o.macro_depth_fraction = 1.0;
    return o;
  }
  Model m_;
  State s_;
  Lattice lat_;
};

TEST_F(CrackAnalysisTest, BreakModeCutsTheModeAngleAtThirtyAndSixtyDegrees) {
  const double deg = M_PI / 180.0;
  EXPECT_EQ(ClassifyBreakMode(0.0), BreakMode::kTensile);
  EXPECT_EQ(ClassifyBreakMode(29.9 * deg), BreakMode::kTensile);
  EXPECT_EQ(ClassifyBreakMode(30.1 * deg), BreakMode::kMixed);
  EXPECT_EQ(ClassifyBreakMode(45.0 * deg), BreakMode::kMixed);
  EXPECT_EQ(ClassifyBreakMode(59.9 * deg), BreakMode::kMixed);
  EXPECT_EQ(ClassifyBreakMode(60.1 * deg), BreakMode::kShear);
  EXPECT_EQ(ClassifyBreakMode(90.0 * deg), BreakMode::kShear);
  EXPECT_EQ(ClassifyBreakMode(150.0 * deg), BreakMode::kShear);  // shear under compression
  EXPECT_EQ(ClassifyBreakMode(M_PI), BreakMode::kShear);
  EXPECT_EQ(ClassifyBreakMode(-0.1), BreakMode::kNone);
  EXPECT_EQ(ClassifyBreakMode(std::nan("")), BreakMode::kNone);
}

TEST_F(CrackAnalysisTest, ModeLimitsSitWhereTheHeaderSaysOnThePapersYieldSurface) {
  // undamaged surface, tanφ = 0.5, σs0 = σt0 = 1: τ² = (1 − σ_n/2)² − 1/4
  auto angle_at = [](double sn) { return std::atan2(std::sqrt((1 - 0.5 * sn) * (1 - 0.5 * sn) - 0.25), sn); };
  EXPECT_EQ(ClassifyBreakMode(angle_at(0.72)), BreakMode::kTensile);
  EXPECT_EQ(ClassifyBreakMode(angle_at(0.70)), BreakMode::kMixed);
  EXPECT_EQ(ClassifyBreakMode(angle_at(0.38)), BreakMode::kMixed);
  EXPECT_EQ(ClassifyBreakMode(angle_at(0.36)), BreakMode::kShear);
  EXPECT_EQ(ClassifyBreakMode(angle_at(-1.0)), BreakMode::kShear);
}

TEST_F(CrackAnalysisTest, ChainSplitsIntoOneBlockPerCutPlusOne) {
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

TEST_F(CrackAnalysisTest, SoilBoundaryBondsDoNotJoinBlocks) {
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

TEST_F(CrackAnalysisTest, IntactLatticeIsOneBlockAndAPlanarCutMakesTwo) {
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

TEST_F(CrackAnalysisTest, DetachedGrainIsDebrisNotABlock) {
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

TEST_F(CrackAnalysisTest, MinimumBlockIsOnePercentButAtLeastTwentyGrains) {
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

TEST_F(CrackAnalysisTest, BlockNetworkIsTheUpperFractionOfTheLayerByInitialHeight) {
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

TEST_F(CrackAnalysisTest, CrackThroughTheTopSeventyPercentMakesTwoBlocksButNotOverTheWholeDepth) {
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

TEST_F(CrackAnalysisTest, CrackThroughTheTopThirtyPercentOnlyIsNoMacroCrack) {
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

TEST_F(CrackAnalysisTest, FirstMacroCrackIsTheBreakThatCompletesTheCutThroughTheUpperHalf) {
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

TEST_F(CrackAnalysisTest, FirstBreakRaisingBlocksIsTheBondThatCompletesTheCut) {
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

TEST_F(CrackAnalysisTest, TallyCountsByTypeAndModeAndClassifiesUnlabelledBreaks) {
  CrackAnalyzer a;
  int32_t ss = -1, sb = -1, ss2 = -1;
  for (int32_t b = 0; b < m_.n_bonds0(); ++b) {
    if (m_.bond_type[b] == BondType::kSoilBoundary && sb < 0) sb = b;
    if (m_.bond_type[b] == BondType::kSoilSoil && ss < 0) ss = b;
    else if (m_.bond_type[b] == BondType::kSoilSoil && ss2 < 0) ss2 = b;
  }
  BreakBond(m_, &s_, ss, 1.0, BreakMode::kTensile);
  BreakBond(m_, &s_, sb, 2.0, BreakMode::kShear);
  EXPECT_EQ(a.TallyBreaks(s_).Total(), 2);
  // a break the producer did not label: classified from its bond's mode angle (here shear under
  // compression); one whose bond never yielded stays unclassified
  s_.bonds.plastic_n[ss2] = 1e-7;
  s_.bonds.plastic_s[ss2] = 5e-6;
  s_.bonds.mode_angle[ss2] = 2.0;
  BreakBond(m_, &s_, ss2, 3.0, BreakMode::kNone);
  BreakEvent never_yielded = s_.breaks.back();
  never_yielded.bond = sb;
  never_yielded.mode = BreakMode::kNone;
  EXPECT_EQ(EffectiveBreakMode(s_, never_yielded), BreakMode::kNone);
  const MicrocrackTally& t = a.TallyBreaks(s_);
  EXPECT_EQ(t.ByType(BondType::kSoilSoil), 2);
  EXPECT_EQ(t.ByType(BondType::kSoilBoundary), 1);
  EXPECT_EQ(t.At(BondType::kSoilSoil, BreakMode::kTensile), 1);
  EXPECT_EQ(t.At(BondType::kSoilSoil, BreakMode::kShear), 1);
  EXPECT_EQ(t.At(BondType::kSoilBoundary, BreakMode::kShear), 1);
  EXPECT_EQ(t.ByMode(BreakMode::kNone), 0);
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_EQ(sample.microcracks_soil_soil, s_.counters.broken_soil_soil);
  EXPECT_EQ(sample.microcracks_soil_boundary, s_.counters.broken_soil_boundary);
}

TEST_F(CrackAnalysisTest, IntactTopViewHasNoCracks) {
  CrackAnalyzer a;
  const TopView& v = a.RasterizeTopView(m_, s_);
  EXPECT_GT(v.mould_cells, 1000);
  EXPECT_EQ(v.cracked_cells, 0);
  // a closed cut (bonds broken, nothing moved) is invisible from above
  for (int32_t b : BondsCrossingX(m_, 20 * kH)) BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
  EXPECT_EQ(a.RasterizeTopView(m_, s_).cracked_cells, 0);
}

TEST_F(CrackAnalysisTest, OpenedCutGivesTheGapsShareOfTheTopArea) {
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

TEST_F(CrackAnalysisTest, CrackOpenAboveAnIntactBottomLayerIsSeenWhenDeep) {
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

TEST_F(CrackAnalysisTest, GapsNarrowerThanThreeCellsAreNotCracks) {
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

TEST_F(CrackAnalysisTest, WaterContentOfTopAndBottomHalvesByInitialHeight) {
  // dry the top two layers (initial z above mid-height) to half their water
  const double gs = m_.soil.specific_gravity;
  const double w0 = s_.hydraulics.water[0] / (gs * m_.solid_volume[0]);
  for (int32_t i = 0; i < m_.n_soil; ++i)
    if (m_.position0[i].z() > 3 * kH) s_.hydraulics.water[i] *= 0.5;
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_NEAR(w0, 1.6, 1e-12);
  EXPECT_NEAR(sample.w_top, 0.8, 1e-12);
  EXPECT_NEAR(sample.w_bottom, 1.6, 1e-12);
  EXPECT_NEAR(sample.w_mean, 1.2, 1e-12);
}

TEST_F(CrackAnalysisTest, TensionStatisticsCountIntactBondsOnly) {
  // four bonds: two in tension (1 N, 3 N), one in compression (2 N), one broken in tension
  for (int32_t b = 0; b < 4; ++b) s_.bonds.normal_stress[b] = (b == 2) ? -1e3 : 1e3;
  const double fn[4] = {1.0, 3.0, 2.0, 10.0};
  for (int32_t b = 0; b < 4; ++b)
    s_.bonds.force[b] = (b == 2 ? -fn[b] : fn[b]) * s_.bonds.normal[b];
  BreakBond(m_, &s_, 3, 1.0, BreakMode::kTensile);
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  const double intact = m_.n_bonds0() - 1;
  EXPECT_NEAR(sample.tension_fraction, 2.0 / intact, 1e-15);
  EXPECT_NEAR(sample.mean_tensile_force, 2.0, 1e-12);
  EXPECT_NEAR(sample.mean_compressive_force, 2.0, 1e-12);
}

TEST_F(CrackAnalysisTest, CurlingIsTheEdgesRiseOverTheCentre) {
  Sample sample;
  // a rigid lift of the whole layer is no curling
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.x[i].z() += 0.3 * kH;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_NEAR(sample.curling, 0.0, 1e-15);
  // raise the ends (the outer 10 % of the half-length at either end) by 0.5 mm more
  for (int32_t i = 0; i < m_.n_soil; ++i)
    if (std::abs(m_.position0[i].x() - 20 * kH) >= 0.9 * 20 * kH) s_.particles.x[i].z() += 0.5e-3;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_NEAR(sample.curling, 0.5e-3, 1e-12);
}

TEST_F(CrackAnalysisTest, EvaporationTotalsAreCopiedFromTheState) {
  s_.hydraulics.evaporated = 1.25e-6;
  s_.hydraulics.shortfall = 2.5e-8;
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_EQ(sample.evaporated, 1.25e-6);
  EXPECT_EQ(sample.evaporation_shortfall, 2.5e-8);
}

TEST_F(CrackAnalysisTest, TwoDimensionalSliceUsesTheTopLine) {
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
