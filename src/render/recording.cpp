#include "render/recording.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "render/video_encoder.hpp"

namespace tubeswarm {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

Take start_take(const Scene& scene, const std::string& label) {
  Take t;
  t.scene = &scene;
  t.label = label;
  t.state = initial_state(scene);
  t.camera = Camera(scene.render.camera);
  return t;
}

long frame_count(const Scene& scene) {
  return static_cast<long>(std::floor(scene.simulation.duration * scene.render.fps + 1e-9)) + 1;
}

std::vector<PixelRect> panel_layout(const Scene& scene, int panels, int width, int height) {
  if (panels <= 1) return {{0, 0, width, height}};
  const Bounds b = tube_bounds(scene.walls);
  const double w = b.hi.x() - b.lo.x(), h = b.hi.y() - b.lo.y();
  const int across = width / panels, down = height / panels;
  const bool stacked = std::min(width / w, down / h) >= std::min(across / w, height / h);
  std::vector<PixelRect> rects;
  for (int k = 0; k < panels; ++k)
    rects.push_back(stacked ? PixelRect{0, k * down, width, down} : PixelRect{k * across, 0, across, height});
  return rects;
}

RecordingReport record(std::vector<Take>& takes, const RecordingOptions& options) {
  const auto start = Clock::now();
  const Scene& scene = *takes.front().scene;
  const RenderParams& r = scene.render;
  RecordingReport report;
  report.width = r.width;
  report.height = r.height;
  report.fps = r.fps;
  report.layer = to_string(r.layer);
  report.camera = to_string(r.camera);

  FrameRenderer renderer(scene, r.width, r.height);
  report.renderer = renderer.gl_renderer();
  report.samples = renderer.samples();
  double scale = r.density_scale;
  if (scale <= 0.0)
    for (const Take& t : takes) scale = std::max(scale, initial_density_scale(*t.scene, t.state));
  renderer.set_density_scale(scale > 0.0 ? scale : 1.0);
  const std::vector<PixelRect> panels = panel_layout(scene, static_cast<int>(takes.size()), r.width, r.height);

  std::unique_ptr<VideoEncoder> video;
  if (!options.video_path.empty()) video = std::make_unique<VideoEncoder>(options.video_path, r.width, r.height, r.fps);

  // Steps every take up to `target(take)`; false if a stop or a fault ended it.
  auto advance = [&](auto&& target) {
    for (Take& t : takes) {
      const Scene& s = *t.scene;
      const long until = std::min(s.total_steps(), target(s));
      const auto stepping = Clock::now();
      while (t.state.step < until) {
        if (options.keep_going && !options.keep_going()) {
          report.stopped = true;
          t.outcome = RunOutcome::Stopped;
          break;
        }
        step(s, t.state);
        if (t.state.fault.raised) {
          report.fault = true;
          t.outcome = RunOutcome::Fault;
          break;
        }
      }
      t.simulation_seconds += since(stepping);
      if (report.stopped || report.fault) return false;
    }
    return true;
  };
  const long frames = frame_count(scene);
  for (long k = 0; k < frames; ++k) {
    // Every take at the step nearest this frame's time.
    if (!advance([&](const Scene& s) { return std::lround(static_cast<double>(k) / r.fps / s.simulation.dt); })) break;

    renderer.begin_frame();
    for (size_t p = 0; p < takes.size(); ++p) renderer.draw_panel(takes[p].state, takes[p].label, takes[p].camera, panels[p]);
    const Image& image = renderer.end_frame();
    if (video) video->write(image);
    if (!options.frames_dir.empty()) {
      const auto writing = Clock::now();
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%05ld.png", k);
      write_png(options.frames_dir + name, image);
      report.png_seconds += since(writing);
    }
    report.frames += 1;
    if (options.progress) options.progress(takes.front().state.time);
  }
  // The simulation reaches its duration though the last frame may come before it (duration x fps not
  // whole): frames are a view of the run, not its clock.
  if (!report.stopped && !report.fault) advance([](const Scene& s) { return s.total_steps(); });
  for (Take& t : takes)
    if (t.outcome == RunOutcome::Completed && t.state.step < t.scene->total_steps()) t.outcome = RunOutcome::Stopped;
  if (video) {
    video->finish();  // also after a stop: the frames so far make a valid video
    report.video_seconds = video->seconds();
    report.ffmpeg_cpu_seconds = video->ffmpeg_cpu_seconds();
  }
  report.frame_times = renderer.times();
  report.wall_seconds = since(start);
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
