// The colour maps: brighter is denser; the error map is white at zero and dark at both ends.
#include <gtest/gtest.h>

#include "render/colour_map.hpp"

namespace tubeswarm {
namespace {

TEST(ColourMap, DensityLightnessRisesMonotonically) {
  const auto t = colour_table(ColourMap::Density);
  ASSERT_EQ(t.size(), 256u);
  for (size_t k = 1; k < t.size(); ++k) EXPECT_GT(luminance(t[k]), luminance(t[k - 1])) << k;
  EXPECT_LT(luminance(t.front()), 0.01);
  EXPECT_GT(luminance(t.back()), 0.8);
}

TEST(ColourMap, ErrorIsWhiteAtZeroBlueBelowRedAbove) {
  const auto t = colour_table(ColourMap::Error, 257);
  EXPECT_GE(t[128][0], 245);
  EXPECT_GE(t[128][1], 245);
  EXPECT_GE(t[128][2], 245);
  EXPECT_GT(t[0][2], t[0][0]);
  EXPECT_GT(t[256][0], t[256][2]);
  for (size_t k = 1; k <= 128; ++k) EXPECT_GE(luminance(t[k]), luminance(t[k - 1])) << k;
  for (size_t k = 129; k < t.size(); ++k) EXPECT_LE(luminance(t[k]), luminance(t[k - 1])) << k;
}

}  // namespace
}  // namespace tubeswarm
