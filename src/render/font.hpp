// Text for the HUD through FreeType: the glyphs of one TrueType face (DejaVu Sans, Debian's
// fonts-dejavu-core) rasterised once into an atlas, and strings laid out with its advances and kerning.
#pragma once

#include <string>
#include <vector>

namespace tubeswarm {

// The default face, and where it is looked for.
inline constexpr const char* kDefaultFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct Glyph {
  int width = 0, height = 0;  // [px] of its bitmap
  int left = 0, top = 0;      // [px] bitmap offset from the pen: right, and up from the baseline
  float advance = 0.0f;       // [px]
  int atlas_x = 0, atlas_y = 0;
};

// A glyph quad of a laid-out string: frame pixels (y down) and normalised atlas coordinates.
struct GlyphQuad {
  float x0, y0, x1, y1;
  float u0, v0, u1, v1;
};

class Font {
 public:
  // Rasterises ASCII and the few symbols the HUD uses at `pixel_size`; throws std::runtime_error naming
  // the file if FreeType cannot read it.
  Font(const std::string& file, int pixel_size);

  int pixel_size() const { return pixel_size_; }
  float ascender() const { return ascender_; }    // [px] above the baseline
  float line_height() const { return line_height_; }
  int atlas_width() const { return atlas_width_; }
  int atlas_height() const { return atlas_height_; }
  const std::vector<unsigned char>& atlas() const { return atlas_; }  // coverage, row 0 first

  // Width of a UTF-8 string [px].
  float measure(const std::string& text) const;
  // Quads of a UTF-8 string whose baseline starts at (x, y) [px]; characters without a glyph are skipped.
  void layout(const std::string& text, float x, float y, std::vector<GlyphQuad>& quads) const;

 private:
  const Glyph* find(char32_t c) const;
  float kerning(char32_t left, char32_t right) const;

  int pixel_size_;
  float ascender_ = 0.0f, line_height_ = 0.0f;
  std::vector<char32_t> codes_;
  std::vector<Glyph> glyphs_;
  std::vector<float> kerning_;  // codes_.size()^2 pair adjustments [px]
  int atlas_width_ = 0, atlas_height_ = 0;
  std::vector<unsigned char> atlas_;
};

// The code points of a UTF-8 string (an invalid byte becomes U+FFFD).
std::u32string decode_utf8(const std::string& text);

}  // namespace tubeswarm
