// Tests for engine/src/sample/packing.cpp.
#include "sample/packing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace mudcrack {
namespace {

class PackingTest : public ::testing::Test {
 protected:
  static PackingSpec SmallBox(int dim) {
    PackingSpec s;
    s.dimension = dim;
    s.length = 12e-3;
    s.width = 7e-3;
    s.height = 5e-3;
    s.r_min = 0.45e-3;
    s.r_max = 0.70e-3;
    s.seed = 7;
    return s;
  }
  static double MaxOverlapRatio(const Packing& p) {
    double worst = 0.0;
    for (int32_t i = 0; i < p.size(); ++i)
      for (int32_t j = i + 1; j < p.size(); ++j) {
        const double d = (p.position[i] - p.position[j]).norm();
        const double ov = p.radius[i] + p.radius[j] - d;
        worst = std::max(worst, ov / std::min(p.radius[i], p.radius[j]));
      }
    return worst;
  }
};

TEST_F(PackingTest, BoxPackingIsDenseWithRadiiInRangeAndSoilFirst) {
  Packing p;
  ASSERT_TRUE(GeneratePacking(SmallBox(3), &p).ok());
  ASSERT_GT(p.n_soil, 100);
  ASSERT_GT(p.size(), p.n_soil);
  for (int32_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p.radius[i], 0.45e-3);
    EXPECT_LE(p.radius[i], 0.70e-3);
    const Vec3& x = p.position[i];
    const bool inside = x.x() >= 0 && x.x() <= 12e-3 && x.y() >= 0 && x.y() <= 7e-3 && x.z() >= 0 && x.z() <= 5e-3;
    EXPECT_EQ(p.boundary[i], i < p.n_soil ? 0 : 1);
    EXPECT_EQ(inside, i < p.n_soil) << "particle " << i;
    EXPECT_LE(x.z(), 5e-3);
    EXPECT_GE(x.z(), -1.4e-3 - 1e-9);
  }
  // a small box has a large surface share of loose wall layers: 0.55 is dense for it
  EXPECT_GT(p.solid_fraction, 0.55);
  EXPECT_LT(MaxOverlapRatio(p), 0.03);
}

TEST_F(PackingTest, SameSeedGivesBitIdenticalPackingAndAnotherSeedAnotherOne) {
  // (thread-count independence needs > 20k particles to engage 2 threads: packing_slow_test.cpp)
  PackingSpec s = SmallBox(3);
  Packing a, b, c;
  ASSERT_TRUE(GeneratePacking(s, &a).ok());
  ASSERT_TRUE(GeneratePacking(s, &b).ok());
  s.seed = 8;
  ASSERT_TRUE(GeneratePacking(s, &c).ok());
  ASSERT_EQ(a.size(), b.size());
  for (int32_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position[i], b.position[i]);
    EXPECT_EQ(a.radius[i], b.radius[i]);
  }
  EXPECT_TRUE(a.size() != c.size() || a.position[0] != c.position[0]);
}

TEST_F(PackingTest, DiscPackingLiesInTheXzPlane) {
  PackingSpec s = SmallBox(2);
  s.length = 30e-3;
  Packing p;
  ASSERT_TRUE(GeneratePacking(s, &p).ok());
  ASSERT_GT(p.n_soil, 50);
  for (const Vec3& x : p.position) EXPECT_EQ(x.y(), 0.0);
  EXPECT_GT(p.solid_fraction, 0.74);
  EXPECT_LT(MaxOverlapRatio(p), 0.03);
}

TEST_F(PackingTest, CircularMouldKeepsSoilInsideTheWall) {
  PackingSpec s = SmallBox(3);
  s.shape = MouldShape::kCylinder;
  s.diameter = 12e-3;
  Packing p;
  ASSERT_TRUE(GeneratePacking(s, &p).ok());
  int wall = 0;
  for (int32_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.position[i].x() - 6e-3, p.position[i].y() - 6e-3);
    if (i < p.n_soil) {
      EXPECT_LE(rho, 6e-3 + 1e-12);
    }
    if (i >= p.n_soil && p.position[i].z() > 0) ++wall;
  }
  EXPECT_GT(wall, 20);
}

TEST_F(PackingTest, BondPairsConnectNeighboursButNeverTwoBoundaryParticles) {
  Packing p;
  ASSERT_TRUE(GeneratePacking(SmallBox(3), &p).ok());
  BondPairs b;
  FindBondPairs(p, 0.05, &b);
  ASSERT_FALSE(b.i.empty());
  std::vector<int> degree(p.size(), 0);
  int soil_boundary = 0;
  for (size_t k = 0; k < b.i.size(); ++k) {
    EXPECT_LT(b.i[k], b.j[k]);
    EXPECT_LT(b.i[k], p.n_soil);
    const double gap = (p.position[b.i[k]] - p.position[b.j[k]]).norm() - p.radius[b.i[k]] - p.radius[b.j[k]];
    EXPECT_LT(gap, 0.05 * 0.5 * (p.radius[b.i[k]] + p.radius[b.j[k]]));
    EXPECT_EQ(b.type[k], b.j[k] < p.n_soil ? BondType::kSoilSoil : BondType::kSoilBoundary);
    soil_boundary += b.type[k] == BondType::kSoilBoundary;
    ++degree[b.i[k]];
    ++degree[b.j[k]];
    if (k > 0) {
      EXPECT_TRUE(b.i[k - 1] < b.i[k] || (b.i[k - 1] == b.i[k] && b.j[k - 1] < b.j[k]));
    }
  }
  EXPECT_GT(soil_boundary, 0);
  // brute force: the cell search finds every pair
  size_t brute = 0;
  for (int32_t i = 0; i < p.n_soil; ++i)
    for (int32_t j = i + 1; j < p.size(); ++j) {
      const double rs = p.radius[i] + p.radius[j];
      if ((p.position[i] - p.position[j]).norm() < rs * 1.025) ++brute;
    }
  EXPECT_EQ(brute, b.i.size());
  int bonded_soil = 0;
  for (int32_t i = 0; i < p.n_soil; ++i) bonded_soil += degree[i] >= 3;
  EXPECT_GT(bonded_soil, 0.9 * p.n_soil);
}

TEST_F(PackingTest, BadSpecIsRejectedNamingTheField) {
  PackingSpec s = SmallBox(3);
  s.r_max = 0.1e-3;
  Packing p;
  Status st = GeneratePacking(s, &p);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("r_max"), std::string::npos);
  s = SmallBox(4);
  EXPECT_NE(GeneratePacking(s, &p).message().find("dimension"), std::string::npos);
}

TEST_F(PackingTest, CachedPackingIsReloadedIdentically) {
  const std::string dir = ::testing::TempDir() + "/mudcrack_packing_cache_test";
  std::filesystem::remove_all(dir);
  setenv("MUDCRACK_CACHE_DIR", dir.c_str(), 1);
  PackingSpec s = SmallBox(2);
  Packing a, b, c;
  ASSERT_TRUE(GenerateOrLoadPacking(s, &a).ok());
  ASSERT_TRUE(GenerateOrLoadPacking(s, &b).ok());
  ASSERT_TRUE(GeneratePacking(s, &c).ok());
  unsetenv("MUDCRACK_CACHE_DIR");
  EXPECT_FALSE(std::filesystem::is_empty(dir));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  EXPECT_EQ(a.n_soil, b.n_soil);
  for (int32_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position[i], b.position[i]);
    EXPECT_EQ(a.radius[i], c.radius[i]);
    EXPECT_EQ(a.boundary[i], b.boundary[i]);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mudcrack
