#include "output.hpp"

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
  nlohmann::ordered_json contacts;
  contacts["robot_robot"] = state.contacts_robot_robot;
  contacts["robot_wall"] = state.contacts_robot_wall;
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const ContactEvent& e : state.contact_events) {
    nlohmann::ordered_json ev;
    ev["t"] = e.time;
    ev["kind"] = e.kind == ContactKind::RobotRobot ? "robot_robot" : "robot_wall";
    ev["robot"] = e.a;
    if (e.kind == ContactKind::RobotRobot) ev["other"] = e.b;
    ev["where"] = {e.where.x(), e.where.y()};
    events.push_back(ev);
  }
  contacts["events"] = events;
  contacts["events_truncated"] = state.contacts_robot_robot + state.contacts_robot_wall >
                                 static_cast<long>(state.contact_events.size());
  j["contacts"] = contacts;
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
  write_atomically((fs::path(dir) / "summary.json").string(), summary_json(scene, state, wall_seconds, completed, stopped_by, render));
}

}  // namespace tubeswarm
