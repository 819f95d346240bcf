#include "load/scene_loader.hpp"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

using test::scene_from;

TEST(SceneLoader, ThePaperScenarioLoadsAsModelMdSectionSixDescribesIt) {
  const Scene s = load_scene(test::source_path("scenes/paper_narrow.yaml"));
  EXPECT_EQ(s.robot_count(), 25);
  EXPECT_EQ(s.controller.k4, 4.0);
  EXPECT_EQ(s.controller.h, 2.0);
  EXPECT_EQ(s.simulation.dt, 0.01);
  EXPECT_EQ(s.total_steps(), 3000);
  const auto narrow = s.tube.narrow_sections(0.5);
  ASSERT_EQ(narrow.size(), 2u);
  EXPECT_NEAR(s.tube.frame(narrow[0].at).point.x(), 20.0, 0.01);
  EXPECT_NEAR(s.tube.frame(narrow[1].at).point.x(), 60.0, 0.01);
  EXPECT_NEAR(narrow[0].min_radius, 0.8, 1e-5);  // sampled every 0.01 m
  // The block: x = 2 + 1.55 c, y = gamma_y(2) - 2.025 + 1.35 k.
  const double gy = s.tube.curve().point(*s.tube.curve().first_crossing(0, 2.0)).y();
  EXPECT_NEAR(s.initial_positions[0].x(), 2.0, 1e-12);
  EXPECT_NEAR(s.initial_positions[0].y(), gy - 2.025, 1e-9);
  EXPECT_NEAR(s.initial_positions[24].x(), 2.0 + 4 * 1.55, 1e-12);
  EXPECT_NEAR(s.initial_positions[24].y(), gy - 2.025 + 4 * 1.35, 1e-9);
}

TEST(SceneLoader, TheDensityMethodAndItsCutoff) {
  const std::string paper = test::source_path("scenes/paper_narrow.yaml");
  const std::string neck = test::source_path("scenes/cosine_neck.yaml");
  EXPECT_EQ(load_scene(paper).controller.kde_method, KdeMethod::Exact);  // kde_cutoff: exact, the paper's sum
  EXPECT_EQ(load_scene(paper).controller.kde_cutoff, 0.0);
  EXPECT_EQ(load_scene(neck).controller.kde_cutoff, 8.0);
  EXPECT_EQ(load_scene(neck).controller.kde_method, KdeMethod::Fast);  // the default
  // Beyond the cutoff that fast keeps its bound to, the default sums by cutoff; fast asked for is refused.
  EXPECT_EQ(load_scene(neck, {"controller.kde_cutoff=37"}).controller.kde_method, KdeMethod::Fast);
  EXPECT_EQ(load_scene(neck, {"controller.kde_cutoff=40"}).controller.kde_method, KdeMethod::Cutoff);
  EXPECT_THROW(load_scene(neck, {"controller.kde_cutoff=40", "controller.kde_method=fast"}), SceneError);
  EXPECT_EQ(load_scene(neck, {"controller.kde_method=cutoff"}).controller.kde_method, KdeMethod::Cutoff);
  const Scene fast = load_scene(paper, {"controller.kde_cutoff=6", "controller.kde_method=fast"});
  EXPECT_EQ(fast.controller.kde_method, KdeMethod::Fast);
  EXPECT_EQ(fast.controller.kde_cutoff, 6.0);
  // exact reads no cutoff, so that a sweep may switch methods on a scene that gives one
  const Scene exact = load_scene(neck, {"controller.kde_cutoff=5", "controller.kde_method=exact"});
  EXPECT_EQ(exact.controller.kde_method, KdeMethod::Exact);
  EXPECT_EQ(exact.controller.kde_cutoff, 0.0);
  EXPECT_EQ(load_scene(neck, {"controller.kde_cutoff=exact"}).controller.kde_method, KdeMethod::Exact);
  EXPECT_THROW(load_scene(paper, {"controller.kde_method=fast"}), SceneError);  // a cutoff it cannot have
  EXPECT_THROW(load_scene(neck, {"controller.kde_method=grid"}), SceneError);
}

TEST(SceneLoader, SafeDefaultsAndSafetyFieldsScaleWithTheRobots) {
  const Scene d = test::scene_from(test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n"));
  EXPECT_EQ(d.controller.tube_keeping, TubeKeeping::Section);  // the paper's u3 ...
  EXPECT_EQ(d.safety.filter, SafetyFilter::BarrierCertificate);  // ... and the filter keeps d_w
  EXPECT_DOUBLE_EQ(d.safety.barrier_rate, 50.0);
  EXPECT_DOUBLE_EQ(d.safety.gamma(0.01), 0.5);
  EXPECT_DOUBLE_EQ(d.safety.gamma(0.05), 1.0);  // at most 1
  EXPECT_EQ(d.controller.u4_scaling, U4Scaling::Capped);
  EXPECT_DOUBLE_EQ(d.controller.u4_cap, 0.7);
  EXPECT_DOUBLE_EQ(d.safety.margin, 0.05);       // r_s / 10
  EXPECT_DOUBLE_EQ(d.safety.stall_speed, 0.1);   // k1 / 20
  EXPECT_DOUBLE_EQ(d.safety.stall_seconds, 5.0);
  const Scene s = test::scene_from(test::straight_tube_yaml(
      20, 2, "    - positions: [[2, 0]]\n",
      "  safety_radius: 0.1\n  avoidance_radius: 0.3\ncontroller: {k1: 0.4, tube_keeping: euclidean, u4_cap: 0.85}\n"
      "safety: {stall_seconds: 2, filter: none}\nrender: {labels: ids}\n"));
  EXPECT_EQ(s.controller.tube_keeping, TubeKeeping::Euclidean);
  EXPECT_EQ(s.safety.filter, SafetyFilter::None);
  EXPECT_DOUBLE_EQ(s.controller.u4_cap, 0.85);
  EXPECT_DOUBLE_EQ(s.safety.margin, 0.01);
  EXPECT_DOUBLE_EQ(s.safety.stall_speed, 0.02);
  EXPECT_DOUBLE_EQ(s.safety.stall_seconds, 2.0);
  EXPECT_EQ(s.render.labels, RobotLabels::Ids);
  // The largest margin, r_a - r_s, as the message states it.
  const Scene edge = load_scene_text(test::straight_tube_yaml(20, 2, "    - positions: [[2, 0]]\n"), "inline.yaml",
                                     {"safety.margin=0.2"});
  EXPECT_DOUBLE_EQ(edge.safety.margin, 0.2);
}

TEST(SceneLoader, JitterMovesEachBlockByItsOwnSeededOffsets) {
  const std::string two = "    - positions: [[2, 0], [4, 0]]\n      jitter: 0.2\n    - positions: [[8, 0]]\n";
  const Scene a = test::scene_from(test::straight_tube_yaml(20, 2, two));
  const Scene b = test::scene_from(test::straight_tube_yaml(20, 2, two));
  const Scene c = load_scene_text(test::straight_tube_yaml(20, 2, two), "inline.yaml", {"simulation.seed=2"});
  EXPECT_EQ(a.initial_positions, b.initial_positions);
  EXPECT_NE(a.initial_positions, c.initial_positions);
  EXPECT_GT((a.initial_positions[0] - Vec2(2, 0)).norm(), 0.0);
  EXPECT_LE((a.initial_positions[0] - Vec2(2, 0)).norm(), 0.2);
  EXPECT_EQ(a.initial_positions[2], Vec2(8, 0)) << "the second block has no jitter";
}

TEST(SceneLoader, NumbersMayBeConstantExpressions) {
  const Scene s = scene_from(R"yaml(
tube:
  closed: true
  curve:
    - parametric: {x: "5*cos(s)", y: "3*sin(s)", s: [0, 2*pi]}
  radius: 2/3 + 1/3
robots:
  safety_radius: 1/4
  placement: [{positions: [[5, 0]]}]
controller: {k4: sqrt(16)}
)yaml");
  EXPECT_DOUBLE_EQ(s.robots.safety_radius, 0.25);
  EXPECT_DOUBLE_EQ(s.controller.k4, 4.0);
  EXPECT_NEAR(s.tube.r_u(1.0).value, 1.0, 1e-15);
  EXPECT_TRUE(s.tube.closed());
}

TEST(SceneLoader, AGridIsPlacedByItsOriginOrByItsCentre) {
  const std::string tube = "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 3\nrobots:\n  placement:\n";
  const Scene by_origin = scene_from(tube + "    - grid: {origin: [2, -1], rows: 3, columns: 2, spacing: [1.5, 1]}\n");
  const Scene by_centre = scene_from(tube + "    - grid: {centre: [2.75, 0], rows: 3, columns: 2, spacing: [1.5, 1]}\n");
  ASSERT_EQ(by_centre.robot_count(), 6);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(by_origin.initial_positions[static_cast<size_t>(i)].isApprox(by_centre.initial_positions[static_cast<size_t>(i)]));
  // Columns along +x, rows along +y: robot 1 is the first column's second row.
  EXPECT_TRUE(by_origin.initial_positions[1].isApprox(Vec2(2.0, 0.0)));
  EXPECT_TRUE(by_origin.initial_positions[3].isApprox(Vec2(3.5, -1.0)));  // the second column's first row
}

TEST(SceneLoader, SetOverridesAnyFieldWithAYamlValue) {
  const Scene s = load_scene(test::source_path("scenes/paper_narrow.yaml"),
                             {"controller.k4=2.5", "controller.type=baseline", "robots.placement.0.grid.rows=3"});
  EXPECT_EQ(s.controller.k4, 2.5);
  EXPECT_EQ(s.controller.type, ControllerType::Baseline);
  EXPECT_EQ(s.robot_count(), 15);
}

// An override's value is all text after '=': a tab or a newline inside it is part of the value, never the
// start of a label or of another override (a swept value once set simulation.duration this way).
TEST(SceneLoader, ATabOrNewlineInAnOverrideValueStaysInTheValue) {
  for (const char* sep : {"\t", "\n", "\tsweep#0\t"}) {
    const std::string value = std::string("x") + sep + "simulation.duration=0.5";
    const Scene s = load_scene(test::source_path("scenes/paper_narrow.yaml"), {"name=" + value});
    if (std::string(sep) != "\n") EXPECT_EQ(s.name, value);  // YAML folds a newline in a plain scalar to a space
    EXPECT_EQ(s.simulation.duration, 30.0);
    ASSERT_EQ(s.overrides.size(), 1u);
    EXPECT_EQ(s.overrides[0], "name=" + value);
  }
  try {  // a value that fails names the --set text with the tab shown, on one line
    load_scene(test::source_path("scenes/paper_narrow.yaml"), {"controller.k1=a\tb"});
    ADD_FAILURE() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("command line (--set controller.k1=a\\x09b): controller.k1:", 0), 0u)
        << e.what();
  }
}

TEST(SceneLoader, EveryPieceKindJoinsIntoOneC1Curve) {
  const Scene s = scene_from(R"(
tube:
  curve:
    - line: {from: [0, 0], to: [10, 0]}
    - arc: {radius: 8, angle: 90}
    - polyline: {points: [[18, 8], [18, 20], [30, 20]], corner_radius: 4}
    - spline: {form: parametric, points: [[30, 20], [36, 22], [42, 20]], tangents: [[1, 0], [1, -0.5]]}
    - parametric: {x: "42 + 2*s", y: "20 - s", s: [0, 5]}
  radius: 1.5
robots:
  placement:
    - positions: [[2, 0]]
)");
  const Tube& t = s.tube;
  EXPECT_NEAR(t.frame(10.0 + 8.0 * M_PI / 2).point.x(), 18.0, 1e-9);  // end of the arc
  EXPECT_NEAR(t.frame(10.0 + 8.0 * M_PI / 2).point.y(), 8.0, 1e-9);
  const Vec2 end = t.frame(t.length()).point;
  EXPECT_NEAR(end.x(), 52.0, 1e-6);
  EXPECT_NEAR(end.y(), 15.0, 1e-6);
}

TEST(SceneLoader, WidthsAsTableAndExpressionAndSeparateSides) {
  const Scene s = scene_from(R"yaml(
tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  upper: {table: [{at: 0, r: 2}, {at: {x: 10}, r: 3}, {at: 20, r: 2}]}
  lower: {expression: "1.5 + 0.5 * sin(pi * l / L)"}
robots:
  placement:
    - positions: [[2, 0]]
)yaml");
  EXPECT_NEAR(s.tube.r_u(10.0).value, 3.0, 1e-12);
  EXPECT_NEAR(s.tube.r_d(10.0).value, 2.0, 1e-9);
  EXPECT_NEAR(s.tube.r_d(5.0).slope, 0.5 * M_PI / 20 * std::cos(M_PI / 4), 1e-6);
}

TEST(SceneLoader, RandomPlacementIsInsideApartAndReproducible) {
  const std::string yaml = test::straight_tube_yaml(30, 3, "    - random: {count: 60, from: 1, to: 20}\n",
                                                    "simulation: {seed: 42}\n");
  const Scene a = scene_from(yaml), b = scene_from(yaml);
  ASSERT_EQ(a.robot_count(), 60);
  EXPECT_EQ(a.initial_positions, b.initial_positions);
  for (const Vec2& p : a.initial_positions) {
    EXPECT_GT(a.walls.distance(p), 0.5);
    EXPECT_GE(p.x(), 1.0);
    EXPECT_LE(p.x(), 20.0);
  }
  const Scene c = load_scene_text(yaml, "inline.yaml", {"simulation.seed=43"});
  EXPECT_NE(a.initial_positions, c.initial_positions);
}

TEST(SceneLoader, AClosedLoopWrapsAndHasNoExit) {
  const Scene s = scene_from(R"(
tube:
  closed: true
  curve:
    - arc: {from: [0, -1.2], heading: 0, radius: 1.2, angle: 360}
  radius: 0.25
robots:
  safety_radius: 0.075
  avoidance_radius: 0.12
  placement:
    - positions: [[0, -1.2], [1.2, 0]]
)");
  EXPECT_TRUE(s.tube.closed());
  EXPECT_NEAR(s.tube.length(), 2.4 * M_PI, 1e-9);
}

}  // namespace
}  // namespace tubeswarm

namespace tubeswarm {
namespace {

TEST(SceneLoader, APythonControllerLoadsOnlyForAPythonCallerAndNamesItsFile) {
  const std::filesystem::path dir = test::temp_dir("python_controller");
  test::write_file((dir / "mine.py").string(), "def steer(state):\n    return state.u_safe\n");
  const std::string grid = "    - grid: {origin: [2, -0.5], rows: 2, columns: 2, spacing: 1}\n";
  auto scene_with = [&](const std::string& controller) {
    const std::string path = (dir / "scene.yaml").string();
    test::write_file(path, test::straight_tube_yaml(20, 2, grid, "controller:\n" + controller));
    return path;
  };
  SceneLimits python;
  python.python_controllers = true;
  const std::string path = scene_with("  type: python\n  module: mine.py\n  function: steer\n  params: {gain: 2}\n");
  const Scene s = load_scene(path, {}, python);
  EXPECT_EQ(s.controller.type, ControllerType::Python);
  EXPECT_EQ(s.controller.python_module, (dir / "mine.py").string());  // relative to the scene's folder
  EXPECT_EQ(s.controller.python_function, "steer");
  ASSERT_EQ(s.controller.plugin_params.size(), 1u);
  EXPECT_EQ(s.controller.plugin_params[0].second, 2.0);
  // The command line's load refuses it at controller.type, saying how to run it.
  try {
    load_scene(path);
    FAIL() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.field(), "controller.type");
    EXPECT_NE(std::string(e.what()).find("a python controller runs from Python"), std::string::npos) << e.what();
  }
  auto refusal = [&](const std::string& controller) {
    try {
      load_scene(scene_with(controller), {}, python);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("  type: python\n  module: gone.py\n").find("no such file"), std::string::npos);
  EXPECT_NE(refusal("  type: python\n  module: mine.py\n  function: \"os.system\"\n").find("the name of a function"),
            std::string::npos);
  EXPECT_NE(refusal("  type: python\n  function: steer\n").find("needs controller.module"), std::string::npos);
  EXPECT_NE(refusal("  type: baseline\n  module: mine.py\n").find("read only by controller.type: python"),
            std::string::npos);
  EXPECT_EQ(refusal("  type: python\n"), "");  // the function then comes from the caller
}

}  // namespace
}  // namespace tubeswarm
