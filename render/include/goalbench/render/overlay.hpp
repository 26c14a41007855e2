// Text over frames (stb_easy_font's segment font, drawn on the CPU: no font files).
#pragma once

#include "goalbench/render/image.hpp"

#include <string>

namespace goalbench::render {

// A caption drawn over the top of the image: a translucent dark band, white text.
void draw_caption(Image& image, const std::string& text);

}  // namespace goalbench::render
