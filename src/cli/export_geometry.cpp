// tubeswarm export-geometry: the tube as data, for drawing it elsewhere: C(l) with its tangent and widths, both
// walls as Box2D's chains have them, and the narrow sections, as one CSV table or a GeoJSON FeatureCollection
// (docs/outputs.md, export-geometry).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/file_system.hpp"
#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "load/scene_error.hpp"
#include "run/csv_tables.hpp"
#include "run/output.hpp"
#include "tube/walls.hpp"

namespace tubeswarm::cli {

namespace {

constexpr long kCurveSamples = 2000;       // the default step is L / 2000, as trajectories.h5 samples the tube
constexpr long kMaxSamples = 1'000'000;    // about 100 MB of CSV: a step finer than L / 1e6 is refused

struct ExportFlags {
  SceneOptions scene;
  std::string format = "csv";
  std::optional<std::string> out;  // none: standard output
  std::string step;
  bool quiet = false;
};

SceneError flag_error(const std::string& flag, const std::string& value, const std::string& what) {
  return SceneError("command line (" + flag + (value.empty() ? "" : " " + value) + ")", "", what);
}

// --step as a length [m] > 0, checked before the scene is loaded; 0 when not given.
double parse_step(const std::string& text) {
  if (text.empty()) return 0.0;
  char* end = nullptr;
  errno = 0;
  const double step = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(step) || step <= 0.0)
    throw flag_error("--step", text, "expected the curve's sampling step, a length [m] greater than 0, got '" + text + "'");
  return step;
}

// The l of the curve's samples: uniform, L / n apart with n = ceil(L / step) (so at most `step`), both ends
// included; n = 2000 by default, counted rather than derived from a step that rounding could push to 2001.
std::vector<double> curve_samples(const Tube& tube, double step, const std::string& step_text) {
  const double count = step == 0.0 ? kCurveSamples : std::max(1.0, std::ceil(tube.length() / step));
  if (count > kMaxSamples) {
    char what[256];
    std::snprintf(what, sizeof what, "gives %.3g samples of the tube's %.6g m; at most %ld (a step of at least %.3g m)",
                  count, tube.length(), kMaxSamples, tube.length() / kMaxSamples);
    throw flag_error("--step", step_text, what);
  }
  const long n = static_cast<long>(count);
  std::vector<double> l(static_cast<size_t>(n) + 1);
  for (long k = 0; k <= n; ++k) l[static_cast<size_t>(k)] = tube.length() * static_cast<double>(k) / static_cast<double>(n);
  return l;
}

// The target of --out checked before any work: a regular file or nothing, in a folder that exists.
void check_out(const std::string& out) {
  std::error_code ec;
  if (out.empty()) throw flag_error("--out", "", "expected the file to write, got an empty path");
  if (const Entry e = entry_at(out); e == Entry::Link || e == Entry::Other)
    throw flag_error("--out", out, "is " + entry_words(e) + ": expected a file to write (tubeswarm replaces only a regular file)");
  if (std::filesystem::is_directory(out, ec)) throw flag_error("--out", out, "is a folder: expected the file to write");
  const std::filesystem::path parent = std::filesystem::absolute(out).parent_path();
  if (!std::filesystem::is_directory(parent, ec)) throw flag_error("--out", out, "no folder " + parent.string() + " to write into");
}

void append_cells(std::string& line, std::initializer_list<double> values) {
  for (double v : values) {
    line += ',';
    append_number(line, v);
  }
}

// One table, a part per row: the curve's samples, each wall's vertices, the narrow sections (columns empty where
// they do not apply).
std::string geometry_csv(const Scene& scene, const std::vector<double>& ls) {
  const Tube& tube = scene.tube;
  std::string csv = "part,index,l,x,y,tangent_x,tangent_y,r_u,r_d,from,to\n";
  for (size_t k = 0; k < ls.size(); ++k) {
    const CurveFrame f = tube.frame(ls[k]);
    csv += "curve," + std::to_string(k);
    append_cells(csv, {ls[k], f.point.x(), f.point.y(), f.tangent.x(), f.tangent.y(), tube.r_u(ls[k]).value,
                       tube.r_d(ls[k]).value});
    csv += ",,\n";
  }
  const auto wall = [&](const char* part, const std::vector<Vec2>& points, const std::vector<double>& l) {
    for (size_t k = 0; k < points.size(); ++k) {
      csv += std::string(part) + "," + std::to_string(k);
      append_cells(csv, {l[k], points[k].x(), points[k].y()});
      csv += ",,,,,,\n";
    }
  };
  wall("upper_wall", scene.walls.upper(), scene.walls.upper_l());
  wall("lower_wall", scene.walls.lower(), scene.walls.lower_l());
  const std::vector<NarrowSection> narrow = tube.narrow_sections(scene.robots.safety_radius);
  for (size_t k = 0; k < narrow.size(); ++k) {
    const NarrowSection& n = narrow[k];
    const CurveFrame f = tube.frame(n.at);
    csv += "narrow_section," + std::to_string(k);
    append_cells(csv, {n.at, f.point.x(), f.point.y(), f.tangent.x(), f.tangent.y(), tube.r_u(n.at).value,
                       tube.r_d(n.at).value, n.from, n.to});
    csv += "\n";
  }
  return csv;
}

nlohmann::json line_string(const std::vector<Vec2>& points, bool ring) {
  nlohmann::json coordinates = nlohmann::json::array();
  for (const Vec2& p : points) coordinates.push_back({p.x(), p.y()});
  if (ring && !points.empty()) coordinates.push_back({points.front().x(), points.front().y()});  // a drawn loop closes
  return {{"type", "LineString"}, {"coordinates", coordinates}};
}

nlohmann::json feature(const std::string& id, nlohmann::json geometry, nlohmann::json properties) {
  return {{"type", "Feature"}, {"id", id}, {"geometry", std::move(geometry)}, {"properties", std::move(properties)}};
}

std::string geometry_geojson(const Scene& scene, const std::vector<double>& ls) {
  const Tube& tube = scene.tube;
  std::vector<Vec2> curve;
  nlohmann::json l = nlohmann::json::array(), tangent = nlohmann::json::array(), r_u = nlohmann::json::array(),
                 r_d = nlohmann::json::array();
  for (double at : ls) {
    const CurveFrame f = tube.frame(at);
    curve.push_back(f.point);
    l.push_back(at);
    tangent.push_back({f.tangent.x(), f.tangent.y()});
    r_u.push_back(tube.r_u(at).value);
    r_d.push_back(tube.r_d(at).value);
  }
  nlohmann::json features = nlohmann::json::array();
  // The samples already end at l = L, which is C(0) again on a loop.
  features.push_back(feature("curve", line_string(curve, false),
                             {{"part", "curve"}, {"units", "m"}, {"length", tube.length()}, {"closed", tube.closed()},
                              {"l", l}, {"tangent", tangent}, {"r_u", r_u}, {"r_d", r_d}}));
  features.push_back(feature("upper_wall", line_string(scene.walls.upper(), scene.walls.closed()),
                             {{"part", "upper_wall"}, {"units", "m"}, {"closed", scene.walls.closed()},
                              {"l", scene.walls.upper_l()}}));
  features.push_back(feature("lower_wall", line_string(scene.walls.lower(), scene.walls.closed()),
                             {{"part", "lower_wall"}, {"units", "m"}, {"closed", scene.walls.closed()},
                              {"l", scene.walls.lower_l()}}));
  const std::vector<NarrowSection> narrow = tube.narrow_sections(scene.robots.safety_radius);
  for (size_t k = 0; k < narrow.size(); ++k) {
    const NarrowSection& n = narrow[k];
    std::vector<Vec2> along = {tube.frame(n.from).point};  // C(l) from `from` to `to`, the curve's own samples between
    for (double at : ls)
      if (at > n.from && at < n.to) along.push_back(tube.frame(at).point);
    along.push_back(tube.frame(n.to).point);
    features.push_back(feature("narrow_section_" + std::to_string(k), line_string(along, false),
                               {{"part", "narrow_section"}, {"units", "m"}, {"index", k}, {"from", n.from}, {"to", n.to},
                                {"at", n.at}, {"min_radius", n.min_radius}}));
  }
  const nlohmann::json collection = {
      {"type", "FeatureCollection"},
      {"name", scene.name},
      {"coordinate_frame", "the scene's own planar frame: x and y in metres, not WGS84 longitude and latitude"},
      {"units", {{"coordinates", "m"}, {"l", "m"}, {"r_u", "m"}, {"r_d", "m"}, {"tangent", "unit vector"}}},
      {"features", features}};
  return collection.dump(1) + "\n";
}

int export_geometry_command(const ExportFlags& f) {
  const double step = parse_step(f.step);
  if (f.out) check_out(*f.out);
  SceneLimits limits;
  limits.load_plugins = false;  // the tube needs no controller, and a plugin is code that loading runs
  const Scene scene = load_scene_shown(f.scene.scene, f.scene.all_overrides(), limits);
  const std::vector<double> ls = curve_samples(scene.tube, step, f.step);
  const std::string text = f.format == "geojson" ? geometry_geojson(scene, ls) : geometry_csv(scene, ls);
  if (!f.out) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return std::fflush(stdout) == 0 ? 0 : kOutputFailed;
  }
  try {
    write_atomically(*f.out, text);
  } catch (const std::runtime_error& e) {
    throw OutputWriteError(e.what());
  }
  if (!f.quiet)
    std::printf("wrote %s: %zu curve samples, %zu + %zu wall vertices, %zu narrow sections\n", f.out->c_str(),
                 ls.size(), scene.walls.upper().size(), scene.walls.lower().size(),
                 scene.tube.narrow_sections(scene.robots.safety_radius).size());
  return 0;
}

const bool registered_export_geometry = register_command({10, true, [](CLI::App& app) {
  auto f = std::make_shared<ExportFlags>();
  CLI::App* cmd = app.add_subcommand(
      "export-geometry",
      "Write a scene's tube for drawing it elsewhere: the generating curve's samples (l, x, y, tangent, r_u, r_d), "
      "the upper and lower walls as Box2D has them and the narrow sections, in metres in the scene's own planar "
      "frame (docs/outputs.md)");
  add_scene_options(*cmd, f->scene);
  cmd->add_option("--format", f->format, "csv (one table, a part per row) or geojson (a FeatureCollection of "
                                         "LineStrings); default csv")
      ->check(one_of({"csv", "geojson"}));
  cmd->add_option("--out", f->out, "The file to write (atomically); default: standard output");
  cmd->add_option("--step", f->step, "The curve's sampling step [m], at most this far apart (default L / 2000)");
  cmd->add_flag("--quiet,-q", f->quiet, "Print nothing but errors");
  return std::pair{cmd, CommandAction([f] { return export_geometry_command(*f); })};
}});

}  // namespace

}  // namespace tubeswarm::cli
