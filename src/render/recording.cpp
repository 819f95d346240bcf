#include "render/recording.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "base/stopwatch.hpp"
#include "render/video_encoder.hpp"
#include "run/metrics_rows.hpp"

namespace tubeswarm {

namespace {

}  // namespace

long frame_count(const Scene& scene) {
  return static_cast<long>(std::floor(scene.simulation.duration * scene.render.fps + kFrameTimeTolerance)) + 1;
}

std::vector<PixelRect> panel_layout(const Scene& scene, int panels, int width, int height) {
  if (panels <= 1) return {{0, 0, width, height}};
  const Bounds b = scene_bounds(scene);
  const int across = width / panels, down = height / panels;
  // Each panel's fit camera may turn the tube, so compare the scales the cameras will choose.
  const bool stacked = fit_view(b, {0, 0, width, down}, 0, true).pixels_per_metre >=
                       fit_view(b, {0, 0, across, height}, 0, true).pixels_per_metre;
  std::vector<PixelRect> rects;
  for (int k = 0; k < panels; ++k)
    rects.push_back(stacked ? PixelRect{0, k * down, width, down} : PixelRect{k * across, 0, across, height});
  return rects;
}

namespace {

// Draws frame k once every take has stepped to the step nearest k / fps (or ended): frame 0 at the start.
class FrameRecorder : public RunObserver {
 public:
  FrameRecorder(const std::vector<Take>& takes, const RecordingOptions& options, RecordingReport& report)
      : scene_(*takes.front().scene),
        options_(options),
        report_(report),
        renderer_(scene_, scene_.render.width, scene_.render.height),
        panels_(panel_layout(scene_, static_cast<int>(takes.size()), scene_.render.width, scene_.render.height)),
        frames_(frame_count(scene_)),
        window_(frames_between(scene_.simulation.duration, scene_.render.fps, options.from, options.to)) {
    const RenderParams& r = scene_.render;
    report_.first_frame = window_.first;
    report_.renderer = renderer_.gl_renderer();
    report_.samples = renderer_.samples();
    double scale = r.density_scale;
    if (scale <= 0.0)
      for (const Take& t : takes) scale = std::max(scale, initial_density_scale(*t.scene, t.state));
    renderer_.set_density_scale(scale > 0.0 ? scale : 1.0);
    for (size_t k = 0; k < takes.size(); ++k) cameras_.emplace_back(r.camera);
    if (!options_.video_path.empty())
      video_ = std::make_unique<VideoEncoder>(options_.video_path, r.width, r.height, r.fps);
  }

  void started(std::vector<Take>& takes) override { draw_due(takes); }
  bool reads_measures(const std::vector<Take>& takes) const override { return due(takes) && next_ >= window_.first; }
  void stepped(std::vector<Take>& takes) override { draw_due(takes); }
  void finished(std::vector<Take>&) override {
    if (!video_) return;
    video_->finish();  // also after a stop: the frames so far make a valid video
    report_.video_seconds = video_->seconds();
    report_.ffmpeg_cpu_seconds = video_->ffmpeg_cpu_seconds();
  }
  FrameTimes times() const { return renderer_.times(); }

 private:
  // Is the next frame's time reached by every take, none of them stopped or faulted?
  bool due(const std::vector<Take>& takes) const {
    if (next_ >= frames_ || next_ > window_.last) return false;
    for (const Take& t : takes) {
      if (t.outcome != RunOutcome::Completed) return false;
      const Scene& s = *t.scene;
      const long target = std::lround(static_cast<double>(next_) / s.render.fps / s.simulation.dt);
      if (t.state.step < std::min(s.total_steps(), target)) return false;
    }
    return true;
  }

  void draw_due(std::vector<Take>& takes) {
    for (; due(takes); ++next_) {
      if (next_ < window_.first) continue;  // before --from: simulated, not drawn
      renderer_.begin_frame();
      for (size_t p = 0; p < takes.size(); ++p)
        renderer_.draw_panel(takes[p].state, takes[p].label, cameras_[p], panels_[p]);
      const Image& image = renderer_.end_frame();
      if (video_) video_->write(image);
      if (!options_.frames_dir.empty()) {
        const auto writing = Clock::now();
        char name[32];
        std::snprintf(name, sizeof name, "/frame_%05ld.png", next_);
        write_png(options_.frames_dir + name, image);
        report_.png_seconds += seconds_since(writing);
      }
      report_.frames += 1;
    }
  }

  const Scene& scene_;
  const RecordingOptions& options_;
  RecordingReport& report_;
  FrameRenderer renderer_;
  std::vector<PixelRect> panels_;
  std::vector<Camera> cameras_;
  std::unique_ptr<VideoEncoder> video_;
  long frames_, next_ = 0;
  FrameRange window_;
};

}  // namespace

RecordingReport record(std::vector<Take>& takes, const RecordingOptions& options,
                       const std::vector<RunObserver*>& observers) {
  const auto start = Clock::now();
  const RenderParams& r = takes.front().scene->render;
  RecordingReport report;
  report.width = r.width;
  report.height = r.height;
  report.fps = r.fps;
  report.layer = to_string(r.layer);
  report.camera = to_string(r.camera);
  FrameRecorder frames(takes, options, report);
  std::vector<RunObserver*> watching = observers;
  watching.push_back(&frames);
  MetricsRows rows(watching);
  std::vector<RunObserver*> all = {&rows};
  all.insert(all.end(), watching.begin(), watching.end());
  run(takes, all);
  for (const Take& t : takes) {
    report.stopped = report.stopped || t.outcome == RunOutcome::Stopped;
    report.fault = report.fault || t.outcome == RunOutcome::Fault;
  }
  report.frame_times = frames.times();
  report.wall_seconds = seconds_since(start);
  return report;
}

std::string render_json(const RecordingReport& report) {
  nlohmann::ordered_json j;
  j["frames"] = report.frames;
  j["width"] = report.width;
  j["height"] = report.height;
  j["fps"] = report.fps;
  j["samples"] = report.samples;
  j["layer"] = report.layer;
  j["camera"] = report.camera;
  j["renderer"] = report.renderer;
  const double n = report.frames > 0 ? static_cast<double>(report.frames) : 1.0;
  j["ms_per_frame"] = {{"render", 1e3 * report.frame_times.render / n},
                       {"readback", 1e3 * report.frame_times.readback / n},
                       {"png", 1e3 * report.png_seconds / n},
                       {"video", 1e3 * report.video_seconds / n},
                       {"ffmpeg_cpu", 1e3 * report.ffmpeg_cpu_seconds / n}};
  j["wall_seconds"] = report.wall_seconds;
  return j.dump();
}

}  // namespace tubeswarm
