// What render and compare share: whether a video can be made, the recording of takes into a folder with
// its progress, and the report and exit status of a finished recording.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/flags.hpp"
#include "render/recording.hpp"
#include "render/renderer_module.hpp"
#include "run/output.hpp"

namespace tubeswarm::cli {

// The flags of a command that records (render, compare): the scene's, --out, --duration, the render
// block's, --quiet.
struct RecordingFlags {
  SceneOptions scene;
  RenderOptions render;
  std::string out;
  bool quiet = false;
};
// Adds them to `cmd`, with --controller and --threads if `one_controller` (render; compare runs two).
void add_recording_flags(CLI::App& cmd, RecordingFlags& f, bool one_controller);

// Whether a video can be made: ffmpeg on PATH. Without it, PNG frames still work (with a warning); with
// neither, it is an error (std::invalid_argument) before any work.
bool want_video(const RenderOptions& r);

// Records the takes into out_dir (video, frames), their files and trajectories written as they go,
// reporting progress; a rendering failure is reported and returns nullopt.
std::optional<RecordingReport> record_into(const RendererModule& module, const TrajectoryModule* trajectories,
                                           std::vector<Take>& takes, std::vector<std::unique_ptr<RunFiles>>& files,
                                           const RenderOptions& r, bool video, const std::string& out_dir, bool quiet);

// The exit status (and message) of a finished recording.
int recording_status(const RecordingReport& report, const std::vector<Take>& takes, const std::string& out_dir);
void print_recording(const RecordingReport& report, const std::string& out_dir, bool video, bool frames);

}  // namespace tubeswarm::cli
