// robots.inflow and robots.recycle as the loader reads them (src/load/inflow_reader.cpp): the slots of the
// spawn line, the ids reserved, and each refusal at its field.
#include "load/inflow_reader.hpp"

#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

std::string fed(const std::string& inflow, double radius = 3.0, const std::string& extra = "") {
  return "tube:\n  curve:\n    - line: {from: [0, 0], to: [40, 0]}\n  radius: " + std::to_string(radius) +
         "\nrobots:\n  inflow: " + inflow + "\n" + extra;
}

TEST(InflowReader, SlotsSpanTheEntranceClearOfTheWallsAndAtTheirSpacing) {
  const Scene s = test::scene_from(fed("{rate: 1}"));
  // r_s = 0.5, margin 0.05: lambda in [-3 + 0.55, 3 - 0.55], spacing 2 r_s + 2 margin = 1.1: 5 slots.
  EXPECT_DOUBLE_EQ(s.inflow.at, 0.55);
  EXPECT_DOUBLE_EQ(s.inflow.clearance, 1.1);
  ASSERT_EQ(s.inflow.slots.size(), 5u);
  EXPECT_DOUBLE_EQ(s.inflow.slots.front(), -2.45);
  EXPECT_DOUBLE_EQ(s.inflow.slots.back(), 2.45);
  for (size_t k = 1; k < s.inflow.slots.size(); ++k) EXPECT_GE(s.inflow.slots[k] - s.inflow.slots[k - 1], 1.1);
  EXPECT_EQ(s.inflow.capacity, 31) << "1/s over the default 30 s, and one";
}

TEST(InflowReader, BodiesLargerThanTheirSafetyDiscsSetTheSlotsClearance) {
  const Scene s = test::scene_from(fed("{rate: 1}\n  safety_radius: 0.4\n  avoidance_radius: 0.6\n  body_radius: 0.6"));
  EXPECT_DOUBLE_EQ(s.inflow.clearance, 2 * 0.6 + 2 * 0.04) << "2 r_b + 2 margin, r_b the body";
  EXPECT_DOUBLE_EQ(s.inflow.at, 0.6 + 0.04);
}

TEST(InflowReader, ASpawnLineGivenByXAndASpacing) {
  const Scene s = test::scene_from(fed("{rate: 2, at: {x: 3}, spacing: 2, until: 10}"));
  EXPECT_NEAR(s.inflow.at, 3.0, 1e-9);
  EXPECT_EQ(s.inflow.slots.size(), 3u) << "4.9 m across at 2 m apart";
  EXPECT_EQ(s.inflow.capacity, 21) << "arrivals stop at 10 s";
}

TEST(InflowReader, RefusesWhatCannotWorkAtItsField) {
  struct Case {
    std::string yaml, field, says;
  };
  const Case cases[] = {
      {fed("{}"), "robots.inflow", "expected rate"},
      {fed("{rate: -1}"), "robots.inflow.rate", ">= 0"},
      {fed("{rate: 1, schedule: [[0, 1]]}"), "robots.inflow.schedule", "not both"},
      {fed("{schedule: [[1, 1]]}"), "robots.inflow.schedule[0][0]", "starts at 0"},
      {fed("{schedule: [[0, 1], [0, 2]]}"), "robots.inflow.schedule[1][0]", "after the row before"},
      {fed("{schedule: [[0, 1, 2]]}"), "robots.inflow.schedule[0]", "[from, rate]"},
      {fed("{rate: 1, spacing: 0.5}"), "robots.inflow.spacing", "diameter"},
      {fed("{rate: 1, arrivals: sometimes}"), "robots.inflow.arrivals", "regular"},
      {fed("{rate: 1, at: 0.2}", 0.54), "robots.inflow.at", "too narrow"},
      {fed("{rate: 1, at: 50}"), "robots.inflow.at", "not on the tube"},
      {fed("{rate: 1}", 3.0, "simulation: {until: all_exited}\n"), "robots.inflow", "all_exited"},
      {fed("{rate: 1e6}"), "robots.inflow.rate", "at most"},
      {fed("{rate: 1, colour: red}"), "robots.inflow.colour", ""},
      {fed("{rate: 1, at: 39.6}"), "robots.inflow.at", "no room before the exit"},
      {fed("{rate: 1, at: 39.46}", 3.0, "  model: unicycle\n"), "robots.inflow.at", "expected at below 39.45 m"},
      {fed("{rate: 1000}", 1.0, "  latency_steps: 5000\nsimulation: {duration: 200}\n"), "robots.latency_steps", "GB"},
      {fed("{rate: 5}", 3.0, "arena: {from: [-1, -4], to: [41, 4], robotarium_checks: true}\n"), "arena", "places or reserves"},
  };
  for (const Case& c : cases) {
    const std::string why = test::scene_refusal(c.yaml);
    EXPECT_NE(why.find(c.field), std::string::npos) << c.yaml << "\n -> " << why;
    EXPECT_NE(why.find(c.says), std::string::npos) << c.yaml << "\n -> " << why;
  }
}

TEST(InflowReader, ALoopHasNoEntrance) {
  const std::string ring =
      "tube:\n  closed: true\n  curve:\n    - parametric: {x: \"10*cos(s)\", y: \"10*sin(s)\", s: [0, 2*pi], segments: 256}\n"
      "  radius: 2\nrobots:\n  placement:\n    - positions: [[10, 0]]\n  recycle: true\n";
  EXPECT_NE(test::scene_refusal(ring).find("closed tube"), std::string::npos) << test::scene_refusal(ring);
}

TEST(OutputSections, AreReadAsPositionsOnTheCurveInIncreasingL) {
  const std::string base = "tube:\n  curve:\n    - line: {from: [0, 0], to: [40, 0]}\n  radius: 3\n"
                           "robots:\n  placement:\n    - positions: [[2, 0]]\n";
  const Scene s = test::scene_from(base + "output: {sections: [5, {x: 20}, 40], measure_from: 3}\n");
  ASSERT_EQ(s.output.sections.size(), 3u);
  EXPECT_NEAR(s.output.sections[1], 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.output.section_length, 2.0) << "4 r_s by default";
  EXPECT_DOUBLE_EQ(s.output.measure_from, 3.0);
  EXPECT_NE(test::scene_refusal(base + "output: {sections: [10, 5]}\n").find("output.sections[1]"), std::string::npos);
  EXPECT_NE(test::scene_refusal(base + "output: {sections: [41]}\n").find("not on the tube"), std::string::npos);
  EXPECT_EQ(test::scene_refusal(base + "output: {measure_from: 30}\n"), "")
      << "a window past the run's end is empty (its figures null), not an error: a short --duration of a traffic scene";
  EXPECT_NE(test::scene_refusal(base + "output: {measure_from: -1}\n").find("output.measure_from"), std::string::npos);
}

}  // namespace
}  // namespace tubeswarm
