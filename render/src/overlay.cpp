// The caption strip: stb_easy_font's segment font (no font files), drawn on the CPU into the frame.
#include "goalbench/render/overlay.hpp"

#include <array>
#include <cstdint>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <vector>

namespace goalbench::render {
namespace {

// Blends a colour over the pixels of [x0, x1) x [y0, y1), clipped to the image.
void blend_rect(Image& image, int x0, int y0, int x1, int y1, const std::array<float, 3>& rgb, float alpha) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width), y1 = std::min(y1, image.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4];
      for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(std::lround(p[c] * (1 - alpha) + 255.0f * rgb[c] * alpha));
    }
}

}  // namespace

void draw_caption(Image& image, const std::string& text) {
  if (image.width <= 0 || image.height <= 0 || text.empty()) return;
  // Text 12 px high at 360 rows and up, scaled by whole pixels so that the segments stay crisp.
  const int scale = std::max(1, image.height / 360);
  const int pad = 3 * scale, line = 12 * scale;
  blend_rect(image, 0, 0, image.width, line + 2 * pad, {0.0f, 0.0f, 0.0f}, 0.55f);
  std::string copy = text;
  std::vector<char> buffer(copy.size() * 270 + 1024);  // stb_easy_font: ~270 bytes per character at worst
  unsigned char white[4] = {255, 255, 255, 255};
  const int quads = stb_easy_font_print(0, 0, copy.data(), white, buffer.data(), static_cast<int>(buffer.size()));
  struct FontVertex {
    float x, y, z;
    unsigned char rgba[4];
  };
  const auto* vertices = reinterpret_cast<const FontVertex*>(buffer.data());
  for (int q = 0; q < quads; ++q) {
    const FontVertex* v = vertices + 4 * q;
    float min_x = v[0].x, max_x = v[0].x, min_y = v[0].y, max_y = v[0].y;
    for (int k = 1; k < 4; ++k) {
      min_x = std::min(min_x, v[k].x), max_x = std::max(max_x, v[k].x);
      min_y = std::min(min_y, v[k].y), max_y = std::max(max_y, v[k].y);
    }
    blend_rect(image, pad + static_cast<int>(min_x) * scale, pad + static_cast<int>(min_y) * scale,
               pad + static_cast<int>(max_x) * scale, pad + static_cast<int>(max_y) * scale, {1.0f, 1.0f, 1.0f}, 1.0f);
  }
}

}  // namespace goalbench::render
