#include "sweep/sweep_spec.hpp"

#include <gtest/gtest.h>

#include "load/scene_error.hpp"
#include "sweep_support.hpp"

namespace tubeswarm {
namespace {

using test::source_path;

const std::string kScene = "scene: " + source_path("scenes/paper_narrow.yaml") + "\n";

std::string spec_refusal(const std::string& yaml) {
  try {
    load_sweep_spec_text(yaml, "spec.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepSpec, ReadsTheGridRandomPointsRepetitionsAndSeed) {
  const SweepSpec s = load_sweep_spec_text(kScene + R"(
set: {simulation.duration: 30}
grid:
  controller.k4: [0, 1, 2]
  controller.h: [1, 2]
random:
  count: 4
  ranges: {controller.k2: [0.5, 2.0]}
repetitions: 10
seed: 3
)", "spec.yaml");
  EXPECT_EQ(s.scene, source_path("scenes/paper_narrow.yaml"));
  ASSERT_EQ(s.set.size(), 1u);
  EXPECT_EQ(s.set[0].path, "simulation.duration");
  EXPECT_EQ(s.set[0].value, "30");
  ASSERT_EQ(s.grid.size(), 2u);
  EXPECT_EQ(s.grid[0].values.size(), 3u);
  EXPECT_EQ(s.grid[1].values[1].value, "2");
  EXPECT_EQ(s.grid[1].values[1].location, "spec.yaml:6:21");
  EXPECT_EQ(s.point_count(), 3 * 2 + 4);
  EXPECT_EQ(s.repetitions, 10);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.parameters(), (std::vector<std::string>{"controller.k4", "controller.h", "controller.k2"}));
  // The paper's grid placement moves with no seed: it is the one a sweep jitters, by 0.1 r_s by default.
  EXPECT_EQ(s.unseeded_placements, std::vector<int>{0});
  EXPECT_DOUBLE_EQ(s.jitter, 0.05);
}

TEST(SweepSpec, TheScenePathIsRelativeToTheSpecsFolder) {
  const auto dir = test::temp_dir("sweep_spec");
  std::filesystem::create_directories(dir / "sweeps");
  std::filesystem::copy_file(source_path("scenes/paper_narrow.yaml"), dir / "paper.yaml");
  const std::string spec = test::write_file(dir / "sweeps/a.yaml", "scene: ../paper.yaml\ngrid: {controller.k4: [1]}\n");
  EXPECT_EQ(load_sweep_spec(spec).scene, (dir / "paper.yaml").string());
  test::write_file(dir / "sweeps/b.yaml", "scene: paper.yaml\n");
  EXPECT_NE(spec_refusal(test::read_file(dir / "sweeps/b.yaml")), "");
  std::filesystem::remove_all(dir);
}

TEST(SweepSpec, AValueTheSceneRefusesIsNamedWhereTheSpecGivesIt) {
  const std::string e = spec_refusal(kScene + "grid:\n  controller.k4: [0, -1]\n");
  EXPECT_NE(e.find("spec.yaml:3:22: controller.k4:"), std::string::npos) << e;
  EXPECT_NE(e.find("refuses this value"), std::string::npos) << e;
  const std::string fixed = spec_refusal(kScene + "set: {simulation.duration: 0}\n");
  EXPECT_NE(fixed.find("spec.yaml:2:28: simulation.duration"), std::string::npos) << fixed;
  const std::string unknown = spec_refusal(kScene + "grid:\n  controller.kk4: [1]\n");
  EXPECT_NE(unknown.find("spec.yaml:3:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("did you mean 'k4'"), std::string::npos) << unknown;
}

TEST(SweepSpec, RefusesMalformedSpecsWithTheirPlace) {
  EXPECT_NE(spec_refusal(kScene + "repetitons: 3\n").find("spec.yaml:2:1: "), std::string::npos);
  EXPECT_NE(spec_refusal(kScene + "repetitons: 3\n").find("did you mean 'repetitions'"), std::string::npos);
  EXPECT_NE(spec_refusal(kScene + "grid: {controller.k4: 2}\n").find("expected a list of the values"), std::string::npos);
  EXPECT_NE(spec_refusal(kScene + "grid: {controller.k4: []}\n"), "");
  EXPECT_NE(spec_refusal(kScene + "repetitions: 0\n").find("repetitions"), std::string::npos);
  EXPECT_NE(spec_refusal(kScene + "random: {count: 2, ranges: {controller.k2: [2, 1]}}\n").find("expected lo < hi"),
            std::string::npos);
  EXPECT_NE(spec_refusal(kScene + "random: {count: 2, ranges: {controller.k2: [1]}}\n").find("expected a range [lo, hi]"),
            std::string::npos);
  EXPECT_NE(spec_refusal(kScene + "jitter: 0.5\n").find("expected a jitter below r_s"), std::string::npos);
  EXPECT_NE(spec_refusal("scene: no/such/scene.yaml\n").find("spec.yaml:1:8: scene: no scene file"), std::string::npos);
  EXPECT_NE(spec_refusal(kScene + "grid: {controller.k2: [1]}\nrandom: {count: 1, ranges: {controller.k2: [1, 2]}}\n")
                .find("swept twice"), std::string::npos);
  EXPECT_NE(spec_refusal(kScene + "grid: {'controller.k4=2': [1]}\n").find("expected a scene field path"), std::string::npos);
  EXPECT_NE(spec_refusal(""), "");
  EXPECT_NE(spec_refusal(kScene + "grid: [1, 2]\n").find("expected a mapping"), std::string::npos);
}

// Fields that the sweep itself sets are given with a reason, never overridden in silence.
TEST(SweepSpec, ASeedThatCannotWinIsRefusedWithTheReason) {
  const std::string repeated = spec_refusal(kScene + "grid: {simulation.seed: [1, 2]}\nrepetitions: 3\n");
  EXPECT_NE(repeated.find("the 3 repetitions of each point would be one run"), std::string::npos) << repeated;
  const std::string ranged = spec_refusal(kScene + "random: {count: 2, ranges: {simulation.seed: [1, 9]}}\n");
  EXPECT_NE(ranged.find("spec.yaml:2:46: random.ranges.simulation.seed: a seed is a whole number and is not sampled from a range"), std::string::npos)
      << ranged;
  const std::string expression = spec_refusal(kScene + "grid: {simulation.seed: [2*3]}\n");
  EXPECT_NE(expression.find("expected a seed written as digits"), std::string::npos) << expression;
  const std::string nested = spec_refusal(kScene + "set: {simulation: {seed: 5, duration: 2}}\n");
  EXPECT_NE(nested.find("spec.yaml:2:19: simulation: holds simulation.seed, which the sweep sets"), std::string::npos)
      << nested;
  const std::string jitter = spec_refusal(kScene + "grid: {robots.placement.0: [{grid: {origin: [1, -1], rows: 2, columns: 2, "
                                              "spacing: [1, 1]}, jitter: 0.01}]}\n");
  EXPECT_NE(jitter.find("holds robots.placement.K.jitter"), std::string::npos) << jitter;
  const std::string huge = spec_refusal(kScene + "grid: {simulation.seed: [9007199254740993]}\n");
  EXPECT_NE(huge.find("from 0 to 2^53"), std::string::npos) << huge;
  EXPECT_NE(repeated.find("spec.yaml:3:14: "), std::string::npos) << repeated;  // at repetitions
  const std::string equal = spec_refusal(kScene + "random: {count: 2, ranges: {controller.k2: [1, 1]}}\n");
  EXPECT_NE(equal.find("expected lo < hi, got both ends 1: one value is not a range; put it under set"),
            std::string::npos)
      << equal;
  EXPECT_NE(spec_refusal(kScene + "random: {count: 2, ranges: {controller.k2: [2, 1.5]}}\n")
                .find("expected lo < hi, got lo 2 and hi 1.5"),
            std::string::npos);
}

TEST(SweepSpec, TheWorkIsBoundedBeforeAnythingIsChecked) {
  // 1,000 x 1,000 points: refused by counting, without checking a million values against the scene.
  std::string values = "[";
  for (int k = 0; k < 1000; ++k) values += (k ? ", " : "") + std::to_string(k + 1);
  values += "]";
  const std::string e = spec_refusal(kScene + "grid:\n  controller.k1: " + values + "\n  controller.k2: " + values + "\n");
  EXPECT_NE(e.find("1000000 points x 1 repetitions, more than the 100000 runs"), std::string::npos) << e;
}

}  // namespace
}  // namespace tubeswarm
