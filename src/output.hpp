// Run outputs: metrics.csv and summary.json, each written atomically (a reader never sees half a file).
#pragma once

#include <string>

#include "scene.hpp"
#include "state.hpp"

namespace tubeswarm {

// Writes `content` to a temporary file beside `path`, then renames it into place. Throws
// std::runtime_error naming the path on failure, leaving nothing behind.
void write_atomically(const std::string& path, const std::string& content);

// summary.json as text.
// `stopped_by` names what ended an incomplete run ("SIGINT", "SIGTERM"), if anything did; `render`, a JSON
// object, describes the recording of a rendered run.
std::string summary_json(const Scene& scene, const State& state, double wall_seconds, bool completed,
                         const std::string& stopped_by = "", const std::string& render = "");

// Creates `dir` (and parents) for outputs; throws std::runtime_error saying why it cannot.
void prepare_output_dir(const std::string& dir);

// Writes DIR/metrics.csv and DIR/summary.json.
void write_run_outputs(const std::string& dir, const Scene& scene, const State& state, double wall_seconds,
                       bool completed, const std::string& stopped_by = "", const std::string& render = "");

}  // namespace tubeswarm
