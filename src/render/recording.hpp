// Recording a run as a video: an observer of the run loop (run.hpp) draws each frame once the takes have
// stepped to its time, then sends it to ffmpeg and/or writes it as a PNG. Several takes (tubeswarm compare:
// one per controller) step in lockstep and share each frame, one panel each.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "render/camera.hpp"
#include "render/frame_renderer.hpp"
#include "run/run.hpp"

namespace tubeswarm {

struct RecordingOptions {
  std::string video_path;  // empty: no video
  std::string frames_dir;  // empty: no PNG frames
  double from = 0.0;       // [s] frames are written for the times in [from, to]; the run starts at 0 all the same
  double to = INFINITY;    // [s]
};

struct RecordingReport {
  long frames = 0;
  long first_frame = 0;  // the index k (t = k / fps) of the first frame written
  bool stopped = false;  // an observer said stop
  bool fault = false;    // a take's state became non-finite (its State::fault says where)
  int width = 0, height = 0, fps = 0, samples = 0;
  std::string layer, camera, renderer;
  FrameTimes frame_times;
  double png_seconds = 0.0;    // [s] encoding and writing PNG frames
  double video_seconds = 0.0;  // [s] sending frames to ffmpeg and waiting for it
  double ffmpeg_cpu_seconds = 0.0;  // [s] ffmpeg's own CPU time, on the other core meanwhile
  double wall_seconds = 0.0;   // [s] the whole recording, simulation included
};

// Frames at t = 0, 1/fps, ..., up to the duration: each shows the state after the step nearest its time.
long frame_count(const Scene& scene);

// A frame's time k / fps counts as inside a window this near its end: fps * t is rarely a whole number
// in floating point even when it is one on paper.
inline constexpr double kFrameTimeTolerance = 1e-9;  // [frames]

// The frames k whose times k / fps lie in [from, to], of the frames up to the duration; first > last if none
// does. Inline: the command line checks --from and --to with it before the renderer module is loaded.
struct FrameRange {
  long first = 0, last = -1;
  long count() const { return last >= first ? last - first + 1 : 0; }
};
inline FrameRange frames_between(double duration, int fps, double from, double to) {
  const long all = static_cast<long>(std::floor(duration * fps + kFrameTimeTolerance));
  return {std::max(0L, static_cast<long>(std::ceil(from * fps - kFrameTimeTolerance))),
          std::min(all, static_cast<long>(std::floor(std::min(to, duration) * fps + kFrameTimeTolerance)))};
}

// Panels for `panels` takes in a frame: side by side or stacked, whichever shows the tube larger.
std::vector<PixelRect> panel_layout(const Scene& scene, int panels, int width, int height);

// Runs the takes (all of the same tube and render settings) until their duration, a stop or a fault, with
// their metrics rows, then the given observers (files, stops, progress), then the frames.
RecordingReport record(std::vector<Take>& takes, const RecordingOptions& options,
                       const std::vector<RunObserver*>& observers = {});

// The report as the "render" object of summary.json.
std::string render_json(const RecordingReport& report);

}  // namespace tubeswarm
