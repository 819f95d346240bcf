// Label placement: the taken pixels against brute-force geometry, and the first free candidate chosen.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "render/label_placement.hpp"

namespace tubeswarm {
namespace {

// Is p inside the triangle abc (either winding)? Written here from the signs of three cross products.
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  auto side = [](const Vec2& o, const Vec2& u, const Vec2& v) {
    return (u.x() - o.x()) * (v.y() - o.y()) - (u.y() - o.y()) * (v.x() - o.x());
  };
  const double d1 = side(a, b, p), d2 = side(b, c, p), d3 = side(c, a, p);
  return !((d1 < 0 || d2 < 0 || d3 < 0) && (d1 > 0 || d2 > 0 || d3 > 0));
}

TEST(TakenPixels, APolygonTakesThePixelsWhoseCentresLieInsideIt) {
  const PixelRect window{10, 5, 60, 40};
  TakenPixels taken(window, window);
  const Vec2 a(12.3, 7.1), b(66.2, 20.4), c(25.7, 43.9);
  taken.take_polygon({a, b, c});
  int inside = 0;
  for (int y = window.y; y < window.y + window.height; ++y)
    for (int x = window.x; x < window.x + window.width; ++x) {
      const bool expected = in_triangle({x + 0.5, y + 0.5}, a, b, c);
      inside += expected;
      EXPECT_EQ(taken.taken(x, y), expected) << x << ", " << y;
    }
  EXPECT_GT(inside, 500);
}

TEST(TakenPixels, APolylineTakesThePixelsWithinItsReach) {
  const PixelRect window{0, 0, 50, 50};
  TakenPixels taken(window, window);
  taken.take_polyline({{5, 5}, {45, 5}, {45, 45}}, 2.0);
  EXPECT_TRUE(taken.taken(20, 5));
  EXPECT_TRUE(taken.taken(20, 6));   // centre 1.5 px from the line
  EXPECT_FALSE(taken.taken(20, 7));  // 2.5 px
  EXPECT_TRUE(taken.taken(46, 30));
  EXPECT_FALSE(taken.taken(42, 30));
  EXPECT_FALSE(taken.taken(25, 25));
}

TEST(TakenPixels, ABoxIsFreeExactlyWhenNoPixelInItIsTaken) {
  const PixelRect window{0, 0, 80, 60};
  const PixelRect allowed{5, 0, 70, 60};  // columns 0..4 and 75..79 outside the panel
  TakenPixels taken(window, allowed);
  taken.take_box({30, 20, 40, 24});
  std::mt19937 random(7);
  std::uniform_real_distribution<double> x(-5.0, 85.0), y(-5.0, 65.0), size(1.0, 20.0);
  int free = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double x0 = x(random), y0 = y(random);
    const PixelBox box{x0, y0, x0 + size(random), y0 + size(random)};
    bool expected = true;
    for (int py = static_cast<int>(std::floor(box.y0)) - 1; py <= static_cast<int>(box.y1) + 1; ++py)
      for (int px = static_cast<int>(std::floor(box.x0)) - 1; px <= static_cast<int>(box.x1) + 1; ++px) {
        const bool centre_in = px + 0.5 >= box.x0 && px + 0.5 < box.x1 && py + 0.5 >= box.y0 && py + 0.5 < box.y1;
        if (!centre_in) continue;
        const bool outside = px < 5 || px >= 75 || py < 0 || py >= 60;
        const bool in_taken = px >= 30 && px < 40 && py >= 20 && py < 24;
        if (outside || in_taken) expected = false;
      }
    free += expected;
    EXPECT_EQ(taken.free(box), expected) << box.x0 << " " << box.y0 << " " << box.x1 << " " << box.y1;
  }
  EXPECT_GT(free, 200);
  EXPECT_LT(free, 1800);
}

TEST(PlaceLabel, TakesTheFirstFreeCandidateAndKeepsLaterLabelsOffIt) {
  const PixelRect window{0, 0, 100, 100};
  TakenPixels taken(window, window);
  taken.take_box({0, 0, 100, 50});  // the upper half is taken
  const std::vector<PixelBox> candidates = {{10, 10, 30, 20}, {10, 45, 30, 55}, {10, 60, 30, 70}, {40, 60, 60, 70}};
  const auto first = place_label(taken, candidates, 3.0);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->y0, 60);
  EXPECT_EQ(first->x0, 10);
  // The same candidates again: the first label and its 3 px gap are taken, so the next lands beside it.
  const auto second = place_label(taken, candidates, 3.0);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->x0, 40);
  EXPECT_FALSE(place_label(taken, candidates, 3.0)) << "no candidate left free";
}

TEST(LabelCandidates, StartBesideTheAnchorInTheDirectionAskedAndKeepTheGap) {
  const Vec2 anchor(100, 100), size(40, 10);
  const std::vector<PixelBox> c = label_candidates(anchor, {1, 0}, size, 3.0, 5.0, 2);
  ASSERT_EQ(c.size(), 3u * 16u);
  EXPECT_NEAR(c[0].x0, 103.0, 1e-9);  // its left edge 3 px right of the anchor
  EXPECT_NEAR(0.5 * (c[0].y0 + c[0].y1), 100.0, 1e-9);
  EXPECT_NEAR(c[15].x1, 97.0, 1e-9) << "the last of a ring points the other way";
  for (const PixelBox& b : c) {
    EXPECT_NEAR(b.width(), 40.0, 1e-9);
    EXPECT_NEAR(b.height(), 10.0, 1e-9);
    // Every box keeps at least the gap from the anchor.
    const double dx = std::max({b.x0 - anchor.x(), 0.0, anchor.x() - b.x1});
    const double dy = std::max({b.y0 - anchor.y(), 0.0, anchor.y() - b.y1});
    EXPECT_GE(std::hypot(dx, dy), 3.0 - 1e-9);
  }
  EXPECT_NEAR(c[16].x0, 108.0, 1e-9) << "the next ring 5 px further out";
}

}  // namespace
}  // namespace tubeswarm
