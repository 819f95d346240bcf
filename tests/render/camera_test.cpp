// Views: a fit view shows its bounds whole; the clip transform agrees with the pixel one; follow eases.
#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "render/camera.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

TEST(Camera, AFitViewShowsTheBoundsWholeInsideTheMargin) {
  const Bounds b{{-3, 1}, {17, 5}};
  const PixelRect rect{10, 20, 300, 100};
  const View v = fit_view(b, rect, 5);
  for (const Vec2& corner : {b.lo, b.hi, Vec2(b.lo.x(), b.hi.y())}) {
    const Vec2 p = v.to_pixel(corner);
    EXPECT_GE(p.x(), rect.x + 5 - 1e-9);
    EXPECT_LE(p.x(), rect.x + rect.width - 5 + 1e-9);
    EXPECT_GE(p.y(), rect.y + 5 - 1e-9);
    EXPECT_LE(p.y(), rect.y + rect.height - 5 + 1e-9);
  }
  EXPECT_LT(v.to_pixel(b.hi).y(), v.to_pixel(b.lo).y()) << "world y up is image y down";
}

TEST(Camera, ClipSpaceAgreesWithPixels) {
  const View v = fit_view({{0, 0}, {10, 2}}, {40, 30, 200, 100}, 4);
  const Mat3 m = v.world_to_clip(320, 180);
  const Mat3 px = pixel_to_clip(320, 180);
  for (const Vec2& w : {Vec2(0, 0), Vec2(10, 2), Vec2(3.5, -1)}) {
    const Vec2 p = v.to_pixel(w);
    EXPECT_NEAR(m[0] * w.x() + m[6], px[0] * p.x() + px[6], 1e-5);
    EXPECT_NEAR(m[4] * w.y() + m[7], px[4] * p.y() + px[7], 1e-5);
  }
}

// A scene twice as tall as wide in a 16:9 rectangle: upright it would fill a quarter of the width; turned a
// quarter clockwise it fills the height with its width and most of the width with its height.
TEST(Camera, AFitTurnsATallSceneSoThatItFillsAWideRectangle) {
  const Bounds tall{{0, 0}, {10, 20}};
  const PixelRect rect{0, 0, 320, 180};
  const View upright = fit_view(tall, rect, 0);
  const View turned = fit_view(tall, rect, 0, true);
  EXPECT_FALSE(upright.turned);
  ASSERT_TRUE(turned.turned);
  EXPECT_DOUBLE_EQ(upright.pixels_per_metre, 9.0);   // 180 px / 20 m
  EXPECT_DOUBLE_EQ(turned.pixels_per_metre, 16.0);   // 320 px / 20 m: 10 m then span 160 of 180 px
  // A rotation, not a mirror: world +y points right, world +x points down.
  const Vec2 o = turned.to_pixel({5, 10});
  EXPECT_NEAR((turned.to_pixel({5, 11}) - o - Vec2(16, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((turned.to_pixel({6, 10}) - o - Vec2(0, 16)).norm(), 0.0, 1e-9);
  for (const Vec2& corner : {tall.lo, tall.hi, Vec2(0, 20), Vec2(10, 0)}) {
    const Vec2 p = turned.to_pixel(corner);
    EXPECT_GE(p.x(), -1e-9);
    EXPECT_LE(p.x(), 320 + 1e-9);
    EXPECT_GE(p.y(), -1e-9);
    EXPECT_LE(p.y(), 180 + 1e-9);
    EXPECT_NEAR((turned.to_world(p) - corner).norm(), 0.0, 1e-9);
  }
  const Bounds seen = turned.visible();
  EXPECT_NEAR(seen.hi.x() - seen.lo.x(), 180.0 / 16.0, 1e-9);
  EXPECT_NEAR(seen.hi.y() - seen.lo.y(), 320.0 / 16.0, 1e-9);
  // A scene a little taller than the rectangle's shape gains less than kTurnGain by turning: upright.
  EXPECT_FALSE(fit_view({{0, 0}, {16, 10}}, rect, 0, true).turned);
  EXPECT_FALSE(fit_view({{0, 0}, {20, 10}}, rect, 0, true).turned) << "a wide scene in a wide rectangle";
}

TEST(Camera, ClipSpaceAgreesWithPixelsInATurnedView) {
  const View v = fit_view({{0, 0}, {2, 10}}, {40, 30, 200, 100}, 4, true);
  ASSERT_TRUE(v.turned);
  const Mat3 m = v.world_to_clip(320, 180);
  const Mat3 px = pixel_to_clip(320, 180);
  for (const Vec2& w : {Vec2(0, 0), Vec2(2, 10), Vec2(3.5, -1)}) {
    const Vec2 p = v.to_pixel(w);
    EXPECT_NEAR(m[0] * w.x() + m[3] * w.y() + m[6], px[0] * p.x() + px[6], 1e-5);
    EXPECT_NEAR(m[1] * w.x() + m[4] * w.y() + m[7], px[4] * p.y() + px[7], 1e-5);
  }
}

TEST(Camera, OnlyTheFitCameraTurns) {
  const Scene scene = test::scene_from(R"(
tube:
  curve:
    - line: {from: [0, 0], to: [0, 30]}
  radius: 2
robots:
  placement:
    - positions: [[0, 5], [0, 8]]
)");
  State state = initial_state(scene);
  std::vector<double> l = {5, 8};
  const OccupiedRegion region = occupied_region(scene.tube, l);
  const PixelRect rect{0, 0, 320, 180};
  EXPECT_TRUE(Camera(CameraMode::Fit).view(scene, state, region, rect, 4, 0.1).turned);
  EXPECT_FALSE(Camera(CameraMode::Follow).view(scene, state, region, rect, 4, 0.1).turned);
}

TEST(Camera, FollowFramesTheOccupiedRegionAndEasesTowardsIt) {
  const Scene scene = test::scene_from(test::straight_tube_yaml(100, 2, "    - positions: [[10, 0], [14, 0]]\n"));
  State state = initial_state(scene);
  std::vector<double> l = {10, 14};
  OccupiedRegion region = occupied_region(scene.tube, l);
  const PixelRect rect{0, 0, 320, 180};
  Camera follow(CameraMode::Follow);
  const View first = follow.view(scene, state, region, rect, 4, 0.1);
  EXPECT_NEAR(first.centre.x(), 12.0, 1e-9);
  Camera fit(CameraMode::Fit);
  EXPECT_GT(first.pixels_per_metre, 2.0 * fit.view(scene, state, region, rect, 4, 0.1).pixels_per_metre);
  // The swarm jumps ahead: the camera moves part of the way, then all of it.
  for (int i = 0; i < 2; ++i) state.pos.col(i).x() += 40.0;
  l = {50, 54};
  region = occupied_region(scene.tube, l);
  const View eased = follow.view(scene, state, region, rect, 4, 0.1);
  EXPECT_GT(eased.centre.x(), 12.0);
  EXPECT_LT(eased.centre.x(), 52.0);
  View later = eased;
  for (int k = 0; k < 200; ++k) later = follow.view(scene, state, region, rect, 4, 0.1);
  EXPECT_NEAR(later.centre.x(), 52.0, 1e-6);
}

}  // namespace
}  // namespace tubeswarm
