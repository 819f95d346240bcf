// An RGBA8 frame, top row first, and its PNG files (libpng).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tubeswarm {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<size_t>(w) * h * 4, 0) {}
  std::array<std::uint8_t, 4> pixel(int x, int y) const {
    const std::uint8_t* p = &rgba[(static_cast<size_t>(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
};

// zlib level 1 without filtering: a 1080p frame costs about 70 ms rather than 340 ms at the default
// level, for files about twice as large (platform.md).
inline constexpr int kFastPngCompression = 1;

// Writes `image` to `path` atomically (a temporary file renamed into place); throws std::runtime_error
// naming the path on failure, leaving nothing behind.
void write_png(const std::string& path, const Image& image, int compression = kFastPngCompression);

// Reads an 8-bit RGB or RGBA PNG (as tests and `compare` need); throws std::runtime_error naming the path.
Image read_png(const std::string& path);

}  // namespace tubeswarm
