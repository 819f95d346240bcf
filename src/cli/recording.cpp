#include "cli/recording.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <unistd.h>

#include "base/process.hpp"
#include "base/stopwatch.hpp"
#include "cli/commands.hpp"
#include "trajectories/trajectory_module.hpp"

namespace tubeswarm::cli {

namespace {

// Prints "t = ..., ETA ..." on a terminal, or "t duration" lines to batch's progress pipe.
class RenderProgress : public RunObserver {
 public:
  RenderProgress(double duration, bool quiet, int fd)
      : duration_(duration), terminal_(!quiet && fd < 0 && ::isatty(STDERR_FILENO)), fd_(fd) {}
  void stepped(std::vector<Take>& takes) override {
    const double t = takes.front().state.time;
    if (seconds_since(last_) < kProgressSeconds && t < duration_) return;
    last_ = Clock::now();
    if (fd_ >= 0) {
      char line[64];
      const int n = std::snprintf(line, sizeof line, "%.6g %.6g\n", t, duration_);
      if (::write(fd_, line, static_cast<size_t>(n)) < 0) fd_ = -1;  // the batch has gone: carry on alone
    } else if (terminal_) {
      const double elapsed = seconds_since(start_);
      const double eta = t > 0 ? elapsed * (duration_ - t) / t : 0.0;
      std::fprintf(stderr, "\r  rendering t = %.2f / %.2f s, %3.0f%%, ETA %.0f s   ", t, duration_, 100.0 * t / duration_, eta);
    }
  }
  ~RenderProgress() {
    if (terminal_) std::fprintf(stderr, "\r%70s\r", "");
  }

 private:
  double duration_;
  bool terminal_;
  int fd_;
  Clock::time_point start_ = Clock::now(), last_{};
};

}  // namespace

void add_recording_flags(CLI::App& cmd, RecordingFlags& f, bool one_controller) {
  add_scene_options(cmd, f.scene);
  cmd.add_option("--out", f.out, "Output folder (created if missing)")->required();
  if (one_controller) add_controller_flag(cmd, f.scene);
  add_duration_flag(cmd, f.scene);
  if (one_controller) add_threads_flag(cmd, f.scene, "Threads for the per-robot stages (0: every core)");
  add_render_options(cmd, f.render);
  cmd.add_flag("--quiet,-q", f.quiet, "Print nothing but errors");
}

bool want_video(const RenderOptions& r) {
  if (r.no_video) {
    if (!r.frames) throw std::invalid_argument("--no-video without --frames leaves nothing to render (use `run`)");
    return false;
  }
  if (find_program("ffmpeg")) return true;
  if (!r.frames)
    throw std::invalid_argument("ffmpeg is not on PATH, so no video can be written (apt-get install ffmpeg); "
                                "PNG frames need no ffmpeg: add --frames --no-video");
  std::fprintf(stderr, "tubeswarm: ffmpeg is not on PATH: no video.mp4, PNG frames only (apt-get install ffmpeg)\n");
  return false;
}

std::optional<RecordingReport> record_into(const RendererModule& module, const TrajectoryModule* trajectories,
                                           std::vector<Take>& takes, std::vector<std::unique_ptr<RunFiles>>& files,
                                           const RenderOptions& r, bool video, const std::string& out_dir, bool quiet) {
  namespace fs = std::filesystem;
  RecordingOptions options;
  options.from = r.from;
  options.to = r.to;
  if (video) options.video_path = (fs::path(out_dir) / "video.mp4").string();
  if (r.frames) {
    options.frames_dir = (fs::path(out_dir) / "frames").string();
    prepare_output_dir(options.frames_dir);
  }
  RenderProgress progress(takes.front().scene->simulation.duration, quiet, r.progress_fd);
  StopOnSignal stop;
  std::vector<RunObserver*> observers;
  for (const auto& f : files) observers.push_back(f.get());
  observers.insert(observers.end(), {&stop, &progress});
  std::vector<std::unique_ptr<RunObserver>> trajectory_files;
  if (trajectories)
    for (size_t k = 0; k < takes.size(); ++k) {
      const std::string dir = takes.size() == 1 ? out_dir : (std::filesystem::path(out_dir) / takes[k].label).string();
      trajectory_files.push_back(trajectories->open(*takes[k].scene, dir, k));
      observers.push_back(trajectory_files.back().get());
    }
  try {
    return module.record(takes, options, observers);
  } catch (const OutputWriteError&) {
    throw;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tubeswarm: rendering failed: %s\n", e.what());
    return std::nullopt;
  }
}

int recording_status(const RecordingReport& report, const std::vector<Take>& takes, const std::string& out_dir) {
  for (const Take& t : takes)
    if (t.outcome == RunOutcome::Fault) {
      const State::Fault& f = t.state.fault;
      std::fprintf(stderr, "tubeswarm: %s (%s): the run stopped at step %ld in the %s stage: robot %d: %s; outputs in %s are "
                   "marked incomplete\n", t.scene->source.c_str(), t.label.c_str(), f.step, f.stage.c_str(), f.robot,
                   f.what.c_str(), out_dir.c_str());
      return kRuntimeFault;
    }
  if (report.stopped) {
    std::fprintf(stderr, "tubeswarm: stopped by %s at t = %g s after %ld frames; the video so far and the outputs in %s "
                 "are marked incomplete\n", stopped_by(RunOutcome::Stopped).c_str(), takes.front().state.time, report.frames, out_dir.c_str());
    return 128 + stop_signal;
  }
  return 0;
}

void print_recording(const RecordingReport& report, const std::string& out_dir, bool video, bool frames) {
  const double n = std::max<double>(1.0, static_cast<double>(report.frames));
  std::printf("rendered %ld frames of %dx%d at %d fps in %.1f s (per frame: render %.1f ms, readback %.1f ms, "
              "png %.1f ms, video %.1f ms)\n", report.frames, report.width, report.height, report.fps,
              report.wall_seconds, 1e3 * report.frame_times.render / n, 1e3 * report.frame_times.readback / n,
              1e3 * report.png_seconds / n, 1e3 * report.video_seconds / n);
  if (video) std::printf("wrote %s/video.mp4\n", out_dir.c_str());
  if (frames)
    std::printf("wrote %s/frames/frame_%05ld.png .. frame_%05ld.png\n", out_dir.c_str(), report.first_frame,
                report.first_frame + report.frames - 1);
}

}  // namespace tubeswarm::cli
