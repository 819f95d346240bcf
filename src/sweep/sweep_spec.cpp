#include "sweep/sweep_spec.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "engine/scene.hpp"
#include "load/scene_loader.hpp"
#include "load/yaml_reader.hpp"

namespace tubeswarm {

namespace {

namespace fs = std::filesystem;

constexpr long kMaxRepetitions = 10'000;
constexpr long kMaxAxisValues = 10'000;
constexpr long kMaxRandomPoints = 100'000;
constexpr double kDefaultJitterShare = 0.1;  // the default jitter, as a share of r_s

// A value as the one line of YAML that `--set PATH=VALUE` takes: scalars as written, lists and maps in flow style.
std::string one_line(const YAML::Node& node) {
  YAML::Emitter out;
  if (node.IsScalar()) {  // quoted where the text needs it ("a: b", "x #y"), and a quoted string stays one
    if (node.Tag() == "!") out << YAML::DoubleQuoted;
    out << node.Scalar();
    return out.c_str();
  }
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
  const std::string& text = v.node().IsScalar() ? v.node().Scalar() : std::string();
  if (path == kSeedPath && (text.empty() || text.size() > 16 || !std::all_of(text.begin(), text.end(), ::isdigit) ||
                            std::stoull(text) > (1ull << 53)))
    v.fail("expected a seed written as digits, from 0 to 2^53 = 9007199254740992 (runs.csv records it), got " + v.shown());
  return {path, one_line(v.node()), v.location()};
}

// Every value the spec gives: set, then the grid's.
std::vector<const SweepValue*> all_values(const SweepSpec& spec) {
  std::vector<const SweepValue*> out;
  for (const SweepValue& v : spec.set) out.push_back(&v);
  for (const SweepAxis& a : spec.grid)
    for (const SweepValue& v : a.values) out.push_back(&v);
  return out;
}

// The field below v.path that the sweep sets after v, if v's value (a mapping or list) holds it:
// "simulation.seed" in a mapping of simulation, or a placement's jitter in robots, robots.placement or
// robots.placement.K. Empty if none.
std::string field_held_below(const SweepValue& v) {
  const bool entry = v.path.rfind("robots.placement.", 0) == 0 && v.path.size() > 17 &&
                     v.path.find_first_not_of("0123456789", 17) == std::string::npos;
  if (v.path != "simulation" && v.path != "robots" && v.path != "robots.placement" && !entry) return "";
  YAML::Node n;
  try {
    n = YAML::Load(v.value);
  } catch (const YAML::Exception&) {
    return "";  // the scene check says what is wrong with it
  }
  if (v.path == "simulation") return n.IsMap() && n["seed"].IsDefined() ? kSeedPath : "";
  if (v.path == "robots") n = n.IsMap() ? n["placement"] : YAML::Node();
  const auto jittered = [](const YAML::Node& e) { return e.IsMap() && e["jitter"].IsDefined(); };
  bool held = entry ? jittered(n) : false;
  if (!entry && n.IsSequence())
    for (const YAML::Node& e : n) held = held || jittered(e);
  return held ? "robots.placement.K.jitter" : "";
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
  std::vector<Override> overrides;
  for (size_t k = 0; k < values.size(); ++k)
    overrides.emplace_back(values[k]->path + "=" + values[k]->value, "sweep#" + std::to_string(k));
  try {
    SceneLimits limits;
    limits.load_plugins = spec.load_plugins;
    load_scene(spec.scene, overrides, limits);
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

SweepSpec load_sweep_spec(const std::string& path, bool load_plugins) {
  return load_sweep_spec_text(read_yaml_file(path, "sweep spec"), path, load_plugins);
}

namespace {

// Whether the spec sets or sweeps the field at `path`.
bool names(const SweepSpec& spec, const std::string& path) {
  const auto is = [&](const auto& v) { return v.path == path; };
  return std::any_of(spec.set.begin(), spec.set.end(), is) || std::any_of(spec.grid.begin(), spec.grid.end(), is) ||
         std::any_of(spec.ranges.begin(), spec.ranges.end(), is);
}

// The spec's fields among themselves, before any scene is loaded: each swept once, no seed or jitter the
// sweep would override, a given seed with one repetition, and at most kMaxSweepRuns runs.
void check_sweep_fields(SweepSpec& spec, const YamlValue& top, const std::optional<YamlValue>& repetitions) {
  // Each field swept once: a path in the grid and in the ranges would be set twice per run.
  std::vector<std::string> seen;
  for (const std::string& p : spec.parameters()) {
    if (std::find(seen.begin(), seen.end(), p) != seen.end())
      top.fail("the field " + p + " is swept twice (in grid and in random.ranges): sweep each field once");
    seen.push_back(p);
  }

  // A swept or set seed wins over the one the sweep derives; repetitions would then all be one run.
  // A seed or a jitter inside a mapping the spec sets (set: {simulation: {seed: 5}}) would be overridden by
  // the sweep's own, which comes after: refused, naming the field to give instead.
  for (const SweepValue* v : all_values(spec))
    if (const std::string field = field_held_below(*v); !field.empty())
      throw SceneError(v->location, v->path,
                       "holds " + field + ", which the sweep sets for each run after this value: give " + field +
                           " as a field of its own (set: or grid:), so that it wins");
  spec.seed_given = names(spec, kSeedPath);
  if (spec.seed_given && spec.repetitions > 1)
    (repetitions ? *repetitions : top)
        .fail("simulation.seed is given, so the " + std::to_string(spec.repetitions) +
              " repetitions of each point would be one run: use repetitions: 1 with the seeds you choose, or " +
              "leave simulation.seed to the sweep (the spec's seed: derives each run's own)");
  // Seeds that differ from point to point move the placements the seed does not, through the jitter.
  for (const SweepAxis& a : spec.grid) spec.seeds_vary = spec.seeds_vary || (a.path == kSeedPath && a.values.size() > 1);

  // Bound the work before doing it: points x repetitions, counted without overflow.
  double points = spec.random_count;
  double grid_points = 1.0;
  for (const SweepAxis& a : spec.grid) grid_points *= static_cast<double>(a.values.size());
  if (!(spec.grid.empty() && spec.random_count > 0)) points += grid_points;
  if (points * static_cast<double>(spec.repetitions) > static_cast<double>(kMaxSweepRuns))
    top.fail("the spec asks for " + std::to_string(static_cast<long long>(points)) + " points x " +
             std::to_string(spec.repetitions) + " repetitions, more than the " + std::to_string(kMaxSweepRuns) +
             " runs a sweep may have: split it into several sweeps");
}

}  // namespace

// Longer than most: the spec's sections in one pass, in the order their checks need (set, grid and random,
// then repetitions and the seed rules, then each value against the scene), each a few lines.
SweepSpec load_sweep_spec_text(const std::string& text, const std::string& file, bool load_plugins) {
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
  spec.load_plugins = load_plugins;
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
      if (range.hi == range.lo)
        v.fail("expected lo < hi, got both ends " + ends[0].node().Scalar() + ": one value is not a range; " +
               "put it under set");
      if (!(range.hi > range.lo))
        v.fail("expected lo < hi, got lo " + ends[0].node().Scalar() + " and hi " + ends[1].node().Scalar());
      if (range.path == kSeedPath)  // a uniform draw is not a whole number
        v.fail("a seed is a whole number and is not sampled from a range: sweep it in grid, or leave the seeds "
               "to the spec's seed");
      spec.ranges.push_back(range);
    }
    if (spec.ranges.empty()) ranges.fail("expected at least one field to sample");
    r.finish();
  }
  const std::optional<YamlValue> repetitions = m.get("repetitions");
  if (repetitions) spec.repetitions = repetitions->integer(1, kMaxRepetitions);
  if (auto seed = m.get("seed")) spec.seed = static_cast<std::uint64_t>(seed->integer(0, 1L << 53));
  std::optional<YamlValue> jitter = m.get("jitter");
  if (jitter) spec.jitter = jitter->at_least(0.0);
  m.finish();

  check_sweep_fields(spec, top, repetitions);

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
  SceneLimits limits;
  limits.load_plugins = load_plugins;
  const Scene base = load_scene(spec.scene, set_overrides(fixed_texts), limits);
  // The plugin libraries the runs load: the scene's, and each one the spec names (relative to the scene).
  if (base.controller.type == ControllerType::Plugin) spec.plugin_files.push_back(base.controller.plugin_path);
  for (const SweepAxis& a : spec.grid)
    if (a.path == "controller.plugin")
      for (const SweepValue& v : a.values) {
        const fs::path p = v.value;
        spec.plugin_files.push_back((p.is_relative() ? fs::path(spec.scene).parent_path() / p : p).lexically_normal().string());
      }
  const double r_s = base.robots.safety_radius;
  if (!jitter) spec.jitter = kDefaultJitterShare * r_s;
  else if (spec.jitter >= r_s)
    jitter->fail("expected a jitter below r_s = " + std::to_string(r_s) +
                 " m (an offset in metres of at most this much per robot), got " + jitter->shown());
  // ... unless the spec gives that placement's jitter itself, which then wins.
  for (size_t k = 0; k < base.placement_follows_seed.size(); ++k)
    if (!base.placement_follows_seed[k] && !names(spec, "robots.placement." + std::to_string(k) + ".jitter"))
      spec.unseeded_placements.push_back(static_cast<int>(k));
  return spec;
}

}  // namespace tubeswarm
