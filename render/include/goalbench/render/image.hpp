// An RGBA8 image, rows top to bottom, and PNG files.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace goalbench::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, row 0 is the top of the picture

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}

  std::array<std::uint8_t, 4> pixel(int x, int y) const {
    const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  bool operator==(const Image&) const = default;
};

// Writes an 8-bit RGB PNG (alpha dropped: frames are opaque) through a temporary file renamed on
// success, so no partial file is ever left under `path`. Throws std::runtime_error naming the path.
void write_png(const std::filesystem::path& path, const Image& image);

// Reads a PNG (any bit depth and colour type) into RGBA8. Throws std::runtime_error naming the path.
Image read_png(const std::filesystem::path& path);

}  // namespace goalbench::render
