// controller.type: plugin (src/engine/controllers/plugin.cpp): the documented example built on its own and run,
// a plugin that copies the baseline giving the baseline's run bit for bit, and every way a library can fail
// to be a controller named at the scene's field with exit status 2.
#include <algorithm>
#include <cstdio>
#include <chrono>
#include <csignal>
#include <string>

#include <unistd.h>

#include <set>

#include <gtest/gtest.h>

#include "base/interrupt.hpp"
#include "engine/controllers/plugin.hpp"
#include "engine/simulation.hpp"
#include "load/scene_loader.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

std::string paper() { return test::source_path("scenes/paper_narrow.yaml"); }

std::vector<std::string> plugin_overrides(const std::string& library) {
  return {"controller.type=plugin", "controller.plugin=" + library};
}

TEST(Plugin, TheDocumentedExampleBuildsOnItsOwnAndRunsThePaperScenario) {
  const fs::path dir = test::temp_dir("plugin_example");
  const test::CommandResult r = test::run_tubeswarm(
      "run " + test::source_path("docs/examples/plugin_controller/scene.yaml") + " -q --duration 10 --out " +
      (dir / "run").string() + " --set controller.plugin=" + EXAMPLE_PLUGIN);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = test::read_file(dir / "run" / "summary.json");
  EXPECT_NE(summary.find("\"controller\": \"plugin\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("libsoft_saturation.so"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"robot_robot\": 0"), std::string::npos) << summary;
  fs::remove_all(dir);
}

TEST(Plugin, TheExamplesSofterSaturationSlowsTheSwarmAgainstTheBaseline) {
  // tanh: |w_i| < min(|u123|, v_limit), so by t = 10 s its robots have come less far than the baseline's.
  auto mean_l = [](const std::vector<std::string>& overrides) {
    const Scene scene = load_scene(paper(), set_overrides(overrides));
    State state = initial_state(scene);
    while (state.time < 10.0 - 1e-9) step(scene, state);
    double sum = 0.0;
    for (int i : state.active) sum += state.coord[i].l;
    return sum / static_cast<double>(state.active.size());
  };
  std::vector<std::string> soft = plugin_overrides(EXAMPLE_PLUGIN);
  soft.push_back("controller.params={v_limit: 1.5}");
  const double base = mean_l({"controller.type=baseline"}), slow = mean_l(soft);
  EXPECT_LT(slow, base - 1.0) << "soft " << slow << " m, baseline " << base << " m";
}

TEST(Plugin, ABaselineWrittenAsAPluginGivesTheBaselinesRunBitForBit) {
  const Scene base = load_scene(paper(), {"controller.type=baseline"});
  const Scene plugin = load_scene(paper(), set_overrides(plugin_overrides(TEST_PLUGIN_copy_baseline)));
  State a = initial_state(base), b = initial_state(plugin);
  for (int k = 0; k < 1000; ++k) {
    step(base, a);
    step(plugin, b);
  }
  EXPECT_TRUE(a.pos == b.pos) << "max difference " << (a.pos - b.pos).cwiseAbs().maxCoeff() << " m";
  EXPECT_TRUE(a.vel == b.vel);
  EXPECT_EQ(a.exited(), b.exited());
}

TEST(Plugin, ThePluginsCommandsPassTheSafetyFilterLikeABuiltInControllers) {
  // The paper's baseline touches the necks' walls without the filter (docs/safety.md); written as a plugin,
  // it is filtered like the built-in one: the same run bit for bit, and no contact.
  const std::string cosine = test::source_path("scenes/cosine_neck.yaml");
  const std::vector<std::string> grid = {"robots.placement.0.grid.origin=[1.5, -2.7]", "simulation.duration=20"};
  std::vector<std::string> base_set = grid, plugin_set = plugin_overrides(TEST_PLUGIN_copy_baseline);
  base_set.push_back("controller.type=baseline");
  plugin_set.insert(plugin_set.end(), grid.begin(), grid.end());
  const Scene base = load_scene(cosine, set_overrides(base_set)), plugin = load_scene(cosine, set_overrides(plugin_set));
  State a = initial_state(base), b = initial_state(plugin);
  while (a.step < base.total_steps()) {
    step(base, a);
    step(plugin, b);
  }
  EXPECT_TRUE(a.pos == b.pos) << "max difference " << (a.pos - b.pos).cwiseAbs().maxCoeff() << " m";
  EXPECT_GT(b.filter_totals.robot_steps, 0);
  EXPECT_EQ(b.filter_totals.robot_steps, a.filter_totals.robot_steps);
  EXPECT_EQ(b.contacts_robot_robot + b.contacts_robot_wall, 0);
}

// `validate` with the scene's controller block replaced: exit 2, the message names the field and `what`.
void expect_refused(const std::vector<std::string>& sets, const std::string& field, const std::string& what) {
  std::string args = "validate " + paper();
  for (const std::string& s : sets) args += " --set '" + s + "'";
  const test::CommandResult r = test::run_tubeswarm(args);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(field), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
}

TEST(Plugin, AMissingFileIsNamedAtTheField) {
  expect_refused(plugin_overrides("/nonexistent/libnothing.so"), "controller.plugin",
                 "no such file: /nonexistent/libnothing.so");
  expect_refused(plugin_overrides(test::source_path("docs")), "controller.plugin", "docs is not a file");
}

TEST(Plugin, AFileThatIsNoLibraryIsRefused) {
  expect_refused(plugin_overrides(paper()), "controller.plugin", "cannot load");
}

TEST(Plugin, ALibraryWithoutTheEntryPointIsRefused) {
  expect_refused(plugin_overrides(TEST_PLUGIN_no_entry), "controller.plugin", "has no entry point tubeswarm_controller_plugin");
}

TEST(Plugin, ALibraryBuiltForAnotherVersionOfTheSeamIsRefused) {
  expect_refused(plugin_overrides(TEST_PLUGIN_wrong_version), "controller.plugin",
                 "was built for controller API version " + std::to_string(api::kControllerApiVersion + 1));
}

TEST(Plugin, ThePluginsOwnRefusalOfItsParametersIsShownAtTheParameters) {
  std::vector<std::string> sets = plugin_overrides(EXAMPLE_PLUGIN);
  sets.push_back("controller.params={v_limit: 9}");
  expect_refused(sets, "controller.params", "soft_saturation refused the scene: controller.params.v_limit must be in (0, v_max = 3]");
  sets.back() = "controller.params={v_lmit: 2}";
  expect_refused(sets, "controller.params", "unknown parameter controller.params.v_lmit");
}

// What a plugin is given is the scene's: every constant of ControllerConfig as config_echo reads it, with
// the gains, bandwidth, step and seed set to values no default has, and the paper's 25 robots.
TEST(Plugin, ThePluginReadsTheScenesGainsBandwidthStepSeedAndRobotCount) {
  std::vector<std::string> sets = plugin_overrides(TEST_PLUGIN_config_echo);
  for (const char* s : {"controller.k1=1.25", "controller.k2=0.75", "controller.k3=1.5", "controller.k4=2.5",
                        "controller.h=1.75", "simulation.dt=0.005", "simulation.seed=12345"})
    sets.push_back(s);
  const Scene scene = load_scene(paper(), set_overrides({"simulation.dt=0.005"}));
  char length[64];
  std::snprintf(length, sizeof length, "L=%.17g", scene.tube.length());
  expect_refused(sets, "controller.plugin",  // the field that named the library, with no params given
                 "config_echo refused the scene: k1=1.25 k2=0.75 k3=1.5 k4=2.5 h=1.75 v_max=3 eps_s=9.9999999999999995e-07 "
                 "r_s=0.5 r_a=0.69999999999999996 " + std::string(length) + " closed=0 dt=0.0050000000000000001 "
                 "seed=12345 robots=25 params=0");
}

// create() returning no controller, with or without a reason, or throwing anything, is the plugin refusing
// the scene: exit 2 at controller.params with what it said, never a crash or a run without a controller.
TEST(Plugin, ACreateThatReturnsNothingOrThrowsIsARefusalWithItsReason) {
  const auto answered = [](int answer) {
    std::vector<std::string> sets = plugin_overrides(TEST_PLUGIN_config_echo);
    sets.push_back("controller.params={answer: " + std::to_string(answer) + "}");
    return sets;
  };
  expect_refused(answered(1), "controller.params", "config_echo refused the scene: (it gave no reason)");
  expect_refused(answered(2), "controller.params",
                 "config_echo threw while creating its controller: config_echo: create was told to throw");
  expect_refused(answered(3), "controller.params", "config_echo threw while creating its controller (something that is not a std::exception)");
  // And the same library, told to create, runs.
  const fs::path dir = test::temp_dir("plugin_create");
  std::string args = "run " + paper() + " --duration 0.1 -q --out " + (dir / "out").string();
  for (const std::string& s : answered(4)) args += " --set '" + s + "'";
  const test::CommandResult r = test::run_tubeswarm(args);
  EXPECT_EQ(r.status, 0) << r.output;
  fs::remove_all(dir);
}

// A relative controller.plugin is found beside the scene, from whatever folder tubeswarm is started in, and
// not in the folder it is started in.
TEST(Plugin, ARelativePluginPathIsTheScenesFolders) {
  const fs::path dir = test::temp_dir("plugin_relative");
  fs::create_directories(dir / "scenes/lib");
  fs::create_directories(dir / "elsewhere/lib");
  fs::copy_file(TEST_PLUGIN_copy_baseline, dir / "scenes/lib/controller.so");
  fs::copy_file(TEST_PLUGIN_copy_baseline, dir / "elsewhere/lib/other.so");
  const std::string scene = test::read_file(paper());
  test::write_file(dir / "scenes/s.yaml", scene);
  const std::string run = " --duration 0.1 -q --out ../out --set controller.type=plugin --set controller.plugin=";
  const auto beside = test::run_tubeswarm_in((dir / "elsewhere").string(), "run ../scenes/s.yaml" + run + "lib/controller.so");
  EXPECT_EQ(beside.status, 0) << beside.output;
  const auto here = test::run_tubeswarm_in((dir / "elsewhere").string(), "run ../scenes/s.yaml" + run + "lib/other.so");
  EXPECT_EQ(here.status, 2) << here.output;
  EXPECT_NE(here.output.find("no such file: ../scenes/lib/other.so"), std::string::npos) << here.output;
  fs::remove_all(dir);
}

TEST(Plugin, PluginFieldsUnderAnotherControllerAreRefused) {
  expect_refused({"controller.plugin=" + std::string(EXAMPLE_PLUGIN)}, "controller.plugin",
                 "is read only by controller.type: plugin");
  expect_refused({"controller.type=plugin"}, "controller.type", "plugin needs controller.plugin");
}

// A plugin is code: its library is loaded (its constructors run) only once the rest of the scene is
// valid, never by validate --no-plugins or sweep --dry-run.
TEST(PluginTrust, ThePluginIsLoadedOnlyForAValidSceneAndNeverByNoPluginsOrADryRun) {
  const fs::path dir = test::temp_dir("plugin_trust");
  const std::string marker = (dir / "loaded").string(), env = "TUBESWARM_TEST_PLUGIN_MARKER='" + marker + "' ";
  const std::string sets = " --set controller.type=plugin --set controller.plugin=" + std::string(TEST_PLUGIN_hostile);
  const auto invalid = test::run_shell(env + TUBESWARM_EXE + " validate " + paper() + sets + " --set controller.k1=-1 2>&1");
  EXPECT_EQ(invalid.status, 2) << invalid.output;
  EXPECT_FALSE(fs::exists(marker)) << "the library was loaded for an invalid scene";
  const auto unloaded = test::run_shell(env + TUBESWARM_EXE + " validate --no-plugins " + paper() + sets + " 2>&1");
  EXPECT_EQ(unloaded.status, 0) << unloaded.output;
  EXPECT_NE(unloaded.output.find("was not loaded (--no-plugins)"), std::string::npos) << unloaded.output;
  EXPECT_FALSE(fs::exists(marker));
  const std::string spec = test::write_file(dir / "spec.yaml", "scene: " + paper() + "\nset: {controller.type: plugin, "
                                            "controller.plugin: " + TEST_PLUGIN_hostile + "}\ngrid: {controller.k2: [1, 2]}\n");
  const auto dry = test::run_shell(env + TUBESWARM_EXE + " sweep " + spec + " --out " + (dir / "sweep").string() + " --dry-run 2>&1");
  EXPECT_EQ(dry.status, 0) << dry.output;
  EXPECT_FALSE(fs::exists(marker)) << "a dry run loaded the library";
  const auto loaded = test::run_shell(env + TUBESWARM_EXE + " validate " + paper() + sets + " 2>&1");
  EXPECT_EQ(loaded.status, 0) << loaded.output;
  EXPECT_TRUE(fs::exists(marker)) << "the marker works: a valid scene loads its plugin";
  fs::remove_all(dir);
}

// A plugin that throws, anything, is a runtime fault at that step: exit 3, the steps before kept, the
// outputs marked incomplete, no temporaries. summary.json names the plugin.
TEST(PluginTrust, APluginThatThrowsAnythingIsARuntimeFaultThatKeepsTheStepsBefore) {
  for (const char* mode : {"1", "2"}) {
    const fs::path dir = test::temp_dir("plugin_throws");
    const auto r = test::run_tubeswarm("run " + paper() + " --out " + (dir / "out").string() +
                                       " --set controller.type=plugin --set controller.plugin=" + TEST_PLUGIN_hostile +
                                       " --set 'controller.params={mode: " + mode + "}' -q");
    EXPECT_EQ(r.status, 3) << r.output;
    EXPECT_NE(r.output.find(std::string(mode) == "1" ? "the controller threw: hostile plugin: mode 1"
                                                     : "threw something that is not a std::exception"),
              std::string::npos) << r.output;
    const std::string summary = test::read_file(dir / "out/summary.json");
    EXPECT_NE(summary.find("\"completed\": false"), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"name\": \"hostile\""), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"step\": 5"), std::string::npos) << summary;
    const std::string metrics = test::read_file(dir / "out/metrics.csv");
    EXPECT_GE(std::count(metrics.begin(), metrics.end(), '\n'), 2);  // the header and the rows before the fault
    for (const auto& e : fs::directory_iterator(dir / "out"))
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    fs::remove_all(dir);
  }
}

// One that never returns: SIGTERM cannot end its step, so within kStuckStepSeconds the process says so and
// exits 128 + 15, publishing nothing; the next command in the folder clears the temporaries it left.
TEST(PluginTrust, APluginThatNeverReturnsStillStopsOnSigtermWithinTheStatedTime) {
  const fs::path dir = test::temp_dir("plugin_stuck");
  ::setenv("TUBESWARM_TEST_PLUGIN_STUCK", (dir / "stuck").c_str(), 1);  // inherited by the process started here
  const pid_t pid = test::spawn_tubeswarm({"run", paper(), "--out", (dir / "out").string(), "-q", "--set",
                                           "controller.type=plugin", "--set", std::string("controller.plugin=") + TEST_PLUGIN_hostile,
                                           "--set", "controller.params={mode: 3}"});
  ::unsetenv("TUBESWARM_TEST_PLUGIN_STUCK");
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  ASSERT_TRUE(test::await([&] { return fs::exists(dir / "stuck"); }, "the plugin's step 5, which never returns", 30, pid));
  const auto asked = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  EXPECT_EQ(test::wait_exit(pid, kStuckStepSeconds + 10), 128 + SIGTERM);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  EXPECT_LT(took, kStuckStepSeconds + 2.0);
  EXPECT_FALSE(fs::exists(dir / "out/summary.json"));
  const auto again = test::run_tubeswarm("run " + paper() + " --duration 1 -q --out " + (dir / "out").string());
  EXPECT_EQ(again.status, 0) << again.output;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  fs::remove_all(dir);
}

// The inputs digest of a sweep's runs covers the bytes of the plugin they load: a library replaced between
// a sweep and its resume runs again (it once kept the old results).
TEST(PluginTrust, ASweepRunsAgainWhenItsPluginLibraryChanges) {
  const fs::path dir = test::temp_dir("plugin_digest");
  fs::copy_file(TEST_PLUGIN_copy_baseline, dir / "controller.so");
  const std::string spec = test::write_file(dir / "spec.yaml", "scene: " + paper() + "\nset: {simulation.duration: 0.5, "
                                            "controller.type: plugin, controller.plugin: " + (dir / "controller.so").string() +
                                            "}\ngrid: {controller.k2: [1, 2]}\n");
  const std::string sweep = "sweep " + spec + " --out " + (dir / "out").string();
  ASSERT_EQ(test::run_tubeswarm(sweep).status, 0);
  const auto same = test::run_tubeswarm(sweep);
  EXPECT_NE(same.output.find("2 done before, 0 to run"), std::string::npos) << same.output;
  fs::copy_file(TEST_PLUGIN_hostile, dir / "controller.so", fs::copy_options::overwrite_existing);
  const auto changed = test::run_tubeswarm(sweep);
  EXPECT_EQ(changed.status, 0) << changed.output;
  EXPECT_NE(changed.output.find("0 done before, 2 to run"), std::string::npos) << changed.output;
  fs::remove_all(dir);
}

// A sweep's worker runs several runs in one process, but plugin code may stay loaded after dlclose (its
// statics, threads or handlers would reach the next run): after a run that loaded a plugin, the worker
// starts no other, and each run is a process of its own, as alone. Each run folder's marker keeps the pid
// of the process that wrote it.
TEST(PluginTrust, ASweepRunsEachPluginRunInAProcessOfItsOwn) {
  const fs::path dir = test::temp_dir("plugin_workers");
  const std::string spec = test::write_file(dir / "spec.yaml", "scene: " + paper() + "\nset: {simulation.duration: 0.2, "
                                            "controller.type: plugin, controller.plugin: " + TEST_PLUGIN_copy_baseline +
                                            "}\ngrid: {controller.k2: [1, 2, 3, 4]}\n");
  const auto r = test::run_tubeswarm("sweep " + spec + " --out " + (dir / "out").string() + " --jobs 1 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::is_empty(dir / "out/logs")) << "a worker that ends well leaves no log";
  std::set<std::string> writers;
  for (const auto& e : fs::directory_iterator(dir / "out/runs")) writers.insert(test::read_file(e.path() / ".tubeswarm"));
  EXPECT_EQ(writers.size(), 4u) << "each plugin run in a worker of its own";
  fs::remove_all(dir);
}

// A worker whose runs ended well but which then ended badly (here exit status 3 at the process's very end, as
// a crash in a library's destructor or a sanitizer's report at exit would) is never silent: the sweep names the
// worker's runs and its own log, kept, and exits 1; the runs are kept, so a resume runs none again. A worker that
// ends well leaves no log of its own. Alone, the same run's process ends with that status as its own.
TEST(PluginTrust, AWorkerThatFailsAfterItsRunsEndedFailsTheSweepAndKeepsTheRuns) {
  const fs::path dir = test::temp_dir("plugin_worker_exit");
  const std::string spec = test::write_file(dir / "spec.yaml", "scene: " + paper() + "\nset: {simulation.duration: 0.2, "
                                            "controller.type: plugin, controller.plugin: " + TEST_PLUGIN_hostile +
                                            ", controller.params: {mode: 5}}\ngrid: {controller.k2: [1, 2]}\n");
  const std::string sweep = "sweep " + spec + " --out " + (dir / "out").string() + " --jobs 1";
  const auto r = test::run_tubeswarm(sweep);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("a sweep worker ended (exit status 3) after its runs (p000-r00 to p000-r00) had "
                          "ended; " + (dir / "out/logs/p000-r00.worker.log").string() + " says more"),
            std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_regular_file(dir / "out/logs/p000-r00.worker.log"));
  EXPECT_NE(r.output.find("2 of 2 runs done"), std::string::npos) << r.output;
  const auto again = test::run_tubeswarm(sweep);
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("2 done before, 0 to run"), std::string::npos) << again.output;
  const auto alone = test::run_tubeswarm("run " + paper() + " --out " + (dir / "alone").string() +
                                         " --set simulation.duration=0.2 --set controller.type=plugin --set controller.plugin=" +
                                         TEST_PLUGIN_hostile + " --set 'controller.params={mode: 5}' -q");
  EXPECT_EQ(alone.status, 3) << alone.output;
  EXPECT_TRUE(fs::exists(dir / "alone/summary.json"));
  fs::remove_all(dir);
}

// Commands above v_max, a plugin's included, are held to it and counted.
TEST(PluginTrust, CommandsAboveVMaxAreHeldToItAndCounted) {
  const Scene scene = load_scene(paper(), {"controller.type=plugin", std::string("controller.plugin=") + TEST_PLUGIN_hostile,
                                           "controller.params={mode: 4}", "simulation.duration=1", "safety.filter=none"});
  State state = initial_state(scene);
  run(scene, state, {});
  EXPECT_GT(state.commands_held, 0);
  for (int i : state.active) EXPECT_LE(state.body_velocity.col(i).norm(), scene.controller.v_max * (1 + 1e-9));
}

}  // namespace
}  // namespace tubeswarm
