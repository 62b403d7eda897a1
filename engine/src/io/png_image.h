// RgbImage and PNG files: an 8-bit RGB raster written and read with libpng's simplified API.
#ifndef MUDCRACK_IO_PNG_IMAGE_H_
#define MUDCRACK_IO_PNG_IMAGE_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mudcrack/status.h"

namespace mudcrack {

using Rgb = std::array<uint8_t, 3>;

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major from the top row, 3 bytes per pixel
  void Resize(int w, int h, Rgb fill) {
    width = w;
    height = h;
    rgb.resize(static_cast<size_t>(w) * h * 3);
    for (size_t p = 0; p < rgb.size(); p += 3) {
      rgb[p] = fill[0];
      rgb[p + 1] = fill[1];
      rgb[p + 2] = fill[2];
    }
  }
  Rgb At(int x, int y) const {
    const size_t p = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[p], rgb[p + 1], rgb[p + 2]};
  }
  void Set(int x, int y, Rgb c) {
    const size_t p = (static_cast<size_t>(y) * width + x) * 3;
    rgb[p] = c[0];
    rgb[p + 1] = c[1];
    rgb[p + 2] = c[2];
  }
};

// Writes atomically (temporary file + rename). IoError naming the path on failure.
Status WritePng(const std::string& path, const RgbImage& image);
// Reads any PNG, converted to 8-bit RGB.
Status ReadPng(const std::string& path, RgbImage* image);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_PNG_IMAGE_H_
