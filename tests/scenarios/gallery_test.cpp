// The gallery (docs/gallery.md): every scene validates and runs under both controllers, shortened to 15 s,
// and its flow-adaptive run touches nothing.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

class Gallery : public ::testing::TestWithParam<std::string> {};

TEST_P(Gallery, ValidatesAndRunsUnderBothControllersWithoutAContactUnderFlowAdaptive) {
  const std::string scene = test::source_path("scenes/gallery/" + GetParam() + ".yaml");
  ASSERT_EQ(test::run_tubeswarm("validate " + scene).status, 0);
  const auto dir = test::temp_dir("gallery_" + GetParam());
  for (const std::string controller : {"flow_adaptive", "baseline"}) {
    const fs::path out = dir / controller;
    const auto r = test::run_tubeswarm("run " + scene + " --out '" + out.string() + "' --duration 15 -q --controller " + controller);
    ASSERT_EQ(r.status, 0) << controller << ": " << r.output;
    const nlohmann::json s = nlohmann::json::parse(test::read_file(out / "summary.json"));
    EXPECT_TRUE(s["completed"].get<bool>());
    if (controller == "flow_adaptive") {
      EXPECT_EQ(s["contacts"]["robot_robot"], 0) << GetParam();
      EXPECT_EQ(s["contacts"]["robot_wall"], 0) << GetParam();
      EXPECT_GT(s["min_robot_distance"].get<double>(), 2 * s["safety_radius"].get<double>());
    }
  }
  fs::remove_all(dir);
}

TEST(GalleryFolder, HoldsTheEightScenesTheDocShows) {
  size_t n = 0;
  const std::string doc = test::read_file(test::source_path("docs/gallery.md"));
  for (const auto& e : fs::directory_iterator(test::source_path("scenes/gallery"))) {
    ++n;
    const std::string name = e.path().stem().string();
    EXPECT_NE(doc.find("## " + name + ":"), std::string::npos) << name << " has no section in docs/gallery.md";
    EXPECT_TRUE(fs::exists(test::source_path("docs/images/gallery_" + name + ".png"))) << name;
  }
  EXPECT_EQ(n, 8u);
}

// What an author needs and the format's doc must say (the authoring round's edge 9): the spline's default form
// and what the u4 options are next to the paper and the authors' code; the expression language (edge 2).
TEST(SceneFormatDoc, StatesTheDefaultsAuthorsAskedAbout) {
  const std::string doc = test::read_file(test::source_path("docs/scene-format.md"));
  EXPECT_NE(doc.find("A `spline` without `form` is `form: y_of_x`"), std::string::npos);
  EXPECT_NE(doc.find("The paper states condition (1) and no scaling rule; the authors' code scans `steps`"), std::string::npos);
  EXPECT_NE(doc.find("### Expressions"), std::string::npos);
  EXPECT_NE(doc.find("`c ? a : b`, the only conditional"), std::string::npos);
  EXPECT_NE(doc.find("| `pieces` |"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Gallery,
                         ::testing::Values("funnel", "ring", "s_bend", "v_bend", "asymmetric", "three_necks", "hairpin",
                                           "corridor"));

}  // namespace
}  // namespace tubeswarm
