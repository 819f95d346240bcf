// Recording a run as a video: an observer of the run loop (run.hpp) draws each frame once the takes have
// stepped to its time, then sends it to ffmpeg and/or writes it as a PNG. Several takes (tubeswarm compare:
// one per controller) step in lockstep and share each frame, one panel each.
#pragma once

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
};

struct RecordingReport {
  long frames = 0;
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

// Panels for `panels` takes in a frame: side by side or stacked, whichever shows the tube larger.
std::vector<PixelRect> panel_layout(const Scene& scene, int panels, int width, int height);

// Runs the takes (all of the same tube and render settings) until their duration, a stop or a fault, with
// their metrics rows, then the given observers (files, stops, progress), then the frames.
RecordingReport record(std::vector<Take>& takes, const RecordingOptions& options,
                       const std::vector<RunObserver*>& observers = {});

// The report as the "render" object of summary.json.
std::string render_json(const RecordingReport& report);

}  // namespace tubeswarm
