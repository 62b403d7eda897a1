// Tests for engine/src/step/microcracks.cpp.
#include "step/crack_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {

using testing::BreakBond;

class MicrocracksTest : public testing::CrackLatticeTest {};

TEST_F(MicrocracksTest, BreakModeCutsTheModeAngleAtThirtyAndSixtyDegrees) {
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

TEST_F(MicrocracksTest, ModeLimitsSitWhereTheHeaderSaysOnThePapersYieldSurface) {
  // undamaged surface, tanφ = 0.5, σs0 = σt0 = 1: τ² = (1 − σ_n/2)² − 1/4
  auto angle_at = [](double sn) { return std::atan2(std::sqrt((1 - 0.5 * sn) * (1 - 0.5 * sn) - 0.25), sn); };
  EXPECT_EQ(ClassifyBreakMode(angle_at(0.72)), BreakMode::kTensile);
  EXPECT_EQ(ClassifyBreakMode(angle_at(0.70)), BreakMode::kMixed);
  EXPECT_EQ(ClassifyBreakMode(angle_at(0.38)), BreakMode::kMixed);
  EXPECT_EQ(ClassifyBreakMode(angle_at(0.36)), BreakMode::kShear);
  EXPECT_EQ(ClassifyBreakMode(angle_at(-1.0)), BreakMode::kShear);
}

TEST_F(MicrocracksTest, TallyCountsByTypeAndModeAndClassifiesUnlabelledBreaks) {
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

}  // namespace
}  // namespace mudcrack
