// tubeswarm export-geometry: the tube's curve, walls and narrow sections as CSV and GeoJSON, checked against the
// scene's definition worked out here (an arc of radius 10 about the origin), and its refusals of bad input.
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

constexpr double kExact = 1e-9;  // [m] the exported numbers read back to the doubles computed (and the arc's own rounding)
constexpr double kNarrowStep = 0.01;  // [m] the narrow sections are found on samples this far apart

// Half a circle of radius 10 about the origin, counter-clockwise from (10, 0): C(l) = 10 (cos(l/10), sin(l/10)),
// t_c = (-sin, cos), n_c = t_c turned +90 degrees = (-cos, -sin), towards the centre. r_u = 1, r_d = 0.5 + 0.04 l:
// r_c = 0.75 + 0.02 l is narrow (at most 2 r_s = 1) from l = 0 to 12.5, narrowest at l = 0.
constexpr const char* kArc = R"(tube:
  curve:
    - arc: {from: [10, 0], heading: 90, radius: 10, angle: 180}
  upper: 1
  lower: {expression: "0.5 + 0.04 * l"}
robots:
  placement:
    - positions: [[-4.1615, 9.093]]
)";
constexpr double kRadius = 10.0;
constexpr double kLength = kRadius * std::numbers::pi;

struct Expected {
  double x, y, tx, ty, r_u, r_d;
};
Expected on_arc(double l) {
  const double a = l / kRadius;
  return {kRadius * std::cos(a), kRadius * std::sin(a), -std::sin(a), std::cos(a), 1.0, 0.5 + 0.04 * l};
}

// The cells of one CSV line, empty ones kept.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else
      out.back().push_back(c);
  }
  return out;
}

std::map<std::string, std::vector<std::vector<std::string>>> parts(const std::string& csv) {
  std::map<std::string, std::vector<std::vector<std::string>>> by_part;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "part,index,l,x,y,tangent_x,tangent_y,r_u,r_d,from,to");
  while (std::getline(in, line)) {
    const auto row = cells(line);
    EXPECT_EQ(row.size(), 11u) << line;
    by_part[row[0]].push_back(row);
  }
  return by_part;
}

TEST(ExportGeometry, TheCsvWallsAreTheCurveOffsetByTheWidthsAlongTheNormal) {
  const fs::path dir = test::temp_dir("export_csv");
  const std::string scene = test::write_file(dir / "arc.yaml", kArc);
  const auto r = test::run_tubeswarm("export-geometry '" + scene + "' --out '" + (dir / "arc.csv").string() + "' --step 0.05");
  ASSERT_EQ(r.status, 0) << r.output;
  auto by_part = parts(test::read_file(dir / "arc.csv"));

  // The curve: every L / ceil(L / 0.05), both ends included.
  const auto& curve = by_part["curve"];
  const size_t n = static_cast<size_t>(std::ceil(kLength / 0.05));
  ASSERT_EQ(curve.size(), n + 1);
  for (size_t k = 0; k < curve.size(); ++k) {
    const double l = std::stod(curve[k][2]);
    EXPECT_EQ(curve[k][1], std::to_string(k));
    EXPECT_NEAR(l, kLength * static_cast<double>(k) / static_cast<double>(n), kExact);
    const Expected e = on_arc(l);
    EXPECT_NEAR(std::stod(curve[k][3]), e.x, kExact) << k;
    EXPECT_NEAR(std::stod(curve[k][4]), e.y, kExact) << k;
    EXPECT_NEAR(std::stod(curve[k][5]), e.tx, kExact) << k;
    EXPECT_NEAR(std::stod(curve[k][6]), e.ty, kExact) << k;
    EXPECT_NEAR(std::stod(curve[k][7]), e.r_u, kExact) << k;
    EXPECT_NEAR(std::stod(curve[k][8]), e.r_d, 1e-6) << k;  // an expression width is a Hermite table of 0.01 m
    EXPECT_EQ(curve[k][9] + curve[k][10], "");
  }

  // Each wall vertex at its l is C(l) + r_u n_c (upper, radius 9) or C(l) - r_d n_c (lower, radius 10 + r_d).
  for (const auto& [part, sign] : {std::pair{"upper_wall", 1.0}, std::pair{"lower_wall", -1.0}}) {
    const auto& wall = by_part[part];
    ASSERT_GT(wall.size(), 10u) << part;
    EXPECT_EQ(std::stod(wall.front()[2]), 0.0) << part;
    EXPECT_NEAR(std::stod(wall.back()[2]), kLength, kExact) << part;
    double last_l = -1.0;
    for (const auto& row : wall) {
      const double l = std::stod(row[2]);
      EXPECT_GT(l, last_l) << part;  // in increasing l, as Box2D's chain runs
      last_l = l;
      const Expected e = on_arc(l);
      const double width = sign > 0 ? e.r_u : e.r_d;
      const double nx = -e.ty, ny = e.tx;  // n_c = t_c turned +90 degrees
      EXPECT_NEAR(std::stod(row[3]), e.x + sign * width * nx, 1e-6) << part << " at l = " << l;
      EXPECT_NEAR(std::stod(row[4]), e.y + sign * width * ny, 1e-6) << part << " at l = " << l;
      EXPECT_NEAR(std::hypot(std::stod(row[3]), std::stod(row[4])), kRadius - sign * width, 1e-6) << part;
      for (size_t c = 5; c < row.size(); ++c) EXPECT_EQ(row[c], "") << part;
    }
  }

  // The one narrow section: l = 0 .. 12.5, narrowest at l = 0 (r_c = 0.75).
  const auto& narrow = by_part["narrow_section"];
  ASSERT_EQ(narrow.size(), 1u);
  EXPECT_NEAR(std::stod(narrow[0][2]), 0.0, kNarrowStep);
  EXPECT_NEAR(std::stod(narrow[0][9]), 0.0, kNarrowStep);
  EXPECT_NEAR(std::stod(narrow[0][10]), 12.5, kNarrowStep);
  EXPECT_NEAR((std::stod(narrow[0][7]) + std::stod(narrow[0][8])) / 2, 0.75, 1e-3);
  EXPECT_EQ(by_part.size(), 4u);

  // Without --out the same table goes to standard output; without --step the curve has L / 2000 steps.
  const auto same = test::run_shell(std::string(TUBESWARM_EXE) + " export-geometry '" + scene + "' --step 0.05 2>/dev/null");
  EXPECT_EQ(same.output, test::read_file(dir / "arc.csv"));
  const auto fine = test::run_shell(std::string(TUBESWARM_EXE) + " export-geometry '" + scene + "' 2>/dev/null");
  EXPECT_EQ(parts(fine.output)["curve"].size(), 2001u);
  // The paper's tube too, whose L / 2000 read back as a step would give 2001 steps.
  const auto paper = test::run_shell(std::string(TUBESWARM_EXE) + " export-geometry '" +
                                     test::source_path("scenes/paper_narrow.yaml") + "' 2>/dev/null");
  EXPECT_EQ(parts(paper.output)["curve"].size(), 2001u);
  fs::remove_all(dir);
}

TEST(ExportGeometry, TheGeoJsonIsAFeatureCollectionOfTheCurveWallsAndNarrowSectionsInMetres) {
  const fs::path dir = test::temp_dir("export_geojson");
  const std::string scene = test::write_file(dir / "arc.yaml", kArc);
  const auto r = test::run_tubeswarm("export-geometry '" + scene + "' --format geojson --out '" +
                                     (dir / "arc.geojson").string() + "' --step 0.1");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json g = nlohmann::json::parse(test::read_file(dir / "arc.geojson"));
  EXPECT_EQ(g["type"], "FeatureCollection");
  EXPECT_NE(g["coordinate_frame"].get<std::string>().find("not WGS84"), std::string::npos);
  std::map<std::string, nlohmann::json> by_part;
  for (const auto& f : g["features"]) {
    EXPECT_EQ(f["type"], "Feature");
    EXPECT_EQ(f["geometry"]["type"], "LineString");
    EXPECT_EQ(f["properties"]["units"], "m");
    by_part[f["properties"]["part"]] = f;
  }
  ASSERT_EQ(g["features"].size(), 4u);
  const nlohmann::json& curve = by_part["curve"];
  const auto& points = curve["geometry"]["coordinates"];
  ASSERT_EQ(points.size(), static_cast<size_t>(std::ceil(kLength / 0.1)) + 1);
  ASSERT_EQ(curve["properties"]["l"].size(), points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const Expected e = on_arc(curve["properties"]["l"][k].get<double>());
    EXPECT_NEAR(points[k][0].get<double>(), e.x, kExact);
    EXPECT_NEAR(points[k][1].get<double>(), e.y, kExact);
    EXPECT_NEAR(curve["properties"]["r_d"][k].get<double>(), e.r_d, 1e-6);
  }
  EXPECT_NEAR(curve["properties"]["length"].get<double>(), kLength, kExact);
  for (const char* wall : {"upper_wall", "lower_wall"}) {
    const auto& coordinates = by_part[wall]["geometry"]["coordinates"];
    EXPECT_EQ(coordinates.size(), by_part[wall]["properties"]["l"].size()) << wall;
    const double radius = std::string(wall) == "upper_wall" ? 9.0 : 10.5;  // at l = 0
    EXPECT_NEAR(coordinates[0][0].get<double>(), radius, 1e-6) << wall;
  }
  const nlohmann::json& narrow = by_part["narrow_section"]["properties"];
  EXPECT_NEAR(narrow["to"].get<double>(), 12.5, kNarrowStep);
  EXPECT_NEAR(narrow["min_radius"].get<double>(), 0.75, 1e-3);
  fs::remove_all(dir);
}

TEST(ExportGeometry, ALoopsWallsAreClosedRingsInGeoJson) {
  const fs::path dir = test::temp_dir("export_loop");
  const std::string scene = test::write_file(dir / "loop.yaml", "tube:\n  closed: true\n  curve:\n"
      "    - arc: {from: [10, 0], heading: 90, radius: 10, angle: 360}\n  radius: 1.5\n"
      "robots:\n  placement:\n    - positions: [[-10, 0]]\n");
  const auto r = test::run_shell(std::string(TUBESWARM_EXE) + " export-geometry '" + scene + "' --format geojson 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json g = nlohmann::json::parse(r.output);
  for (const auto& f : g["features"]) {
    const auto& c = f["geometry"]["coordinates"];
    EXPECT_TRUE(f["properties"]["closed"].get<bool>()) << f["id"];
    EXPECT_NEAR(c.front()[0].get<double>(), c.back()[0].get<double>(), 1e-6) << f["id"];
    EXPECT_NEAR(c.front()[1].get<double>(), c.back()[1].get<double>(), 1e-6) << f["id"];
  }
  fs::remove_all(dir);
}

TEST(ExportGeometry, BadInputIsLocatedExitsTwoAndWritesNothing) {
  const fs::path dir = test::temp_dir("export_bad");
  const std::string scene = test::write_file(dir / "arc.yaml", kArc);
  const std::string bad_scene = test::write_file(dir / "bad.yaml", std::string(kArc) + "controller: {k1: fast}\n");
  const std::string out = (dir / "out.csv").string();
  fs::create_symlink(dir / "target.csv", dir / "link.csv");
  struct Case {
    std::string args, says;
  };
  for (const Case& c : std::vector<Case>{
           {"'" + scene + "' --format kml --out '" + out + "'", "command line (--format): "},
           {"'" + scene + "' --step 0 --out '" + out + "'", "command line (--step 0): expected the curve's sampling step, a length [m] greater than 0"},
           {"'" + scene + "' --step -1 --out '" + out + "'", "command line (--step -1): "},
           {"'" + scene + "' --step abc --out '" + out + "'", "command line (--step abc): "},
           {"'" + scene + "' --step nan --out '" + out + "'", "command line (--step nan): "},
           {"'" + scene + "' --step 1e-9 --out '" + out + "'", "command line (--step 1e-9): gives 3.14e+10 samples"},
           {"'" + scene + "' --out ''", "command line (--out): expected the file to write, got an empty path"},
           {"'" + scene + "' --out '" + (dir / "link.csv").string() + "'", "is a symbolic link"},
           {"'" + scene + "' --out '" + dir.string() + "'", "is a folder"},
           {"'" + scene + "' --out '" + (dir / "no/such/out.csv").string() + "'", "no folder"},
           {"'" + (dir / "missing.yaml").string() + "' --out '" + out + "'", "missing.yaml: cannot read the scene file"},
           {"'" + bad_scene + "' --out '" + out + "'", "bad.yaml:9:18: controller.k1: expected a number"},
           {"--out '" + out + "'", "scene is required"},
       }) {
    const auto r = test::run_tubeswarm("export-geometry " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
    EXPECT_FALSE(fs::exists(dir / "target.csv")) << c.args;  // nothing written through the link
  }
  for (const auto& entry : fs::directory_iterator(dir))  // no temporary left beside the files
    EXPECT_NE(entry.path().filename().string().find(".tmp."), 0u) << entry.path();
  fs::remove_all(dir);
}

TEST(ExportGeometry, HelpAnswers) {
  const auto r = test::run_tubeswarm("export-geometry --help");
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* flag : {"--format", "--out", "--step", "geojson", "[m]"})
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag << " in " << r.output;
  EXPECT_NE(test::run_tubeswarm("--help").output.find("export-geometry"), std::string::npos);
}

}  // namespace
}  // namespace tubeswarm
