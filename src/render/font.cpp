#include "render/font.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <ft2build.h>
#include FT_FREETYPE_H

namespace tubeswarm {

namespace {

// ASCII, then the symbols of the HUD's labels: rho, lambda, superscript 2, minus, plus-minus, times, degree.
std::vector<char32_t> hud_code_points() {
  std::vector<char32_t> codes;
  for (char32_t c = 32; c < 127; ++c) codes.push_back(c);
  for (char32_t c : {U'\u03C1', U'\u03BB', U'\u00B2', U'\u2212', U'\u00B1', U'\u00D7', U'\u00B0', U'\u2013'})
    codes.push_back(c);
  return codes;
}

constexpr int kAtlasWidth = 512;  // [px]
constexpr int kPadding = 1;       // [px] between glyphs, so linear sampling never bleeds

struct Library {
  FT_Library handle = nullptr;
  FT_Face face = nullptr;
  ~Library() {
    if (face) FT_Done_Face(face);
    if (handle) FT_Done_FreeType(handle);
  }
};

}  // namespace

std::u32string decode_utf8(const std::string& text) {
  std::u32string out;
  for (size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    const int extra = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xE ? 2 : (b >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || (extra > 0 && i + extra >= text.size())) {  // not a lead byte, or cut short
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    char32_t c = extra == 0 ? b : b & (0x3F >> extra);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      ok = ok && (next >> 6) == 0x2;
      c = (c << 6) | (next & 0x3F);
    }
    out.push_back(ok ? c : U'\uFFFD');
    i += ok ? extra + 1 : 1;
  }
  return out;
}

Font::Font(const std::string& file, int pixel_size) : pixel_size_(pixel_size) {
  Library ft;
  if (FT_Init_FreeType(&ft.handle) != 0) throw std::runtime_error("FreeType could not start");
  if (FT_New_Face(ft.handle, file.c_str(), 0, &ft.face) != 0)
    throw std::runtime_error(file + ": FreeType cannot read this font (is fonts-dejavu-core installed?)");
  FT_Set_Pixel_Sizes(ft.face, 0, static_cast<FT_UInt>(pixel_size));
  ascender_ = static_cast<float>(ft.face->size->metrics.ascender) / 64.0f;
  line_height_ = static_cast<float>(ft.face->size->metrics.height) / 64.0f;

  // Shelf packing into rows of the atlas, in code point order.
  struct Bitmap {
    std::vector<unsigned char> pixels;
  };
  std::vector<Bitmap> bitmaps;
  int x = kPadding, y = kPadding, row_height = 0;
  for (char32_t c : hud_code_points()) {
    if (FT_Load_Char(ft.face, c, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot slot = ft.face->glyph;
    Glyph g;
    g.width = static_cast<int>(slot->bitmap.width);
    g.height = static_cast<int>(slot->bitmap.rows);
    g.left = slot->bitmap_left;
    g.top = slot->bitmap_top;
    g.advance = static_cast<float>(slot->advance.x) / 64.0f;
    if (x + g.width + kPadding > kAtlasWidth) {
      x = kPadding;
      y += row_height + kPadding;
      row_height = 0;
    }
    g.atlas_x = x;
    g.atlas_y = y;
    x += g.width + kPadding;
    row_height = std::max(row_height, g.height);
    Bitmap b;
    for (int r = 0; r < g.height; ++r)
      b.pixels.insert(b.pixels.end(), slot->bitmap.buffer + r * slot->bitmap.pitch,
                      slot->bitmap.buffer + r * slot->bitmap.pitch + g.width);
    codes_.push_back(c);
    glyphs_.push_back(g);
    bitmaps.push_back(std::move(b));
  }
  atlas_width_ = kAtlasWidth;
  atlas_height_ = y + row_height + kPadding;
  atlas_.assign(static_cast<size_t>(atlas_width_) * atlas_height_, 0);
  for (size_t i = 0; i < glyphs_.size(); ++i) {
    const Glyph& g = glyphs_[i];
    for (int r = 0; r < g.height; ++r)
      std::copy_n(&bitmaps[i].pixels[static_cast<size_t>(r) * g.width], g.width,
                  &atlas_[static_cast<size_t>(g.atlas_y + r) * atlas_width_ + g.atlas_x]);
  }
  kerning_.assign(codes_.size() * codes_.size(), 0.0f);
  if (FT_HAS_KERNING(ft.face)) {
    for (size_t a = 0; a < codes_.size(); ++a)
      for (size_t b = 0; b < codes_.size(); ++b) {
        FT_Vector k{};
        FT_Get_Kerning(ft.face, FT_Get_Char_Index(ft.face, codes_[a]), FT_Get_Char_Index(ft.face, codes_[b]),
                       FT_KERNING_DEFAULT, &k);
        kerning_[a * codes_.size() + b] = static_cast<float>(k.x) / 64.0f;
      }
  }
}

const Glyph* Font::find(char32_t c) const {
  const auto it = std::find(codes_.begin(), codes_.end(), c);
  return it == codes_.end() ? nullptr : &glyphs_[static_cast<size_t>(it - codes_.begin())];
}

float Font::kerning(char32_t left, char32_t right) const {
  const auto a = std::find(codes_.begin(), codes_.end(), left);
  const auto b = std::find(codes_.begin(), codes_.end(), right);
  if (a == codes_.end() || b == codes_.end()) return 0.0f;
  return kerning_[static_cast<size_t>(a - codes_.begin()) * codes_.size() + static_cast<size_t>(b - codes_.begin())];
}

float Font::measure(const std::string& text) const {
  float width = 0.0f;
  char32_t previous = 0;
  for (char32_t c : decode_utf8(text)) {
    const Glyph* g = find(c);
    if (g == nullptr) continue;
    width += kerning(previous, c) + g->advance;
    previous = c;
  }
  return width;
}

void Font::layout(const std::string& text, float x, float y, std::vector<GlyphQuad>& quads) const {
  char32_t previous = 0;
  const float w = static_cast<float>(atlas_width_), h = static_cast<float>(atlas_height_);
  for (char32_t c : decode_utf8(text)) {
    const Glyph* g = find(c);
    if (g == nullptr) continue;
    x += kerning(previous, c);
    previous = c;
    if (g->width > 0 && g->height > 0) {
      const float x0 = std::round(x) + static_cast<float>(g->left), y0 = std::round(y) - static_cast<float>(g->top);
      quads.push_back({x0, y0, x0 + static_cast<float>(g->width), y0 + static_cast<float>(g->height),
                       static_cast<float>(g->atlas_x) / w, static_cast<float>(g->atlas_y) / h,
                       static_cast<float>(g->atlas_x + g->width) / w, static_cast<float>(g->atlas_y + g->height) / h});
    }
    x += g->advance;
  }
}

}  // namespace tubeswarm
