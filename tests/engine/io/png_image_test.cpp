// Tests for engine/src/io/png_image.cpp.
#include "io/png_image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace mudcrack {
namespace {

class PngImageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("mudcrack_png_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(PngImageTest, PixelsRoundTripExactly) {
  RgbImage img;
  img.Resize(7, 3, {1, 2, 3});
  img.Set(6, 2, {250, 128, 0});
  img.Set(0, 1, {9, 99, 199});
  const std::string path = (dir_ / "a.png").string();
  ASSERT_TRUE(WritePng(path, img).ok());
  RgbImage back;
  ASSERT_TRUE(ReadPng(path, &back).ok());
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, img.rgb);
}

TEST_F(PngImageTest, EmptyImageAndBadPathsAreErrors) {
  RgbImage empty;
  EXPECT_EQ(WritePng((dir_ / "e.png").string(), empty).code(), Status::Code::kInvalidArgument);
  RgbImage img;
  img.Resize(2, 2, {0, 0, 0});
  EXPECT_EQ(WritePng((dir_ / "no" / "dir.png").string(), img).code(), Status::Code::kIoError);
  RgbImage back;
  EXPECT_EQ(ReadPng((dir_ / "missing.png").string(), &back).code(), Status::Code::kIoError);
}

}  // namespace
}  // namespace mudcrack
