#include "trajectories/trajectory_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <unistd.h>

#include <hdf5.h>

#include "engine/robot_model.hpp"
#include "run/metrics_rows.hpp"

namespace tubeswarm {

namespace {

constexpr const char* kVersion = "tubeswarm " TUBESWARM_VERSION;  // from CMakeLists.txt's project()

// One extendible dataset of shape [rows, robots, width] (width 0: [rows, robots]; robots 0: [rows]),
// chunked by row, grown by one row at each output step.
class Series {
 public:
  Series(hid_t file, const char* name, hid_t type, hsize_t robots, hsize_t width, const char* unit)
      : type_(type), robots_(robots), width_(width) {
    rank_ = robots == 0 ? 1 : width == 0 ? 2 : 3;
    hsize_t dims[3] = {0, robots, width}, max[3] = {H5S_UNLIMITED, robots, width};
    hsize_t chunk[3] = {1, std::max<hsize_t>(robots, 1), std::max<hsize_t>(width, 1)};
    if (rank_ == 1) chunk[0] = 1024;  // t: many rows to a chunk
    const hid_t space = H5Screate_simple(rank_, dims, max);
    const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(props, rank_, chunk);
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
  }
  ~TrajectoryFile() override {
    if (file_ >= 0) {  // never finished: an exception ended the run, so nothing is left behind
      close();
      std::remove(tmp_.c_str());
    }
  }

  void started(std::vector<Take>& takes) override { record(takes[take_].state); }
  void stepped(std::vector<Take>& takes) override { record(takes[take_].state); }
  void finished(std::vector<Take>& takes) override {
    const Take& t = takes[take_];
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
    for (size_t i = 0; i < n; ++i) exited_row_[i] = !std::isnan(state.exit_time[i]);
    // Eigen's 2 x N column-major matrices are N rows of (x, y): the datasets' [robot][component].
    const bool ok = t_->append(rows_, &state.time) && positions_->append(rows_, state.pos.data()) &&
                    centres_->append(rows_, state.centre.data()) && velocities_->append(rows_, state.vel.data()) &&
                    headings_->append(rows_, state.heading.data()) && in_tube_->append(rows_, in_tube_row_.data()) &&
                    exited_->append(rows_, exited_row_.data());
    if (!ok) throw std::runtime_error("writing " + path_ + " failed (HDF5; is the disk full?)");
    ++rows_;
  }

  void close() {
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
  std::unique_ptr<Series> t_, positions_, centres_, velocities_, headings_, in_tube_, exited_;
  std::vector<unsigned char> in_tube_row_, exited_row_;
  hsize_t rows_ = 0;
  long last_step_ = -1;
};

}  // namespace

std::unique_ptr<RunObserver> open_trajectories(const Scene& scene, const std::string& dir, size_t take) {
  return std::make_unique<TrajectoryFile>(scene, dir, take);
}

}  // namespace tubeswarm
