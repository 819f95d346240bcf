#include "sweep/sweep_spec.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "scene.hpp"
#include "scene_loader.hpp"
#include "yaml_reader.hpp"

namespace tubeswarm {

namespace {

namespace fs = std::filesystem;

constexpr long kMaxRepetitions = 10'000;
constexpr long kMaxAxisValues = 10'000;
constexpr long kMaxRandomPoints = 100'000;
constexpr double kDefaultJitterShare = 0.1;  // the default jitter, as a share of r_s

// A value as the one line of YAML that `--set PATH=VALUE` takes: scalars as written, lists and maps in flow style.
std::string one_line(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);
  out.SetMapFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

// A field path as --set takes it: dot-separated names and list indices, no spaces or '='.
std::string field_path(const YamlValue& key_holder, const std::string& key) {
  const bool bad = key.empty() || key.find_first_of("= \t") != std::string::npos || key.front() == '.' ||
                   key.back() == '.' || key.find("..") != std::string::npos;
  if (bad) key_holder.fail("expected a scene field path such as controller.k4, got '" + key + "'");
  return key;
}

SweepValue sweep_value(const std::string& path, const YamlValue& v) {
  if (v.node().IsNull()) v.fail("expected a value for " + path + ", got nothing");
  return {path, one_line(v.node()), v.location()};
}

// The message of a SceneError without its location and field, to say again at the spec's place.
std::string what_of(const SceneError& e) {
  std::string what = e.what();
  const std::string prefix = e.location() + ": " + (e.field().empty() ? "" : e.field() + ": ");
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

// Loads the scene with the given overrides; an error caused by one of them is moved to its place in the
// spec ("SPEC:line:col: controller.k4: expected ..."), one in the scene itself keeps the scene's location.
void check_against_scene(const SweepSpec& spec, const std::vector<const SweepValue*>& values) {
  std::vector<std::string> overrides;
  for (size_t k = 0; k < values.size(); ++k)
    overrides.push_back("sweep#" + std::to_string(k) + "\t" + values[k]->path + "=" + values[k]->value);
  try {
    load_scene(spec.scene, overrides);
  } catch (const SceneError& e) {
    for (size_t k = 0; k < values.size(); ++k)
      if (e.location() == "command line (sweep#" + std::to_string(k) + ")")
        throw SceneError(values[k]->location, e.field().empty() ? values[k]->path : e.field(),
                         what_of(e) + " (the scene " + spec.scene + " refuses this value)");
    throw;
  }
}

}  // namespace

long SweepSpec::point_count() const {
  long grid_points = 1;
  for (const SweepAxis& a : grid) grid_points *= static_cast<long>(a.values.size());
  return (grid.empty() && random_count > 0 ? 0 : grid_points) + random_count;
}

std::vector<std::string> SweepSpec::parameters() const {
  std::vector<std::string> names;
  for (const SweepAxis& a : grid) names.push_back(a.path);
  for (const SweepRange& r : ranges) names.push_back(r.path);
  return names;
}

SweepSpec load_sweep_spec(const std::string& path) {
  return load_sweep_spec_text(read_yaml_file(path, "sweep spec"), path);
}

SweepSpec load_sweep_spec_text(const std::string& text, const std::string& file) {
  if (!is_utf8(file))
    throw SceneError("command line (sweep spec " + printable(file) + ")", "", "the file name is not valid UTF-8 text");
  check_yaml_text(text, file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1), "",
                     "YAML syntax error: " + e.msg);
  }
  const YamlSource source{file, {}};
  const YamlValue top(root, "", &source, YAML::Mark());
  if (!root.IsDefined() || root.IsNull())
    top.fail("the sweep spec is empty: expected a mapping with the fields scene and grid or random");
  YamlMap m(top);
  m.reject_unknown({"scene", "set", "grid", "random", "repetitions", "seed", "jitter"});

  SweepSpec spec;
  spec.file = file;
  spec.text = text;
  const YamlValue scene = m.require("scene", "the scene file, relative to the spec's folder");
  const fs::path scene_path = fs::path(file).parent_path() / scene.text();
  std::error_code ec;
  if (!fs::is_regular_file(scene_path, ec))
    scene.fail("no scene file " + scene_path.string() + " (the path is relative to the spec's folder)");
  spec.scene = fs::absolute(scene_path).lexically_normal().string();

  if (auto set = m.get("set")) {
    YamlMap fields(*set);
    for (const std::string& key : fields.keys()) spec.set.push_back(sweep_value(field_path(*set, key), *fields.get(key)));
  }
  if (auto grid = m.get("grid")) {
    YamlMap axes(*grid);
    for (const std::string& key : axes.keys()) {
      const YamlValue values = *axes.get(key);
      if (!values.is_sequence())
        values.fail("expected a list of the values " + key + " takes, such as [0, 1, 2], got " + values.shown());
      SweepAxis axis{field_path(*grid, key), {}};
      const std::vector<YamlValue> items = values.items(1);
      if (static_cast<long>(items.size()) > kMaxAxisValues)
        values.fail("expected at most " + std::to_string(kMaxAxisValues) + " values, got " + std::to_string(items.size()));
      for (const YamlValue& v : items) axis.values.push_back(sweep_value(axis.path, v));
      spec.grid.push_back(std::move(axis));
    }
  }
  if (auto random = m.get("random")) {
    YamlMap r(*random);
    spec.random_count = r.require("count", "how many points to sample").integer(1, kMaxRandomPoints);
    const YamlValue ranges = r.require("ranges", "a mapping of fields to [lo, hi]");
    YamlMap fields(ranges);
    for (const std::string& key : fields.keys()) {
      const YamlValue v = *fields.get(key);
      const std::vector<YamlValue> ends = v.is_sequence() ? v.items() : std::vector<YamlValue>{};
      if (ends.size() != 2) v.fail("expected a range [lo, hi] of numbers, got " + v.shown());
      SweepRange range{field_path(ranges, key), ends[0].number(), ends[1].number(), v.location()};
      if (!(range.hi > range.lo)) v.fail("expected lo < hi, got " + v.shown());
      spec.ranges.push_back(range);
    }
    if (spec.ranges.empty()) ranges.fail("expected at least one field to sample");
    r.finish();
  }
  if (auto rep = m.get("repetitions")) spec.repetitions = rep->integer(1, kMaxRepetitions);
  if (auto seed = m.get("seed")) spec.seed = static_cast<std::uint64_t>(seed->integer(0, 1L << 53));
  std::optional<YamlValue> jitter = m.get("jitter");
  if (jitter) spec.jitter = jitter->at_least(0.0);
  m.finish();

  // Each field swept once: a path in the grid and in the ranges would be set twice per run.
  std::vector<std::string> seen;
  for (const std::string& p : spec.parameters()) {
    if (std::find(seen.begin(), seen.end(), p) != seen.end())
      top.fail("the field " + p + " is swept twice (in grid and in random.ranges): sweep each field once");
    seen.push_back(p);
  }

  // Bound the work before doing it: points x repetitions, counted without overflow.
  double points = spec.random_count;
  double grid_points = 1.0;
  for (const SweepAxis& a : spec.grid) grid_points *= static_cast<double>(a.values.size());
  if (!(spec.grid.empty() && spec.random_count > 0)) points += grid_points;
  if (points * static_cast<double>(spec.repetitions) > static_cast<double>(kMaxSweepRuns))
    top.fail("the spec asks for " + std::to_string(static_cast<long long>(points)) + " points x " +
             std::to_string(spec.repetitions) + " repetitions, more than the " + std::to_string(kMaxSweepRuns) +
             " runs a sweep may have: split it into several sweeps");

  // Every value against the scene: the fixed overrides together, then each swept value with them (the
  // other axes at their first values), then each range's ends. A combination the scene refuses still
  // fails its own runs, which the table shows.
  std::vector<const SweepValue*> fixed;
  for (const SweepValue& v : spec.set) fixed.push_back(&v);
  check_against_scene(spec, fixed);
  for (size_t a = 0; a < spec.grid.size(); ++a)
    for (const SweepValue& value : spec.grid[a].values) {
      std::vector<const SweepValue*> with = fixed;
      for (size_t b = 0; b < spec.grid.size(); ++b) with.push_back(b == a ? &value : &spec.grid[b].values.front());
      check_against_scene(spec, with);
    }
  for (const SweepRange& r : spec.ranges)
    for (double end : {r.lo, r.hi}) {
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", end);
      const SweepValue v{r.path, text, r.location};
      std::vector<const SweepValue*> with = fixed;
      with.push_back(&v);
      check_against_scene(spec, with);
    }
  // The jitter that makes repetitions differ, for each placement that the seed does not move.
  std::vector<std::string> fixed_texts;
  for (const SweepValue& v : spec.set) fixed_texts.push_back(v.path + "=" + v.value);
  const Scene base = load_scene(spec.scene, fixed_texts);
  const double r_s = base.robots.safety_radius;
  if (!jitter) spec.jitter = kDefaultJitterShare * r_s;
  else if (spec.jitter >= r_s)
    jitter->fail("expected a jitter below r_s = " + std::to_string(r_s) +
                 " m (an offset in metres of at most this much per robot), got " + jitter->shown());
  for (size_t k = 0; k < base.placement_follows_seed.size(); ++k)
    if (!base.placement_follows_seed[k]) spec.unseeded_placements.push_back(static_cast<int>(k));
  return spec;
}

}  // namespace tubeswarm
