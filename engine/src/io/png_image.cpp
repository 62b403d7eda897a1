// PNG writing and reading through libpng's simplified (png_image) API, which needs no setjmp.
#include "io/png_image.h"

#include <png.h>

#include <cstdio>
#include <cstring>

#include "io/file_util.h"

namespace mudcrack {

Status WritePng(const std::string& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    return Status::InvalidArgument(path + ": image has no pixels or the wrong buffer size");
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  const std::string tmp = TemporaryPathFor(path);
  if (png_image_write_to_file(&png, tmp.c_str(), 0, image.rgb.data(), 0, nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    std::remove(tmp.c_str());
    return Status::IoError(path + ": cannot write PNG (" + why + ")");
  }
  return ReplaceFile(tmp, path);
}

Status ReadPng(const std::string& path, RgbImage* image) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    return Status::IoError(path + ": cannot read PNG (" + why + ")");
  }
  png.format = PNG_FORMAT_RGB;
  image->width = static_cast<int>(png.width);
  image->height = static_cast<int>(png.height);
  image->rgb.resize(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, image->rgb.data(), 0, nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    return Status::IoError(path + ": cannot decode PNG (" + why + ")");
  }
  return Status::Ok();
}

}  // namespace mudcrack
