// Safety with the defaults, on the scenes that broke it (docs/safety.md): the cosine neck, whose exact
// symmetry wedged robots against its steep walls, and the funnel of wide_10k, whose walls slope at 1.2.
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

State run_safety_scene(const std::string& file, const std::vector<std::string>& overrides) {
  const Scene scene = load_scene(test::source_path(file), set_overrides(overrides));
  State state = initial_state(scene);
  EXPECT_EQ(run(scene, state), RunOutcome::Completed);
  return state;
}

long breaches(const State& s) {
  long n = 0;
  for (const EnvelopeEvent& e : s.envelope.events()) n += e.breach();
  return n;
}

TEST(CosineNeck, UnderTheDefaultsItsExactGridPassesWithNoContactNoBreachAndNoStall) {
  // The shipped grid, mirrored about the curve, and the same grid moved along the tube: the safety filter's
  // yield angle breaks each mirrored pair's symmetry, so the neck is passed one at a time, without jitter.
  for (const char* x : {"1", "0.8", "1.5", "2", "2.5", "3"}) {
    const State s = run_safety_scene("scenes/cosine_neck.yaml", {std::string("robots.placement.0.grid.origin=[") + x + ", -2.7]"});
    EXPECT_EQ(s.contacts_robot_robot + s.contacts_robot_wall, 0) << "x = " << x;
    EXPECT_EQ(breaches(s), 0) << "x = " << x;
    EXPECT_GE(s.exited(), 18) << "x = " << x;
    EXPECT_EQ(s.stalls.count(), 0) << "x = " << x;
  }
}

TEST(CosineNeck, WithoutTheFilterTheEuclideanBarrierDeadlocksTheSymmetricPair) {
  // The defaults before the safety filter: no contact, but the mirrored pair in front of the neck (robots 21
  // and 23, y = -+1.35 in the last column) stalls, and few robots pass.
  const State s = run_safety_scene("scenes/cosine_neck.yaml", {"safety.filter=none", "controller.tube_keeping=euclidean"});
  EXPECT_EQ(s.contacts_robot_robot, 0);
  EXPECT_EQ(s.contacts_robot_wall, 0);
  EXPECT_EQ(breaches(s), 0);
  EXPECT_GE(s.min_wall_distance, 0.5);
  EXPECT_GE(s.min_robot_distance, 1.0);
  bool pair[2] = {false, false};
  for (const Stall& st : s.stalls.stalls())
    if (st.robot == 21 || st.robot == 23) pair[st.robot == 23] = st.l < 20.0;
  EXPECT_TRUE(pair[0] && pair[1]) << "the knife-edge pair should be reported as stalled before the neck";
  EXPECT_LT(s.exited(), 12);
}

TEST(CosineNeck, TheFilterKeepsContactsAwayWhereTheSectionBarrierAloneTouchesUnderEveryController) {
  // The grid at x = 1.5 m with the exact u4 scaling, which touches without the filter (the next test):
  // with it, no contact under any built-in controller.
  for (const char* controller : {"flow_adaptive", "baseline", "decentralized"}) {
    const State s = run_safety_scene("scenes/cosine_neck.yaml",
                              {std::string("controller.type=") + controller, "controller.u4_scaling=exact",
                               "robots.placement.0.grid.origin=[1.5, -2.7]"});
    EXPECT_EQ(s.contacts_robot_robot + s.contacts_robot_wall, 0) << controller;
    EXPECT_EQ(breaches(s), 0) << controller;
    EXPECT_GT(s.filter_totals.robot_steps, 0) << controller;
    EXPECT_EQ(s.filter_totals.infeasible, 0) << controller;
  }
}

TEST(CosineNeck, WithoutTheFilterExactScalingAndSectionKeepingRobotsTouch) {
  // What the filter prevents: the same scene and grid moved to x = 1.5 m, as docs/safety.md shows.
  const State s = run_safety_scene("scenes/cosine_neck.yaml", {"controller.u4_scaling=exact", "controller.tube_keeping=section",
                                                        "safety.filter=none", "robots.placement.0.grid.origin=[1.5, -2.7]"});
  EXPECT_GT(s.contacts_robot_wall, 100);
  EXPECT_GT(breaches(s), 0);
  EXPECT_LT(s.min_wall_distance, 0.5);
  // The record is complete: every begin counted, each end after its begin, at most one open per pair.
  long begins = 0;
  std::map<std::tuple<int, int, int, int>, int> open;  // (kind, a, b, wall edge) -> begun and not ended
  for (const ContactEvent& e : s.contact_events) {
    const auto key = std::make_tuple(static_cast<int>(e.kind), e.a, e.b, e.wall_segment);
    if (e.phase == ContactPhase::Begin) {
      ++begins;
      EXPECT_EQ(open[key]++, 0);
    } else {
      EXPECT_EQ(open[key]--, 1) << "an end without its begin";
    }
  }
  EXPECT_EQ(begins, s.contacts_robot_robot + s.contacts_robot_wall);
  int still_open = 0;
  for (const auto& [key, n] : open) still_open += n;
  EXPECT_LE(still_open, 4);
}

// End to end: a run that must touch, through the command line, counted alike in every output. Which pairs
// touch is one trajectory's detail: the density method is pinned to the one this placement was chosen under.
TEST(CosineNeck, ContactsOfARunThatTouchesAreCountedAlikeInEveryOutput) {
  namespace fs = std::filesystem;
  const fs::path dir = test::temp_dir("touching");
  const test::CommandResult r = test::run_tubeswarm(
      "run " + test::source_path("scenes/cosine_neck.yaml") + " -q --set controller.u4_scaling=exact"
      " --set controller.kde_method=cutoff"
      " --set controller.tube_keeping=section --set safety.filter=none --set 'robots.placement.0.grid.origin=[1.5, -2.7]'"
      " --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto summary = nlohmann::json::parse(test::read_file(dir / "summary.json"));
  const long rr = summary["contacts"]["robot_robot"], rw = summary["contacts"]["robot_wall"];
  EXPECT_GT(rr, 0);
  EXPECT_GT(rw, 0);
  // metrics.csv's last row: the cumulative counts.
  const std::string metrics = test::read_file(dir / "metrics.csv");
  const std::string last = metrics.substr(metrics.rfind('\n', metrics.size() - 2) + 1);
  EXPECT_NE(last.find("," + std::to_string(rr) + "," + std::to_string(rw) + ","), std::string::npos) << last;
  // contacts.csv: one begin line per contact counted.
  std::istringstream contacts(test::read_file(dir / "contacts.csv"));
  std::string line;
  long begins_rr = 0, begins_rw = 0;
  while (std::getline(contacts, line)) {
    begins_rr += line.find(",begin,robot_robot,") != std::string::npos;
    begins_rw += line.find(",begin,robot_wall,") != std::string::npos;
  }
  EXPECT_EQ(begins_rr, rr);
  EXPECT_EQ(begins_rw, rw);
  // violations.csv: the breaches summary.json counts.
  std::istringstream violations(test::read_file(dir / "violations.csv"));
  long breaches = 0;
  while (std::getline(violations, line)) breaches += line.find(",breach,") != std::string::npos;
  long counted = 0;
  for (const auto& [kind, n] : summary["envelope"]["breaches"].items()) counted += n.get<long>();
  EXPECT_GT(breaches, 0);
  EXPECT_EQ(breaches, counted);
  fs::remove_all(dir);
}

TEST(CosineNeck, JitterBreaksTheSymmetryAndTheSwarmPassesSafely) {
  for (const char* seed : {"1", "2"}) {
    const State s = run_safety_scene("scenes/cosine_neck.yaml", {"robots.placement.0.jitter=0.05", std::string("simulation.seed=") + seed});
    EXPECT_EQ(s.contacts_robot_robot + s.contacts_robot_wall, 0) << "seed " << seed;
    EXPECT_EQ(breaches(s), 0);
    EXPECT_GE(s.exited(), 16) << "seed " << seed;
  }
}

TEST(CosineNeck, TheFilterKeepsDoubleIntegratorsThatCanBrakeInTimeOffEachOtherAndTheWalls) {
  // Inertial bodies (robot_model.cpp): the filter chooses among the velocities reachable in the step and keeps
  // the braking distance of each closing speed. At 10 m/s^2 that is enough for no contact; without the filter
  // the same swarm touches.
  const std::vector<std::string> set = {"robots.model=double_integrator", "robots.max_acceleration=10",
                                        "controller.u4_scaling=exact", "robots.placement.0.grid.origin=[1.5, -2.7]"};
  const State with = run_safety_scene("scenes/cosine_neck.yaml", set);
  EXPECT_EQ(with.contacts_robot_robot + with.contacts_robot_wall, 0);
  EXPECT_EQ(breaches(with), 0);
  std::vector<std::string> off = set;
  off.push_back("safety.filter=none");
  const State without = run_safety_scene("scenes/cosine_neck.yaml", off);
  EXPECT_GT(without.contacts_robot_robot + without.contacts_robot_wall, 0);
}

// wide_10k's funnel (r from 70 m to 0.9 m over 60 m) with 110 robots that reach its walls within 40 s.
std::vector<std::string> funnel(const std::string& keeping, const std::string& filter = "none") {
  return {"controller.tube_keeping=" + keeping, "safety.filter=" + filter, "simulation.duration=40",
          "robots.placement.0.grid={origin: [150, -6.5], rows: 11, columns: 10, spacing: 1.3}"};
}

TEST(Funnel, WithoutTheFilterTheSectionBarrierLetsRobotsTouchItsSteepWalls) {
  const State s = run_safety_scene("scenes/wide_10k.yaml", funnel("section"));
  EXPECT_GT(s.contacts_robot_wall, 0);
  EXPECT_LT(s.min_wall_distance, 0.5);
  EXPECT_GE(s.min_section_wall_distance, 0.5) << "what the section barrier bounds, it keeps";
}

TEST(Funnel, TheSafetyFilterKeepsTheSectionBarriersRobotsOffItsWalls) {
  const State s = run_safety_scene("scenes/wide_10k.yaml", funnel("section", "barrier_certificate"));
  EXPECT_EQ(s.contacts_robot_wall, 0);
  EXPECT_EQ(s.contacts_robot_robot, 0);
  EXPECT_GE(s.min_wall_distance, 0.5);
  EXPECT_EQ(breaches(s), 0);
  EXPECT_GT(s.filter_totals.robot_steps, 0);
}

TEST(Funnel, TheEuclideanBarrierAloneKeepsEveryRobotOffItsWalls) {
  const State s = run_safety_scene("scenes/wide_10k.yaml", funnel("euclidean"));
  EXPECT_EQ(s.contacts_robot_wall, 0);
  EXPECT_EQ(s.contacts_robot_robot, 0);
  EXPECT_GE(s.min_wall_distance, 0.5);
  EXPECT_EQ(breaches(s), 0);
}

}  // namespace
}  // namespace tubeswarm
