// The research workflow's traffic claims (docs/traffic.md) on the paper's tube fed for 300 s
// (scenes/traffic/paper_inflow.yaml): below the tube's capacity the exit's flux is the inflow's, above it
// the flux saturates while the entrance's queue grows; ids are never reused; the defaults touch nothing; and
// at every section the counted flux is the density times the speed (q = k v) of a steady flow.
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

nlohmann::json run_at(const fs::path& dir, double rate) {
  const fs::path out = dir / ("rate_" + std::to_string(rate));
  const auto r = test::run_tubeswarm("run " + test::source_path("scenes/traffic/paper_inflow.yaml") + " --out '" +
                                     out.string() + "' -q --set robots.inflow.rate=" + std::to_string(rate));
  EXPECT_EQ(r.status, 0) << r.output;
  return nlohmann::json::parse(test::read_file(out / "summary.json"));
}

TEST(PaperTubeInflow, FluxFollowsTheInflowBelowCapacityAndSaturatesAboveItWithoutAContact) {
  const auto dir = test::temp_dir("traffic");
  std::map<double, nlohmann::json> runs;
  for (double rate : {0.5, 1.0, 3.0}) runs[rate] = run_at(dir, rate);
  for (auto& [rate, s] : runs) {
    const nlohmann::json& f = s["flow"];
    EXPECT_EQ(s["contacts"]["robot_robot"], 0) << rate;
    EXPECT_EQ(s["contacts"]["robot_wall"], 0) << rate;
    EXPECT_EQ(f["measured_seconds"].get<double>(), 240.0);
    // No id reused: each entry took a new id, each robot exited at most once.
    EXPECT_EQ(f["inflow"]["ids_used"], f["inflow"]["entered"]) << rate;
    EXPECT_LE(f["inflow"]["laps_max"].get<int>(), 1) << rate;
    EXPECT_LE(f["inflow"]["ids_used"].get<int>(), f["inflow"]["ids_reserved"].get<int>());
    // q = k v at every section, within 10 %: the counted flux against what density and speed imply.
    for (const nlohmann::json& sec : f["sections"])
      EXPECT_NEAR(sec["density_times_speed"].get<double>(), sec["flux"].get<double>(), 0.1 * sec["flux"].get<double>())
          << "rate " << rate << " at l = " << sec["l"];
  }
  // Below capacity: every robot that arrives leaves, at the rate it came (a regular schedule: within one robot
  // over the 240 s window), and none waited.
  for (double rate : {0.5, 1.0}) {
    const nlohmann::json& f = runs[rate]["flow"];
    EXPECT_NEAR(f["exit"]["flux"].get<double>(), rate, 1.0 / 240.0 + 1e-12) << rate;
    EXPECT_EQ(f["inflow"]["deferred"], 0) << rate;
    for (const nlohmann::json& sec : f["sections"]) EXPECT_NEAR(sec["flux"].get<double>(), rate, 1.0 / 240.0 + 1e-12);
  }
  // Above it: the exit passes far fewer than arrive, and the queue at the entrance holds the rest.
  const nlohmann::json& over = runs[3.0]["flow"];
  const double saturated = over["exit"]["flux"].get<double>();
  EXPECT_GT(saturated, 1.0) << "at least what passed at 1 robot/s";
  EXPECT_LT(saturated, 2.0) << "the necks pass well under 3 robots/s";
  EXPECT_GT(over["inflow"]["waiting_at_end"].get<int>(), 300);
  EXPECT_GT(over["inflow"]["deferred"].get<int>(), 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
