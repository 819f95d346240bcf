// Run outputs: metrics.csv and summary.json, each written atomically (a reader never sees half a file).
#pragma once

#include <optional>
#include <string>

#include <sys/types.h>

#include "engine/scene.hpp"
#include "engine/state.hpp"
#include "run/observer.hpp"

namespace tubeswarm {

// summary.json as text.
// `stopped_by` names what ended an incomplete run ("SIGINT", "SIGTERM"), if anything did; `render`, a JSON
// object, describes the recording of a rendered run.
std::string summary_json(const Scene& scene, const State& state, double wall_seconds, bool completed,
                         const std::string& stopped_by = "", const std::string& render = "");

// A write that failed after the work began (a full disk, say): what the run wrote is taken back, nothing
// is published, and the command exits with its own status (4).
class OutputWriteError : public std::runtime_error {
 public:
  explicit OutputWriteError(const std::string& what) : std::runtime_error(what) {}
};

// Creates `dir` (and parents) for outputs and probes it by writing; throws std::runtime_error saying why it
// cannot. For a folder of a command's own, use OutputFolder.
void prepare_output_dir(const std::string& dir);

// The names a command owns in its output folder: its files, folders and their temporaries.
bool owned_output_name(const std::string& name);

// An output folder held by one command, from before its work until it exits: created if missing; locked
// against a second tubeswarm writing there at once (flock on DIR/.tubeswarm, whose presence also marks the
// folder as tubeswarm's); cleared of what an earlier command wrote (owned_output_name: results, frames,
// plots, videos and temporaries a kill -9 left), so that no stale file sits beside new results; refused if
// its file system has less free space than `bytes_needed`. Throws std::runtime_error (a bad --out: exit 2).
class OutputFolder {
 public:
  OutputFolder(const std::string& dir, double bytes_needed);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // What an earlier command had written there and this one cleared (the command line says so).
  const std::vector<std::string>& replaced() const { return replaced_; }

 private:
  int lock_fd_ = -1;
  std::vector<std::string> replaced_;
};

// The process holding DIR's OutputFolder lock, if one does (the pid it wrote there): a run of an earlier
// sweep, killed with -9, that is still writing.
std::optional<pid_t> output_folder_holder(const std::string& dir);

// "replacing the earlier outputs in DIR: summary.json, metrics.csv, ..." for a folder that held some, else "".
std::string replaced_note(const OutputFolder& folder, const std::string& dir);

// The bytes metrics.csv will take at most, for OutputFolder's free-space check.
double expected_output_bytes(const Scene& scene);

// The CSV files of one run, streamed as it goes: metrics.csv, contacts.csv, violations.csv and stalls.csv
// grow in temporaries beside their names (NAME.tmp.PID) as rows come, intervals close and stalls end, so
// memory stays bounded however long the run; publish() adds what is still open, renames them into place
// and writes summary.json. An unpublished run leaves no temporaries.
// Write failures throw OutputWriteError.
// As an observer of the run loop, it drains its take (the `take`-th) before each round of steps.
class RunFiles : public RunObserver {
 public:
  explicit RunFiles(const std::string& dir, size_t take = 0);
  ~RunFiles();
  RunFiles(const RunFiles&) = delete;
  RunFiles& operator=(const RunFiles&) = delete;

  // Appends a metrics row of its take to metrics.csv as it is recorded.
  void recorded(size_t take, const MetricsRow& row) override;
  // Appends the state's contact events, closed intervals and ended stalls to their files and drops them
  // from the state.
  void drain(State& state);
  bool keep_going(std::vector<Take>& takes) override {
    drain(takes[take_].state);
    return true;
  }
  // Drains the rest, writes the other files and renames every file into place.
  void publish(const Scene& scene, State& state, double wall_seconds, bool completed,
               const std::string& stopped_by = "", const std::string& render = "");

 private:
  struct Stream {
    std::string path, tmp;
    FILE* file = nullptr;
  };
  void append(Stream& s, const std::string& text);
  void discard();

  std::string dir_;
  size_t take_;
  Stream metrics_, contacts_, violations_, stalls_;
  bool published_ = false;
  bool metrics_header_ = false;
};

}  // namespace tubeswarm
