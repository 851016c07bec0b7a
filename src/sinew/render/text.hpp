#pragma once
/// @file
/// Labels drawn into an image with a built-in 5×7 pixel font (digits, letters, a little
/// punctuation; lower case is drawn as upper case). Enough for colour-bar numbers and names.

#include <array>
#include <cstdint>
#include <string_view>

#include <sinew/render/image.hpp>

namespace sinew::render {

/// Width in pixels of `text` drawn at `scale` (each glyph 6 × scale wide, spacing included).
int text_width(std::string_view text, int scale);

/// Height in pixels of a line of text at `scale` (7 × scale).
inline int text_height(int scale) { return 7 * scale; }

/// Draws `text` with its top-left corner at (x, y), each font pixel a scale × scale square of
/// `color`; characters without a glyph are drawn as a box. Clipped to the image.
void draw_text(Image& image, int x, int y, std::string_view text, int scale, std::array<std::uint8_t, 3> color);

}  // namespace sinew::render
