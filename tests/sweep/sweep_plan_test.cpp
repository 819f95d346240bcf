#include "sweep/sweep_plan.hpp"

#include <set>

#include <gtest/gtest.h>

#include "sweep_support.hpp"

namespace tubeswarm {
namespace {

using test::source_path;

SweepSpec spec_of(const std::string& body) {
  return load_sweep_spec_text("scene: " + source_path("scenes/paper_narrow.yaml") + "\n" + body, "spec.yaml");
}

TEST(SweepPlan, TheGridRunsFirstAxisSlowestWithARunPerRepetition) {
  const SweepPlan p = plan_sweep(spec_of("grid:\n  controller.k4: [0, 4]\n  controller.h: [1, 2, 3]\nrepetitions: 2\n"),
                                 "text", "v");
  ASSERT_EQ(p.points.size(), 6u);
  ASSERT_EQ(p.runs.size(), 12u);
  EXPECT_EQ(p.points[1].id, "p001");
  EXPECT_EQ(p.points[1].values[0].value, "0");
  EXPECT_EQ(p.points[1].values[1].value, "2");
  EXPECT_EQ(p.points[3].values[0].value, "4");
  EXPECT_EQ(p.points[3].values[1].value, "1");
  EXPECT_EQ(p.runs[3].id, "p001-r01");
  EXPECT_EQ(p.runs[3].overrides,
            (std::vector<std::string>{"controller.k4=0", "controller.h=2", "simulation.seed=" + std::to_string(p.runs[3].seed),
                                      "robots.placement.0.jitter=0.05"}));
}

TEST(SweepPlan, SeedsDependOnTheSpecSeedThePointsValuesAndTheRepetitionOnly) {
  const SweepPlan a = plan_sweep(spec_of("grid: {controller.k4: [0, 4]}\nrepetitions: 5\n"), "text", "v");
  // The same point further down a longer list: the same seeds.
  const SweepPlan b = plan_sweep(spec_of("grid: {controller.k4: [1, 2, 0, 4]}\nrepetitions: 5\n"), "text", "v");
  for (long r = 0; r < 5; ++r) {
    EXPECT_EQ(a.runs[static_cast<size_t>(r)].seed, b.runs[static_cast<size_t>(10 + r)].seed);
    EXPECT_EQ(a.runs[static_cast<size_t>(5 + r)].seed, b.runs[static_cast<size_t>(15 + r)].seed);
  }
  std::set<std::uint64_t> seeds;
  for (const SweepRun& r : b.runs) {
    seeds.insert(r.seed);
    EXPECT_LT(r.seed, 1ull << 53);  // what simulation.seed accepts
  }
  EXPECT_EQ(seeds.size(), b.runs.size());
  const SweepPlan c = plan_sweep(spec_of("grid: {controller.k4: [0, 4]}\nrepetitions: 5\nseed: 2\n"), "text", "v");
  EXPECT_NE(a.runs[0].seed, c.runs[0].seed);
}

TEST(SweepPlan, OneRepetitionRunsThePlacementAsWrittenAndJitterCanBeTurnedOff) {
  const SweepPlan one = plan_sweep(spec_of("grid: {controller.k4: [0]}\n"), "text", "v");
  EXPECT_EQ(one.runs[0].overrides.size(), 2u);  // k4, seed: no jitter
  const SweepPlan off = plan_sweep(spec_of("grid: {controller.k4: [0]}\nrepetitions: 3\njitter: 0\n"), "text", "v");
  EXPECT_EQ(off.runs[0].overrides.size(), 2u);
}

// A field the spec sweeps wins over the one the sweep would add: a swept jitter is the jitter of that
// placement (none is added after it), and a swept seed is the run's seed, in runs.csv as in the run.
TEST(SweepPlan, ASweptJitterOrSeedWinsOverTheSweepsOwn) {
  const SweepPlan jitter = plan_sweep(spec_of("grid: {robots.placement.0.jitter: [0, 0.02]}\nrepetitions: 3\n"),
                                      "text", "v");
  for (const SweepRun& r : jitter.runs) {
    ASSERT_EQ(r.overrides.size(), 2u);
    EXPECT_EQ(r.overrides[0].rfind("robots.placement.0.jitter=", 0), 0u);
    EXPECT_EQ(r.overrides[1].rfind("simulation.seed=", 0), 0u);
  }
  EXPECT_EQ(jitter.runs[0].overrides[0], "robots.placement.0.jitter=0");
  const SweepPlan seeds = plan_sweep(spec_of("grid: {simulation.seed: [7, 1234567]}\n"), "text", "v");
  ASSERT_EQ(seeds.runs.size(), 2u);
  EXPECT_EQ(seeds.runs[0].seed, 7u);
  EXPECT_EQ(seeds.runs[1].seed, 1234567u);
  // Seeds that differ move the grid placement too, through its jitter: else every seed would be one run.
  EXPECT_EQ(seeds.runs[1].overrides,
            (std::vector<std::string>{"simulation.seed=1234567", "robots.placement.0.jitter=0.05"}));
  const SweepPlan fixed = plan_sweep(spec_of("set: {simulation.seed: 5}\ngrid: {controller.k4: [0, 1]}\n"), "text", "v");
  EXPECT_EQ(fixed.runs[1].seed, 5u);
  EXPECT_EQ(fixed.runs[1].overrides, (std::vector<std::string>{"simulation.seed=5", "controller.k4=1"}));
}

TEST(SweepPlan, RandomPointsAreUniformInTheirRangesAndTheSameEveryTime) {
  const std::string body = "random:\n  count: 200\n  ranges: {controller.k2: [0.5, 2.0], controller.k4: [0, 8]}\n";
  const SweepPlan p = plan_sweep(spec_of(body), "text", "v");
  const SweepPlan q = plan_sweep(spec_of(body), "text", "v");
  ASSERT_EQ(p.points.size(), 200u);
  double sum = 0.0;
  for (size_t k = 0; k < p.points.size(); ++k) {
    const double k2 = std::stod(p.points[k].values[0].value);
    EXPECT_GE(k2, 0.5);
    EXPECT_LT(k2, 2.0);
    sum += std::stod(p.points[k].values[1].value);
    EXPECT_EQ(p.points[k].values[0].value, q.points[k].values[0].value);
  }
  EXPECT_NEAR(sum / 200.0, 4.0, 0.5);  // the mean of U(0, 8), within 3 standard errors (0.16 each)
}

TEST(SweepPlan, TheInputsDigestFollowsTheSceneTextTheVersionAndTheOverrides) {
  const SweepSpec s = spec_of("grid: {controller.k4: [0, 4]}\n");
  const SweepPlan a = plan_sweep(s, "text", "v"), b = plan_sweep(s, "text 2", "v"), c = plan_sweep(s, "text", "w");
  EXPECT_NE(a.runs[0].inputs, a.runs[1].inputs);
  EXPECT_NE(a.runs[0].inputs, b.runs[0].inputs);
  EXPECT_NE(a.runs[0].inputs, c.runs[0].inputs);
  EXPECT_EQ(a.runs[0].inputs, plan_sweep(s, "text", "v").runs[0].inputs);
  EXPECT_EQ(digest(""), "cbf29ce484222325");  // FNV-1a's offset basis
}

}  // namespace
}  // namespace tubeswarm
