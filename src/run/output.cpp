#include "run/output.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "base/file_system.hpp"
#include "engine/controllers/plugin.hpp"
#include "engine/robot_model.hpp"
#include "run/csv_tables.hpp"

namespace tubeswarm {

namespace fs = std::filesystem;

namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Box2D's contacts: begins per kind, ends, and the deepest contact of each kind (contacts.csv has them all).
nlohmann::ordered_json contacts_json(const State& state) {
  nlohmann::ordered_json c;
  c["robot_robot"] = state.contacts_robot_robot;
  c["robot_wall"] = state.contacts_robot_wall;
  c["ended"] = state.contact_totals.ended;
  nlohmann::ordered_json deepest = nlohmann::ordered_json::object();
  for (int k = 0; k < 2; ++k) {
    if (!state.contact_totals.any[k]) continue;
    const ContactEvent& e = state.contact_totals.deepest[k];
    nlohmann::ordered_json ev;
    ev["t"] = e.time;
    ev["step"] = e.step;
    ev["robot"] = e.a;
    if (e.kind == ContactKind::RobotRobot) ev["other"] = e.b;
    else ev["wall_side"] = e.wall_side == 0 ? "upper" : e.wall_side == 1 ? "lower" : "arena";
    ev["where"] = {e.where.x(), e.where.y()};
    ev["depth"] = e.depth;
    ev["impulse"] = e.impulse;
    deepest[k == 0 ? "robot_robot" : "robot_wall"] = ev;
  }
  c["deepest"] = deepest;
  c["file"] = "contacts.csv";
  return c;
}

// The robot model and its limits; for unicycles, how often the wheels had to be saturated.
nlohmann::ordered_json robot_model_json(const RobotParams& r, const State& state) {
  nlohmann::ordered_json j;
  j["name"] = to_string(r.model);
  if (r.model == RobotModel::Unicycle) {
    j["lookahead"] = r.lookahead;
    j["wheel_radius"] = r.wheel_radius;
    j["axle_length"] = r.axle_length;
    j["max_wheel_speed"] = r.max_wheel_speed;
    j["max_speed"] = r.max_speed;
    j["max_turn_rate"] = r.max_turn_rate;
    j["wheel_saturation"] = to_string(r.wheel_saturation);
    j["wheel_speed_limited"] = state.wheels_limited;
  } else if (r.model == RobotModel::DoubleIntegrator) {
    j["max_acceleration"] = r.max_acceleration;
  }
  return j;
}

// The controller's envelope: breaches and near misses per kind, the worst of each (violations.csv has them all).
nlohmann::ordered_json envelope_json(const Scene& scene, const State& state) {
  nlohmann::ordered_json j, breaches, near, worst = nlohmann::ordered_json::object();
  for (EnvelopeKind kind : kEnvelopeKinds) {
    const EnvelopeTotals totals = state.envelope.totals(kind);
    breaches[to_string(kind)] = totals.breaches;
    near[to_string(kind)] = totals.near_misses;
    const EnvelopeEvent* w = totals.any ? &totals.worst : nullptr;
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
  nlohmann::ordered_json longest = nlohmann::ordered_json::array();
  for (const Stall& s : state.stalls.longest(state.time)) {
    longest.push_back({{"robot", s.robot}, {"since", s.since}, {"until", finite_or_null(s.until)},
                       {"where", {s.where.x(), s.where.y()}}, {"l", s.l}});
  }
  nlohmann::ordered_json j;
  j["count"] = state.stalls.count();
  j["at_end"] = state.stalls.stalled_now();
  j["longest"] = longest;
  j["file"] = "stalls.csv";
  return j;
}

// Times to a share of the swarm exited (null: not reached before the run ended), the mean exit time and
// the exit rates (docs/outputs.md).
nlohmann::ordered_json throughput_json(const Scene& scene, const State& state, const std::vector<double>& sorted_exits) {
  // With arrivals the swarm is the robots that entered; recycled robots exit once a lap, so shares of
  // "the swarm exited" mean nothing there (null).
  const int n = scene.inflow.arrivals_on ? state.inflow.next_id : scene.robot_count();
  auto time_to = [&](int percent) {
    const size_t k = static_cast<size_t>((percent * n + 99) / 100);  // robots that must have left, rounded up
    if (scene.inflow.recycle) return nlohmann::json();
    if (k == 0) return nlohmann::json(0.0);
    return k <= sorted_exits.size() ? nlohmann::json(sorted_exits[k - 1]) : nlohmann::json();
  };
  double sum = 0.0;
  for (double t : sorted_exits) sum += t;
  nlohmann::ordered_json j;
  j["exited"] = sorted_exits.size();
  j["time_to_50"] = time_to(50);
  j["time_to_90"] = time_to(90);
  j["makespan"] = time_to(100);
  j["mean_exit_time"] = sorted_exits.empty() ? nlohmann::json() : nlohmann::json(sum / static_cast<double>(sorted_exits.size()));
  j["exit_rate_mean"] = state.time > 0.0 ? nlohmann::json(static_cast<double>(sorted_exits.size()) / state.time) : nlohmann::json();
  j["exit_rate_max"] = state.metrics_totals.exit_rate_max;
  j["exit_rate_window"] = scene.output.exit_rate_window;
  j["ended"] = scene.simulation.until_all_exited && state.active.empty() ? "all_exited" : "duration";
  return j;
}

// Steady-state traffic over the measurement window [measure_from, t_reached] (docs/traffic.md).
nlohmann::ordered_json flow_json(const Scene& scene, const State& state) {
  const double from = scene.output.measure_from, seconds = state.time - from;
  const MetricsTotals& m = state.metrics_totals;
  auto per_second = [&](double count) { return seconds > 0.0 ? nlohmann::json(count / seconds) : nlohmann::json(); };
  auto per_row = [&](double sum) { return m.flow_rows > 0 ? nlohmann::json(sum / static_cast<double>(m.flow_rows)) : nlohmann::json(); };
  nlohmann::ordered_json j;
  j["measure_from"] = from;
  j["measured_seconds"] = std::max(0.0, seconds);
  j["rows"] = m.flow_rows;
  j["in_tube_mean"] = per_row(m.in_tube_sum);
  long exits = 0;
  for (double t : state.exits) exits += t >= from;
  j["exit"] = {{"exits", exits}, {"flux", per_second(static_cast<double>(exits))}};
  if (scene.inflow.on()) {
    const InflowState::Totals& in = state.inflow.totals;
    nlohmann::ordered_json a;
    a["arrivals"] = in.arrivals;
    a["entered"] = in.entered;
    a["deferred"] = in.deferred;
    a["refused"] = in.refused;
    a["recycled"] = in.recycled;
    a["waiting_at_end"] = state.inflow.queue.size();
    a["waiting_mean"] = per_row(m.waiting_sum);
    a["queue_max"] = in.queue_max;
    a["wait_mean"] = in.entered > 0 ? nlohmann::json(in.wait_sum / static_cast<double>(in.entered)) : nlohmann::json();
    a["ids_reserved"] = scene.inflow.capacity;
    a["ids_used"] = state.inflow.next_id;
    int laps_max = 0;
    for (int laps : state.inflow.laps) laps_max = std::max(laps_max, laps);
    a["laps_max"] = laps_max;
    j["inflow"] = a;
  }
  nlohmann::ordered_json sections = nlohmann::ordered_json::array();
  for (size_t k = 0; k < scene.output.sections.size(); ++k) {
    const MetricsTotals::Section none;
    const MetricsTotals::Section& t = k < m.sections.size() ? m.sections[k] : none;
    const long crossings = state.section_counts.measured[k];
    const nlohmann::json density = per_row(t.density_sum);
    const nlohmann::json speed = t.robots > 0 ? nlohmann::json(t.speed_sum / static_cast<double>(t.robots)) : nlohmann::json();
    sections.push_back({{"l", scene.output.sections[k]},
                        {"crossings", crossings},
                        {"flux", per_second(static_cast<double>(crossings))},
                        {"density_mean", density},
                        {"speed_mean", speed},
                        // q = k v: the flux the density and speed imply (equal to the counted one in a steady flow)
                        {"density_times_speed", density.is_number() && speed.is_number()
                                                    ? nlohmann::json(density.get<double>() * speed.get<double>())
                                                    : nlohmann::json()}});
  }
  j["section_length"] = scene.output.section_length;
  j["sections"] = sections;
  return j;
}

nlohmann::ordered_json filter_json(const Scene& scene, const State& state) {
  nlohmann::ordered_json j;
  j["type"] = to_string(scene.safety.filter);
  if (scene.safety.filter == SafetyFilter::None) return j;
  const State::FilterTotals& f = state.filter_totals;
  j["barrier_rate"] = scene.safety.barrier_rate;
  j["gamma"] = scene.safety.gamma(scene.simulation.dt);
  j["robot_steps_filtered"] = f.robot_steps;
  j["steps_with_filtering"] = f.steps;
  j["most_robots_in_a_step"] = f.max_robots;
  j["max_change"] = f.max_change;
  j["infeasible"] = f.infeasible;
  j["max_relaxation"] = f.max_relaxation;
  return j;
}

}  // namespace

void prepare_output_dir(const std::string& dir) {
  if (dir.empty()) throw std::runtime_error("the output folder is an empty path: expected a folder, such as out/run");
  check_folder_target(dir, "the output folder");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw std::runtime_error("the output folder " + dir + " is a file, not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the output folder " + dir + ": " + ec.message());
  // Probe by writing, before any work: access() says yes to root even where nothing can be written.
  // The probe's name is this process's own: two runs started at once into one folder reach the output lock,
  // which refuses one of them by name, rather than one failing on the other's probe (EEXIST).
  const std::string probe = (fs::path(dir) / (".tubeswarm-write-probe." + std::to_string(::getpid()))).string();
  const int fd = create_new_file(probe);
  if (fd < 0) throw std::runtime_error("cannot write into the output folder " + dir + ": " + std::strerror(errno));
  ::close(fd);
  std::remove(probe.c_str());
}

std::string summary_json(const Scene& scene, const State& state, double wall_seconds, bool completed,
                         const std::string& stopped_by, const std::string& render) {
  nlohmann::ordered_json j;
  j["scene"] = scene.name;
  j["source"] = scene.source;
  j["controller"] = to_string(scene.controller.type);
  j["tube_keeping"] = to_string(scene.controller.tube_keeping);
  // How rho_hat was summed: the runs of two methods differ within their bounds (docs/performance.md).
  j["kde"] = {{"method", to_string(scene.controller.kde_method)}, {"cutoff", nullptr}};
  if (scene.controller.kde_method != KdeMethod::Exact) j["kde"]["cutoff"] = scene.controller.kde_cutoff;  // [h]
  if (scene.controller.type == ControllerType::Plugin)
    j["plugin"] = {{"path", scene.controller.plugin_path},
                   {"name", scene.controller.plugin ? std::string(scene.controller.plugin->entry().name) : ""}};
  // u4's scaling where the controller reads it (the baseline and a plugin do not)
  if (scene.controller.type == ControllerType::FlowAdaptive || scene.controller.type == ControllerType::Decentralized) {
    j["u4_scaling"] = to_string(scene.controller.u4_scaling);
    if (scene.controller.u4_scaling == U4Scaling::Capped) j["u4_cap"] = scene.controller.u4_cap;
  }
  j["duration"] = scene.simulation.duration;
  j["t_reached"] = state.time;
  j["dt"] = scene.simulation.dt;
  j["steps"] = state.step;
  j["seed"] = scene.simulation.seed;
  j["robots"] = scene.robot_count();
  j["safety_radius"] = scene.robots.safety_radius;
  j["body_radius"] = scene.robots.body_radius;
  j["model"] = robot_model_json(scene.robots, state);
  j["exited"] = state.exited();
  nlohmann::json exits = nlohmann::json::array();
  const std::vector<double>& times = state.exits;  // in time order: every exit, a recycled robot's each lap
  for (double t : times) exits.push_back(t);
  j["exit_times"] = exits;
  j["throughput"] = throughput_json(scene, state, times);
  if (scene.inflow.on() || !scene.output.sections.empty()) j["flow"] = flow_json(scene, state);
  j["safety_filter"] = filter_json(scene, state);
  j["commands_held_to_v_max"] = state.commands_held;  // robot-steps: a controller (a plugin's) asked for more
  j["min_robot_distance"] = finite_or_null(state.min_robot_distance);
  j["min_wall_distance"] = finite_or_null(state.min_wall_distance);
  j["min_section_wall_distance"] = finite_or_null(state.min_section_wall_distance);
  j["after_start"] = {{"min_robot_distance", finite_or_null(state.minima_after_start.robot)},  // t > 0 only
                      {"min_wall_distance", finite_or_null(state.minima_after_start.wall)},
                      {"min_section_wall_distance", finite_or_null(state.minima_after_start.section_wall)}};
  j["contacts"] = contacts_json(state);
  j["envelope"] = envelope_json(scene, state);
  j["stalls"] = stalls_json(state);
  j["amd_mean"] = finite_or_null(state.metrics_totals.amd_mean());
  j["amd_window_start"] = scene.output.amd_window_start;
  j["density_l2_error_final"] =
      state.metrics_totals.rows == 0 ? nlohmann::json() : finite_or_null(state.metrics_totals.last.density_l2_error);
  if (state.controller_needs.estimates) {
    const MetricsTotals& m = state.metrics_totals;
    const double rows = static_cast<double>(m.estimate_rows);
    auto mean = [&](double sum) { return m.estimate_rows > 0 ? nlohmann::json(sum / rows) : nlohmann::json(); };
    j["estimates"] = {{"rows", m.estimate_rows},
                      {"l_b_error_mean", mean(m.l_b_error_sum)},
                      {"l_b_error_max", m.l_b_error_max},
                      {"l_f_error_mean", mean(m.l_f_error_sum)},
                      {"l_f_error_max", m.l_f_error_max},
                      {"rho_hat_error_mean", mean(m.rho_hat_error_sum)},
                      {"rho_hat_error_max", m.rho_hat_error_max},
                      {"n_error_mean", mean(m.n_error_sum)},
                      {"graph_components_max", m.components_max}};
  }
  if (scene.controller.type == ControllerType::Decentralized) {
    const ControllerParams& c = scene.controller;
    j["decentralized"] = {{"sensing_radius", c.sensing_radius}, {"comm_radius", c.comm_radius},
                          {"hop_steps", c.hop_steps},           {"message_loss", c.message_loss},
                          {"known_n", c.known_n},               {"report_lifetime", c.report_lifetime}};
  }
  j["tube"] = {{"length", scene.tube.length()}, {"area", scene.tube.area()}, {"closed", scene.tube.closed()}};
  if (scene.arena.robotarium_checks) {
    const RobotariumFlags& f = state.robotarium;
    j["robotarium"] = {{"collisions", f.collisions},
                       {"collision_steps", f.collision_steps},
                       {"closest_checked_points", finite_or_null(f.closest)},
                       {"outside_arena", f.outside},
                       {"wheel_speed_limited", state.wheels_limited},
                       {"flagged", f.collisions > 0 || f.outside > 0 || state.wheels_limited > 0}};
  }
  j["wall_seconds"] = wall_seconds;
  j["completed"] = completed;
  if (!stopped_by.empty()) j["stopped_by"] = stopped_by;
  if (state.fault.raised)
    j["fault"] = {{"step", state.fault.step}, {"t", static_cast<double>(state.fault.step) * scene.simulation.dt},
                  {"robot", state.fault.robot}, {"stage", state.fault.stage}, {"what", state.fault.what}};
  if (!render.empty()) j["render"] = nlohmann::ordered_json::parse(render);
  // Every text in it was checked to be UTF-8 when the scene was loaded; should one still not be, it is
  // replaced rather than thrown after the work is done.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

namespace {

// What a command writes into its folder; a kill -9 may leave NAME.tmp.PID, video.mp4.partial and its log.
constexpr const char* kOwnedFiles[] = {"metrics.csv", "contacts.csv", "violations.csv", "stalls.csv",
                                       "summary.json", "trajectories.h5", "video.mp4", "video.mp4.partial",
                                       "video.mp4.ffmpeg.log"};
constexpr const char* kOwnedFolders[] = {"frames", "plots", "flow_adaptive", "baseline"};
constexpr const char* kMarker = ".tubeswarm";
constexpr double kBytesPerMetricsRow = 200.0;  // a row of 9 numbers at their shortest round-trip form is below

bool is_one_of(const std::string& name, const auto& names) {
  return std::any_of(std::begin(names), std::end(names), [&](const char* n) { return name == n; });
}

// NAME.tmp.PID of an owned file: a temporary of an earlier command that did not finish.
bool owned_temporary(const std::string& name) {
  const size_t k = name.find(".tmp.");
  return k != std::string::npos && is_one_of(name.substr(0, k), kOwnedFiles) &&
         name.find_first_not_of("0123456789", k + 5) == std::string::npos && name.size() > k + 5;
}

}  // namespace

bool owned_output_name(const std::string& name) {
  return is_one_of(name, kOwnedFiles) || is_one_of(name, kOwnedFolders) || owned_temporary(name);
}

OutputFolder::OutputFolder(const std::string& dir, double bytes_needed) {
  prepare_output_dir(dir);
  const fs::path marker = fs::path(dir) / kMarker;
  const bool ours = fs::exists(marker);
  lock_fd_ = ::open(marker.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw std::runtime_error("cannot write into the output folder " + dir + ": " + std::strerror(errno));
  // Everything below under the lock: another command's files do not change while they are looked at.
  auto refuse = [&](const std::string& why) {
    if (!ours) ::unlink(marker.c_str());  // a refused folder is left as it was
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error(why);
  };
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(lock_fd_, pid, sizeof pid - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error("the output folder " + dir + " is in use by another tubeswarm" +
                             (n > 0 ? " (pid " + std::string(pid, static_cast<size_t>(n)) + ")" : std::string()) +
                             ": wait for it, or choose another --out");
  }
  // Check every entry before touching any: a refusal leaves the folder as it was.
  std::vector<fs::path> stale;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!owned_output_name(name)) continue;
    const bool folder = is_one_of(name, kOwnedFolders);
    const auto status = entry.symlink_status();
    if (folder ? !fs::is_directory(status) : !fs::is_regular_file(status))
      refuse("the output folder " + dir + " holds " + name + " as " +
             (fs::is_directory(status) ? "a folder" : fs::is_symlink(status) ? "a symbolic link"
              : fs::is_regular_file(status) ? "a file" : "something else") +
             ", where tubeswarm writes " + (folder ? "a folder" : "a file") + ": move it away or choose another --out");
    if (!ours)
      refuse("the output folder " + dir + " holds " + name + ", which tubeswarm did not write there (no " +
             marker.string() + "): choose another --out, or move it away");
    stale.push_back(entry.path());
  }
  struct statvfs fsinfo {};
  if (::statvfs(dir.c_str(), &fsinfo) == 0) {
    const double free_bytes = static_cast<double>(fsinfo.f_bavail) * static_cast<double>(fsinfo.f_frsize);
    if (bytes_needed > free_bytes) {
      std::ostringstream why;
      why.precision(3);
      why << "the output folder " << dir << " has " << free_bytes / 1e6 << " MB free, and this run's metrics.csv needs up to "
          << bytes_needed / 1e6 << " MB: free some space, raise output.every, or choose another --out";
      refuse(why.str());
    }
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) < 0) { /* the pid is a courtesy */ }
  for (const fs::path& p : stale) {
    replaced_.push_back(p.filename().string());
    fs::remove_all(p, ec);
  }
  std::sort(replaced_.begin(), replaced_.end());
}

std::optional<pid_t> output_folder_holder(const std::string& dir) {
  const int fd = ::open((fs::path(dir) / kMarker).c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::optional<pid_t> holder;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char text[32] = {0};
    if (::pread(fd, text, sizeof text - 1, 0) > 0) holder = static_cast<pid_t>(std::atol(text));
    if (holder && *holder <= 0) holder.reset();
  }
  ::close(fd);  // and with it the lock, if it was taken here
  return holder;
}

std::string replaced_note(const OutputFolder& folder, const std::string& dir) {
  if (folder.replaced().empty()) return "";
  std::string list;
  for (const std::string& name : folder.replaced()) list += (list.empty() ? "" : ", ") + name;
  return "tubeswarm: replacing the earlier outputs in " + dir + ": " + list + "\n";
}

OutputFolder::~OutputFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // the marker stays: the folder is tubeswarm's
}

double expected_output_bytes(const Scene& scene) {
  const double rows = static_cast<double>(scene.total_steps() / scene.output.every) + 2.0;
  // trajectories.h5: per robot and row, positions, centres and velocities (2 doubles each), a heading and two flags.
  const double trajectories = scene.output.trajectories ? rows * scene.robot_count() * (6 * 8.0 + 8.0 + 2.0) : 0.0;
  return kBytesPerMetricsRow * rows + trajectories;
}

RunFiles::RunFiles(const std::string& dir, size_t take) : dir_(dir), take_(take) {
  const std::string pid = std::to_string(::getpid());
  // metrics.csv's header waits for the first row or drain: its columns depend on the controller (csv_tables.hpp).
  for (auto [stream, name, header] : {std::tuple{&metrics_, "metrics.csv", ""},
                                      std::tuple{&contacts_, "contacts.csv", kContactColumns},
                                      std::tuple{&violations_, "violations.csv", kViolationColumns},
                                      std::tuple{&stalls_, "stalls.csv", kStallColumns}}) {
    stream->path = (fs::path(dir) / name).string();
    stream->tmp = stream->path + ".tmp." + pid;
    stream->file = create_new_stream(stream->tmp);
    if (!stream->file) {
      const std::string why = std::strerror(errno);
      discard();
      throw std::runtime_error("cannot write " + stream->path + ": " + why);
    }
    if (*header) append(*stream, std::string(header) + "\n");
  }
}

RunFiles::~RunFiles() {
  if (!published_) discard();
}

void RunFiles::discard() {
  for (Stream* s : {&metrics_, &contacts_, &violations_, &stalls_}) {
    if (s->file) std::fclose(s->file);
    s->file = nullptr;
    if (!s->tmp.empty()) std::remove(s->tmp.c_str());
  }
}

void RunFiles::append(Stream& s, const std::string& text) {
  if (text.empty()) return;
  // Flushed as it comes (a row per output step at most): the temporary shows how far the run is, and a
  // full disk is seen at once rather than at the end.
  if (std::fwrite(text.data(), 1, text.size(), s.file) != text.size() || std::fflush(s.file) != 0) {
    const std::string why = std::strerror(errno);
    discard();
    throw OutputWriteError("writing " + s.path + " failed: " + why);
  }
}

void RunFiles::recorded(size_t take, const MetricsRow& row) {
  if (take != take_) return;
  if (!metrics_header_) {  // its columns are the controller's (metrics.hpp)
    append(metrics_, metrics_columns(row.estimates, row.sections.size(), row.inflow) + "\n");
    metrics_header_ = true;
  }
  append(metrics_, metrics_csv_rows({row}));
}

void RunFiles::drain(State& state) {
  if (!metrics_header_) {
    append(metrics_, metrics_columns(state) + "\n");
    metrics_header_ = true;
  }
  if (!state.contact_events.empty()) append(contacts_, contacts_csv_rows(state.contact_events));
  state.contact_events.clear();
  if (state.envelope.closed_count() > 0) append(violations_, violations_csv_rows(state.envelope.take_closed()));
  if (state.stalls.ended_count() > 0) append(stalls_, stalls_csv_rows(state.stalls.take_ended()));
}

void RunFiles::publish(const Scene& scene, State& state, double wall_seconds, bool completed,
                       const std::string& stopped_by, const std::string& render) {
  drain(state);
  append(violations_, violations_csv_rows(state.envelope.events()));  // still open at the end
  append(stalls_, stalls_csv_rows(state.stalls.stalls()));            // still going on
  for (Stream* s : {&metrics_, &contacts_, &violations_, &stalls_}) {
    const bool ok = std::fflush(s->file) == 0 && ::fsync(::fileno(s->file)) == 0;
    const std::string why = std::strerror(errno);
    if (!ok) {
      discard();
      throw OutputWriteError("writing " + s->path + " failed: " + why);
    }
  }
  const std::string summary = summary_json(scene, state, wall_seconds, completed, stopped_by, render);
  for (Stream* s : {&metrics_, &contacts_, &violations_, &stalls_}) {
    const bool closed = std::fclose(s->file) == 0;
    s->file = nullptr;
    if (!closed || std::rename(s->tmp.c_str(), s->path.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      discard();
      throw OutputWriteError("writing " + s->path + " failed: " + why);
    }
    s->tmp.clear();
  }
  published_ = true;
  try {  // last: a summary.json says the files beside it are whole
    write_atomically((fs::path(dir_) / "summary.json").string(), summary);
  } catch (const std::runtime_error& e) {
    for (Stream* s : {&metrics_, &contacts_, &violations_, &stalls_}) std::remove(s->path.c_str());  // none without it
    throw OutputWriteError(e.what());
  }
}

}  // namespace tubeswarm
