// Tests for engine/src/io/crack_map.cpp.
#include "io/crack_map.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "lattice_sample.h"

namespace mudcrack {
namespace {

class CrackMapTest : public ::testing::Test {
 protected:
  static constexpr double kH = 1e-3;
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mudcrack_crack_map_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    testing::MakeLattice(40, 6, 4, kH, 0.75 * kH, &m_, &s_);
    m_.soil.shrinkage_limit = 0.13;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // Writes the map, reads the PNG back, and counts its crack-coloured pixels.
  int64_t CrackPixels(RgbImage* back) {
    const std::string path = (dir_ / "map.png").string();
    CrackAnalyzer a;
    const Status st = WriteCrackMap(path, m_, s_, &a);
    EXPECT_TRUE(st.ok()) << st.ToString();
    EXPECT_TRUE(ReadPng(path, back).ok());
    int64_t n = 0;
    for (int y = 0; y < back->height; ++y)
      for (int x = 0; x < back->width; ++x) n += back->At(x, y) == kCrackColour;
    return n;
  }
  void OpenCutAt(double x_cut, double gap) {
    for (int32_t b : testing::BondsCrossingX(m_, x_cut)) testing::BreakBond(m_, &s_, b, 1.0, BreakMode::kTensile);
    testing::ShiftBeyondX(m_, &s_, x_cut, gap);
  }
  std::filesystem::path dir_;
  Model m_;
  State s_;
};

TEST_F(CrackMapTest, IntactSampleShowsNoCrackPixels) {
  RgbImage img;
  EXPECT_EQ(CrackPixels(&img), 0);
  EXPECT_GT(img.width, img.height) << "the 40 × 6 mould is drawn wide";
}

TEST_F(CrackMapTest, CrackedSampleShowsItsCrackAsAStripeOfCrackPixels) {
  OpenCutAt(20 * kH, 2 * kH);
  RgbImage img;
  const int64_t n = CrackPixels(&img);
  EXPECT_GT(n, 0);
  // the crack pixels fill whole columns across the mould, near the middle of the picture
  CrackAnalyzer a;
  const TopView& v = a.RasterizeTopView(m_, s_);
  const int scale = img.width / v.nx;
  int64_t expected = 0;
  for (uint8_t c : v.cracked) expected += c;
  EXPECT_EQ(n, expected * scale * scale) << "each cracked cell is one block of crack pixels";
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.At(x, y) == kCrackColour) {
        EXPECT_GT(x, img.width * 0.4);
        EXPECT_LT(x, img.width * 0.6);
      }
}

TEST_F(CrackMapTest, DrierSoilIsLighter) {
  // dry the right half: its pixels get lighter than the wet left half's
  for (int32_t i = 0; i < m_.n_soil; ++i)
    if (m_.position0[i].x() > 20 * kH) s_.hydraulics.water[i] *= 0.2;
  RgbImage img;
  CrackPixels(&img);
  const Rgb wet = img.At(img.width / 4, img.height / 2), dry = img.At(3 * img.width / 4, img.height / 2);
  EXPECT_GT(dry[0] + dry[1] + dry[2], wet[0] + wet[1] + wet[2] + 100);
}

TEST_F(CrackMapTest, MouldOutlineIsDrawnAroundTheSample) {
  RgbImage img;
  CrackPixels(&img);
  int64_t outline = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) outline += img.At(x, y) == kMouldColour;
  EXPECT_GT(outline, 2 * img.width) << "both long sides at least";
  EXPECT_EQ(img.At(0, 0), kBackgroundColour);
}

TEST_F(CrackMapTest, TwoDimensionalSliceIsDrawnFromTheSideWithItsCrack) {
  Model m;
  State s;
  testing::MakeLattice(40, 1, 4, kH, 0.75 * kH, &m, &s);
  m.dimension = 2;
  for (Vec3& p : m.position0) p.y() = 0;
  s.particles.x = m.position0;
  m.box_lo = Vec3(0, 0, kH);
  m.box_hi = Vec3(40 * kH, 0, 5 * kH);
  CrackAnalyzer a;
  RgbImage intact;
  RenderCrackMap(m, s, &a, &intact);
  int64_t dark = 0, mould = 0;
  for (int y = 0; y < intact.height; ++y)
    for (int x = 0; x < intact.width; ++x) {
      dark += intact.At(x, y) == kCrackColour;
      mould += intact.At(x, y) == kMouldColour;
    }
  EXPECT_EQ(dark, 0);
  EXPECT_GT(mould, 0) << "the base particles";
  for (int32_t b : testing::BondsCrossingX(m, 20 * kH)) testing::BreakBond(m, &s, b, 1.0, BreakMode::kTensile);
  testing::ShiftBeyondX(m, &s, 20 * kH, 2 * kH);
  RgbImage cracked;
  RenderCrackMap(m, s, &a, &cracked);
  dark = 0;
  for (int y = 0; y < cracked.height; ++y)
    for (int x = 0; x < cracked.width; ++x)
      if (cracked.At(x, y) == kCrackColour) {
        ++dark;
        EXPECT_GT(x, cracked.width * 0.4);
        EXPECT_LT(x, cracked.width * 0.6);
      }
  EXPECT_GT(dark, 0);
}

TEST_F(CrackMapTest, UnwritablePathIsAnIoError) {
  CrackAnalyzer a;
  const Status st = WriteCrackMap((dir_ / "missing" / "map.png").string(), m_, s_, &a);
  EXPECT_EQ(st.code(), Status::Code::kIoError);
}

}  // namespace
}  // namespace mudcrack
