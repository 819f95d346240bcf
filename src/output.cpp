#include "output.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <unistd.h>

#include <nlohmann/json.hpp>

namespace tubeswarm {

namespace fs = std::filesystem;

namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Box2D's contacts: begins per kind, ends, and the deepest contact of each kind (contacts.csv has them all).
nlohmann::ordered_json contacts_json(const State& state) {
  nlohmann::ordered_json c;
  c["robot_robot"] = state.contacts_robot_robot;
  c["robot_wall"] = state.contacts_robot_wall;
  long ended = 0;
  const ContactEvent* worst[2] = {nullptr, nullptr};
  for (const ContactEvent& e : state.contact_events) {
    ended += e.phase == ContactPhase::End;
    const ContactEvent*& w = worst[e.kind == ContactKind::RobotRobot ? 0 : 1];
    if (w == nullptr || e.depth >= w->depth) w = &e;  // a contact's end, with its impulse, over its begin
  }
  c["ended"] = ended;
  nlohmann::ordered_json deepest = nlohmann::ordered_json::object();
  for (int k = 0; k < 2; ++k) {
    if (worst[k] == nullptr) continue;
    const ContactEvent& e = *worst[k];
    nlohmann::ordered_json ev;
    ev["t"] = e.time;
    ev["step"] = e.step;
    ev["robot"] = e.a;
    if (e.kind == ContactKind::RobotRobot) ev["other"] = e.b;
    else ev["wall_side"] = e.wall_side == 0 ? "upper" : "lower";
    ev["where"] = {e.where.x(), e.where.y()};
    ev["depth"] = e.depth;
    ev["impulse"] = e.impulse;
    deepest[k == 0 ? "robot_robot" : "robot_wall"] = ev;
  }
  c["deepest"] = deepest;
  c["file"] = "contacts.csv";
  return c;
}

// The controller's envelope: breaches and near misses per kind, the worst of each (violations.csv has them all).
nlohmann::ordered_json envelope_json(const Scene& scene, const State& state) {
  constexpr EnvelopeKind kinds[] = {EnvelopeKind::RobotRobot, EnvelopeKind::SectionWall, EnvelopeKind::Wall};
  nlohmann::ordered_json j, breaches, near, worst = nlohmann::ordered_json::object();
  for (EnvelopeKind kind : kinds) {
    long b = 0, n = 0;
    const EnvelopeEvent* w = nullptr;
    for (const EnvelopeEvent& e : state.envelope.events()) {
      if (e.kind != kind) continue;
      (e.breach() ? b : n)++;
      if (w == nullptr || e.worst < w->worst) w = &e;
    }
    breaches[to_string(kind)] = b;
    near[to_string(kind)] = n;
    if (w != nullptr)
      worst[to_string(kind)] = {{"robot", w->a},         {"other", w->b >= 0 ? nlohmann::json(w->b) : nlohmann::json()},
                                {"distance", w->worst},  {"bound", w->bound},
                                {"t", w->worst_time},    {"where", {w->where.x(), w->where.y()}},
                                {"start", w->start},     {"end", w->end}};
  }
  j["margin"] = scene.safety.margin;
  j["breaches"] = breaches;
  j["near_misses"] = near;
  j["worst"] = worst;
  j["file"] = "violations.csv";
  return j;
}

// Stalls: how many, how many at the end, and the longest few (stalls.csv has them all).
nlohmann::ordered_json stalls_json(const State& state) {
  constexpr size_t kLongest = 10;
  const std::vector<Stall>& all = state.stalls.stalls();
  auto length = [&](const Stall& s) { return (std::isnan(s.until) ? state.time : s.until) - s.since; };
  std::vector<const Stall*> order;
  for (const Stall& s : all) order.push_back(&s);
  std::stable_sort(order.begin(), order.end(), [&](const Stall* a, const Stall* b) { return length(*a) > length(*b); });
  nlohmann::ordered_json longest = nlohmann::ordered_json::array();
  for (size_t k = 0; k < std::min(kLongest, order.size()); ++k) {
    const Stall& s = *order[k];
    longest.push_back({{"robot", s.robot}, {"since", s.since}, {"until", finite_or_null(s.until)},
                       {"where", {s.where.x(), s.where.y()}}, {"l", s.l}});
  }
  nlohmann::ordered_json j;
  j["count"] = all.size();
  j["at_end"] = state.stalls.stalled_now();
  j["longest"] = longest;
  j["file"] = "stalls.csv";
  return j;
}

}  // namespace

void write_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + why);
  }
}

void prepare_output_dir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::runtime_error("the output folder " + dir + " is a file, not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the output folder " + dir + ": " + ec.message());
  // Probe by writing, before any work: access() says yes to root even where nothing can be written.
  const std::string probe = (fs::path(dir) / ".tubeswarm-write-probe").string();
  FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write into the output folder " + dir + ": " + std::strerror(errno));
  std::fclose(f);
  std::remove(probe.c_str());
}

std::string summary_json(const Scene& scene, const State& state, double wall_seconds, bool completed,
                         const std::string& stopped_by, const std::string& render) {
  nlohmann::ordered_json j;
  j["scene"] = scene.name;
  j["source"] = scene.source;
  j["controller"] = to_string(scene.controller.type);
  j["tube_keeping"] = to_string(scene.controller.tube_keeping);
  j["u4_scaling"] = to_string(scene.controller.u4_scaling);
  if (scene.controller.u4_scaling == U4Scaling::Capped) j["u4_cap"] = scene.controller.u4_cap;
  j["duration"] = scene.simulation.duration;
  j["t_reached"] = state.time;
  j["dt"] = scene.simulation.dt;
  j["steps"] = state.step;
  j["seed"] = scene.simulation.seed;
  j["robots"] = scene.robot_count();
  j["safety_radius"] = scene.robots.safety_radius;
  j["exited"] = state.exited();
  nlohmann::json exits = nlohmann::json::array();
  std::vector<double> times;
  for (double t : state.exit_time)
    if (!std::isnan(t)) times.push_back(t);
  std::sort(times.begin(), times.end());
  for (double t : times) exits.push_back(t);
  j["exit_times"] = exits;
  j["min_robot_distance"] = finite_or_null(state.min_robot_distance);
  j["min_wall_distance"] = finite_or_null(state.min_wall_distance);
  j["min_section_wall_distance"] = finite_or_null(state.min_section_wall_distance);
  j["contacts"] = contacts_json(state);
  j["envelope"] = envelope_json(scene, state);
  j["stalls"] = stalls_json(state);
  j["amd_mean"] = finite_or_null(amd_mean(state.rows, scene.output.amd_window_start));
  j["amd_window_start"] = scene.output.amd_window_start;
  j["density_l2_error_final"] = state.rows.empty() ? nlohmann::json() : finite_or_null(state.rows.back().density_l2_error);
  j["tube"] = {{"length", scene.tube.length()}, {"area", scene.tube.area()}, {"closed", scene.tube.closed()}};
  j["wall_seconds"] = wall_seconds;
  j["completed"] = completed;
  if (!stopped_by.empty()) j["stopped_by"] = stopped_by;
  if (state.fault.raised)
    j["fault"] = {{"step", state.fault.step}, {"t", static_cast<double>(state.fault.step) * scene.simulation.dt},
                  {"robot", state.fault.robot}, {"stage", state.fault.stage}, {"what", state.fault.what}};
  if (!render.empty()) j["render"] = nlohmann::ordered_json::parse(render);
  return j.dump(2) + "\n";
}

void write_run_outputs(const std::string& dir, const Scene& scene, const State& state, double wall_seconds,
                       bool completed, const std::string& stopped_by, const std::string& render) {
  write_atomically((fs::path(dir) / "metrics.csv").string(), metrics_csv(state.rows));
  write_atomically((fs::path(dir) / "contacts.csv").string(), contacts_csv(state.contact_events));
  write_atomically((fs::path(dir) / "violations.csv").string(), violations_csv(state.envelope.events()));
  write_atomically((fs::path(dir) / "stalls.csv").string(), stalls_csv(state.stalls.stalls()));
  write_atomically((fs::path(dir) / "summary.json").string(), summary_json(scene, state, wall_seconds, completed, stopped_by, render));
}

}  // namespace tubeswarm
