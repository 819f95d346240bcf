// FreeType text: UTF-8 decoded, glyphs in the atlas, strings laid out left to right.
#include <gtest/gtest.h>

#include "render/font.hpp"

namespace tubeswarm {
namespace {

TEST(Font, DecodesUtf8AndReplacesBrokenBytes) {
  EXPECT_EQ(decode_utf8("a\u03C1\u00B2"), std::u32string(U"a\u03C1\u00B2"));
  EXPECT_EQ(decode_utf8("\xff"), std::u32string(U"\uFFFD"));
  EXPECT_EQ(decode_utf8("x\xce"), std::u32string(U"x\uFFFD"));  // cut short
}

TEST(Font, RasterisesGlyphsAndLaysOutStringsLeftToRight) {
  const Font font(kDefaultFontFile, 20);
  EXPECT_GT(font.line_height(), 20.0f);
  EXPECT_GT(font.ascender(), 10.0f);
  long ink = 0;
  for (unsigned char c : font.atlas()) ink += c;
  EXPECT_GT(ink, 0);
  std::vector<GlyphQuad> quads;
  font.layout("t = 1.5 s \u03C1", 10, 30, quads);
  ASSERT_EQ(quads.size(), 7u);  // spaces have no bitmap
  for (size_t k = 1; k < quads.size(); ++k) EXPECT_GT(quads[k].x0, quads[k - 1].x0);
  EXPECT_LT(quads[0].y0, 30.0f);  // above the baseline
  EXPECT_NEAR(font.measure("ab") , font.measure("a") + font.measure("b"), 2.0);
  EXPECT_GT(font.measure("exited 25"), font.measure("exited 2"));
}

TEST(Font, AMissingFontFileIsAnErrorNamingIt) {
  try {
    Font font("/nonexistent/Font.ttf", 12);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/Font.ttf"), std::string::npos);
  }
}

}  // namespace
}  // namespace tubeswarm
