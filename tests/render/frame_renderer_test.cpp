// Frames decoded as pictures: robots, background, heat map, HUD text, and a golden image.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "render/image.hpp"
#include "render_support.hpp"

namespace tubeswarm {
namespace {

using test::Frame;

const Rgba kWhite = {255, 255, 255, 255};
const Rgba kTubeFillColour = {236, 240, 245, 255};

TEST(FrameRenderer, ThePixelAtEachRobotsCentreHasTheRobotColour) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: density"));
  const State state = initial_state(scene);
  const Frame f = test::draw_frame(scene, state);
  for (int i : state.active)
    EXPECT_LE(test::channel_distance(f.at(state.pos.col(i)), test::kRobotColour), 2) << "robot " << i;
}

TEST(FrameRenderer, OutsideTheTubeIsBackgroundEvenWhereTheDensityIsHigh) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: density"));
  const State state = initial_state(scene);
  const Frame f = test::draw_frame(scene, state);
  // Just beyond the upper wall (r = 2 m) beside the block, where rho_hat is near its peak.
  EXPECT_EQ(f.at({3.2, 2.4}), kWhite);
  EXPECT_EQ(f.at({3.2, -2.4}), kWhite);
  EXPECT_EQ(f.at({10.0, 3.0}), kWhite);
  // And inside, beside the block, the heat map is drawn.
  EXPECT_NE(f.at({3.2, 1.8}), kWhite);
}

TEST(FrameRenderer, TheHeatMapIsBrighterWhereRobotsAreDenser) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: density, velocity_arrows: false"));
  const State state = initial_state(scene);
  const Frame f = test::draw_frame(scene, state);
  // Between the block's robots, beside it, near the lone robot, and far from every robot.
  const double among = luminance(f.at({2.6, -0.6}));
  const double beside = luminance(f.at({6.0, 0.0}));
  const double lone = luminance(f.at({15.0, -0.5}));
  const double empty = luminance(f.at({10.0, 1.5}));
  EXPECT_GT(among, beside);
  EXPECT_GT(beside, lone);
  EXPECT_GT(lone, empty);
  // Far from every robot rho_hat is ~0: the colour map's bottom.
  EXPECT_LE(test::channel_distance(f.at({10.0, 1.5}), colour_table(ColourMap::Density).front()), 3);
}

// One density model: the heat map's field is density.cpp's rho_hat, texel by texel, for the paper's 25
// robots at t = 0, within what single precision, the kernels' cut at kKernelReach h and linear binning allow:
// N kernels cut at exp(-kKernelReach^2 / 2) of their peak 1 / (2 pi N h^2), binning's (dx^2 + dy^2) / (8 h^2)
// of that peak per kernel (docs/rendering.md), and float sums of them.
TEST(FrameRenderer, TheDensityLayersFieldIsTheKernelDensityEstimateOfDensityCpp) {
  const Scene scene = load_scene(test::source_path("scenes/paper_narrow.yaml"), {"render.width=640", "render.height=360"});
  const State state = initial_state(scene);
  FrameRenderer renderer(scene, scene.render.width, scene.render.height);
  Camera camera(scene.render.camera);
  renderer.begin_frame();
  renderer.draw_panel(state, "flow_adaptive", camera, {0, 0, scene.render.width, scene.render.height});
  renderer.end_frame();
  const std::vector<FrameRenderer::FieldSample> field = renderer.density_field();
  ASSERT_GT(field.size(), 1000u);
  const double h = scene.controller.h;
  const double cut = std::exp(-0.5 * FrameRenderer::kKernelReach * FrameRenderer::kKernelReach) / (2.0 * M_PI * h * h);
  double dx = field[1].at.x() - field[0].at.x(), dy = 0.0;  // [m] the texels' spacing
  for (const FrameRenderer::FieldSample& s : field)
    if (s.at.y() > field[0].at.y()) {
      dy = s.at.y() - field[0].at.y();
      break;
    }
  ASSERT_GT(dx, 0.0);
  ASSERT_GT(dy, 0.0);
  const double binning = (dx * dx + dy * dy) / (8.0 * h * h) / (2.0 * M_PI * h * h);
  double peak = 0.0, worst = 0.0;
  for (const FrameRenderer::FieldSample& s : field) {
    const double exact = kernel_density(state.pos, state.active, s.at, h).rho;
    peak = std::max(peak, exact);
    worst = std::max(worst, std::abs(s.rho - exact) - (cut + binning + 1e-6 * exact));
  }
  EXPECT_GT(peak, 0.01) << "the field covers the swarm";
  EXPECT_LE(worst, 0.0) << "a texel off density.cpp's rho_hat by more than the bound";
}

// A scene with an arena is framed whole, arena included, and its edges are drawn as walls are.
TEST(FrameRenderer, AnArenaIsFramedAndItsEdgesDrawnLikeWalls) {
  const Scene scene = load_scene(test::source_path("scenes/robotarium_annular.yaml"), {"render.width=640", "render.height=360"});
  const Frame f = test::draw_frame(scene, initial_state(scene));
  const Rgba white = {255, 255, 255, 255};
  for (const Vec2& edge : {Vec2(-1.6, 0.0), Vec2(1.6, 0.3), Vec2(0.0, 1.0), Vec2(0.5, -1.0)})
    EXPECT_GT(test::channel_distance(f.at(edge), white), 100) << "the arena's edge at " << edge.transpose();
  EXPECT_EQ(f.at({-1.5, 0.9}), white) << "inside the arena, outside the tube: background";
}

TEST(FrameRenderer, TheErrorLayerIsRedWhereDenserThanDesiredBlueWhereSparserAndPlainOutsideTheRegion) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: error, velocity_arrows: false"));
  const State state = initial_state(scene);
  const Frame f = test::draw_frame(scene, state);
  const Rgba dense = f.at({2.6, -0.6}), sparse = f.at({10.0, 1.5});
  EXPECT_GT(dense[0], dense[2] + 60) << "rho_hat above rho_d: red";
  EXPECT_GT(sparse[2], sparse[0] + 60) << "rho_hat below rho_d: blue";
  // R_O spans l = 2 .. 15: beyond the lone robot the tube has its plain fill.
  EXPECT_LE(test::channel_distance(f.at({18.0, 1.0}), kTubeFillColour), 2);
  EXPECT_LE(test::channel_distance(f.at({1.0, 1.5}), kTubeFillColour), 2);
}

TEST(FrameRenderer, WithoutADensityLayerTheWholeTubeHasItsPlainFill) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: none, velocity_arrows: false"));
  const State state = initial_state(scene);
  const Frame f = test::draw_frame(scene, state);
  // Inside R_O (l = 2 .. 15), between and beside the robots, and outside it.
  for (const Vec2& p : {Vec2(2.6, -0.6), Vec2(10.0, 1.5), Vec2(6.0, 0.5), Vec2(18.0, 1.0)})
    EXPECT_LE(test::channel_distance(f.at(p), kTubeFillColour), 2) << p.transpose();
}

TEST(FrameRenderer, ARobotInBreachOfTheEnvelopeIsOrangeAndIdsAreLabelled) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: none, velocity_arrows: false, labels: ids"));
  State state = initial_state(scene);
  ASSERT_EQ(state.breaching.size(), 10u);
  state.breaching[9] = 1;  // the lone robot, as watch_safety marks it inside the envelope
  const Frame f = test::draw_frame(scene, state);
  const Rgba orange = {255, 158, 0, 255};  // kBreaching
  // Beside the label at the robot's centre, half a radius to the side.
  EXPECT_LE(test::channel_distance(f.at(state.pos.col(9) + Vec2(0.0, 0.35)), orange), 3);
  EXPECT_LE(test::channel_distance(f.at(state.pos.col(0) + Vec2(0.0, 0.35)), test::kRobotColour), 3);
  // The id's ink at the robot's centre: some pixel of its disc is dark.
  int dark = 0;
  const Vec2 c = f.view.to_pixel(state.pos.col(9));
  for (int dy = -4; dy <= 4; ++dy)
    for (int dx = -4; dx <= 4; ++dx) {
      const auto px = f.image.pixel(static_cast<int>(c.x()) + dx, static_cast<int>(c.y()) + dy);
      dark += px[0] < 100 && px[1] < 100 && px[2] < 100;
    }
  EXPECT_GT(dark, 3) << "no label ink at the robot's centre";
}

TEST(FrameRenderer, TheCommunicationGraphIsDrawnAndRobotsTakeTheColourOfTheirOwnEstimate) {
  const Scene scene = test::scene_from(test::small_render_yaml(
      "layer: none, velocity_arrows: false, graph: true, estimates: true, density_scale: 0.1"));
  State state = initial_state(scene);
  // A link from the block's corner robot 0 to the lone robot 9, and two robots' own estimates.
  state.links = {{0, 9}};
  state.estimate[0].rho_hat = 0.1;   // the top of the colour bar
  state.estimate[1].rho_hat = 0.0;   // its bottom
  const Frame f = test::draw_frame(scene, state, 0.1);
  const Vec2 middle = 0.5 * (state.pos.col(0) + state.pos.col(9));
  EXPECT_GT(test::channel_distance(f.at(middle), kTubeFillColour), 20) << "no link drawn between robots 0 and 9";
  EXPECT_LE(test::channel_distance(f.at(middle + Vec2(0.0, 1.0)), kTubeFillColour), 2) << "beside the link";
  const std::vector<Rgba> map = colour_table(ColourMap::Density);
  EXPECT_LE(test::channel_distance(f.at(state.pos.col(0) + Vec2(0.0, 0.3)), map.back()), 3);
  EXPECT_LE(test::channel_distance(f.at(state.pos.col(1) + Vec2(0.0, 0.3)), map.front()), 3);
  EXPECT_LE(test::channel_distance(f.at(state.pos.col(2) + Vec2(0.0, 0.3)), test::kRobotColour), 3) << "no estimate: plain";
  // Without render.graph the same state shows no link.
  const Scene plain = test::scene_from(test::small_render_yaml("layer: none, velocity_arrows: false"));
  const Frame g = test::draw_frame(plain, state, 0.1);
  EXPECT_LE(test::channel_distance(g.at(middle), kTubeFillColour), 2);
}

TEST(FrameRenderer, ARobotTouchingAnotherIsDrawnInTheWarningColour) {
  // The controller keeps robots apart, so Box2D is driven directly: two robots pushed into each other.
  const Scene scene = test::scene_from(test::straight_tube_yaml(
      20, 2, "    - positions: [[2, 0.6], [2, -0.6], [8, 0]]\n",
      "render: {width: 320, height: 180, velocity_arrows: false}\n"));
  State state = initial_state(scene);
  for (int k = 0; k < 20 && !state.physics->touching(0); ++k) {
    state.physics->drive(0, {Vec2(0.0, -2.0), 0.0});
    state.physics->drive(1, {Vec2(0.0, 2.0), 0.0});
    state.physics->step(scene.simulation.dt, 8, 3);
    for (int i = 0; i < 3; ++i) state.pos.col(i) = state.physics->position(i);
  }
  ASSERT_TRUE(state.physics->touching(0)) << "the robots never touched";
  EXPECT_TRUE(state.physics->touching(1));
  EXPECT_FALSE(state.physics->touching(2));
  const Frame f = test::draw_frame(scene, state);
  const Rgba touching = {255, 43, 43, 255};  // kTouching
  EXPECT_LE(test::channel_distance(f.at(state.pos.col(0)), touching), 2);
  EXPECT_LE(test::channel_distance(f.at(state.pos.col(1)), touching), 2);
  EXPECT_LE(test::channel_distance(f.at(state.pos.col(2)), test::kRobotColour), 2) << "the third robot touches nothing";
}

// A robot 1 m below the upper wall (y = 2) heading straight at it at v_max: its arrow (2 r_s = 1 m long at
// v_max, from the rim at y = 1.5) would reach 0.5 m past the wall. Dark on the plain fill, light on the
// density field: past the wall either would colour the white page.
TEST(FrameRenderer, AVelocityArrowStopsAtTheWall) {
  for (const std::string layer : {"none", "density"}) {
    const Scene scene = test::scene_from(test::straight_tube_yaml(
        20, 2, "    - positions: [[10, 1.0], [5, -1.0]]\n", "render: {width: 640, height: 360, layer: " + layer + "}\n"));
    State state = initial_state(scene);
    state.vel.col(0) = Vec2(0.0, scene.controller.v_max);
    state.vel.col(1) = Vec2(scene.controller.v_max, 0.0);  // along the tube: its arrow is whole
    const Frame f = test::draw_frame(scene, state);
    ASSERT_GT(f.view.pixels_per_metre, 25.0);  // the wall's 2 px line ends within 0.04 m of y = 2
    for (double y = 2.1; y <= 2.6; y += 0.02) EXPECT_EQ(f.at({10.0, y}), kWhite) << layer << ": y = " << y;
    // Inside the tube the arrows are drawn: the extreme luminance across each arrow's line.
    auto across = [&](const Vec2& world, const Vec2& step) {
      double darkest = 1.0, brightest = 0.0;
      for (int k = -2; k <= 2; ++k) {
        const double lum = luminance(f.at(world + k * step / f.view.pixels_per_metre));
        darkest = std::min(darkest, lum);
        brightest = std::max(brightest, lum);
      }
      return layer == "none" ? darkest : brightest;
    };
    const double arrow_at_wall = across({10.0, 1.75}, {1, 0}), arrow_along = across({6.0, -1.0}, {0, 1});
    const double no_arrow = across({10.0 + 1.0, 1.75}, {1, 0});
    if (layer == "none") {
      EXPECT_LT(arrow_at_wall, 0.3);
      EXPECT_LT(arrow_along, 0.3);
      EXPECT_GT(no_arrow, 0.8);
    } else {
      EXPECT_GT(arrow_at_wall, 0.6);  // a 1.6 px line over the field, anti-aliased
      EXPECT_GT(arrow_along, 0.6);
      EXPECT_LT(no_arrow, 0.3);
    }
  }
}

// Is the world point p within `margin` metres of where the tube is drawn: inside its walls, on them, or on
// its end cross-sections? Worked from the tube's own projection and distances, not from the renderer.
bool near_tube(const Scene& scene, const Vec2& p, double margin) {
  const Tube& tube = scene.tube;
  const Curvilinear q = tube.project(p);
  if (q.l >= 0.0 && q.l <= tube.length() && q.lambda <= tube.r_u(q.l).value && q.lambda >= -tube.r_d(q.l).value)
    return true;
  if (scene.walls.distance(p, margin) < margin) return true;
  for (double l : {0.0, tube.length()}) {
    const Tube::SectionEnds e = tube.section_ends(l);
    const Vec2 d = e.upper - e.lower;
    const double t = std::clamp((p - e.lower).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((p - (e.lower + t * d)).norm() < margin) return true;
  }
  return false;
}

bool in_box(const PixelBox& b, int x, int y) { return x + 0.5 >= b.x0 && x + 0.5 < b.x1 && y + 0.5 >= b.y0 && y + 0.5 < b.y1; }

// Pixels of a label's box that are neither the page nor its ink over the page: the distance of each from
// the line between white and the ink, in 8-bit levels.
int pixels_off_the_ink(const Frame& f, const PixelBox& box, const Rgba& ink) {
  const Eigen::Vector3d white(255, 255, 255), dark(ink[0], ink[1], ink[2]);
  const Eigen::Vector3d d = (dark - white).normalized();
  int off = 0;
  for (int y = static_cast<int>(std::floor(box.y0)); y <= static_cast<int>(box.y1); ++y)
    for (int x = static_cast<int>(std::floor(box.x0)); x <= static_cast<int>(box.x1); ++x) {
      if (!in_box(box, x, y)) continue;
      const auto px = f.image.pixel(x, y);
      const Eigen::Vector3d c(px[0], px[1], px[2]);
      const Eigen::Vector3d from = c - white;
      off += (from - from.dot(d) * d).norm() > 40.0 ? 1 : 0;
    }
  return off;
}

// What a frame of a gallery scene must show: both end labels placed, each box holding only its ink on the
// page (no tube, wall, HUD or other label under it); nothing but the page farther than 4 px from the tube
// (no arrow past a wall); and the tube filling the frame: its drawn pixels span `long_side` of the view
// area's longer axis and `short_side` of the other.
void expect_a_frame_that_explains(const Scene& scene, const State& state, double long_side, double short_side) {
  const Frame f = test::draw_frame(scene, state);
  ASSERT_EQ(f.labels.size(), 2u) << "a label found no free place";
  const Rgba entrance = {31, 153, 71, 255}, exit = {204, 41, 66, 255};  // kEntrance, kExit
  for (const PlacedLabel& label : f.labels) {
    EXPECT_EQ(pixels_off_the_ink(f, label.box, label.text == "exit" ? exit : entrance), 0) << label.text;
    EXPECT_GT(label.box.width() * label.box.height(), 50.0) << label.text;
  }
  const PixelBox a = f.labels[0].box, b = f.labels[1].box;
  EXPECT_TRUE(a.x1 <= b.x0 || b.x1 <= a.x0 || a.y1 <= b.y0 || b.y1 <= a.y0) << "the labels overlap";
  const double margin = 4.0 / f.view.pixels_per_metre;
  int stray = 0, outside = 0;
  int x_lo = f.image.width, x_hi = -1, y_lo = f.image.height, y_hi = -1;
  const PixelRect& area = f.view_area;
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x) {
      if (in_box(a.grown(1), x, y) || in_box(b.grown(1), x, y)) continue;
      const auto px = f.image.pixel(x, y);
      const bool page = px[0] == 255 && px[1] == 255 && px[2] == 255;
      if (!page) {
        x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
      }
      if ((x + y) % 2 != 0) continue;  // the tube's geometry on every other pixel: enough, and half the time
      if (near_tube(scene, f.view.to_world({x + 0.5, y + 0.5}), margin)) continue;
      ++outside;
      stray += page ? 0 : 1;
    }
  EXPECT_GT(outside, 1000);
  EXPECT_EQ(stray, 0) << "pixels drawn away from the tube";
  const double across = (x_hi - x_lo + 1.0) / area.width, down = (y_hi - y_lo + 1.0) / area.height;
  std::printf("the tube spans %.2f of the view's width and %.2f of its height\n", across, down);
  const bool wide = area.width >= area.height;
  EXPECT_GE(wide ? across : down, long_side) << "across " << across << ", down " << down;
  EXPECT_GE(wide ? down : across, short_side) << "across " << across << ", down " << down;
}

// The hairpin's exit runs back beside its entrance: above the exit's upper wall (its inner side) lies the
// exit leg itself, where the label used to be drawn.
TEST(FrameRenderer, AHairpinFrameHasItsLabelsOffTheTubeNoArrowPastAWallAndFillsTheFrame) {
  const Scene scene = load_scene(test::source_path("scenes/gallery/hairpin.yaml"), {"render.width=640", "render.height=360"});
  State state = initial_state(scene);
  for (int k = 0; k < 1000; ++k) step(scene, state);  // 10 s: the swarm in the turn
  expect_a_frame_that_explains(scene, state, 0.85, 0.5);
}

// A tall scene in a wide frame (the corridor is 35 m tall and 23 m wide): upright it spans a third of the
// frame's width; the fit turns it to span most of the width and nearly all of the height.
TEST(FrameRenderer, ATallCorridorIsTurnedToFillAWideFrameWithItsLabelsOffTheTube) {
  const Scene scene = load_scene(test::source_path("scenes/gallery/corridor.yaml"), {"render.width=640", "render.height=360"});
  State state = initial_state(scene);
  for (int k = 0; k < 800; ++k) step(scene, state);
  expect_a_frame_that_explains(scene, state, 0.6, 0.85);
}

// Dark pixels (the HUD's ink) in a rectangle of the frame.
int dark_pixels(const Image& image, const PixelRect& r) {
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const auto p = image.pixel(x, y);
      n += luminance({p[0], p[1], p[2], 255}) < 0.25 ? 1 : 0;
    }
  return n;
}

TEST(FrameRenderer, TheHudsTextIsDrawnWhereTheHudIs) {
  const Scene with = test::scene_from(test::small_render_yaml("hud: true"));
  const Scene without = test::scene_from(test::small_render_yaml("hud: false"));
  const Frame a = test::draw_frame(with, initial_state(with));
  const Frame b = test::draw_frame(without, initial_state(without));
  ASSERT_GT(a.hud_text.height, 0);
  // "flow_adaptive  t = 0.00 s" and the counts: a few hundred pixels of ink, with glyph-shaped gaps.
  const int ink = dark_pixels(a.image, a.hud_text);
  EXPECT_GT(ink, 150);
  EXPECT_LT(ink, a.hud_text.width * a.hud_text.height / 4);
  EXPECT_EQ(dark_pixels(b.image, a.hud_text), 0) << "without the HUD that strip is background";
}

TEST(FrameRenderer, DrawingTheSameStateTwiceGivesTheSameBytes) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: density"));
  const State state = initial_state(scene);
  EXPECT_EQ(test::draw_frame(scene, state).image.rgba, test::draw_frame(scene, state).image.rgba);
}

// Anti-aliasing is the shaders' (shape.frag, disc.frag) by default: one sample a pixel, and MSAA only
// when asked for.
TEST(FrameRenderer, TheDefaultIsOneSampleAndMultisamplingOnlyWhenAsked) {
  const Scene plain = test::scene_from(test::small_render_yaml("layer: none"));
  EXPECT_EQ(plain.render.samples, 1);
  EXPECT_EQ(FrameRenderer(plain, 320, 180).samples(), 1);
  const Scene msaa = test::scene_from(test::small_render_yaml("layer: none, samples: 4"));
  EXPECT_EQ(FrameRenderer(msaa, 320, 180).samples(), 4);
}

// A pixel's colour between two regions, strictly: more than `margin` levels from both in some channel.
bool between(const Rgba& p, const Rgba& a, const Rgba& b, int margin) {
  return test::channel_distance(p, a) > margin && test::channel_distance(p, b) > margin;
}

// With one sample, a disc's rim pixels have partial coverage: the pixels whose centres lie within 0.25 px
// of the rim are mixed between the outline and the tube's fill, not one or the other.
TEST(FrameRenderer, ADiscsRimHasIntermediateCoverageWithOneSample) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: none, velocity_arrows: false, hud: false, samples: 1"));
  const State state = initial_state(scene);
  const Frame f = test::draw_frame(scene, state);
  const Vec2 c = f.view.to_pixel(state.pos.col(9));  // the lone robot
  const double r = scene.robots.body_radius * f.view.pixels_per_metre;
  const Rgba outline = {8, 56, 41, 255};  // kRobotOutline
  int rim = 0, mixed = 0;
  for (int y = static_cast<int>(c.y() - r - 2); y <= static_cast<int>(c.y() + r + 2); ++y)
    for (int x = static_cast<int>(c.x() - r - 2); x <= static_cast<int>(c.x() + r + 2); ++x) {
      const double d = (Vec2(x + 0.5, y + 0.5) - c).norm();
      if (std::abs(d - r) > 0.25) continue;
      const auto px = f.image.pixel(x, y);
      rim += 1;
      mixed += between({px[0], px[1], px[2], px[3]}, outline, kTubeFillColour, 40);
    }
  ASSERT_GT(rim, 20);
  EXPECT_GE(mixed, rim * 9 / 10) << rim << " rim pixels, " << mixed << " mixed";
}

// A widening tube's wall, slanted 20 to 40 degrees, one sample a pixel: the wall's outer edge fades into the
// page through pixels of neither colour, where a rasterised line steps from wall to white in every column.
// A one-pixel ramp crossed at a slant leaves some columns with their pixel centres near its ends (within
// 30 levels of wall or page), so most columns, not all, show a mixed pixel; a hard edge shows none.
TEST(FrameRenderer, ADiagonalWallHasNoStairStepWithOneSample) {
  const Scene scene = test::scene_from(
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [12, 0]}\n"
      "  radius:\n    piecewise:\n      - {at: {x: 2}, r: 1}\n      - {at: {x: 10}, r: 4.5}\n"
      "robots:\n  placement:\n    - positions: [[6, 0]]\n"
      "render: {width: 320, height: 180, layer: none, velocity_arrows: false, hud: false, samples: 1}\n");
  const Frame f = test::draw_frame(scene, initial_state(scene));
  ASSERT_FALSE(f.view.turned);
  const Rgba wall = {33, 38, 46, 255};  // kWall
  const std::vector<Vec2>& upper = scene.walls.upper();
  int columns = 0, soft = 0;
  for (size_t k = 0; k + 1 < upper.size(); ++k) {
    const Vec2 d = upper[k + 1] - upper[k];
    const double slope = d.y() / d.x();
    if (!(d.x() > 0.0 && slope > std::tan(20 * M_PI / 180) && slope < std::tan(40 * M_PI / 180))) continue;
    const Vec2 on = f.view.to_pixel(0.5 * (upper[k] + upper[k + 1]));  // on the upper wall's line
    const int x = static_cast<int>(on.x());
    // Up the column from a pixel below the wall's line, inside it, to the white page above.
    bool found_wall = false, mixed = false;
    for (int y = static_cast<int>(on.y()) + 1; y >= static_cast<int>(on.y()) - 6; --y) {
      const auto px = f.image.pixel(x, y);
      const Rgba p = {px[0], px[1], px[2], px[3]};
      if (test::channel_distance(p, wall) <= 30) found_wall = true;
      else if (found_wall && between(p, wall, kWhite, 30)) mixed = true;
    }
    columns += 1;
    soft += found_wall && mixed;
  }
  ASSERT_GE(columns, 5) << "too few slanted wall edges";
  EXPECT_GE(soft, columns * 2 / 3) << soft << " of " << columns << " columns fade from the wall to the page";
}

// The golden frame: tests/golden/small_density.png, made by this test with TUBESWARM_UPDATE_GOLDEN=1.
// Tolerance: Mesa versions may round anti-aliased edges and the colour map's interpolation differently,
// so a pixel may differ by up to 24 levels per channel, at most 0.2 % of pixels (115) may differ by more,
// and the mean difference must stay under half a level: not enough for a robot drawn elsewhere or a changed
// label (the controller's name is 152 dark pixels here).
TEST(FrameRenderer, MatchesTheGoldenFrame) {
  const Scene scene = test::scene_from(test::small_render_yaml("layer: density"));
  State state = initial_state(scene);
  for (int k = 0; k < 150; ++k) step(scene, state);  // 1.5 s: robots moving, arrows drawn
  const Frame f = test::draw_frame(scene, state, 0.05);
  const std::string golden = test::source_path("tests/golden/small_density.png");
  if (std::getenv("TUBESWARM_UPDATE_GOLDEN") != nullptr) {
    // Never a pass: a frame compared with itself proves nothing. Look at the new file, then rerun.
    write_png(golden, f.image, 9);
    FAIL() << "wrote " << golden << "; look at it, then run again without TUBESWARM_UPDATE_GOLDEN";
  }
  const Image expected = read_png(golden);
  ASSERT_EQ(expected.width, f.image.width);
  ASSERT_EQ(expected.height, f.image.height);
  long far = 0;
  double total = 0.0;
  for (size_t k = 0; k < expected.rgba.size(); k += 4) {
    int most = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(expected.rgba[k + c]) - int(f.image.rgba[k + c]));
      total += d;
      most = std::max(most, d);
    }
    far += most > 24 ? 1 : 0;
  }
  const double pixels = static_cast<double>(expected.width) * expected.height;
  EXPECT_LE(far, static_cast<long>(0.002 * pixels));
  EXPECT_LT(total / (3 * pixels), 0.5);
}

}  // namespace
}  // namespace tubeswarm
