// controller.type: plugin (src/controllers/plugin.cpp): the documented example built on its own and run,
// a plugin that copies the baseline giving the baseline's run bit for bit, and every way a library can fail
// to be a controller named at the scene's field with exit status 2.
#include <string>

#include <gtest/gtest.h>

#include "controllers/plugin.hpp"
#include "simulation.hpp"
#include "scene_loader.hpp"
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
    const Scene scene = load_scene(paper(), overrides);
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
  const Scene plugin = load_scene(paper(), plugin_overrides(TEST_PLUGIN_copy_baseline));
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
  const Scene base = load_scene(cosine, base_set), plugin = load_scene(cosine, plugin_set);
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

TEST(Plugin, PluginFieldsUnderAnotherControllerAreRefused) {
  expect_refused({"controller.plugin=" + std::string(EXAMPLE_PLUGIN)}, "controller.plugin",
                 "is read only by controller.type: plugin");
  expect_refused({"controller.type=plugin"}, "controller.type", "plugin needs controller.plugin");
}

}  // namespace
}  // namespace tubeswarm
