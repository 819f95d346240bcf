// The command line as a user meets it: bad scenes get file:line:col, the field and exit status 2.
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

struct BadScene {
  const char* name;
  const char* yaml;
  const char* where;     // "line:col" of the offending value or key
  const char* field;     // the field named in the message
  const char* says;      // part of what it says
};

constexpr const char* kGood = R"(tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 2
robots:
  placement:
    - positions: [[2, 0], [4, 0]]
)";

const BadScene kBadScenes[] = {
    {"wrong_type", "controller: {k1: fast}\n", "1:18", "controller.k1", "expected a number, got 'fast'"},
    {"quoted_number", "controller: {k1: \"2\"}\n", "1:18", "controller.k1", "quoted string"},
    {"missing_field", "tube:\n  radius: 2\nrobots:\n  placement: []\n", "2:3", "tube", "missing field 'curve'"},
    {"unknown_key", "controller:\n  kl: 2\n", "2:3", "controller.kl", "did you mean 'k1'?"},
    {"negative_width", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: -2\nrobots:\n  placement: [{positions: [[2, 0]]}]\n",
     "4:11", "tube.radius", "expected a positive number"},
    {"avoidance_not_above_safety", "robots:\n  safety_radius: 0.5\n  avoidance_radius: 0.4\n  placement: []\ntube: {}\n",
     "3:21", "robots.avoidance_radius", "must be larger than safety_radius"},
    {"overlapping_robots", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 2\nrobots:\n  placement:\n    - positions: [[2, 0], [2.5, 0]]\n",
     "7:27", "robots.placement[0].positions[1]", "overlap"},
    {"robot_outside", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 2\nrobots:\n  placement:\n    - positions: [[2, 5]]\n",
     "7:19", "robots.placement[0].positions[0]", "outside the tube"},
    {"robot_touching_wall", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 2\nrobots:\n  placement:\n    - positions: [[2, 1.8]]\n",
     "7:19", "robots.placement[0].positions[0]", "from the wall"},
    {"not_regular", "tube:\n  curve:\n    - arc: {from: [0, 0], heading: 0, radius: 1, angle: 90}\n  radius: 1.5\nrobots:\n  placement: [{positions: [[0.3, 0]]}]\n",
     "2:3", "tube", "not regular"},
    {"bad_expression", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  upper: 2\n  lower: {expression: \"1 + \"}\nrobots:\n  placement: [{positions: [[2, 0]]}]\n",
     "5:28", "tube.lower.expression", "bad expression"},
    {"yaml_syntax", "tube: [1, 2\nrobots: 3\n", "2:7", "", "YAML syntax error"},
    {"duplicate_key", "controller: {k1: 1, k1: 2}\n", "1:21", "controller.k1", "duplicate field 'k1'"},
    {"unknown_piece", "tube:\n  curve:\n    - lien: {from: [0, 0], to: [20, 0]}\n  radius: 2\nrobots:\n  placement: []\n",
     "3:7", "tube.curve[0]", "did you mean 'line'?"},
    {"pieces_apart", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n    - line: {from: [21, 0], to: [30, 0]}\n  radius: 2\nrobots:\n  placement: []\n",
     "4:7", "tube.curve[1]", "must join"},
    {"corner", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n    - line: {to: [30, 5]}\n  radius: 2\nrobots:\n  placement: []\n",
     "4:7", "tube.curve[1]", "must be C^1"},
    {"empty_file", "", "1:1", "", "the scene is empty"},
    {"nan_literal", "controller: {k1: .nan}\n", "1:18", "controller.k1", "finite number"},
    {"infinite_literal", "simulation: {dt: -.inf}\n", "1:18", "simulation.dt", "finite number"},
    {"spline_x_backwards", "tube:\n  curve:\n    - spline: {points: [[0, 0], [10, 1], [5, 0]]}\n  radius: 2\nrobots:\n  placement: []\n",
     "3:42", "tube.curve[0].spline.points[2]", "x must increase"},
    {"loop_not_closed", "tube:\n  closed: true\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 2\nrobots:\n  placement: []\n",
     "4:5", "tube.curve", "not at its start"},
    {"position_off_curve", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: {piecewise: [{at: 0, r: 2}, {at: {x: 80}, r: 1}]}\nrobots:\n  placement: []\n",
     "4:48", "tube.radius.piecewise[1].at.x", "never reaches x = 80"},
    {"unknown_controller", "controller: {type: flow}\n", "1:20", "controller.type", "expected one of flow_adaptive, baseline"},
    {"too_narrow", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 0.4\nrobots:\n  placement: []\n",
     "2:3", "tube", "too narrow"},
    {"huge_swarm", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 2\nrobots:\n  placement:\n    - grid: {origin: [1, 0], rows: 100000, columns: 10000, spacing: 1.1}\n",
     "7:13", "robots.placement[0].grid", "would need about 1024 GB"},
    {"fractional_rows", "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 2\nrobots:\n  placement:\n    - grid: {origin: [1, 0], rows: 2.5, columns: 2, spacing: 1.1}\n",
     "7:36", "robots.placement[0].grid.rows", "whole number"},
};

void PrintTo(const BadScene& bad, std::ostream* os) { *os << bad.name; }

class BadSceneTest : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneTest, IsRefusedWithPositionFieldAndExitStatusTwo) {
  const BadScene& bad = GetParam();
  const fs::path dir = test::temp_dir(bad.name);
  const std::string file = test::write_file(dir / "scene.yaml", bad.yaml);
  const test::CommandResult r = test::run_tubeswarm("validate " + file);
  EXPECT_EQ(r.status, 2) << r.output;
  std::string prefix = "tubeswarm: " + file + ":" + bad.where + ": ";
  if (*bad.field) prefix += std::string(bad.field) + ": ";
  EXPECT_EQ(r.output.rfind(prefix, 0), 0u) << "expected it to start with\n  " << prefix << "\ngot\n  " << r.output;
  EXPECT_NE(r.output.find(bad.says), std::string::npos) << r.output;
  // run refuses it the same way, and leaves no output folder behind.
  const test::CommandResult run = test::run_tubeswarm("run " + file + " --out " + (dir / "out").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Cli, BadSceneTest, ::testing::ValuesIn(kBadScenes),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Cli, BadSetValueNamesTheCommandLine) {
  const fs::path dir = test::temp_dir("set");
  const std::string file = test::write_file(dir / "scene.yaml", kGood);
  const test::CommandResult r = test::run_tubeswarm("validate " + file + " --set controller.k1=abc");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output.rfind("tubeswarm: command line (--set controller.k1=abc): controller.k1: expected a number", 0), 0u)
      << r.output;
  const test::CommandResult typo = test::run_tubeswarm("validate " + file + " --set controller.kk4=1");
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.output.find("did you mean 'k4'?"), std::string::npos) << typo.output;
  fs::remove_all(dir);
}

TEST(Cli, BinaryFileIsNotAScene) {
  const fs::path dir = test::temp_dir("binary");
  const std::string file = test::write_file(dir / "scene.yaml", std::string("\x7f" "ELF\0\0\x01", 7));
  const test::CommandResult r = test::run_tubeswarm("validate " + file);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find(file + ":1:1: not a text file"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(Cli, MissingFileAndBadArgumentsExitTwo) {
  EXPECT_EQ(test::run_tubeswarm("validate /nonexistent/scene.yaml").status, 2);
  EXPECT_EQ(test::run_tubeswarm("run").status, 2);
  EXPECT_EQ(test::run_tubeswarm("frobnicate").status, 2);
  EXPECT_EQ(test::run_tubeswarm("run " + test::source_path("scenes/paper_narrow.yaml") + " --out /tmp/x --controller pid").status, 2);
}

TEST(Cli, HelpAnswersForTheToolAndEachCommand) {
  const test::CommandResult top = test::run_tubeswarm("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.output.find("run"), std::string::npos);
  EXPECT_NE(top.output.find("validate"), std::string::npos);
  const test::CommandResult run = test::run_tubeswarm("run --help");
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.output.find("--controller"), std::string::npos);
  EXPECT_NE(run.output.find("--set"), std::string::npos);
}

TEST(Cli, ValidateDescribesTheTube) {
  const test::CommandResult r = test::run_tubeswarm("validate " + test::source_path("scenes/paper_narrow.yaml"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("length 70.47 m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("narrow sections (r_s < r_c <= 2 r_s): 2"), std::string::npos);
  EXPECT_NE(r.output.find("robots: 25"), std::string::npos);
}

TEST(Cli, RunWritesMetricsAndSummaryAndRefusesAFileAsOutputFolder) {
  const fs::path dir = test::temp_dir("run");
  const std::string file = test::write_file(dir / "scene.yaml", kGood);
  const test::CommandResult r = test::run_tubeswarm("run " + file + " --out " + (dir / "out").string() + " --duration 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "metrics.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  for (const auto& entry : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left behind: " << entry.path();
  test::write_file(dir / "afile", "x");
  const test::CommandResult bad = test::run_tubeswarm("run " + file + " --out " + (dir / "afile").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("is a file, not a folder"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm

namespace tubeswarm {
namespace {

TEST(Cli, BenchPrintsOneJsonObjectWithStageTimesBox2DAloneAndMemory) {
  const test::CommandResult r =
      test::run_tubeswarm("bench " + test::source_path("scenes/paper_narrow.yaml") + " --steps 50 --threads 1 --robots 20");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* key : {"\"robots\":20", "\"steps\":50", "\"threads\":1", "\"wall_seconds\":", "\"robot_steps_per_second\":",
                          "\"stage_seconds\":{\"projection\":", "\"density\":", "\"control\":", "\"physics\":",
                          "\"contacts\":", "\"metrics\":", "\"box2d_only_seconds\":", "\"peak_rss_bytes\":"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1);  // one line
  EXPECT_EQ(test::run_tubeswarm("bench " + test::source_path("scenes/paper_narrow.yaml") + " --robots 26").status, 2);
}

}  // namespace
}  // namespace tubeswarm
