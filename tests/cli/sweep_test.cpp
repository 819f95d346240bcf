// `tubeswarm sweep` with the local executor, as a user runs it; the Slurm executor's tests, which need the
// test cluster, are in sweep/slurm_executor_test.cpp.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <set>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run/output.hpp"
#include "sweep_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::run_tubeswarm;

std::string sweep(const fs::path& spec, const fs::path& out, const std::string& extra = "") {
  return "sweep '" + spec.string() + "' --out '" + out.string() + "' " + extra;
}

TEST(SweepCommand, WritesTheManifestTablesPlotsAndReport) {
  const auto dir = test::temp_dir("sweep");
  const auto r = run_tubeswarm(sweep(test::small_spec(dir), dir / "out"));
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out/sweep.json"));
  ASSERT_EQ(m["runs"].size(), 12u);
  EXPECT_EQ(m["parameters"], (nlohmann::json{"controller.k4", "controller.h"}));
  EXPECT_EQ(m["runs"][0]["status"], "done");
  EXPECT_EQ(m["runs"][0]["output"], "runs/p000-r00");
  EXPECT_EQ(m["spec"]["digest"].get<std::string>().size(), 16u);
  EXPECT_TRUE(fs::exists(dir / "out/runs/p003-r02/summary.json"));
  EXPECT_TRUE(fs::exists(dir / "out/runs/p003-r02/metrics.csv"));
  const auto runs = test::csv_rows(read_file(dir / "out/runs.csv"));
  ASSERT_EQ(runs.size(), 13u);  // the header and a row per run
  // Each column once: summary.json's own seed is summary.seed beside the sweep's seed column.
  std::set<std::string> names(runs[0].begin(), runs[0].end());
  EXPECT_EQ(names.size(), runs[0].size());
  EXPECT_EQ(names.count("summary.seed"), 1u);
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(runs[0].begin(), runs[0].end(), name) - runs[0].begin());
  };
  EXPECT_EQ(runs[5][column("seed")], runs[5][column("summary.seed")]);
  const auto points = test::csv_rows(read_file(dir / "out/points.csv"));
  ASSERT_EQ(points.size(), 5u);
  EXPECT_EQ(points[0][0], "point");
  EXPECT_EQ(points[0][1], "controller.k4");
  EXPECT_EQ(points[1][3], "3");  // runs of the point
  // The repetitions of a point differ (the jittered grid), so its minimum distance has a spread.
  size_t sd = 0;
  for (size_t k = 0; k < points[0].size(); ++k)
    if (points[0][k] == "min_robot_distance_sd") sd = k;
  ASSERT_GT(sd, 0u);
  EXPECT_GT(std::stod(points[1][sd]), 0.0);
  EXPECT_TRUE(fs::exists(dir / "out/plots/amd_mean_vs_controller_k4.png"));
  EXPECT_TRUE(fs::exists(dir / "out/plots/p_contact_vs_controller_h.png"));
  const std::string report = read_file(dir / "out/report.md");
  EXPECT_NE(report.find("| p003 | 4 | 2 | 3/3 |"), std::string::npos) << report;
  fs::remove_all(dir);
}

TEST(SweepCommand, TheTablesDoNotDependOnTheJobCount) {
  const auto dir = test::temp_dir("sweep_jobs");
  const std::string spec = test::small_spec(dir);
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "one", "--jobs 1 -q")).status, 0);
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "two", "--jobs 2 -q")).status, 0);
  EXPECT_EQ(test::runs_without_wall_times(dir / "one"), test::runs_without_wall_times(dir / "two"));
  EXPECT_EQ(read_file(dir / "one/points.csv"), read_file(dir / "two/points.csv"));
  fs::remove_all(dir);
}

TEST(SweepCommand, ResumingKeepsDoneRunsAndRunsWhatChanged) {
  const auto dir = test::temp_dir("sweep_resume");
  const std::string spec = test::small_spec(dir);
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "out")).status, 0);
  const std::string points = read_file(dir / "out/points.csv");
  auto again = run_tubeswarm(sweep(spec, dir / "out"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("12 done before, 0 to run"), std::string::npos) << again.output;
  EXPECT_EQ(read_file(dir / "out/points.csv"), points);
  // A run whose status is gone, and one whose output is gone, run again; the others are kept.
  fs::remove(dir / "out/status/p001-r01.json");
  fs::remove(dir / "out/runs/p002-r00/summary.json");
  again = run_tubeswarm(sweep(spec, dir / "out"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("10 done before, 2 to run"), std::string::npos) << again.output;
  EXPECT_EQ(read_file(dir / "out/points.csv"), points);
  // A changed spec: the new points run, the kept ones do not, and a point taken out leaves the tables.
  test::write_file(dir / "spec.yaml", "scene: " + test::source_path("scenes/paper_narrow.yaml") +
                                         "\nset: {simulation.duration: 2}\ngrid:\n  controller.k4: [0, 4, 8]\n"
                                         "  controller.h: [1, 2]\nrepetitions: 3\nseed: 7\n");
  again = run_tubeswarm(sweep(spec, dir / "out"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("6 points x 3 repetitions = 18 runs; 12 done before, 6 to run"), std::string::npos)
      << again.output;
  EXPECT_EQ(test::csv_rows(read_file(dir / "out/points.csv")).size(), 7u);
  fs::remove_all(dir);
}

// A run is done only for the inputs it ran with: a changed `set:` reruns every run, though no id changes.
TEST(SweepCommand, ResumingAfterTheSpecsSetChangedRunsEveryRunAgain) {
  const auto dir = test::temp_dir("sweep_set");
  const auto spec_with = [&](double duration) {
    return test::write_file(dir / "spec.yaml", "scene: " + test::source_path("scenes/paper_narrow.yaml") +
                                                   "\nset: {simulation.duration: " + std::to_string(duration) +
                                                   "}\ngrid: {controller.k4: [0, 4]}\nrepetitions: 1\n");
  };
  ASSERT_EQ(run_tubeswarm(sweep(spec_with(0.5), dir / "out")).status, 0);
  const auto again = run_tubeswarm(sweep(spec_with(0.25), dir / "out"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("2 runs; 0 done before, 2 to run"), std::string::npos) << again.output;
  for (const char* run : {"p000-r00", "p001-r00"})
    EXPECT_EQ(nlohmann::json::parse(read_file(dir / "out/runs" / run / "summary.json"))["duration"], 0.25) << run;
  fs::remove_all(dir);
}

// points.csv recomputed from the runs' own summary.json files: the mean, the sample standard deviation and
// Student's t interval of a metric (t(0.975, 4) = 2.7764, from the published table), and P(contact) with
// Wilson's interval (z = 1.96), on a sweep where some runs touch and some do not (no filter, weak u2).
TEST(SweepCommand, ThePointsTableIsTheRunsOwnSummariesWithTheirIntervals) {
  const auto dir = test::temp_dir("sweep_points");
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/paper_narrow.yaml") + "\nset: {safety.filter: none, simulation.duration: 8}\n"
      "grid: {controller.k2: [0.006, 1]}\nrepetitions: 5\n");
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "out", "-q")).status, 0);
  const auto rows = test::csv_rows(read_file(dir / "out/points.csv"));
  ASSERT_EQ(rows.size(), 3u);
  const auto at = [&](size_t row, const std::string& name) {
    const auto it = std::find(rows[0].begin(), rows[0].end(), name);
    EXPECT_NE(it, rows[0].end()) << "no column " << name;
    return it == rows[0].end() ? NAN : std::stod(rows[row][it - rows[0].begin()]);
  };
  const double t4 = 2.7764451051977987, z = 1.959963984540054;
  long touching_points = 0, clean_points = 0;
  for (size_t p = 1; p < rows.size(); ++p) {
    std::vector<double> closest;
    long touched = 0;
    for (int r = 0; r < 5; ++r) {
      const nlohmann::json s = nlohmann::json::parse(
          read_file(dir / "out/runs" / (rows[p][0] + "-r0" + std::to_string(r)) / "summary.json"));
      closest.push_back(s["min_robot_distance"]);
      touched += s["contacts"]["robot_robot"].get<long>() + s["contacts"]["robot_wall"].get<long>() > 0;
    }
    double mean = 0, squares = 0;
    for (double d : closest) mean += d / 5.0;
    for (double d : closest) squares += (d - mean) * (d - mean);
    const double sd = std::sqrt(squares / 4.0), half = t4 * sd / std::sqrt(5.0);
    EXPECT_NEAR(at(p, "min_robot_distance_mean"), mean, 1e-12);
    EXPECT_NEAR(at(p, "min_robot_distance_sd"), sd, 1e-12);
    EXPECT_NEAR(at(p, "min_robot_distance_ci95_lo"), mean - half, 1e-9);
    EXPECT_NEAR(at(p, "min_robot_distance_ci95_hi"), mean + half, 1e-9);
    const double n = 5, k = static_cast<double>(touched), q = k / n;
    const double centre = (q + z * z / (2 * n)) / (1 + z * z / n);
    const double w = z * std::sqrt(q * (1 - q) / n + z * z / (4 * n * n)) / (1 + z * z / n);
    EXPECT_EQ(at(p, "contact_runs"), k);
    EXPECT_NEAR(at(p, "p_contact"), q, 1e-12);
    EXPECT_NEAR(at(p, "p_contact_ci95_lo"), std::max(0.0, centre - w), 1e-9);
    EXPECT_NEAR(at(p, "p_contact_ci95_hi"), std::min(1.0, centre + w), 1e-9);
    touching_points += touched > 0 && touched < 5;
    clean_points += touched == 0;
  }
  // The sweep is the one meant: a point whose runs differ in touching, and one that touches nothing.
  EXPECT_EQ(touching_points, 1);
  EXPECT_EQ(clean_points, 1);
  // The plots are of these numbers: each PNG's Description holds the lists tools/sweep_plots.py handed to
  // matplotlib, and the picture has pixels of the line's colour (#d1495b). Where matplotlib put them is not
  // checked.
  for (const auto& [metric, mean, lo, hi] :
       {std::tuple{"p_contact", "p_contact", "p_contact_ci95_lo", "p_contact_ci95_hi"},
        std::tuple{"min_robot_distance", "min_robot_distance_mean", "min_robot_distance_ci95_lo", "min_robot_distance_ci95_hi"}}) {
    const fs::path png = dir / "out/plots" / (std::string(metric) + "_vs_controller_k2.png");
    const auto read = test::run_shell("/usr/bin/python3 -c \"import sys; from PIL import Image; im = Image.open(sys.argv[1]).convert('RGB'); "
                                      "print(sum(1 for p in im.getdata() if p == (0xd1, 0x49, 0x5b))); print(Image.open(sys.argv[1]).text['Description'])\" '" +
                                      png.string() + "' 2>&1");
    ASSERT_EQ(read.status, 0) << read.output;
    const size_t newline = read.output.find('\n');
    EXPECT_GT(std::stol(read.output.substr(0, newline)), 50) << metric << ": no line drawn";
    const nlohmann::json drawn = nlohmann::json::parse(read.output.substr(newline + 1));
    ASSERT_EQ(drawn["lines"].size(), 1u) << drawn;
    // Both axes carry their units: k2 scales a barrier's slope [1/m^2] into a velocity.
    EXPECT_EQ(drawn["xlabel"], "controller.k2 [m^3/s]");
    EXPECT_EQ(drawn["ylabel"], std::string(metric) == "p_contact" ? "P(any contact) [fraction of runs]" : "minimum robot distance [m]");
    const nlohmann::json& line = drawn["lines"][0];
    for (size_t p = 1; p < rows.size(); ++p) {
      EXPECT_DOUBLE_EQ(line["x"][p - 1].get<double>(), std::stod(rows[p][1])) << metric;
      EXPECT_DOUBLE_EQ(line["mean"][p - 1].get<double>(), at(p, mean)) << metric;
      EXPECT_DOUBLE_EQ(line["lo"][p - 1].get<double>(), at(p, lo)) << metric;
      EXPECT_DOUBLE_EQ(line["hi"][p - 1].get<double>(), at(p, hi)) << metric;
    }
  }
  fs::remove_all(dir);
}

// tools/traffic_plots.py draws the runs' own flow figures (docs/traffic.md): each point of the exit's flux is
// the mean of its runs' summary.json flow.exit.flux with Student's t half-width, and each point of flux against
// density is the runs' section means.
TEST(SweepCommand, TheFundamentalDiagramIsTheRunsOwnFlowFigures) {
  const auto dir = test::temp_dir("sweep_traffic");
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/traffic/paper_inflow.yaml") +
      "\nset: {simulation.duration: 40, output.measure_from: 10, robots.inflow.arrivals: poisson}\n"
      "grid: {controller.k4: [0, 4], robots.inflow.rate: [0.5, 3]}\nrepetitions: 3\n");
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "out", "-q")).status, 0);
  const auto drawn = test::run_shell("/usr/bin/python3 " + test::source_path("tools/traffic_plots.py") + " '" +
                                     (dir / "out").string() + "' 2>&1");
  ASSERT_EQ(drawn.status, 0) << drawn.output;
  EXPECT_TRUE(fs::exists(dir / "out/traffic/traffic.md"));
  auto description = [&](const std::string& png) {
    const auto r = test::run_shell("/usr/bin/python3 -c \"import sys; from PIL import Image; "
                                   "print(Image.open(sys.argv[1]).text['Description'])\" '" +
                                   (dir / "out/traffic" / png).string() + "' 2>&1");
    EXPECT_EQ(r.status, 0) << r.output;
    return nlohmann::json::parse(r.output);
  };
  const nlohmann::json exit = description("exit_flux.png"), neck = description("flux_density_1.png");
  EXPECT_EQ(exit["x"], "inflow rate [robots/s]");
  EXPECT_EQ(neck["x"], "density [robots/m]");
  EXPECT_EQ(neck["y"], "flux [robots/s]");
  // The runs of each point, by the run ids' point number: k4 is the grid's first field.
  const auto rows = test::csv_rows(read_file(dir / "out/runs.csv"));
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
  };
  const size_t k4 = column("controller.k4"), rate = column("robots.inflow.rate");
  ASSERT_LT(rate, rows[0].size());
  const double t2 = 4.302652729911275;  // t(0.975, 2)
  long checked = 0;
  for (const nlohmann::json* plot : {&exit, &neck})
    for (const nlohmann::json& line : (*plot)["lines"])
      for (size_t j = 0; j < line["rate"].size(); ++j) {
        std::vector<double> flux, density;
        for (size_t r = 1; r < rows.size(); ++r) {
          if (std::stod(rows[r][k4]) != std::stod(line["name"].get<std::string>()) ||
              std::stod(rows[r][rate]) != line["rate"][j].get<double>())
            continue;
          const nlohmann::json f = nlohmann::json::parse(read_file(dir / "out/runs" / rows[r][0] / "summary.json"))["flow"];
          flux.push_back(plot == &exit ? f["exit"]["flux"].get<double>() : f["sections"][0]["flux"].get<double>());
          density.push_back(f["sections"][0]["density_mean"].get<double>());
        }
        ASSERT_EQ(flux.size(), 3u);
        const double mean = (flux[0] + flux[1] + flux[2]) / 3.0;
        double squares = 0;
        for (double q : flux) squares += (q - mean) * (q - mean);
        EXPECT_NEAR(line["y"][j].get<double>(), mean, 1e-12);
        EXPECT_NEAR(line["y_half_width"][j].get<double>(), t2 * std::sqrt(squares / 2.0) / std::sqrt(3.0), 1e-9);
        if (plot == &neck) EXPECT_NEAR(line["x"][j].get<double>(), (density[0] + density[1] + density[2]) / 3.0, 1e-12);
        ++checked;
      }
  EXPECT_EQ(checked, 8) << "two lines of two rates on each plot";
  fs::remove_all(dir);
}

TEST(SweepCommand, AFailedRunIsShownRetriedAndLosesNoOther) {
  const auto dir = test::temp_dir("sweep_fail");
  // Each value is valid with the other axis's first value; one combination (r_a below r_s) is not.
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/paper_narrow.yaml") + "\nset: {simulation.duration: 1}\n"
      "grid:\n  robots.safety_radius: [0.5, 0.6]\n  robots.avoidance_radius: [0.7, 0.55]\nrepetitions: 2\n");
  const auto r = run_tubeswarm(sweep(spec, dir / "out", "--retry 1"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("RETRY  p003-r00 (exit 2)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAILED p003-r00 (exit 2)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("6 of 8 runs done"), std::string::npos) << r.output;
  const auto runs = test::csv_rows(read_file(dir / "out/runs.csv"));
  ASSERT_EQ(runs.size(), 9u);
  EXPECT_EQ(runs[7][6], "failed");
  EXPECT_EQ(runs[7][7], "2");
  EXPECT_NE(runs[7][8].find("avoidance_radius"), std::string::npos) << runs[7][8];
  EXPECT_EQ(runs[1][6], "done");
  EXPECT_NE(read_file(dir / "out/report.md").find("## Failed runs"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out/logs/p003-r00.log"));  // a failed run's log is kept
  EXPECT_FALSE(fs::exists(dir / "out/logs/p000-r00.log"));
  fs::remove_all(dir);
}

// The pids that wrote the sweep's run folders (each folder's marker keeps its writer's): one per worker.
std::set<std::string> run_writers(const fs::path& out) {
  std::set<std::string> pids;
  for (const auto& e : fs::directory_iterator(out / "runs")) pids.insert(read_file(e.path() / ".tubeswarm"));
  return pids;
}

// Several runs in one worker process write, byte for byte, what each run writes alone (`tubeswarm run` with
// its overrides), but for summary.json's wall time: nothing of one run leaks into the next.
TEST(SweepCommand, ARunInAWorkerOfSeveralWritesWhatTheRunAloneWrites) {
  const auto dir = test::temp_dir("sweep_worker");
  ASSERT_EQ(run_tubeswarm(sweep(test::small_spec(dir, 1.0), dir / "out", "--jobs 1 -q")).status, 0);
  EXPECT_EQ(run_writers(dir / "out").size(), 1u);  // the 12 runs in one worker
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out/sweep.json"));
  ASSERT_EQ(m["runs"].size(), 12u);
  for (const auto& run : m["runs"]) {
    const std::string id = run["id"];
    std::vector<std::string> args = {"run", test::source_path("scenes/paper_narrow.yaml"), "--out",
                                     (dir / "alone" / id).string(), "--quiet"};
    for (const auto& o : run["overrides"]) args.insert(args.end(), {"--set", o.get<std::string>()});
    ASSERT_EQ(test::run_tubeswarm_args(args, {"", (dir / "alone.log").string(), {}}).status, 0) << read_file(dir / "alone.log");
    for (const char* file : {"metrics.csv", "contacts.csv", "violations.csv", "stalls.csv"})
      EXPECT_EQ(read_file(dir / "out/runs" / id / file), read_file(dir / "alone" / id / file)) << id << " " << file;
    nlohmann::json batched = nlohmann::json::parse(read_file(dir / "out/runs" / id / "summary.json"));
    nlohmann::json alone = nlohmann::json::parse(read_file(dir / "alone" / id / "summary.json"));
    batched.erase("wall_seconds");
    alone.erase("wall_seconds");
    EXPECT_EQ(batched, alone) << id;
  }
  fs::remove_all(dir);
}

// A worker that dies in a run (kill -9, as a crash or an abort would end it): that run fails, with how it
// ended; the runs the worker had finished are kept, and those it had not begun run in another worker.
TEST(SweepCommand, ARunWhoseWorkerDiesFailsAloneAndTheWorkersOtherRunsAreKeptOrRun) {
  const auto dir = test::temp_dir("sweep_worker_dies");
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/paper_narrow.yaml") +
      "\ngrid: {controller.k4: [2, 4]}\nrepetitions: 10\n");
  const pid_t pid = test::spawn_tubeswarm({"sweep", spec, "--out", (dir / "out").string(), "--jobs", "1", "-q"});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  ASSERT_TRUE(test::await([&] { return fs::exists(dir / "out/status/p000-r01.json"); }, "the second run's status", 60, pid));
  // The third run under way (its folder held), in the worker that ran the first two.
  const auto holder = [&] { return output_folder_holder((dir / "out/runs/p000-r02").string()); };
  ASSERT_TRUE(test::await([&] { return holder().has_value(); }, "the third run holding its folder", 30, pid));
  const pid_t worker = *holder();
  ASSERT_EQ(std::to_string(worker), read_file(dir / "out/runs/p000-r00/.tubeswarm"));
  ::kill(worker, SIGKILL);
  EXPECT_EQ(test::wait_exit(pid, 60), 1);
  const auto runs = test::csv_rows(read_file(dir / "out/runs.csv"));
  ASSERT_EQ(runs.size(), 21u);
  std::vector<std::string> failed;
  for (size_t k = 1; k < runs.size(); ++k)
    if (runs[k][5] != "done") failed.push_back(runs[k][0] + " " + runs[k][5] + " " + runs[k][6] + " " + runs[k][7]);
  ASSERT_EQ(failed.size(), 1u) << read_file(dir / "out/runs.csv");
  EXPECT_EQ(failed[0].rfind("p000-r02 failed 137 killed by signal", 0), 0u) << failed[0];
  EXPECT_GE(run_writers(dir / "out").size(), 2u);  // the runs not begun went to another worker
  // Run again, the failed run alone runs: the tables are those of a sweep that nothing interrupted.
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "out", "-q")).status, 0);
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "whole", "-q")).status, 0);
  EXPECT_EQ(test::runs_without_wall_times(dir / "out"), test::runs_without_wall_times(dir / "whole"));
  EXPECT_EQ(read_file(dir / "out/points.csv"), read_file(dir / "whole/points.csv"));
  fs::remove_all(dir);
}

TEST(SweepCommand, CtrlCStopsCleanlyAndTheSameCommandFinishesTheSweep) {
  const auto dir = test::temp_dir("sweep_stop");
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/paper_narrow.yaml") +
      "\nset: {simulation.duration: 10}\ngrid: {controller.k4: [2, 4]}\nrepetitions: 8\n");
  const pid_t pid = test::spawn_tubeswarm({"sweep", spec, "--out", (dir / "out").string(), "--jobs", "1", "-q"});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  ASSERT_TRUE(test::await([&] { return fs::exists(dir / "out/status/p000-r02.json"); }, "the third run's status", 60, pid));
  ::kill(pid, SIGINT);
  EXPECT_EQ(test::wait_exit(pid, 30), 128 + SIGINT);
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out/sweep.json"));
  size_t done = 0;
  for (const auto& run : m["runs"]) done += run["status"] == "done";
  EXPECT_GE(done, 3u);
  EXPECT_LT(done, 16u);
  for (const auto& e : fs::recursive_directory_iterator(dir / "out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  const auto r = run_tubeswarm(sweep(spec, dir / "out", "-q"));
  EXPECT_EQ(r.status, 0) << r.output;
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "whole", "-q")).status, 0);
  EXPECT_EQ(test::runs_without_wall_times(dir / "out"), test::runs_without_wall_times(dir / "whole"));
  fs::remove_all(dir);
}

// kill -9 of a sweep: its runs get SIGTERM as it dies (they stopped, marked incomplete, instead of
// writing on as orphans), and the same command once more finishes the sweep.
TEST(SweepCommand, AfterKillNineNoRunIsLeftWritingAndOneResumeFinishes) {
  const auto dir = test::temp_dir("sweep_kill9");
  std::string scene = read_file(test::source_path("scenes/wide_10k.yaml"));
  scene.replace(scene.find("\nrobots:"), 8, "\nrobots:\n  limit: 300");
  test::write_file(dir / "s.yaml", scene);
  const std::string spec = test::write_file(dir / "spec.yaml", "scene: s.yaml\nset: {simulation.duration: 4}\n"
                                                               "grid: {controller.k4: [2, 4]}\nrepetitions: 2\n");
  const pid_t pid = test::spawn_tubeswarm({"sweep", spec, "--out", (dir / "out").string(), "--jobs", "2", "-q"});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  const auto writing = [&] { return output_folder_holder((dir / "out/runs/p000-r00").string()).has_value(); };
  ASSERT_TRUE(test::await(writing, "a run of the sweep holding p000-r00", 30, pid));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(test::wait_exit(pid, 10), 128 + SIGKILL);
  EXPECT_TRUE(test::await([&] { return !writing(); }, "the killed sweep's run letting p000-r00 go", 5));
  const auto again = run_tubeswarm(sweep(spec, dir / "out"));
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("4 of 4 runs done"), std::string::npos) << again.output;
  fs::remove_all(dir);
}

// A run still writing a job's folder when the sweep resumes (an orphan of a killed call, here started by
// hand) is stopped and waited for, and the job then runs: one resume finishes, no run fails "in use".
TEST(SweepCommand, AResumeStopsARunLeftWritingAndRunsTheJob) {
  const auto dir = test::temp_dir("sweep_orphan");
  const std::string spec = test::small_spec(dir, 0.5);
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "out", "-q")).status, 0);
  std::string scene = read_file(test::source_path("scenes/wide_10k.yaml"));
  scene.replace(scene.find("\nrobots:"), 8, "\nrobots:\n  limit: 300");
  const std::string slow = test::write_file(dir / "slow.yaml", scene);
  const pid_t orphan = test::spawn_tubeswarm({"run", slow, "--out", (dir / "out/runs/p000-r00").string(), "-q"});
  test::KillOnExit reaper{orphan};  // a failed assertion leaves no process behind
  const auto writing = [&] { return output_folder_holder((dir / "out/runs/p000-r00").string()).has_value(); };
  ASSERT_TRUE(test::await(writing, "the hand-started run holding p000-r00", 30, orphan));
  const auto r = run_tubeswarm(sweep(test::small_spec(dir, 0.6), dir / "out"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("stopping run p000-r00 (pid " + std::to_string(orphan) + ")"), std::string::npos) << r.output;
  EXPECT_EQ(test::wait_exit(orphan, 10), 128 + SIGTERM);
  fs::remove_all(dir);
}

// A disk that fills during a sweep (a tmpfs with 40 kB left): runs that cannot write fail, every table is
// still tried, each one not written is said, the exit status is 4, and no temporary is left. (It once
// stopped at the first status file with exit 2 and wrote no table.) Needs root to mount, as CI is.
TEST(SweepCommand, AFullDiskFailsRunsNotTheSweepAndSaysWhatWasNotWritten) {
  const auto dir = test::temp_dir("sweep_full");
  const fs::path small = dir / "small";
  fs::create_directories(small);
  if (test::run_shell("mount -t tmpfs -o size=1m tmpfs '" + small.string() + "' 2>&1").status != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (not root)";
  test::run_shell("dd if=/dev/zero of='" + (small / "fill").string() + "' bs=1k 2>/dev/null; truncate -s -40k '" +
                  (small / "fill").string() + "'");
  const auto r = run_tubeswarm(sweep(test::small_spec(dir, 0.5), small / "out"));
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(small / "out"))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) left.push_back(e.path().string());
  test::run_shell("umount '" + small.string() + "'");
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("could not write"), std::string::npos) << r.output;
  EXPECT_EQ(left, std::vector<std::string>{});
  fs::remove_all(dir);
}

TEST(SweepCommand, ABadSpecRunsNothingAndWritesNothing) {
  const auto dir = test::temp_dir("sweep_bad");
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/paper_narrow.yaml") + "\ngrid:\n  controller.k4: [1, -2]\n");
  const auto r = run_tubeswarm(sweep(spec, dir / "out"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(spec + ":3:22: controller.k4:"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  const auto opt = run_tubeswarm(sweep(spec, dir / "out", "--slurm-opt 'array=0-9'"));
  EXPECT_EQ(opt.status, 2);
  fs::remove_all(dir);
}

TEST(SweepCommand, RefusesAFolderHoldingWhatNoSweepWrote) {
  const auto dir = test::temp_dir("sweep_folder");
  fs::create_directories(dir / "out");
  test::write_file(dir / "out/thesis.tex", "mine");
  const auto r = run_tubeswarm(sweep(test::small_spec(dir), dir / "out"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("the folder holds thesis.tex, which no sweep wrote"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(dir / "out/thesis.tex"), "mine");
  fs::remove_all(dir);
}

TEST(SweepCommand, DryRunPrintsTheManifestAndTheSlurmScriptAndRunsNothing) {
  const auto dir = test::temp_dir("sweep_dry");
  const auto r = run_tubeswarm(sweep(test::small_spec(dir), dir / "out",
                                     "--executor slurm --dry-run --runs-per-task 5 --slurm-opt partition=short "
                                     "--slurm-opt time=00:10:00 --slurm-opt cpus-per-task=2"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"p003-r02\""), std::string::npos);
  // The options go on sbatch's command line, one argument each; the script holds none of them.
  EXPECT_NE(r.output.find("# 'sbatch' '--parsable' '--array=0-2' "), std::string::npos) << r.output;  // 12 runs, 5 a task
  EXPECT_NE(r.output.find(" '--partition=short'"), std::string::npos);
  EXPECT_NE(r.output.find(" '--time=00:10:00'"), std::string::npos);
  EXPECT_NE(r.output.find(" '--cpus-per-task=2'"), std::string::npos);  // given: not the default's
  EXPECT_EQ(r.output.find("'--cpus-per-task=1'"), std::string::npos);
  EXPECT_NE(r.output.find(" '--ntasks=1'"), std::string::npos);
  EXPECT_EQ(r.output.find("#SBATCH"), std::string::npos);
  EXPECT_NE(r.output.find(" sweep-task "), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(SweepCommand, HostileSlurmTextIsRefusedOrStaysOneQuotedArgument) {
  const auto dir = test::temp_dir("sweep_hostile");
  const std::string spec = test::small_spec(dir);
  // A newline in an option or in the folder would be a line of the job script: refused, nothing written,
  // for sweeps and batches alike.
  for (const std::string& args :
       {sweep(spec, dir / "out", "--executor slurm --dry-run --slurm-opt \"$(printf 'job-name=x\\ntouch PWNED')\""),
        "sweep '" + spec + "' --executor slurm --dry-run --out \"$(printf '" + (dir / "out").string() +
            "\\ntouch PWNED\\n#')\"",
        sweep(spec, dir / "out", "--executor slurm --dry-run --slurm-opt output=/tmp/elsewhere"),
        sweep(spec, dir / "o%j", "--executor slurm --dry-run"),
        "batch " + test::source_path("scenes/paper_narrow.yaml") + " --executor slurm --out '" + (dir / "out").string() +
            "' --slurm-opt \"$(printf 'job-name=x\\ntouch PWNED')\""}) {
    const auto r = test::run_tubeswarm_in(dir.string(), args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("command line (--"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "PWNED"));
  // Spaces and options inside a value stay one argument of sbatch: no option is smuggled through.
  const auto smuggle = run_tubeswarm(sweep(spec, dir / "with space", "--executor slurm --dry-run --runs-per-task 12 "
                                                                      "--slurm-opt 'comment=x --array=0-9 --output=/tmp/x'"));
  EXPECT_EQ(smuggle.status, 0) << smuggle.output;
  EXPECT_NE(smuggle.output.find(" '--comment=x --array=0-9 --output=/tmp/x'"), std::string::npos) << smuggle.output;
  EXPECT_NE(smuggle.output.find(" '--array=0-0' "), std::string::npos) << smuggle.output;
  EXPECT_NE(smuggle.output.find("with space/slurm/task-%A_%a.out'"), std::string::npos) << smuggle.output;
  fs::remove_all(dir);
}

TEST(SweepCommand, RenderWorstRendersEachPointsWorstRun) {
  ASSERT_EQ(test::run_shell("command -v ffmpeg >/dev/null").status, 0) << "ffmpeg is not installed";
  const auto dir = test::temp_dir("sweep_render");
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/paper_narrow.yaml") +
      "\nset: {simulation.duration: 1, render.width: 160, render.height: 96, render.fps: 5, render.samples: 1}\n"
      "grid: {controller.k4: [0, 4]}\nrepetitions: 2\n");
  const auto r = run_tubeswarm(sweep(spec, dir / "out", "--render worst"));
  ASSERT_EQ(r.status, 0) << r.output;
  // The worst run of a point, from the runs' own summaries: fewest exits, then the closest approach.
  std::set<std::string> worst;
  for (const std::string& point : {"p000", "p001"}) {
    std::string id;
    double exits = 0, closest = 0;
    for (const std::string& r : {"-r00", "-r01"}) {
      const nlohmann::json s = nlohmann::json::parse(read_file(dir / "out/runs" / (point + r) / "summary.json"));
      const double e = s["exited"], d = s["min_robot_distance"];
      if (id.empty() || e < exits || (e == exits && d < closest)) id = point + r, exits = e, closest = d;
    }
    worst.insert(id);
  }
  std::set<std::string> rendered;
  for (const auto& e : fs::directory_iterator(dir / "out/renders"))
    if (fs::exists(e.path() / "video.mp4")) rendered.insert(e.path().filename().string());
  EXPECT_EQ(rendered, worst);
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out/sweep.json"));
  EXPECT_EQ(m["renders"].size(), 2u);
  fs::remove_all(dir);
}

// The paper's claim as docs/sweeps.md measures it, on fewer repetitions: AMD rises with k4 beyond the
// repetitions' spread, and the jittered paper scene gives its four exits at k4 = 4 every time.
TEST(SweepScenario, AmdAndExitsRiseWithTheDistributionTerm) {
  const auto dir = test::temp_dir("sweep_k4");
  const std::string spec = test::write_file(dir / "spec.yaml",
      "scene: " + test::source_path("scenes/paper_narrow.yaml") + "\ngrid: {controller.k4: [0, 2, 4]}\nrepetitions: 4\n");
  ASSERT_EQ(run_tubeswarm(sweep(spec, dir / "out", "-q")).status, 0);
  const auto rows = test::csv_rows(read_file(dir / "out/points.csv"));
  ASSERT_EQ(rows.size(), 4u);
  auto column = [&](const std::string& name) {
    for (size_t k = 0; k < rows[0].size(); ++k)
      if (rows[0][k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return size_t{0};
  };
  const size_t lo = column("amd_mean_ci95_lo"), hi = column("amd_mean_ci95_hi"), exits = column("exits_mean");
  for (size_t p = 1; p + 1 < rows.size(); ++p)
    EXPECT_LT(std::stod(rows[p][hi]), std::stod(rows[p + 1][lo])) << "AMD intervals of k4 = " << rows[p][1] << " and " << rows[p + 1][1];
  EXPECT_EQ(std::stod(rows[1][exits]), 0.0);
  EXPECT_LT(std::stod(rows[2][exits]), 4.0);
  EXPECT_EQ(std::stod(rows[3][exits]), 4.0);
  fs::remove_all(dir);
}

TEST(SweepTask, ATaskThatCannotWriteTheFolderSaysTheFolderMustBeShared) {
  const auto dir = test::temp_dir("sweep_task");
  test::write_file(dir / "status", "not a folder");
  const auto r = run_tubeswarm("sweep-task '" + dir.string() + "' 0 0");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("must be on a file system that every node shares"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
