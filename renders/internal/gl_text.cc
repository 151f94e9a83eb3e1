#include "renders/internal/gl_text.h"

#include <GL/gl.h>
#include <stb_truetype.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "core/error.h"

namespace uwb::renders::internal {
namespace {
constexpr int kFirstChar = 32;
constexpr int kNumChars = 95;  // ' ' .. '~'
}  // namespace

GlFont::GlFont(const std::string& ttf_path, float pixel_height) : pixel_height_(pixel_height) {
  std::ifstream in(ttf_path, std::ios::binary);
  if (!in) core::ThrowInputError(ttf_path, "font: cannot open (Debian package fonts-dejavu-core)");
  const std::vector<unsigned char> ttf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Power-of-two atlas sized to the font: 95 glyphs of ~h x 0.7h fit in 16 columns x 6 rows.
  int side = 128;
  while (side < 16 * pixel_height * 1.2f) side *= 2;
  std::vector<unsigned char> atlas(static_cast<size_t>(side) * side);
  std::vector<stbtt_bakedchar> baked(kNumChars);
  const int rows = stbtt_BakeFontBitmap(ttf.data(), 0, pixel_height, atlas.data(), side, side, kFirstChar,
                                        kNumChars, baked.data());
  if (rows <= 0) core::ThrowInputError(ttf_path, "font: expected a TrueType file that fits the atlas");
  glyphs_.resize(kNumChars);
  for (int i = 0; i < kNumChars; ++i) {
    float x = 0.f, y = 0.f;
    stbtt_aligned_quad q;
    stbtt_GetBakedQuad(baked.data(), side, side, i, &x, &y, &q, 1);
    glyphs_[i] = {q.x0, q.y0, q.x1, q.y1, q.s0, q.t0, q.s1, q.t1, baked[i].xadvance};
  }
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA, side, side, 0, GL_ALPHA, GL_UNSIGNED_BYTE, atlas.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
}

GlFont::~GlFont() {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
}

float GlFont::Width(std::string_view text) const {
  float w = 0.f;
  for (char c : text) {
    const int i = static_cast<unsigned char>(c) - kFirstChar;
    if (i >= 0 && i < kNumChars) w += glyphs_[i].advance;
  }
  return w;
}

void GlFont::Draw(float x, float y, std::string_view text, const float rgba[4]) const {
  glEnable(GL_TEXTURE_2D);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  glColor4fv(rgba);
  // Snap the pen to whole pixels so NEAREST sampling reproduces the baked glyphs exactly.
  float pen = std::round(x);
  const float base = std::round(y);
  glBegin(GL_QUADS);
  for (char c : text) {
    const int i = static_cast<unsigned char>(c) - kFirstChar;
    if (i < 0 || i >= kNumChars) continue;
    const Glyph& g = glyphs_[i];
    glTexCoord2f(g.s0, g.t0); glVertex2f(pen + g.x0, base + g.y0);
    glTexCoord2f(g.s1, g.t0); glVertex2f(pen + g.x1, base + g.y0);
    glTexCoord2f(g.s1, g.t1); glVertex2f(pen + g.x1, base + g.y1);
    glTexCoord2f(g.s0, g.t1); glVertex2f(pen + g.x0, base + g.y1);
    pen += g.advance;
  }
  glEnd();
  glBindTexture(GL_TEXTURE_2D, 0);
  glDisable(GL_TEXTURE_2D);
}

}  // namespace uwb::renders::internal
