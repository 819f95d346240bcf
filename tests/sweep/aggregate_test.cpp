// A sweep's tables from hand-made summaries (src/sweep/aggregate.cpp): which run is a point's worst, what
// counts as a contact, and the medians that count runs which never reached a time as later than all.
#include "sweep/aggregate.hpp"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sweep_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

// A summary.json with the fields the tables read.
void summary(const fs::path& dir, const std::string& run, int exited, double closest, long robot_robot, long robot_wall,
             const nlohmann::json& makespan) {
  fs::create_directories(dir / "runs" / run);
  const nlohmann::json s = {{"exited", exited},
                            {"exit_times", nlohmann::json::array()},
                            {"min_robot_distance", closest},
                            {"min_wall_distance", 1.0},
                            {"throughput", {{"makespan", makespan}}},
                            {"contacts", {{"robot_robot", robot_robot}, {"robot_wall", robot_wall}}}};
  test::write_file(dir / "runs" / run / "summary.json", s.dump());
}

struct Tables {
  SweepPlan plan;
  SweepTables tables;
};

// Two points of four repetitions, every run done, their summaries written by `write`.
template <class Write>
Tables tables_of(const fs::path& dir, Write write) {
  const SweepSpec spec = load_sweep_spec_text(
      "scene: " + test::source_path("scenes/paper_narrow.yaml") + "\ngrid: {controller.k4: [0, 4]}\nrepetitions: 4\n", "spec.yaml");
  Tables t{plan_sweep(spec, "text", "v"), {}};
  write();
  t.tables = sweep_tables(dir.string(), spec, t.plan, std::vector<RunOutcomeRow>(t.plan.runs.size(), {"done", "", 0}));
  return t;
}

// Fewest exits first, however close another run came; among equal exits, the closest approach; the first of
// equals.
TEST(SweepTables, APointsWorstRunHasTheFewestExitsThenTheClosestApproach) {
  const fs::path dir = test::temp_dir("aggregate_worst");
  const Tables t = tables_of(dir, [&] {
    summary(dir, "p000-r00", 3, 0.90, 0, 0, 5.0);
    summary(dir, "p000-r01", 2, 1.20, 0, 0, 5.0);  // fewest exits, though the farthest apart
    summary(dir, "p000-r02", 3, 0.80, 0, 0, 5.0);
    summary(dir, "p000-r03", 2, 1.30, 0, 0, 5.0);
    summary(dir, "p001-r00", 4, 1.10, 0, 0, 5.0);
    summary(dir, "p001-r01", 4, 0.95, 0, 0, 5.0);  // equal exits: the closest
    summary(dir, "p001-r02", 4, 0.95, 0, 0, 5.0);  // as close, but later
    summary(dir, "p001-r03", 4, 1.00, 0, 0, 5.0);
  });
  EXPECT_EQ(t.tables.worst, (std::vector<std::string>{"p000-r01", "p001-r01"}));
  fs::remove_all(dir);
}

// A run with any contact, robot-robot or robot-wall, is a contact run: 3 of 4 at p000 (one of them touching
// only a wall), none at p001; Wilson's interval of 3 / 4 worked by hand with z = 1.96.
TEST(SweepTables, AContactRunIsOneThatTouchedARobotOrAWall) {
  const fs::path dir = test::temp_dir("aggregate_contacts");
  const Tables t = tables_of(dir, [&] {
    summary(dir, "p000-r00", 1, 1.0, 2, 0, 5.0);
    summary(dir, "p000-r01", 1, 1.0, 0, 1, 5.0);  // a wall only
    summary(dir, "p000-r02", 1, 1.0, 1, 3, 5.0);
    summary(dir, "p000-r03", 1, 1.0, 0, 0, 5.0);
    for (const char* r : {"p001-r00", "p001-r01", "p001-r02", "p001-r03"}) summary(dir, r, 1, 1.0, 0, 0, 5.0);
  });
  ASSERT_EQ(t.tables.points.size(), 2u);
  const Proportion& c = t.tables.points[0].contact;
  EXPECT_EQ(c.k, 3);
  EXPECT_EQ(c.n, 4);
  const double z = 1.959963984540054, n = 4, p = 0.75;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  EXPECT_NEAR(c.lo, centre - half, 1e-12);
  EXPECT_NEAR(c.hi, centre + half, 1e-12);
  EXPECT_EQ(t.tables.points[1].contact.k, 0);
  fs::remove_all(dir);
}

// Runs that never emptied the tube (makespan null) count as later than every run that did: the median of
// {4, 6, never, never} is (6 + never) / 2, not reached, so NaN; of {4, 6, 8, never}, (6 + 8) / 2 = 7.
TEST(SweepTables, TheMakespanMedianCountsRunsThatNeverEmptiedTheTubeAsLater) {
  const fs::path dir = test::temp_dir("aggregate_median");
  const Tables t = tables_of(dir, [&] {
    summary(dir, "p000-r00", 1, 1.0, 0, 0, 4.0);
    summary(dir, "p000-r01", 1, 1.0, 0, 0, 6.0);
    summary(dir, "p000-r02", 1, 1.0, 0, 0, nullptr);
    summary(dir, "p000-r03", 1, 1.0, 0, 0, nullptr);
    summary(dir, "p001-r00", 1, 1.0, 0, 0, 8.0);
    summary(dir, "p001-r01", 1, 1.0, 0, 0, 4.0);
    summary(dir, "p001-r02", 1, 1.0, 0, 0, nullptr);
    summary(dir, "p001-r03", 1, 1.0, 0, 0, 6.0);
  });
  EXPECT_TRUE(std::isnan(t.tables.points[0].makespan_median));
  EXPECT_DOUBLE_EQ(t.tables.points[1].makespan_median, 7.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
