// Tests for engine/src/step/force_fabric.cpp.
#include "step/observables.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {

using testing::BondsCrossingX;
using testing::BreakBond;

TEST(ForceFabric, BondsAlongXInTensionAndAlongYInCompressionGiveThoseAxes) {
  const std::vector<Vec3> n = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)};
  const std::vector<double> f = {2.0, 1.0, -3.0, -0.5};
  ForceFabric t, c;
  FabricOf(n, f, false, &t, &c);
  EXPECT_EQ(t.bonds, 2);
  EXPECT_EQ(c.bonds, 2);
  EXPECT_DOUBLE_EQ(t.fraction, 0.5);
  EXPECT_DOUBLE_EQ(t.mean_force, 1.5);
  EXPECT_DOUBLE_EQ(c.mean_force, 1.75);
  EXPECT_DOUBLE_EQ(t.tensor[0], 1.0);  // F_xx: every tensile force along x
  EXPECT_DOUBLE_EQ(t.tensor[1], 0.0);
  EXPECT_DOUBLE_EQ(c.tensor[1], 1.0);  // F_yy
  EXPECT_DOUBLE_EQ(t.anisotropy, 1.0);
  EXPECT_DOUBLE_EQ(c.anisotropy, 1.0);
  EXPECT_NEAR(t.angle_deg, 0.0, 1e-12);
  EXPECT_NEAR(c.angle_deg, 90.0, 1e-12);
}

TEST(ForceFabric, UnequalForcesOnTwoAxesGiveTheForceWeightedAnisotropy) {
  // 2 N along x, 1 N along y: F = diag(2/3, 1/3), anisotropy (2/3 − 1/3)/(2/3 + 1/3) = 1/3, axis x
  ForceFabric t, c;
  FabricOf({Vec3(1, 0, 0), Vec3(0, 1, 0)}, {2.0, 1.0}, false, &t, &c);
  EXPECT_NEAR(t.anisotropy, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(t.angle_deg, 0.0, 1e-12);
  EXPECT_EQ(c.bonds, 0);
  EXPECT_DOUBLE_EQ(c.anisotropy, 0.0);
  // equal forces along x and y: isotropic in the plane
  FabricOf({Vec3(1, 0, 0), Vec3(0, 1, 0)}, {1.0, 1.0}, false, &t, &c);
  EXPECT_NEAR(t.anisotropy, 0.0, 1e-15);
}

TEST(ForceFabric, DiagonalBondsGiveTheirDirectionAndVerticalOnesDoNotCountInThePlane) {
  const double s = std::sqrt(0.5);
  ForceFabric t, c;
  FabricOf({Vec3(s, s, 0), Vec3(-s, -s, 0), Vec3(0, 0, 1)}, {1.0, 1.0, 2.0}, false, &t, &c);
  EXPECT_NEAR(t.angle_deg, 45.0, 1e-9);
  EXPECT_NEAR(t.anisotropy, 1.0, 1e-12);
  EXPECT_NEAR(t.tensor[2], 0.5, 1e-15);  // F_zz: half of Σ|f|
  FabricOf({Vec3(s, -s, 0)}, {-1.0}, false, &t, &c);
  EXPECT_NEAR(c.angle_deg, -45.0, 1e-9);
  // a 2D slice uses the x–z plane: a vertical bond lies at 90°
  FabricOf({Vec3(0, 0, 1)}, {1.0}, true, &t, &c);
  EXPECT_NEAR(t.angle_deg, 90.0, 1e-12);
  EXPECT_NEAR(t.anisotropy, 1.0, 1e-12);
}

class ForceNetworkTest : public testing::CrackLatticeTest {
 protected:
  // x bonds in tension (1 N), y bonds in compression (2 N), z bonds unloaded
  void LoadLattice() {
    for (int32_t b = 0; b < m_.n_bonds0(); ++b) {
      const Vec3& n = s_.bonds.normal[b];
      const double f = std::abs(n.x()) > 0.5 ? 1.0 : (std::abs(n.y()) > 0.5 ? -2.0 : 0.0);
      s_.bonds.normal_stress[b] = f * 1e3;
      s_.bonds.force[b] = f * n;
    }
  }
};

TEST_F(ForceNetworkTest, LatticeWithXTensionAndYCompressionHasThoseFabrics) {
  LoadLattice();
  ForceNetwork net;
  MeasureForceNetwork(m_, s_, DefaultLipDistance(m_), &net);
  // soil–soil bonds of a 40 × 6 × 4 lattice: 39·6·4 along x, 40·5·4 along y, 40·6·3 along z
  EXPECT_EQ(net.all.intact, 39 * 6 * 4 + 40 * 5 * 4 + 40 * 6 * 3);
  EXPECT_EQ(net.all.tension.bonds, 39 * 6 * 4);
  EXPECT_EQ(net.all.compression.bonds, 40 * 5 * 4);
  EXPECT_NEAR(net.all.tension.angle_deg, 0.0, 1e-12);
  EXPECT_NEAR(net.all.compression.angle_deg, 90.0, 1e-12);
  EXPECT_NEAR(net.all.tension.anisotropy, 1.0, 1e-12);
  EXPECT_NEAR(net.all.compression.anisotropy, 1.0, 1e-12);
  EXPECT_NEAR(net.all.compression.mean_force, 2.0, 1e-12);
  // nothing broken: no lip, every bond in a block interior
  EXPECT_EQ(net.lip.intact, 0);
  EXPECT_EQ(net.interior.intact, net.all.intact);
  // the time series carries the global fabric and the compressive fraction
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_NEAR(sample.fabric_compression_angle_deg, 90.0, 1e-12);
  EXPECT_NEAR(sample.compression_fraction, 40.0 * 5 * 4 / m_.n_bonds0(), 1e-12);
}

TEST_F(ForceNetworkTest, BondsWithinTheLipDistanceOfACutAreNearLipsTheOthersInteriors) {
  LoadLattice();
  for (int32_t b : BondsCrossingX(m_, 20 * kH)) BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
  const double d = 2.0 * kH;  // lip particles: x = 19.5 h and 20.5 h
  ForceNetwork net;
  std::vector<uint8_t> near;
  MeasureForceNetwork(m_, s_, d, &net, &near);
  EXPECT_EQ(net.lip.intact + net.interior.intact, net.all.intact);
  int64_t expected_lip = 0;
  for (int32_t b = 0; b < m_.n_bonds0(); ++b) {
    if (m_.bond_type[b] != BondType::kSoilSoil || s_.bonds.broken[b]) {
      EXPECT_EQ(near[b], 2);
      continue;
    }
    // the nearest lip particle shares y and z with one of the bond's ends or lies between them
    const Vec3 mid = 0.5 * (m_.position0[m_.bond_i[b]] + m_.position0[m_.bond_j[b]]);
    double best = 1e9;
    for (int32_t i = 0; i < m_.n_soil; ++i) {
      const double x = m_.position0[i].x();
      if (std::abs(x - 19.5 * kH) < 1e-12 || std::abs(x - 20.5 * kH) < 1e-12)
        best = std::min(best, (m_.position0[i] - mid).norm());
    }
    const bool lip = best <= d;
    expected_lip += lip;
    EXPECT_EQ(near[b], lip ? 1 : 0) << b;
  }
  EXPECT_EQ(net.lip.intact, expected_lip);
  EXPECT_GT(expected_lip, 0);
  // the x bond between x = 2.5 h and 3.5 h is far from the cut
  EXPECT_GT(net.interior.tension.bonds, 0);
}

}  // namespace
}  // namespace mudcrack
