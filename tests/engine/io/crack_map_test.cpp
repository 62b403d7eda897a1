// Tests for engine/src/io/crack_map.cpp.
#include "io/crack_map.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "lattice_sample.h"
#include "step/observables.h"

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

TEST_F(CrackMapTest, CrackedSampleShowsItsCrackAsAStripeOfCrackPixelsAsWideAsTheGap) {
  OpenCutAt(20 * kH, 2 * kH);
  RgbImage img;
  const int64_t n = CrackPixels(&img);
  EXPECT_GT(n, 0);
  // every crack pixel lies in the gap, near the middle of the picture
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.At(x, y) == kCrackColour) {
        EXPECT_GT(x, img.width * 0.4);
        EXPECT_LT(x, img.width * 0.6);
      }
  // across the middle row the dark run is the uncovered width between the halves' stamped discs
  // (radius 1.15 × 0.75 h on either side), in the map's 0.25 mm cells; the picture is 43.25 mm wide
  const double width_mm = 1e3 * ((20.5 * kH + 2 * kH - 1.15 * 0.75 * kH) - (19.5 * kH + 1.15 * 0.75 * kH));
  const double px_per_mm = img.width / 43.25;
  int64_t row = 0;
  for (int x = 0; x < img.width; ++x) row += img.At(x, (img.height - 20) / 2) == kCrackColour;
  EXPECT_NEAR(row, width_mm * px_per_mm, 2 * 0.25 * px_per_mm) << "to two map cells";
}

TEST_F(CrackMapTest, ShrunkenButBondedGrainsShowNoDarkPores) {
  // one layer of grains shrunk to 0.2 h on their lattice sites, every bond intact: the continuum
  // stays soil, where the old rule saw the bare base between them
  m_ = Model();
  s_ = State();
  testing::MakeLattice(40, 6, 1, kH, 0.75 * kH, &m_, &s_);
  m_.soil.shrinkage_limit = 0.13;
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.radius[i] = 0.2 * kH;
  RgbImage img;
  EXPECT_EQ(CrackPixels(&img), 0);
  // while the top view sees the bare base between them, every such cell under an intact bond's bridge
  CrackAnalyzer a;
  const TopView& v = a.RasterizeTopView(m_, s_);
  BondCover cover;
  CoverBonds(m_, s_, v, &cover);
  int64_t bare = 0, bridged = 0;
  for (size_t c = 0; c < v.owner.size(); ++c)
    if (v.in_mould[c] && v.owner[c] < 0) {
      ++bare;
      bridged += cover.intact_owner[c] >= 0;
    }
  EXPECT_GT(bare, 100);
  EXPECT_GT(bridged, 0.9 * bare);
}

TEST_F(CrackMapTest, TheLegendHasAScaleBarOfItsStatedLengthAndTheWaterContent) {
  RgbImage img;
  CrackPixels(&img);
  // the longest run of label pixels in a row is the scale bar: 10 mm of the 43.25 mm picture
  int longest = 0, label = 0;
  for (int y = 0; y < img.height; ++y) {
    int run = 0;
    for (int x = 0; x < img.width; ++x) {
      const bool on = img.At(x, y) == kLabelColour;
      label += on;
      run = on ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  EXPECT_NEAR(longest, img.width * 10.0 / 43.25, 2.0);
  EXPECT_GT(label, longest * 3 + 200) << "the bar's text and the water content";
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
