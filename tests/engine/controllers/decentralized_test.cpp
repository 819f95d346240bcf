// The decentralized controller (src/engine/controllers/decentralized.cpp) on the paper's main scenario: with
// radii that cover the swarm and no delay it is the flow-adaptive controller; with lossy messages and short
// radii it stays safe (u2 and u3 do not depend on communication); its estimates reach metrics.csv.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "load/scene_loader.hpp"
#include "observers.hpp"
#include "run/metrics_rows.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

std::string paper() { return test::source_path("scenes/paper_narrow.yaml"); }

// Runs `scene` to t; the largest distance between the two runs' robots at any step on the way.
double largest_gap(const Scene& a_scene, const Scene& b_scene, double until) {
  State a = initial_state(a_scene), b = initial_state(b_scene);
  double gap = 0.0;
  while (a.time < until - 1e-9) {
    step(a_scene, a);
    step(b_scene, b);
    gap = std::max(gap, (a.pos - b.pos).colwise().norm().maxCoeff());
  }
  return gap;
}

const std::vector<std::string> kCoverAll = {"controller.type=decentralized", "controller.sensing_radius=1000",
                                            "controller.comm_radius=1000"};

TEST(Decentralized, WithRadiiThatCoverTheSwarmAndNoDelayItIsTheFlowAdaptiveController) {
  std::vector<std::string> now = kCoverAll;
  now.push_back("controller.hop_steps=0");
  // Each robot senses every robot (the same kernels, summed in another order) and hears every report at
  // once, so R_O, A and N are the centralized ones: the same trajectories up to rounding (measured 0 m).
  const double gap = largest_gap(load_scene(paper()), load_scene(paper(), set_overrides(now)), 30.0);
  EXPECT_LT(gap, 1e-9) << "the runs parted by " << gap << " m";
}

TEST(Decentralized, WithOneStepPerHopItFollowsTheFlowAdaptiveControllerThenTheSameOutcome) {
  // Reports one step old move R_O's ends by up to v_max dt = 3 cm a step: the robots part slowly (0.25 mm
  // by t = 1 s, measured), then, as the swarm files through the necks in another order, by metres; what
  // the paper measures stays: the same exits, AMD within 2 % (measured 0.8 %).
  std::vector<std::string> late = kCoverAll;
  late.push_back("controller.hop_steps=1");
  const Scene flow = load_scene(paper()), decentral = load_scene(paper(), set_overrides(late));
  const double gap = largest_gap(flow, decentral, 1.0);
  EXPECT_LT(gap, 1e-3) << "the runs parted by " << gap << " m in the first second";
  EXPECT_GT(gap, 0.0) << "a one-step delay that changes nothing is not a delay";
  State a = initial_state(flow), b = initial_state(decentral);
  run(flow, a);
  run(decentral, b);
  EXPECT_EQ(a.exited(), b.exited());
  EXPECT_NEAR(b.metrics_totals.amd_mean(), a.metrics_totals.amd_mean(), 0.02 * a.metrics_totals.amd_mean());
}

TEST(Decentralized, HalfTheMessagesLostAndShortRadiiStillGiveNoContact) {
  // Under the Euclidean wall barrier (tubeswarm's default; the paper scene's section barrier touches its
  // steep necks' walls under either controller: docs/safety.md), for two seeds of the losses.
  for (const char* radius : {"4", "8"})
    for (const char* seed : {"1", "2"}) {
      const Scene scene = load_scene(
          paper(), {"controller.type=decentralized", "controller.tube_keeping=euclidean",
                    std::string("controller.comm_radius=") + radius, std::string("controller.sensing_radius=") + radius,
                    "controller.message_loss=0.5", "controller.hop_steps=2", std::string("simulation.seed=") + seed});
      State s = initial_state(scene);
      long most_components = 0;
      while (s.step < scene.total_steps()) {
        step(scene, s);
        most_components = std::max<long>(most_components, s.graph_components);
        ASSERT_FALSE(s.fault.raised) << s.fault.what;
      }
      const std::string what = std::string("radius ") + radius + ", seed " + seed;
      EXPECT_EQ(s.contacts_robot_robot, 0) << what;
      EXPECT_EQ(s.contacts_robot_wall, 0) << what;
      EXPECT_GT(s.min_robot_distance, 2.0 * scene.robots.safety_radius) << what;
      EXPECT_GT(s.exited(), 0) << what;
      if (std::string(radius) == "4") EXPECT_GT(most_components, 1) << "the single-file sections split a 4 m graph";
    }
}

TEST(Decentralized, TheEstimatesAreThoseOfTheReportsTheRobotsHeard) {
  // known_n: every robot's N is the true one; without, the count of the reports it holds.
  for (bool known : {true, false}) {
    const Scene scene = load_scene(paper(), {"controller.type=decentralized", "controller.comm_radius=4",
                                             std::string("controller.known_n=") + (known ? "true" : "false")});
    State s = initial_state(scene);
    for (int k = 0; k < 1500; ++k) step(scene, s);
    for (const api::RobotInput& in : s.control_in) {
      const api::Estimate& e = s.estimate[in.id];
      if (known) EXPECT_EQ(e.n, static_cast<double>(s.control_in.size()));
      else EXPECT_LE(e.n, scene.robot_count());
      EXPECT_LE(e.l_b, in.l);  // its own report is among them
      EXPECT_GE(e.l_f, in.l);
      EXPECT_GT(e.rho_hat, 0.0);
    }
  }
}

TEST(Decentralized, TwoGroupsOutOfReachEachCountOnlyThemselves) {
  // Six robots near the entrance, four 20 m ahead, 6 m radii: two components, and each robot's N_i, R_O,i
  // are its own group's.
  const Scene scene = test::scene_from(test::straight_tube_yaml(
      60, 3,
      "    - grid: {origin: [2, -1], rows: 2, columns: 3, spacing: [1.5, 1.5]}\n"
      "    - grid: {origin: [25, -1], rows: 2, columns: 2, spacing: [1.5, 1.5]}\n",
      "controller: {type: decentralized, k1: 0.2, hop_steps: 0, sensing_radius: 6, comm_radius: 6}\n"
      "simulation: {duration: 1}\n"));
  State s = initial_state(scene);
  step(scene, s);
  EXPECT_EQ(s.graph_components, 2);
  double l_b_error_sum = 0.0;
  for (const api::RobotInput& in : s.control_in) {
    const api::Estimate& e = s.estimate[in.id];
    const bool rear = in.id < 6;
    EXPECT_EQ(e.n, rear ? 6.0 : 4.0) << "robot " << in.id;
    EXPECT_LT(rear ? e.l_f : -e.l_b, rear ? 6.0 : -24.0) << "robot " << in.id << ": R_O = " << e.l_b << " .. " << e.l_f;
    // Its own kernels (the other group's weigh exp(-20^2 / 8) = 2e-22 of one) over its own N_i, not N = 10.
    EXPECT_NEAR(e.rho_hat, s.rho_hat[in.id] * 10.0 / e.n, 1e-12 * s.rho_hat[in.id]) << "robot " << in.id;
    l_b_error_sum += std::abs(e.l_b - s.occupied.l_b);
  }
  // The metrics judge them against the whole swarm's: R_O's ends off by the other group's extent.
  const MetricsRow row = metrics_row(scene, s);
  EXPECT_EQ(row.graph_components, 2);
  EXPECT_EQ(row.n_estimate_min, 4);
  EXPECT_EQ(row.n_estimate_max, 6);
  EXPECT_DOUBLE_EQ(row.n_estimate_mean, (6 * 6.0 + 4 * 4.0) / 10);
  EXPECT_DOUBLE_EQ(row.l_b_error_mean, l_b_error_sum / 10);
  EXPECT_GT(row.l_b_error_max, 20.0);
  EXPECT_GT(row.l_f_error_max, 20.0);
  EXPECT_GT(row.rho_hat_error_max, 0.0);  // N_i < N: each group's rho_hat_i is too high
}

// The two radii act apart: sensing_radius chooses whose kernels robot i sums, comm_radius whose reports it
// holds (and so N_i). Three robots 2 m apart, h = 1: robot 0's rho_hat_i, worked by hand from model.md
// section 4 with its own N_i, rho_hat_i = (N / N_i) x 1/(2 pi N h^2) x the sum over the robots it senses.
TEST(Decentralized, SensingRadiusChoosesTheKernelsAndCommRadiusTheCount) {
  const double k0 = 1.0, k2 = std::exp(-2.0), k4 = std::exp(-8.0);  // exp(-d^2 / 2h^2) at d = 0, 2, 4
  const double kernel = 1.0 / (2.0 * M_PI * 3.0);                     // 1/(2 pi N h^2), N = 3
  struct Case {
    double sensing, comm, n_i, rho_0;
  };
  for (const Case& c : {Case{2.5, 10, 3, kernel * (k0 + k2)},           // senses robot 1, hears both
                        Case{10, 10, 3, kernel * (k0 + k2 + k4)},       // senses both, hears both
                        Case{10, 1.5, 1, 3.0 * kernel * (k0 + k2 + k4)},  // senses both, hears none
                        Case{2.5, 1.5, 1, 3.0 * kernel * (k0 + k2)}}) {
    const Scene scene = test::scene_from(test::straight_tube_yaml(
        60, 3, "    - positions: [[10, 0], [12, 0], [14, 0]]\n",
        "controller: {type: decentralized, k1: 0.2, h: 1, hop_steps: 0, sensing_radius: " + std::to_string(c.sensing) +
            ", comm_radius: " + std::to_string(c.comm) + "}\nsimulation: {duration: 1}\n"));
    State s = initial_state(scene);
    step(scene, s);
    EXPECT_EQ(s.estimate[0].n, c.n_i) << "sensing " << c.sensing << ", comm " << c.comm;
    EXPECT_NEAR(s.estimate[0].rho_hat, c.rho_0, 1e-12) << "sensing " << c.sensing << ", comm " << c.comm;
  }
}

TEST(Decentralized, WithRadiiThatCoverTheSwarmTheEstimateColumnsAreZero) {
  std::vector<std::string> now = kCoverAll;
  now.push_back("controller.hop_steps=0");
  const Scene scene = load_scene(paper(), set_overrides(now));
  State s = initial_state(scene);
  test::RowLog log;
  run(scene, s, {&log}, 500);
  ASSERT_GT(log.rows.size(), 10u);
  for (size_t k = 1; k < log.rows.size(); ++k) {  // row 0, at t = 0, precedes any control
    const MetricsRow& r = log.rows[k];
    EXPECT_EQ(r.l_b_error_max, 0.0) << "t = " << r.t;
    EXPECT_EQ(r.l_f_error_max, 0.0) << "t = " << r.t;
    EXPECT_LT(r.rho_hat_error_max, 1e-15) << "t = " << r.t;
    EXPECT_EQ(r.n_estimate_min, 25);
    EXPECT_EQ(r.n_estimate_max, 25);
    EXPECT_EQ(r.graph_components, 1);
  }
  EXPECT_TRUE(std::isnan(log.rows.front().l_b_error_mean));
}

TEST(Decentralized, AStepLongerThanTheDefaultReportLifetimeKeepsReportsForAStep) {
  // dt = 1 s > the default 0.5 s: each report lives one step, and the robots still hear each other.
  const Scene scene = test::scene_from(test::straight_tube_yaml(
      40, 3, "    - grid: {origin: [2, -1], rows: 2, columns: 3, spacing: [1.5, 1.5]}\n",
      "controller: {type: decentralized, k1: 0.2, v_max: 1, hop_steps: 0}\nsimulation: {dt: 1, duration: 5}\n"));
  State s = initial_state(scene);
  for (int k = 0; k < 5; ++k) step(scene, s);
  ASSERT_FALSE(s.fault.raised) << s.fault.what;
  for (const api::RobotInput& in : s.control_in) EXPECT_EQ(s.estimate[in.id].n, 6.0) << "robot " << in.id;
}

TEST(Decentralized, TheIssuesCommandWritesThePerRobotEstimateColumns) {
  const fs::path dir = test::temp_dir("decentralized_cli");
  const test::CommandResult r = test::run_tubeswarm("run " + paper() +
                                                    " --controller decentralized --set controller.comm_radius=8 -q --out " +
                                                    (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = test::read_file(dir / "out" / "metrics.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* column : {"l_b_error_mean", "l_b_error_max", "l_f_error_mean", "l_f_error_max", "rho_hat_error_mean",
                             "rho_hat_error_max", "n_estimate_mean", "n_estimate_max", "graph_components"})
    EXPECT_NE(header.find(column), std::string::npos) << column << " missing from " << header;
  const std::string summary = test::read_file(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"estimates\""), std::string::npos);
  EXPECT_NE(summary.find("\"comm_radius\": 8.0"), std::string::npos) << summary;
  // The flow-adaptive run has none of them.
  ASSERT_EQ(test::run_tubeswarm("run " + paper() + " -q --duration 1 --out " + (dir / "flow").string()).status, 0);
  EXPECT_EQ(test::read_file(dir / "flow" / "metrics.csv").find("l_b_error"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
