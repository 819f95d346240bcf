// The safety preflight (src/load/preflight.cpp): Euclidean clearance at d_t = r_s and knife-edge symmetry.
#include "load/preflight.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

Scene cosine_neck(const std::vector<std::string>& overrides = {}) {
  return load_scene(test::source_path("scenes/cosine_neck.yaml"), set_overrides(overrides));
}

TEST(Preflight, AStraightTubeOfConstantWidthKeepsTheFullClearanceAndWarnsOfNothing) {
  const Scene s = test::scene_from(test::straight_tube_yaml(20, 2, "    - positions: [[2, 0], [4, 1]]\n"));
  const Preflight p = safety_preflight(s);
  EXPECT_NEAR(p.clearance_ratio, 1.0, 1e-6);
  EXPECT_EQ(p.mirrored_pairs, 0);
  EXPECT_DOUBLE_EQ(p.narrowest_radius, 2.0);
  EXPECT_TRUE(p.warnings.empty());
}

// A constant-width arc has no slope: its walls' chords put a disc at d_t = r_s a hair nearer than r_s
// (a ratio of 0.9998), which is sampling, not steepness, and gives no warning.
TEST(Preflight, AConstantWidthArcIsNotSteep) {
  const Scene s = test::scene_from(R"(
tube:
  curve:
    - line: {from: [0, 0], to: [5, 0]}
    - arc: {radius: 6, angle: 120}
  radius: 2
robots:
  placement:
    - positions: [[1, 0]]
safety: {filter: none}
)");
  const Preflight p = safety_preflight(s);
  EXPECT_LT(p.clearance_ratio, 1.0);
  EXPECT_GT(p.clearance_ratio, 0.99);
  EXPECT_TRUE(p.warnings.empty()) << p.warnings[0];
}

// The GRITSbot's 0.2 m/s in a scene scaled for k1 = 2: 0 exits and 35 stalls in silence before; now warned.
TEST(Preflight, AModelTooSlowForTheGainsIsWarned) {
  const Preflight p = safety_preflight(cosine_neck({"robots.model=unicycle"}));
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("robots.max_speed = 0.2 m/s is below k1 = 2 m/s"), std::string::npos) << p.warnings[0];
  EXPECT_TRUE(safety_preflight(load_scene(test::source_path("scenes/robotarium_annular.yaml"))).warnings.empty());
}

TEST(Preflight, TheCosineNecksSteepestWallGivesTheClearanceOfItsSlope) {
  const Preflight p = safety_preflight(cosine_neck({"safety.filter=none"}));
  // r = 4.4 + 3.6 cos(pi l / 20): |dr/dl| peaks at 3.6 pi / 20 at l = 10 (and 32), where a disc at d_t = r_s
  // is r_s / sqrt(1 + r'^2) from the straight-ish wall, to first order in the wall's curvature.
  const double slope = 3.6 * std::numbers::pi / 20.0;
  EXPECT_NEAR(p.clearance_ratio, 1.0 / std::sqrt(1.0 + slope * slope), 0.01);
  EXPECT_NEAR(std::fmod(p.clearance_l, 22.0), 10.0, 1.0);
  ASSERT_GE(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("steep"), std::string::npos) << p.warnings[0];
  EXPECT_NE(p.warnings[0].find("euclidean"), std::string::npos);
  // The safety filter keeps d_w itself: the same ratio, and no warning.
  const Preflight f = safety_preflight(cosine_neck());
  EXPECT_EQ(f.clearance_ratio, p.clearance_ratio);
  EXPECT_TRUE(f.warnings.empty());
}

TEST(Preflight, AGridSymmetricAboutACurveThatNarrowsIsFlaggedWithoutTheFilterUntilJitterBreaksIt) {
  EXPECT_EQ(safety_preflight(cosine_neck()).mirrored_pairs, 10);  // counted, not warned of: the filter breaks it
  EXPECT_TRUE(safety_preflight(cosine_neck()).warnings.empty());
  const Preflight p = safety_preflight(cosine_neck({"safety.filter=none"}));
  EXPECT_EQ(p.mirrored_pairs, 10);  // rows at y = +-1.35 and +-2.7, five columns
  EXPECT_DOUBLE_EQ(p.narrowest_radius, 0.8);
  ASSERT_EQ(p.warnings.size(), 2u);
  EXPECT_NE(p.warnings[1].find("jitter"), std::string::npos) << p.warnings[1];

  const Preflight j = safety_preflight(cosine_neck({"robots.placement.0.jitter=0.01", "safety.filter=none"}));
  EXPECT_EQ(j.mirrored_pairs, 0);
  EXPECT_EQ(j.warnings.size(), 1u);
}

TEST(Preflight, SymmetryIsHarmlessWhereTheTubeNeverNarrowsToTwoRobots) {
  const Scene s = test::scene_from(test::straight_tube_yaml(20, 3, "    - positions: [[2, 1], [2, -1]]\n"));
  const Preflight p = safety_preflight(s);
  EXPECT_EQ(p.mirrored_pairs, 1);
  EXPECT_TRUE(p.warnings.empty());
}

}  // namespace
}  // namespace tubeswarm
