// Recording a run as a video: the simulation steps to each frame's time, the frame is drawn, then sent to
// ffmpeg and/or written as a PNG. Several takes (tubeswarm compare: one per controller) step in lockstep
// and share each frame, one panel each.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "render/camera.hpp"
#include "render/frame_renderer.hpp"
#include "scene.hpp"
#include "simulation.hpp"
#include "state.hpp"

namespace tubeswarm {

struct Take {
  const Scene* scene = nullptr;
  std::string label;  // the HUD's name for it
  State state;
  Camera camera;
  RunOutcome outcome = RunOutcome::Completed;
  double simulation_seconds = 0.0;  // [s] wall time spent stepping it
};

// A take of `scene` at t = 0.
Take start_take(const Scene& scene, const std::string& label);

struct RecordingOptions {
  std::string video_path;                      // empty: no video
  std::string frames_dir;                      // empty: no PNG frames
  std::function<bool()> keep_going;            // false stops the recording (an interrupt)
  std::function<void(double t)> progress;      // after each frame, with its simulated time
};

struct RecordingReport {
  long frames = 0;
  bool stopped = false;  // keep_going said stop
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

// Records the takes (all of the same tube and render settings) until their duration, a stop or a fault.
RecordingReport record(std::vector<Take>& takes, const RecordingOptions& options);

// The report as the "render" object of summary.json.
std::string render_json(const RecordingReport& report);

}  // namespace tubeswarm
