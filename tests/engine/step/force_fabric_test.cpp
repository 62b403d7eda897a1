// Tests for engine/src/step/force_fabric.cpp.
#include "step/observables.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "crack_lattice_test.h"

namespace mudcrack {
namespace {

using testing::BondsCrossingX;
using testing::BreakBond;
using testing::ShiftBeyondX;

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
  CrackAnalyzer a;
  MeasureForceNetwork(m_, s_, a.RasterizeTopView(m_, s_), DefaultLipDistance(m_), &net);
  // soil–soil bonds of a 40 × 6 × 4 lattice: 39·6·4 along x, 40·5·4 along y, 40·6·3 along z
  EXPECT_EQ(net.all.intact, 39 * 6 * 4 + 40 * 5 * 4 + 40 * 6 * 3);
  EXPECT_EQ(net.all.tension.bonds, 39 * 6 * 4);
  EXPECT_EQ(net.all.compression.bonds, 40 * 5 * 4);
  EXPECT_NEAR(net.all.tension.angle_deg, 0.0, 1e-12);
  EXPECT_NEAR(net.all.compression.angle_deg, 90.0, 1e-12);
  EXPECT_NEAR(net.all.tension.anisotropy, 1.0, 1e-12);
  EXPECT_NEAR(net.all.compression.anisotropy, 1.0, 1e-12);
  EXPECT_NEAR(net.all.compression.mean_force, 2.0, 1e-12);
  // no crack seen: no lip, every bond in a block interior
  EXPECT_EQ(net.lip.intact, 0);
  EXPECT_EQ(net.interior.intact, net.all.intact);
  // the time series carries the global fabric and the compressive fraction
  Sample sample;
  AnalyzeCracks(m_, s_, &sample);
  EXPECT_NEAR(sample.fabric_compression_angle_deg, 90.0, 1e-12);
  EXPECT_NEAR(sample.compression_fraction, 40.0 * 5 * 4 / m_.n_bonds0(), 1e-12);
}

TEST_F(ForceNetworkTest, BondsWithinTheLipDistanceOfAnOpenCrackAreNearLipsTheOthersInteriors) {
  LoadLattice();
  for (int32_t b : BondsCrossingX(m_, 20 * kH)) BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
  CrackAnalyzer a;
  ForceNetwork net;
  // a closed cut is no lip
  MeasureForceNetwork(m_, s_, a.RasterizeTopView(m_, s_), 2.0 * kH, &net);
  EXPECT_EQ(net.lip.intact, 0);
  // opened by 2 h it is: the bonds whose midpoint lies within d of the cracked cells, in plan
  ShiftBeyondX(m_, &s_, 20 * kH, 2 * kH);
  const TopView& v = a.RasterizeTopView(m_, s_);
  double xa = 1e9, xb = -1e9;
  for (int iy = 0; iy < v.ny; ++iy)
    for (int ix = 0; ix < v.nx; ++ix)
      if (v.cracked[static_cast<size_t>(iy) * v.nx + ix]) {
        xa = std::min(xa, v.CellCentreX(ix));
        xb = std::max(xb, v.CellCentreX(ix));
      }
  ASSERT_LT(xa, xb);
  const double d = 2.0 * kH;
  std::vector<uint8_t> near;
  MeasureForceNetwork(m_, s_, v, d, &net, &near);
  EXPECT_EQ(net.lip.intact + net.interior.intact, net.all.intact);
  int64_t lips = 0;
  for (int32_t b = 0; b < m_.n_bonds0(); ++b) {
    if (m_.bond_type[b] != BondType::kSoilSoil || s_.bonds.broken[b]) {
      EXPECT_EQ(near[b], 2);
      continue;
    }
    const double x = 0.5 * (s_.particles.x[m_.bond_i[b]].x() + s_.particles.x[m_.bond_j[b]].x());
    lips += near[b] == 1;
    // to a cell and a half (the window is whole cells, the cells' centres half a cell in)
    if (x > xa - d + 1.5 * v.cell && x < xb + d - 1.5 * v.cell) {
      EXPECT_EQ(near[b], 1) << b << " x " << x;
    }
    if (x < xa - d - 1.5 * v.cell || x > xb + d + 1.5 * v.cell) {
      EXPECT_EQ(near[b], 0) << b << " x " << x;
    }
  }
  EXPECT_EQ(net.lip.intact, lips);
  EXPECT_GT(lips, 0);
  EXPECT_GT(net.interior.tension.bonds, 0);
}

}  // namespace
}  // namespace mudcrack
