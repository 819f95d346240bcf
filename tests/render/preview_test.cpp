// The preview, by decoding the PNG it writes: robots and walls where the scene puts them, the width plot's
// curves where r_u(l) and r_d(l) are; and the command line's preview and validate --preview.
#include "render/preview.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "render/image.hpp"
#include "render_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

const Rgba kWallColour = {33, 38, 46, 255};     // kWall
const Rgba kUpperInk = {31, 92, 191, 255};      // preview.cpp's r_u line
const Rgba kLowerInk = {217, 115, 26, 255};     // and r_d's

Rgba pixel(const Image& image, const Vec2& p) {
  const auto px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
  return {px[0], px[1], px[2], px[3]};
}

// The nearest distance of a colour within a few pixels of p (lines are thin and anti-aliased).
int nearest(const Image& image, const Vec2& p, const Rgba& colour, int reach = 2) {
  int best = 1000;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) best = std::min(best, test::channel_distance(pixel(image, p + Vec2(dx, dy)), colour));
  return best;
}

TEST(Preview, DrawsTheRobotsTheWallsAndTheWidthsWhereTheSceneHasThem) {
  // An asymmetric straight tube: r_u narrows from 3 to 1.5 m, r_d is 2 m throughout.
  const Scene scene = test::scene_from(
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [30, 0]}\n"
      "  upper: {pieces: [{constant: 3, to: 10}, {cosine: 1.5, to: 20}, {constant: 1.5}]}\n  lower: 2\n"
      "robots:\n  placement:\n    - grid: {centre: [4, 0], rows: 3, columns: 2, spacing: 1.2}\n");
  const auto dir = test::temp_dir("preview");
  const std::string path = (dir / "p.png").string();
  const PreviewReport report = preview(scene, {path, 1200, 800, false});
  const Image image = read_png(path);
  ASSERT_EQ(image.width, 1200);
  ASSERT_EQ(image.height, 800);
  for (const Vec2& p : scene.initial_positions)
    EXPECT_LE(test::channel_distance(pixel(image, report.tube_view.to_pixel(p)), test::kRobotColour), 2) << p.transpose();
  for (double l : {5.0, 15.0, 25.0}) {
    EXPECT_LE(nearest(image, report.tube_view.to_pixel(scene.tube.upper_wall(l)), kWallColour), 10) << "upper wall at l = " << l;
    EXPECT_LE(nearest(image, report.tube_view.to_pixel(scene.tube.lower_wall(l)), kWallColour), 10) << "lower wall at l = " << l;
  }
  // Half-way between the walls, away from the robots: the tube's fill, not a wall.
  EXPECT_GT(test::channel_distance(pixel(image, report.tube_view.to_pixel({25.0, -0.25})), kWallColour), 100);
  // The plot: r(l) mapped with the axes the report gives (top of the axis at 1.1 x the widest width).
  const PixelRect& a = report.plot;
  auto plot_pixel = [&](double l, double r) { return Vec2(a.x + a.width * l / 30.0, a.y + a.height * (1.0 - r / 3.3)); };
  for (double l : {3.0, 15.0, 27.0}) {
    EXPECT_LE(nearest(image, plot_pixel(l, scene.tube.r_u(l).value), kUpperInk), 30) << "r_u at l = " << l;
    EXPECT_LE(nearest(image, plot_pixel(l, 2.0), kLowerInk), 30) << "r_d at l = " << l;
  }
  fs::remove_all(dir);
}

TEST(Preview, TheCommandWritesThePngAndRefusesAFolder) {
  const auto dir = test::temp_dir("preview_cli");
  const std::string scene = test::source_path("scenes/paper_narrow.yaml");
  auto r = test::run_tubeswarm("preview " + scene + " --out '" + (dir / "a.png").string() + "' --labels --width 800 --height 500");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_png((dir / "a.png").string()).width, 800);
  r = test::run_tubeswarm("validate " + scene + " --preview '" + (dir / "b.png").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("valid scene 'paper_narrow'"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "b.png"));
  r = test::run_tubeswarm("preview " + scene + " --out '" + dir.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("command line (--out " + dir.string() + "): is a folder: expected the PNG file to write"),
            std::string::npos) << r.output;
  r = test::run_tubeswarm("validate " + scene + " --preview /no/such/folder/p.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("command line (--preview /no/such/folder/p.png): no folder /no/such/folder"), std::string::npos) << r.output;
  r = test::run_tubeswarm("preview " + scene + " --out x.png --width 0");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("command line (--width): expected a whole number from 32 to 7680, got '0'"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(Preview, TheRegularityMarginIsKappaTimesTheInnerWidth) {
  // An arc of radius 10 with r = 2: kappa r = 0.2 along it.
  const Scene scene = test::scene_from(
      "tube:\n  curve:\n    - arc: {from: [0, 0], heading: 0, radius: 10, angle: 90}\n  radius: 2\n"
      "robots:\n  placement: [{positions: [[1, 0.2]]}]\n");
  EXPECT_NEAR(regularity_margin(scene.tube).worst, 0.2, 1e-6);
}

}  // namespace
}  // namespace tubeswarm
