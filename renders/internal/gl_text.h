#pragma once
// Internal to renders/: TrueType text drawn as textured quads in the current GL context (stb_truetype).
// Requires a current GL context for every call after construction.
#include <string>
#include <string_view>
#include <vector>

namespace uwb::renders::internal {

class GlFont {
 public:
  // Reads the font and bakes printable ASCII at `pixel_height` into a texture.
  // Throws core::InputError naming the file when it cannot be read or parsed.
  GlFont(const std::string& ttf_path, float pixel_height);
  ~GlFont();
  GlFont(const GlFont&) = delete;
  GlFont& operator=(const GlFont&) = delete;

  // Draws `text` with its baseline starting at pixel (x, y), y measured down from the top, in a
  // projection where one unit is one pixel and y grows downwards. Colour is RGBA 0..1.
  void Draw(float x, float y, std::string_view text, const float rgba[4]) const;
  // Advance width of `text`, pixels.
  float Width(std::string_view text) const;
  float pixel_height() const { return pixel_height_; }

 private:
  struct Glyph {
    float x0, y0, x1, y1;      // quad offsets from the pen, pixels
    float s0, t0, s1, t1;      // texture coordinates
    float advance;
  };
  float pixel_height_;
  unsigned int texture_ = 0;
  std::vector<Glyph> glyphs_;  // printable ASCII 32..126
};

}  // namespace uwb::renders::internal
