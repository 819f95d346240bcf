#include "load/placement_reader.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "engine/robot_model.hpp"
#include "engine/swarm.hpp"
#include "load/tube_reader.hpp"
#include "load/work_budget.hpp"

namespace tubeswarm::load {

namespace {

constexpr double kRandomCoverage = 0.5;  // share of a stretch's area random placement may cover
// Each block's jitter its own stream: the scene's seed times this prime, plus the block's index.
constexpr std::uint64_t kJitterStreamStride = 1000003u;

}  // namespace

// A list of points [x, y] or {l, offset}.
std::vector<Vec2> PlacementReader::read_positions(const YamlValue& body, const Scene& s) {
  std::vector<Vec2> placed;
  if (body.is_sequence())
    check_robot_budget(body, static_cast<double>(body.node().size() + s.robot_count()), limits_.max_robots);
  for (const YamlValue& p : bounded_items(body, 1)) {
    placed.push_back(read_point(p, s.tube.curve()));
    robot_origin_.push_back(p);
  }
  return placed;
}

// A grid of rows x columns robots by its first robot (origin) or its centre.
std::vector<Vec2> PlacementReader::read_grid(const YamlValue& body, const Scene& s) {
  std::vector<Vec2> placed;
  YamlMap m(body);
  m.reject_unknown({"origin", "centre", "rows", "columns", "spacing"});
  GridBlock g;
  // Columns run along +x and rows along +y from the origin, the robot of column 0, row 0 (the block's
  // lowest x and y); or the block is placed by its centre.
  if (m.has("origin") && m.has("centre"))
    m.get("centre")->fail("give either origin (the first robot's centre) or centre (the block's), not both");
  const std::optional<YamlValue> centre = m.get("centre");
  const YamlValue at = centre ? *centre : m.require("origin", "the first robot's centre [x, y], or the block's centre as centre: [x, y]");
  const Vec2 given = read_point(at, s.tube.curve());
  g.rows = m.require("rows", "robots along y").integer(1, kMaxRobots);
  g.columns = m.require("columns", "robots along x").integer(1, kMaxRobots);

  const YamlValue sp = m.require("spacing", "[dx, dy] in metres, or one number for both");
  if (sp.is_sequence() && sp.node().size() != 2)
    sp.fail("expected a number (the same spacing along x and y) or a pair [dx, dy] in metres, got a list of " +
            std::to_string(sp.node().size()));
  g.spacing = sp.is_scalar() ? Vec2(bounded_length(sp), bounded_length(sp)) : bounded_point(sp);
  if (!(g.spacing.x() > 0.0 && g.spacing.y() > 0.0)) sp.fail("spacings must be positive");
  m.finish();
  g.origin = centre ? Vec2(given - 0.5 * Vec2(g.spacing.x() * static_cast<double>(g.columns - 1),
                                              g.spacing.y() * static_cast<double>(g.rows - 1)))
                    : given;
  const double total = static_cast<double>(g.rows) * static_cast<double>(g.columns) + s.robot_count();
  check_robot_budget(body, total, limits_.max_robots);
  placed = grid_positions(g);
  robot_origin_.insert(robot_origin_.end(), placed.size(), body);
  return placed;
}

// `count` robots at random between l = from and to, each its own seed's or the scene's; their l into
// `placed_l`; whether the scene's seed moves them into `follows_seed`.
std::vector<Vec2> PlacementReader::read_random(const YamlValue& body, const Scene& s, std::vector<double>& placed_l,
                                               bool& follows_seed) {
  std::vector<Vec2> placed;
  YamlMap m(body);
  RandomBlock r;
  const YamlValue count = m.require("count", "how many robots");
  r.count = count.integer(1, std::numeric_limits<long>::max());
  check_robot_budget(count, static_cast<double>(r.count) + s.robot_count(), limits_.max_robots);
  r.l_from = m.get("from") ? read_position(*m.get("from"), s.tube.curve()) : 0.0;
  r.l_to = m.get("to") ? read_position(*m.get("to"), s.tube.curve()) : s.tube.length();
  if (!(r.l_to > r.l_from)) body.fail("expected from < to along the tube");
  // Random sequential placement jams at 54.7 % of the area covered (Feder 1980) and slows down long
  // before; kRandomCoverage bounds the attempts it takes.
  double area = 0.0;  // of the stretch, by Gauss-Legendre over cells of at most a metre
  const int cells = static_cast<int>(std::ceil(r.l_to - r.l_from));
  for (int k = 0; k < cells; ++k)
    area += gauss5([&](double l) { return s.tube.r_u(l).value + s.tube.r_d(l).value; },
                   r.l_from + (r.l_to - r.l_from) * k / cells, r.l_from + (r.l_to - r.l_from) * (k + 1) / cells);
  const double fits = kRandomCoverage * area / (std::numbers::pi * s.robots.safety_radius * s.robots.safety_radius);
  if (static_cast<double>(r.count) > fits)
    count.fail(std::to_string(r.count) + " discs of radius r_s cannot fit between l = " + fmt(r.l_from) + " and " +
               fmt(r.l_to) + " m at random: its area of about " + fmt(area) + " m^2 holds at most " +
               std::to_string(static_cast<long>(fits)) + " (random placement covers at most " + fmt(100 * kRandomCoverage) +
               " % of it; a grid packs denser)");
  follows_seed = !m.has("seed");
  r.seed = m.get("seed") ? static_cast<std::uint64_t>(m.get("seed")->integer(0, 1L << 53)) : s.simulation.seed;
  m.finish();
  check_work_per_step(s, static_cast<double>(r.count + s.robot_count()), count, given_.bandwidth);  // before placing them
  placed = random_positions(s.tube, s.walls, r, s.robots.safety_radius, s.initial_positions, &placed_l);
  if (static_cast<long>(placed.size()) < r.count)
    body.fail("could place only " + std::to_string(placed.size()) + " of " + std::to_string(r.count) +
              " non-overlapping robots between l = " + fmt(r.l_from) + " and " + fmt(r.l_to) + " m");
  robot_origin_.insert(robot_origin_.end(), placed.size(), body);
  return placed;
}

// A positions block's headings, one per position, in degrees from +x as every angle of a scene (a line's
// heading), for a robot model that turns (a Robotarium script's initial poses, say); returned in radians.
std::vector<double> PlacementReader::read_headings(const YamlValue& v, const std::string& kind, size_t count,
                                                   const Scene& s) {
  if (kind != "positions") v.fail("headings are given with positions only, one per position; got a " + kind + " block");
  if (!model_spec(s.robots.model).turns)
    v.fail(std::string("robots.model ") + to_string(s.robots.model) + " has no heading: expected no headings, or "
           "robots.model: unicycle");
  if (!v.is_sequence() || v.node().size() != count)
    v.fail("expected a list of " + std::to_string(count) + " headings in degrees, one per position, got " + v.shown());
  std::vector<double> headings;
  for (const YamlValue& h : v.items(1)) {
    const double a = h.number();
    if (!(std::abs(a) <= kMaxHeadingDegrees))
      h.fail("expected a heading in degrees within +-" + fmt(kMaxHeadingDegrees) + ", got " + h.shown());
    headings.push_back(a * std::numbers::pi / 180.0);
  }
  return headings;
}

void PlacementReader::read(const YamlValue& v, Scene& s) {
  int block = -1;
  for (const YamlValue& item : v.items(1)) {
    ++block;
    YamlMap outer(item);
    const std::string kind = outer.one_of({"grid", "positions", "random"}, "placement");
    const YamlValue body = *outer.get(kind);
    double jitter = 0.0;  // [m] seeded offsets, applied below
    std::optional<YamlValue> jitter_v = outer.get("jitter");
    if (jitter_v) {
      jitter = jitter_v->at_least(0.0);
      if (jitter >= s.robots.safety_radius)
        jitter_v->fail("expected a jitter below r_s = " + fmt(s.robots.safety_radius) +
                       " m (an offset in metres of at most this much per robot), got " + jitter_v->shown());
    }
    const std::optional<YamlValue> headings_v = outer.get("headings");
    outer.finish();
    std::vector<Vec2> placed;
    std::vector<double> placed_l;  // [m] their l where the placement knows it (random)
    bool follows_seed = jitter > 0.0;
    if (kind == "positions") placed = read_positions(body, s);
    else if (kind == "grid") placed = read_grid(body, s);
    else placed = read_random(body, s, placed_l, follows_seed);
    // Each block its own stream, from the scene's seed and the block's index: adding a block leaves the
    // offsets of the others as they were.
    if (jitter > 0.0) jitter_positions(placed, jitter, s.simulation.seed * kJitterStreamStride + static_cast<std::uint64_t>(block));
    robot_jitter_.resize(robot_origin_.size(), jitter);
    s.placement_follows_seed.push_back(follows_seed || jitter > 0.0);
    std::vector<double> headings(placed.size(), NAN);  // [rad] NaN: along the tangent
    if (headings_v) headings = read_headings(*headings_v, kind, placed.size(), s);
    s.initial_headings.resize(s.initial_positions.size(), NAN);
    s.initial_headings.insert(s.initial_headings.end(), headings.begin(), headings.end());
    s.initial_positions.insert(s.initial_positions.end(), placed.begin(), placed.end());
    placed_l.resize(placed.size(), NAN);  // grids and lists: their robots' l is found at the check
    s.placement_l.insert(s.placement_l.end(), placed_l.begin(), placed_l.end());
  }
}

void PlacementReader::keep_first(long n) {
  robot_origin_.erase(robot_origin_.begin() + n, robot_origin_.end());
  robot_jitter_.resize(static_cast<size_t>(n));
}

void PlacementReader::check_initial_swarm(Scene& s) const {
  // Assumption 3: every safety disc inside the tube, and no two of them meeting.
  const double rs = s.robots.safety_radius;
  auto jittered = [&](int i) {
    const double j = robot_jitter_[static_cast<size_t>(i)];
    return j > 0.0 ? "; the placement's jitter of " + fmt(j) + " m moved it there: use a smaller jitter or another seed"
                   : std::string();
  };
  s.initial_locations.resize(s.initial_positions.size());
  locate_swarm(s.tube, s.initial_positions, s.placement_l, [&](int i, const TubeLocation& loc) {
    s.initial_locations[static_cast<size_t>(i)] = loc;  // located once: the run and the preflight start from it
    const Vec2 p = s.initial_positions[i];
    const Curvilinear q = loc.q;
    const std::string who = "robot " + std::to_string(i) + " at " + fmt(p);
    if (!s.tube.contains(q) || (!s.tube.closed() && q.l >= s.tube.length()))
      robot_origin_[i].fail(who + " is outside the tube (Assumption 3)" + jittered(i));
    if (s.arena.present) {  // the arena's edges are walls too: the whole body on the floor
      const double b = s.robots.body_radius;
      if (!(p.x() - b >= s.arena.lo.x() && p.x() + b <= s.arena.hi.x() && p.y() - b >= s.arena.lo.y() &&
            p.y() + b <= s.arena.hi.y()))
        robot_origin_[i].fail(who + " is not on the arena (" + fmt(s.arena.lo) + " to " + fmt(s.arena.hi) +
                              ") with its whole body of radius " + fmt(b) + " m" + jittered(i));
    }
    const double d = s.walls.distance(p);
    if (d <= rs)
      robot_origin_[i].fail(who + " is " + fmt(d) + " m from the wall: its safety disc of radius r_s = " +
                            fmt(rs) + " m must be inside the tube (Assumption 3)" + jittered(i));
  });
  // Bodies larger than their safety discs (body_radius > r_s, allowed to test a wrong r_s): Box2D needs
  // them apart and inside the walls at t = 0 too, or it pushes them out of each other in the first step.
  const double rb = s.robots.body_radius;
  if (rb > rs) {
    for (size_t i = 0; i < s.initial_positions.size(); ++i)
      if (const double d = s.walls.distance(s.initial_positions[i]); d <= rb)
        robot_origin_[i].fail("robot " + std::to_string(i) + " at " + fmt(s.initial_positions[i]) + " is " + fmt(d) +
                              " m from the wall: its body of radius " + fmt(rb) + " m crosses it at t = 0");
    if (const auto pair = first_overlap(s.initial_positions, 2.0 * rb)) {
      const auto [i, j] = *pair;
      robot_origin_[j].fail("the bodies of robots " + std::to_string(i) + " and " + std::to_string(j) + " overlap at t = 0: " +
                            "their centres are " + fmt((s.initial_positions[i] - s.initial_positions[j]).norm()) +
                            " m apart, less than 2 body_radius = " + fmt(2.0 * rb) + " m");
    }
  }
  if (const auto pair = first_overlap(s.initial_positions, 2.0 * rs)) {
    const auto [i, j] = *pair;
    const Vec2 a = s.initial_positions[i], b = s.initial_positions[j];
    robot_origin_[j].fail("robots " + std::to_string(i) + " at " + fmt(a) + " and " + std::to_string(j) + " at " +
                          fmt(b) + " overlap: their centres are " + fmt((a - b).norm()) +
                          " m apart, less than 2 r_s = " + fmt(2.0 * rs) + " m (Assumption 3)" + jittered(j));
  }
}

}  // namespace tubeswarm::load
