// The same scene and seed give the same output, bit for bit (docs/reliability.md, "Determinism").
#include <cstring>
#include <filesystem>
#include <regex>
#include <sstream>

#include <algorithm>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

// FNV-1a over the bits of every robot's position, velocity and coordinates, and the step counters.
std::uint64_t state_hash(const State& s) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](const void* data, size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ULL;
  };
  mix(s.pos.data(), sizeof(double) * s.pos.size());
  mix(s.vel.data(), sizeof(double) * s.vel.size());
  for (const Curvilinear& q : s.coord) mix(&q, sizeof q);
  mix(s.active.data(), sizeof(int) * s.active.size());
  mix(&s.step, sizeof s.step);
  mix(&s.contacts_robot_robot, sizeof s.contacts_robot_robot);
  return h;
}

TEST(Determinism, TheFullStateAfterManyStepsHashesTheSameTwice) {
  const Scene scene = load_scene(test::source_path("scenes/paper_narrow.yaml"), {"simulation.duration=8"});
  State a = initial_state(scene), b = initial_state(scene);
  run(scene, a);
  run(scene, b);
  EXPECT_EQ(a.step, 800);
  EXPECT_EQ(state_hash(a), state_hash(b));
}

TEST(Determinism, RandomScenesWithTheSameSeedRunIdentically) {
  const std::string yaml = test::straight_tube_yaml(40, 3, "    - random: {count: 40, from: 1, to: 15}\n",
                                                    "simulation: {seed: 9, duration: 3}\n");
  const Scene s1 = test::scene_from(yaml), s2 = test::scene_from(yaml);
  State a = initial_state(s1), b = initial_state(s2);
  run(s1, a);
  run(s2, b);
  EXPECT_EQ(state_hash(a), state_hash(b));
}

std::string without_wall_seconds(const std::string& json) {
  return std::regex_replace(json, std::regex("\"wall_seconds\": [^,\\n]*"), "\"wall_seconds\": X");
}

TEST(Determinism, TwoRunsWriteByteIdenticalOutputsApartFromWallSeconds) {
  const fs::path dir = test::temp_dir("determinism");
  for (const char* run : {"a", "b"}) {
    const test::CommandResult r = test::run_tubeswarm("run " + test::source_path("scenes/paper_narrow.yaml") +
                                                      " -q --out " + (dir / run).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const std::string ma = test::read_file(dir / "a" / "metrics.csv"), mb = test::read_file(dir / "b" / "metrics.csv");
  EXPECT_FALSE(ma.empty());
  EXPECT_EQ(ma, mb);
  const std::string sa = test::read_file(dir / "a" / "summary.json"), sb = test::read_file(dir / "b" / "summary.json");
  EXPECT_NE(sa.find("\"wall_seconds\""), std::string::npos);
  EXPECT_EQ(without_wall_seconds(sa), without_wall_seconds(sb));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm

namespace tubeswarm {
namespace {

TEST(Determinism, EventFilesAreByteIdenticalAcrossRunsAndThreadCounts) {
  // The cosine neck under the defaults before the safety filter: hundreds of contacts and envelope intervals.
  const fs::path dir = test::temp_dir("events");
  for (const char* t : {"1", "2", "2b"}) {
    const test::CommandResult r = test::run_tubeswarm(
        "run " + test::source_path("scenes/cosine_neck.yaml") + " -q --threads " + std::string(t).substr(0, 1) +
        " --duration 12 --set controller.u4_scaling=exact --set controller.tube_keeping=section"
        " --set safety.filter=none --set 'robots.placement.0.grid.origin=[1.5, -2.7]' --out " + (dir / t).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  for (const char* file : {"contacts.csv", "violations.csv"}) {
    const std::string one = test::read_file(dir / "1" / file);
    EXPECT_GT(std::count(one.begin(), one.end(), '\n'), 50) << file;
    EXPECT_EQ(one, test::read_file(dir / "2" / file)) << file;
    EXPECT_EQ(one, test::read_file(dir / "2b" / file)) << file;
  }
  fs::remove_all(dir);
}

TEST(Determinism, OutputsAreByteIdenticalOnOneAndTwoThreads) {
  // 2500 robots: the per-robot stages do split across threads.
  const fs::path dir = test::temp_dir("threads");
  const std::string scene = test::write_file(dir / "s.yaml",
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [200, 0]}\n  radius: 40\n"
      "robots:\n  placement:\n    - grid: {origin: [2, -32], rows: 50, columns: 50, spacing: 1.3}\n"
      "controller: {h: 1}\nsimulation: {duration: 0.4}\n");
  for (const char* t : {"1", "2"}) {
    const test::CommandResult r =
        test::run_tubeswarm("run " + scene + " -q --threads " + t + " --out " + (dir / t).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(test::read_file(dir / "1" / "metrics.csv"), test::read_file(dir / "2" / "metrics.csv"));
  EXPECT_EQ(without_wall_seconds(test::read_file(dir / "1" / "summary.json")),
            without_wall_seconds(test::read_file(dir / "2" / "summary.json")));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm

namespace tubeswarm {
namespace {

// SHA-256 of `text`, by coreutils' sha256sum.
std::string sha256(const std::string& text, const std::filesystem::path& scratch) {
  const std::string file = test::write_file(scratch, text);
  const test::CommandResult r = test::run_shell("sha256sum '" + file + "'");
  EXPECT_EQ(r.status, 0) << r.output;
  return r.output.substr(0, 64);
}

// summary.json without the lines that belong to the machine and the checkout, not to the run: its wall time
// and the scene's path as given on the command line.
std::string without_machine_lines(const std::string& json) {
  std::istringstream in(json);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("\"wall_seconds\"") == std::string::npos && line.find("\"source\"") == std::string::npos)
      out += line + '\n';
  return out;
}

// Pinned hashes, in the manner of Box2D's test_determinism: the paper scenario's outputs must be these bits
// on every run, thread count, commit and compiler (g++ -O3 here, clang -O2 in the sanitizer build). They
// change only on purpose, in a commit that says why (docs/performance.md, "Outputs, bit for bit").
constexpr const char* kPaperMetricsSha256 = "ef60f153d4f84810da97d8419bceb0b11e94b13574182dbe7c822c12062707e3";
// summary.json changed on purpose with issue 29: it says how rho_hat was summed, "kde": {"method", "cutoff"}
// (metrics.csv kept its bits).
constexpr const char* kPaperSummarySha256 = "025cbd0ca23359855bd446979d8710e0f3eff77b109aa61ecca9952e7900a83e";

TEST(Determinism, ThePaperScenarioGivesItsPinnedHashesOnOneAndTwoThreads) {
  const fs::path dir = test::temp_dir("pinned");
  for (const char* threads : {"1", "2"}) {
    const fs::path out = dir / threads;
    const test::CommandResult r = test::run_tubeswarm(
        "run " + test::source_path("scenes/paper_narrow.yaml") + " -q --threads " + threads + " --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(sha256(test::read_file(out / "metrics.csv"), dir / "hashed"), kPaperMetricsSha256)
        << "metrics.csv on " << threads << " thread(s)";
    EXPECT_EQ(sha256(without_machine_lines(test::read_file(out / "summary.json")), dir / "hashed"), kPaperSummarySha256)
        << "summary.json (without wall_seconds and source) on " << threads << " thread(s)";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
