#include "trajectories/trajectory_file.hpp"

#include <algorithm>
#include <cstddef>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include <unistd.h>

#include <hdf5.h>

#include "engine/robot_model.hpp"
#include "run/metrics_rows.hpp"

namespace tubeswarm {

namespace {

constexpr const char* kVersion = "tubeswarm " TUBESWARM_VERSION;  // from CMakeLists.txt's project()

// Chunks of kChunkRows output steps by kChunkRobots robots: reading one robot's whole run, or one step's
// whole swarm, reads a few chunks, not the file. Compressed (shuffle + deflate 4).
constexpr hsize_t kChunkRows = 64;
constexpr hsize_t kChunkRobots = 256;
constexpr unsigned kDeflateLevel = 4;

// One extendible dataset of shape [rows, robots, width] (width 0: [rows, robots]; robots 0: [rows]),
// grown by one row at each output step.
class Series {
 public:
  Series(hid_t file, const char* name, hid_t type, hsize_t robots, hsize_t width, const char* unit)
      : type_(type), robots_(robots), width_(width) {
    rank_ = robots == 0 ? 1 : width == 0 ? 2 : 3;
    hsize_t dims[3] = {0, robots, width}, max[3] = {H5S_UNLIMITED, robots, width};
    hsize_t chunk[3] = {kChunkRows, std::clamp<hsize_t>(robots, 1, kChunkRobots), std::max<hsize_t>(width, 1)};
    if (rank_ == 1) chunk[0] = 1024;  // t: many rows to a chunk
    const hid_t space = H5Screate_simple(rank_, dims, max);
    const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(props, rank_, chunk);
    H5Pset_shuffle(props);
    H5Pset_deflate(props, kDeflateLevel);
    dataset_ = H5Dcreate2(file, name, type, space, H5P_DEFAULT, props, H5P_DEFAULT);
    H5Pclose(props);
    H5Sclose(space);
    if (dataset_ < 0) throw std::runtime_error(std::string("cannot create the dataset ") + name);
    const hid_t text = H5Tcopy(H5T_C_S1);
    H5Tset_size(text, H5T_VARIABLE);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(dataset_, "unit", text, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attribute, text, &unit);
    H5Aclose(attribute);
    H5Sclose(scalar);
    H5Tclose(text);
  }
  ~Series() {
    if (dataset_ >= 0) H5Dclose(dataset_);
  }
  Series(const Series&) = delete;
  Series& operator=(const Series&) = delete;

  // Appends row `row` (the rows before it written) from `data`: robots x width values, row-major.
  bool append(hsize_t row, const void* data) {
    hsize_t dims[3] = {row + 1, robots_, width_}, start[3] = {row, 0, 0}, count[3] = {1, robots_, width_};
    if (H5Dset_extent(dataset_, dims) < 0) return false;
    const hid_t file_space = H5Dget_space(dataset_);
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const hid_t memory = H5Screate_simple(rank_, count, nullptr);
    const herr_t status = H5Dwrite(dataset_, type_, memory, file_space, H5P_DEFAULT, data);
    H5Sclose(memory);
    H5Sclose(file_space);
    return status >= 0;
  }

 private:
  hid_t type_;
  hsize_t robots_, width_;
  int rank_ = 1;
  hid_t dataset_ = -1;
};

void text_attribute(hid_t where, const char* name, const std::string& value) {
  const hid_t text = H5Tcopy(H5T_C_S1);
  H5Tset_size(text, H5T_VARIABLE);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(where, name, text, scalar, H5P_DEFAULT, H5P_DEFAULT);
  const char* c = value.c_str();
  H5Awrite(attribute, text, &c);
  H5Aclose(attribute);
  H5Sclose(scalar);
  H5Tclose(text);
}

template <class T>
void number_attribute(hid_t where, const char* name, hid_t type, T value) {
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(where, name, type, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attribute, type, &value);
  H5Aclose(attribute);
  H5Sclose(scalar);
}

// A dataset written once: `values` of shape dims (rank 1 or 2), with its unit.
void fixed_dataset(hid_t where, const char* name, const std::vector<double>& values, std::vector<hsize_t> dims,
                   const char* unit) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t dataset = H5Dcreate2(where, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (dataset < 0 || (!values.empty() && H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                                  values.data()) < 0))
    throw std::runtime_error(std::string("cannot write the dataset ") + name);
  text_attribute(dataset, "unit", unit);
  H5Dclose(dataset);
  H5Sclose(space);
}

// A table of records (a compound dataset), one field per column: `columns` names, their offsets into T and
// their HDF5 types; `units` as one attribute "name: unit, ...".
struct Column {
  const char* name;
  size_t offset;
  hid_t type;
};
template <class T>
void table(hid_t where, const char* name, const std::vector<T>& rows, const std::vector<Column>& columns,
           const std::string& units) {
  const hid_t record = H5Tcreate(H5T_COMPOUND, sizeof(T));
  for (const Column& c : columns) H5Tinsert(record, c.name, c.offset, c.type);
  const hsize_t n = rows.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t dataset = H5Dcreate2(where, name, record, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (dataset < 0 || (n > 0 && H5Dwrite(dataset, record, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()) < 0))
    throw std::runtime_error(std::string("cannot write the table ") + name);
  text_attribute(dataset, "units", units);
  H5Dclose(dataset);
  H5Sclose(space);
  H5Tclose(record);
}

// Contacts and envelope intervals as the tables hold them (docs/outputs.md).
struct ContactRecord {
  double t;
  long long step;
  unsigned char begin;  // 1: the contact began, 0: it ended
  unsigned char wall;   // 0: robot-robot, 1: robot-wall
  int robot, other, wall_side, wall_segment;
  double x, y, depth, impulse;
};
struct IntervalRecord {
  unsigned char kind;  // 0: robot_robot, 1: section_wall, 2: wall (EnvelopeKind)
  unsigned char breach;
  int robot, other;
  long long start_step, end_step;
  double start, end, worst, bound, x, y, worst_time;
};

// The tube, once: C(l) and the half-widths sampled every L / kTubeSamples, the walls as Box2D has them, the
// narrow sections, the arena.
constexpr int kTubeSamples = 2000;

void write_tube(hid_t file, const Scene& scene) {
  const hid_t group = H5Gcreate2(file, "tube", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const Tube& tube = scene.tube;
  std::vector<double> l, curve, tangent, r_u, r_d;
  for (int k = 0; k <= kTubeSamples; ++k) {
    const double at = tube.length() * k / kTubeSamples;
    const CurveFrame f = tube.frame(at);
    l.push_back(at);
    curve.insert(curve.end(), {f.point.x(), f.point.y()});
    tangent.insert(tangent.end(), {f.tangent.x(), f.tangent.y()});
    r_u.push_back(tube.r_u(at).value);
    r_d.push_back(tube.r_d(at).value);
  }
  const hsize_t samples = l.size();
  fixed_dataset(group, "l", l, {samples}, "m");
  fixed_dataset(group, "curve", curve, {samples, 2}, "m");
  fixed_dataset(group, "tangent", tangent, {samples, 2}, "1");
  fixed_dataset(group, "r_u", r_u, {samples}, "m");
  fixed_dataset(group, "r_d", r_d, {samples}, "m");
  auto polyline = [&](const char* name, const std::vector<Vec2>& points) {
    std::vector<double> xy;
    for (const Vec2& p : points) xy.insert(xy.end(), {p.x(), p.y()});
    fixed_dataset(group, name, xy, {points.size(), 2}, "m");
  };
  polyline("upper_wall", scene.walls.upper());
  polyline("lower_wall", scene.walls.lower());
  std::vector<double> narrow;
  const auto sections = tube.narrow_sections(scene.robots.safety_radius);
  for (const NarrowSection& n : sections) narrow.insert(narrow.end(), {n.from, n.to, n.at, n.min_radius});
  fixed_dataset(group, "narrow_sections", narrow, {sections.size(), 4}, "m");
  text_attribute(group, "narrow_sections_columns", "from, to, at, min_radius (r_s < r_c <= 2 r_s)");
  if (scene.arena.present)
    fixed_dataset(group, "arena", {scene.arena.lo.x(), scene.arena.lo.y(), scene.arena.hi.x(), scene.arena.hi.y()},
                  {4}, "m");
  number_attribute(group, "length", H5T_NATIVE_DOUBLE, tube.length());
  number_attribute(group, "area", H5T_NATIVE_DOUBLE, tube.area());
  number_attribute(group, "closed", H5T_NATIVE_UINT8, static_cast<unsigned char>(tube.closed()));
  H5Gclose(group);
}

class TrajectoryFile : public RunObserver {
 public:
  TrajectoryFile(const Scene& scene, const std::string& dir, size_t take)
      : scene_(scene),
        take_(take),
        path_((std::filesystem::path(dir) / "trajectories.h5").string()),
        tmp_(path_ + ".tmp." + std::to_string(::getpid())),
        n_(static_cast<hsize_t>(scene.robot_count())) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported here, by name, not printed by HDF5
    ::unlink(tmp_.c_str());  // a link left at the name is removed, never written through
    file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0) throw std::runtime_error("cannot write " + path_ + " (HDF5 could not create " + tmp_ + ")");
    t_ = std::make_unique<Series>(file_, "t", H5T_NATIVE_DOUBLE, 0, 0, "s");
    positions_ = std::make_unique<Series>(file_, "positions", H5T_NATIVE_DOUBLE, n_, 2, "m");
    centres_ = std::make_unique<Series>(file_, "centres", H5T_NATIVE_DOUBLE, n_, 2, "m");
    velocities_ = std::make_unique<Series>(file_, "velocities", H5T_NATIVE_DOUBLE, n_, 2, "m/s");
    headings_ = std::make_unique<Series>(file_, "headings", H5T_NATIVE_DOUBLE, n_, 0, "rad");
    in_tube_ = std::make_unique<Series>(file_, "in_tube", H5T_NATIVE_UINT8, n_, 0, "1: in the tube");
    exited_ = std::make_unique<Series>(file_, "exited", H5T_NATIVE_UINT8, n_, 0, "1: left through C(L)");
    l_ = std::make_unique<Series>(file_, "l", H5T_NATIVE_DOUBLE, n_, 0, "m");
    lambda_ = std::make_unique<Series>(file_, "lambda", H5T_NATIVE_DOUBLE, n_, 0, "m");
    for (auto [series, name] : {std::pair{&u1_, "u1"}, {&u2_, "u2"}, {&u3_, "u3"}, {&u4_, "u4"}})
      *series = std::make_unique<Series>(file_, name, H5T_NATIVE_DOUBLE, n_, 2, "m/s");
    rho_hat_ = std::make_unique<Series>(file_, "rho_hat", H5T_NATIVE_DOUBLE, n_, 0, "1/m^2");
    rho_d_ = std::make_unique<Series>(file_, "rho_d", H5T_NATIVE_DOUBLE, n_, 0, "1/m^2");
    filter_change_ = std::make_unique<Series>(file_, "filter_change", H5T_NATIVE_DOUBLE, n_, 0, "m/s");
    filtered_ = std::make_unique<Series>(file_, "filtered", H5T_NATIVE_UINT8, n_, 0, "1: the safety filter replaced the command");
    breaching_ = std::make_unique<Series>(file_, "breaching", H5T_NATIVE_UINT8, n_, 0, "1: inside the safety envelope");
    stalled_ = std::make_unique<Series>(file_, "stalled", H5T_NATIVE_UINT8, n_, 0, "1: stalled (no progress)");
    if (scene.inflow.on()) {  // a changing population: who is out of the world, and each robot's laps
      waiting_ = std::make_unique<Series>(file_, "waiting", H5T_NATIVE_UINT8, n_, 0,
                                          "1: out of the world, waiting to enter (NaN positions before its first entry)");
      laps_ = std::make_unique<Series>(file_, "laps", H5T_NATIVE_INT, n_, 0, "exits through C(L) so far");
    }
    number_attribute(file_, "placed_robots", H5T_NATIVE_INT, scene.placed_count());
    number_attribute(file_, "ids_reserved_for_arrivals", H5T_NATIVE_INT, scene.inflow.capacity);
    write_tube(file_, scene);
    text_attribute(file_, "scene", scene.text);
    std::string overrides;
    for (const std::string& o : scene.overrides) overrides += (overrides.empty() ? "" : "\n") + o;
    text_attribute(file_, "overrides", overrides);
    text_attribute(file_, "source", scene.source);
    text_attribute(file_, "controller", to_string(scene.controller.type));
    text_attribute(file_, "model", to_string(scene.robots.model));
    text_attribute(file_, "tubeswarm_version", kVersion);
    number_attribute(file_, "seed", H5T_NATIVE_UINT64, static_cast<unsigned long long>(scene.simulation.seed));
    number_attribute(file_, "dt", H5T_NATIVE_DOUBLE, scene.simulation.dt);
    number_attribute(file_, "every", H5T_NATIVE_INT, scene.output.every);
    number_attribute(file_, "safety_radius", H5T_NATIVE_DOUBLE, scene.robots.safety_radius);
    number_attribute(file_, "body_radius", H5T_NATIVE_DOUBLE, scene.robots.body_radius);
    number_attribute(file_, "avoidance_radius", H5T_NATIVE_DOUBLE, scene.robots.avoidance_radius);
    number_attribute(file_, "v_max", H5T_NATIVE_DOUBLE, scene.controller.v_max);
    number_attribute(file_, "h", H5T_NATIVE_DOUBLE, scene.controller.h);
    text_attribute(file_, "units", "dt, safety_radius, body_radius, avoidance_radius, h: s, m, m, m, m; v_max: m/s; "
                                   "each dataset's own in its unit (or units) attribute");
  }
  ~TrajectoryFile() override {
    if (file_ >= 0) {  // never finished: an exception ended the run, so nothing is left behind
      close();
      std::remove(tmp_.c_str());
    }
  }

  void started(std::vector<Take>& takes) override { record(takes[take_].state); }
  void stepped(std::vector<Take>& takes) override {
    keep_events(takes[take_].state);
    record(takes[take_].state);
  }
  void finished(std::vector<Take>& takes) override {
    const Take& t = takes[take_];
    for (const EnvelopeEvent& e : t.state.envelope.events()) keep_interval(e);  // the open ones too
    write_tables();
    number_attribute(file_, "completed", H5T_NATIVE_UINT8, static_cast<unsigned char>(t.outcome == RunOutcome::Completed));
    number_attribute(file_, "rows", H5T_NATIVE_UINT64, static_cast<unsigned long long>(rows_));
    close();
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      std::remove(tmp_.c_str());
      throw std::runtime_error("cannot write " + path_ + ": renaming " + tmp_ + " failed");
    }
  }

 private:
  // A row on the metrics rows' steps (metrics_rows.hpp), at most one per step.
  void record(const State& state) {
    if (state.fault.raised || state.step == last_step_ || !output_step(scene_, state)) return;
    last_step_ = state.step;
    const size_t n = static_cast<size_t>(n_);
    in_tube_row_.assign(n, 0);
    exited_row_.assign(n, 0);
    for (int i : state.active) in_tube_row_[static_cast<size_t>(i)] = 1;
    for (size_t i = 0; i < n; ++i) exited_row_[i] = state.left[i];
    // Eigen's 2 x N column-major matrices are N rows of (x, y): the datasets' [robot][component].
    l_row_.resize(n);
    lambda_row_.resize(n);
    filtered_row_.assign(state.filtered.begin(), state.filtered.end());
    breaching_row_.assign(state.breaching.begin(), state.breaching.end());
    stalled_row_.assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
      l_row_[i] = state.coord[i].l;
      lambda_row_[i] = state.coord[i].lambda;
      stalled_row_[i] = state.stalls.stalled(static_cast<int>(i));
    }
    const bool ok = t_->append(rows_, &state.time) && positions_->append(rows_, state.pos.data()) &&
                    centres_->append(rows_, state.centre.data()) && velocities_->append(rows_, state.vel.data()) &&
                    headings_->append(rows_, state.heading.data()) && in_tube_->append(rows_, in_tube_row_.data()) &&
                    exited_->append(rows_, exited_row_.data()) && l_->append(rows_, l_row_.data()) &&
                    lambda_->append(rows_, lambda_row_.data()) && u1_->append(rows_, state.u1.data()) &&
                    u2_->append(rows_, state.u2.data()) && u3_->append(rows_, state.u3.data()) &&
                    u4_->append(rows_, state.u4.data()) && rho_hat_->append(rows_, state.rho_hat.data()) &&
                    rho_d_->append(rows_, state.rho_d.data()) &&
                    filter_change_->append(rows_, state.filter_change.data()) &&
                    filtered_->append(rows_, filtered_row_.data()) && breaching_->append(rows_, breaching_row_.data()) &&
                    stalled_->append(rows_, stalled_row_.data()) &&
                    (!waiting_ || (waiting_->append(rows_, state.inflow.waiting.data()) &&
                                   laps_->append(rows_, state.inflow.laps.data())));
    if (!ok) throw std::runtime_error("writing " + path_ + " failed (HDF5; is the disk full?)");
    ++rows_;
  }

  // This step's contact events (stamped with it: whoever drains the state, each is kept once) and the
  // envelope intervals closed so far, each once.
  void keep_events(const State& state) {
    for (const ContactEvent& e : state.contact_events) {
      if (e.step != state.step) continue;
      contacts_.push_back({e.time, e.step, static_cast<unsigned char>(e.phase == ContactPhase::Begin),
                           static_cast<unsigned char>(e.kind == ContactKind::RobotWall), e.a, e.b, e.wall_side,
                           e.wall_segment, e.where.x(), e.where.y(), e.depth, e.impulse});
    }
    const std::vector<EnvelopeEvent> events = state.envelope.events();
    for (size_t k = 0; k < state.envelope.closed_count() && k < events.size(); ++k) keep_interval(events[k]);
  }
  void keep_interval(const EnvelopeEvent& e) {
    if (!seen_.insert({static_cast<int>(e.kind), e.a, e.b, e.start_step}).second) return;
    intervals_.push_back({static_cast<unsigned char>(e.kind), static_cast<unsigned char>(e.breach()), e.a, e.b,
                          e.start_step, e.end_step, e.start, e.end, e.worst, e.bound, e.where.x(), e.where.y(),
                          e.worst_time});
  }
  void write_tables() {
    const hid_t d = H5T_NATIVE_DOUBLE, i = H5T_NATIVE_INT, ll = H5T_NATIVE_LLONG, u8 = H5T_NATIVE_UINT8;
    table(file_, "contacts", contacts_,
          {{"t", offsetof(ContactRecord, t), d}, {"step", offsetof(ContactRecord, step), ll},
           {"begin", offsetof(ContactRecord, begin), u8}, {"wall", offsetof(ContactRecord, wall), u8},
           {"robot", offsetof(ContactRecord, robot), i}, {"other", offsetof(ContactRecord, other), i},
           {"wall_side", offsetof(ContactRecord, wall_side), i}, {"wall_segment", offsetof(ContactRecord, wall_segment), i},
           {"x", offsetof(ContactRecord, x), d}, {"y", offsetof(ContactRecord, y), d},
           {"depth", offsetof(ContactRecord, depth), d}, {"impulse", offsetof(ContactRecord, impulse), d}},
          "t: s; x, y, depth: m; impulse: N s; begin: 1 begin, 0 end; wall: 0 robot-robot, 1 robot-wall; other: -1 "
          "for a wall; wall_side: 0 upper, 1 lower, 2 arena (as contacts.csv)");
    table(file_, "violations", intervals_,
          {{"kind", offsetof(IntervalRecord, kind), u8}, {"breach", offsetof(IntervalRecord, breach), u8},
           {"robot", offsetof(IntervalRecord, robot), i}, {"other", offsetof(IntervalRecord, other), i},
           {"start_step", offsetof(IntervalRecord, start_step), ll}, {"end_step", offsetof(IntervalRecord, end_step), ll},
           {"start", offsetof(IntervalRecord, start), d}, {"end", offsetof(IntervalRecord, end), d},
           {"worst", offsetof(IntervalRecord, worst), d}, {"bound", offsetof(IntervalRecord, bound), d},
           {"x", offsetof(IntervalRecord, x), d}, {"y", offsetof(IntervalRecord, y), d},
           {"worst_time", offsetof(IntervalRecord, worst_time), d}},
          "start, end, worst_time: s; worst, bound, x, y: m; kind: 0 robot_robot, 1 section_wall, 2 wall; breach: 1 "
          "worst < bound, 0 a near miss (as violations.csv)");
  }

  void close() {
    for (auto* series : {&l_, &lambda_, &u1_, &u2_, &u3_, &u4_, &rho_hat_, &rho_d_, &filter_change_, &filtered_,
                         &breaching_, &stalled_, &waiting_, &laps_})
      series->reset();
    t_.reset();
    positions_.reset();
    centres_.reset();
    velocities_.reset();
    headings_.reset();
    in_tube_.reset();
    exited_.reset();
    H5Fclose(file_);
    file_ = -1;
  }

  const Scene& scene_;
  size_t take_;
  std::string path_, tmp_;
  hsize_t n_;
  hid_t file_ = -1;
  std::unique_ptr<Series> t_, positions_, centres_, velocities_, headings_, in_tube_, exited_, waiting_, laps_;
  std::unique_ptr<Series> l_, lambda_, u1_, u2_, u3_, u4_, rho_hat_, rho_d_, filter_change_, filtered_, breaching_,
      stalled_;
  std::vector<unsigned char> in_tube_row_, exited_row_, filtered_row_, breaching_row_, stalled_row_;
  std::vector<double> l_row_, lambda_row_;
  std::vector<ContactRecord> contacts_;
  std::vector<IntervalRecord> intervals_;
  std::set<std::tuple<int, int, int, long>> seen_;  // the intervals kept: (kind, a, b, start_step)
  hsize_t rows_ = 0;
  long last_step_ = -1;
};

}  // namespace

std::unique_ptr<RunObserver> open_trajectories(const Scene& scene, const std::string& dir, size_t take) {
  return std::make_unique<TrajectoryFile>(scene, dir, take);
}

}  // namespace tubeswarm
