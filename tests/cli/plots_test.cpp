// The run plots of tools/plots.py (what make_plots draws for render and compare): each PNG's Description holds
// the numbers handed to matplotlib, checked here against runs whose answers are worked out by hand.
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

constexpr double kDt = 0.01;        // [s] the scenes' step
constexpr double kRowEvery = 0.1;   // [s] a metrics row every 10 steps
constexpr double kStored = 1e-6;    // [m] trajectories.h5 keeps l and lambda as 32-bit floats

// Three baseline robots on a straight tube of half-width 2, farther apart than r_s + r_a and farther than r_a
// from the walls: no barrier acts, so each moves along +x at k1 = 2 m/s and keeps its lambda.
constexpr double kX[] = {2, 4, 6};
constexpr double kLambda[] = {-1.0, 0.5, 1.2};
std::string straight_run_yaml(bool trajectories) {
  return test::straight_tube_yaml(20, 2, "    - positions: [[2, -1], [4, 0.5], [6, 1.2]]\n",
                                  std::string("controller: {type: baseline}\nsimulation: {duration: 8.5}\n") +
                                      (trajectories ? "output: {trajectories: true}\n" : ""));
}

// tools/plots.py on one run folder; its exit status and everything it printed.
test::CommandResult plots(const fs::path& run, const fs::path& out, const std::string& flags = "") {
  return test::run_shell("/usr/bin/python3 '" + test::source_path("tools/plots.py") + "' --out '" + out.string() +
                         "' " + flags + " '" + run.string() + "' 2>&1");
}

// Every PNG's Description in a folder, by file name.
nlohmann::json descriptions(const fs::path& folder) {
  const auto r = test::run_shell("/usr/bin/python3 -c \"import glob, json, os, sys; from PIL import Image; "
                                 "print(json.dumps({os.path.basename(p): json.loads(Image.open(p).text['Description']) "
                                 "for p in glob.glob(os.path.join(sys.argv[1], '*.png'))}))\" '" + folder.string() + "' 2>&1");
  EXPECT_EQ(r.status, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

fs::path run_scene_to_folder(const fs::path& dir, const std::string& yaml) {
  const std::string scene = test::write_file(dir / "scene.yaml", yaml);
  const auto r = test::run_tubeswarm("run '" + scene + "' --out '" + (dir / "run").string() + "' -q");
  EXPECT_EQ(r.status, 0) << r.output;
  return dir / "run";
}

TEST(Plots, EveryAxisOfEveryRunPlotCarriesItsUnit) {
  const fs::path dir = test::temp_dir("plots_units");
  const fs::path run = run_scene_to_folder(dir, straight_run_yaml(true));
  const auto r = plots(run, dir / "plots");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json all = descriptions(dir / "plots");
  for (const char* name : {"amd.png", "distances.png", "density_error.png", "exits.png", "spacetime.png", "lateral.png"})
    EXPECT_TRUE(all.contains(name)) << name;
  const std::regex with_unit(R"(.+ \[[^\]]+\]$)");
  for (const auto& [name, d] : all.items()) {
    bool has_x = false;
    for (const auto& axes : d.at("axes")) {
      const std::string x = axes.at("xlabel"), y = axes.at("ylabel");
      EXPECT_TRUE(std::regex_match(y, with_unit)) << name << ": y axis '" << y << "'";
      // A shared t axis is labelled once, under the lowest plot.
      if (!x.empty()) EXPECT_TRUE(std::regex_match(x, with_unit)) << name << ": x axis '" << x << "'";
      has_x = has_x || !x.empty();
    }
    EXPECT_TRUE(has_x) << name << ": no x axis label";
  }
  EXPECT_EQ(all["density_error.png"]["axes"][0]["ylabel"], "||ρ̂ − ρd|| over R_O [1/m]");
  EXPECT_EQ(all["lateral.png"]["axes"][0]["xlabel"], "lambda [m]");
  fs::remove_all(dir);
}

TEST(Plots, ExitsSpaceTimeAndLateralDrawWhatTheRobotsDid) {
  const fs::path dir = test::temp_dir("plots_numbers");
  const fs::path run = run_scene_to_folder(dir, straight_run_yaml(true));
  ASSERT_EQ(plots(run, dir / "plots").status, 0);
  const nlohmann::json all = descriptions(dir / "plots");
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(run / "summary.json"));

  // Robot k reaches C(L) at (20 - x_k) / k1: 7 s and 8 s; the robot from x = 2 is at 19 m when the run ends.
  const nlohmann::json& exits = all["exits.png"]["runs"][0];
  ASSERT_EQ(exits["t"].size(), 2u) << exits;
  EXPECT_NEAR(exits["t"][0].get<double>(), 7.0, kDt);
  EXPECT_NEAR(exits["t"][1].get<double>(), 8.0, kDt);
  EXPECT_EQ(exits["exited"], (nlohmann::json{1, 2}));
  EXPECT_EQ(exits["exited"].back(), summary["exited"]);
  EXPECT_EQ(exits["t"], summary["exit_times"]);

  // One line per robot, each from its start to its last row in the tube.
  const nlohmann::json& space = all["spacetime.png"]["runs"][0];
  EXPECT_EQ(space["robots"], 3);
  ASSERT_EQ(space["lines"].size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const nlohmann::json& line = space["lines"][k];
    EXPECT_EQ(line["robot"], k);
    EXPECT_EQ(line["t_first"], 0.0);
    EXPECT_NEAR(line["l_first"].get<double>(), kX[k], kStored);
  }
  EXPECT_NEAR(space["lines"][0]["l_last"].get<double>(), 2 + 2 * 8.5, 1e-3);
  EXPECT_EQ(space["lines"][0]["points"], 86);  // every row of 0 .. 8.5 s
  for (int k : {1, 2}) {
    const double exit = (20 - kX[k]) / 2;
    const double last = space["lines"][k]["t_last"];
    EXPECT_LT(last, exit) << k;
    EXPECT_GE(last, exit - kRowEvery - kDt) << k;
    EXPECT_EQ(space["lines"][k]["points"], std::lround(exit / kRowEvery)) << k;  // rows at t < exit
  }

  // Constant widths: the middle, l = 10, which every robot crosses at its own lambda.
  const nlohmann::json& lateral = all["lateral.png"]["runs"][0];
  EXPECT_EQ(lateral["chosen"], "middle");
  EXPECT_DOUBLE_EQ(lateral["l"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(lateral["r_u"].get<double>(), 2.0);
  ASSERT_EQ(lateral["lambda"].size(), 3u) << lateral;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(lateral["robot"][k], k);
    EXPECT_NEAR(lateral["lambda"][k].get<double>(), kLambda[k], kStored);
  }
  // 20 bins of 0.2 m from -2: lambda -1 in bin 5, 0.5 in bin 12, 1.2 in bin 16.
  nlohmann::json counts = nlohmann::json::array();
  for (int b = 0; b < 20; ++b) counts.push_back(b == 5 || b == 12 || b == 16 ? 1 : 0);
  EXPECT_EQ(lateral["counts"], counts);

  // --section chooses the cross-section.
  ASSERT_EQ(plots(run, dir / "at15", "--section 15").status, 0);
  const nlohmann::json given = descriptions(dir / "at15")["lateral.png"]["runs"][0];
  EXPECT_EQ(given["chosen"], "given");
  EXPECT_DOUBLE_EQ(given["l"].get<double>(), 15.0);
  EXPECT_EQ(given["robot"], (nlohmann::json{0, 1, 2}));
  fs::remove_all(dir);
}

TEST(Plots, TheLateralPlotDefaultsToTheNarrowestCrossSection) {
  const fs::path dir = test::temp_dir("plots_narrowest");
  // Half-width 2 narrowing to 1.5 at l = 12 and widening again: the knot is the minimum (monotone pieces).
  const fs::path run = run_scene_to_folder(dir, "tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n"
                                      "  radius: {table: [{at: 0, r: 2}, {at: 12, r: 1.5}, {at: 20, r: 2}]}\n"
                                      "robots:\n  placement:\n    - positions: [[4, 0.3]]\n"
                                      "simulation: {duration: 6}\noutput: {trajectories: true}\n");
  ASSERT_EQ(plots(run, dir / "plots").status, 0);
  const nlohmann::json lateral = descriptions(dir / "plots")["lateral.png"]["runs"][0];
  EXPECT_EQ(lateral["chosen"], "narrowest");
  EXPECT_NEAR(lateral["l"].get<double>(), 12.0, 20.0 / 2000);  // trajectories.h5 samples the widths every L / 2000
  EXPECT_NEAR(lateral["r_u"].get<double>(), 1.5, 1e-6);
  EXPECT_EQ(lateral["robot"], (nlohmann::json{0}));
  fs::remove_all(dir);
}

TEST(Plots, ARunWithoutTrajectoriesIsSaidAndItsTrajectoryPlotsSkipped) {
  const fs::path dir = test::temp_dir("plots_no_h5");
  const fs::path run = run_scene_to_folder(dir, straight_run_yaml(false));
  const auto r = plots(run, dir / "plots");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("has no trajectories.h5 (the run did not write it: --set output.trajectories=true)"),
            std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "plots/exits.png"));
  EXPECT_FALSE(fs::exists(dir / "plots/spacetime.png"));
  EXPECT_FALSE(fs::exists(dir / "plots/lateral.png"));
  EXPECT_EQ(plots(run, dir / "quiet", "--quiet").output, "");
  fs::remove_all(dir);
}

TEST(Plots, ASectionOffTheTubeIsRefusedBeforeAnyPlotIsWritten) {
  const fs::path dir = test::temp_dir("plots_bad_section");
  const fs::path run = run_scene_to_folder(dir, straight_run_yaml(true));
  for (const char* section : {"21", "-1", "nan"}) {
    const auto r = plots(run, dir / "plots", std::string("--section ") + section);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(std::string("command line (--section ")), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "plots")) << section;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
