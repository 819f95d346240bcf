// A job of a sweep or a batch: one `tubeswarm` process (a run or a render) with its output folder, and the
// status file it leaves when it ends, which is how every executor (local or Slurm) and a resumed sweep
// know what is done: DIR/status/<id>.json, written atomically once the process has exited.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

#include <nlohmann/json_fwd.hpp>

#include "base/process.hpp"

namespace tubeswarm {

struct Job {
  std::string id;                 // p000-r00, render-p000-r00, a batch's scene folder
  std::vector<std::string> args;  // after the executable: run SCENE --out DIR/runs/ID --quiet --set ...
  std::string out_dir;            // the folder it writes (also in args)
  std::string inputs;             // digest of what decides its outputs (SweepRun::inputs)
};

struct JobStatus {
  int exit = 0;              // the process's exit status; 128 + signal if a signal ended it
  double wall_seconds = 0.0;
  std::string inputs;        // the job's inputs when it ran
  std::string host;          // where it ran
  std::string error;         // the last line it wrote on stderr, if it failed
  std::string unrecorded;    // why DIR/status/ID.json could not be written (a full disk), if it could not
};

// A job as JSON and back: a Slurm submission's task list, a worker's runs on its stdin.
nlohmann::json job_json(const Job& job);
Job job_from(const nlohmann::json& j);
// A status as one line of JSON and back: how a worker tells its executor that a run ended.
std::string status_line(const JobStatus& status);
JobStatus status_from(const std::string& line);

// DIR/status/ID.json and DIR/logs/ID.log.
std::string status_path(const std::string& dir, const std::string& id);
std::string log_path(const std::string& dir, const std::string& id);
// What a worker whose first job is `id` says between and after its runs: DIR/logs/<id>.worker.log, deleted
// when the worker ends, unless it ended badly after its runs (then kept, and named).
std::string worker_log_path(const std::string& dir, const std::string& id);

// Throws std::runtime_error unless DIR/status and DIR/logs are real folders or missing (never a link): the
// check every status and log write makes, made once before any job starts.
void check_job_folders(const std::string& dir);

// The job's status in DIR, if it has ended there.
std::optional<JobStatus> read_status(const std::string& dir, const std::string& id);
// Whether it ended there with exit status 0 for the same inputs.
bool job_done(const std::string& dir, const Job& job);
void write_status(const std::string& dir, const std::string& id, const JobStatus& status);
// Forgets an ended job (before it runs again).
void clear_status(const std::string& dir, const std::string& id);

// Starts `exe` with the job's arguments, `extra_args` and `--threads N`, its stdout and stderr in
// DIR/logs/ID.log, with `setup`'s other descriptors and environment. Throws std::runtime_error if it cannot
// be started.
pid_t spawn_job(const std::string& exe, const Job& job, const std::string& dir, int threads,
                const std::vector<std::string>& extra_args = {}, ChildSetup setup = {});

// After the job's process ended with the wait status `wait_status`: its status (the error line read from
// its log, the log removed if it succeeded), written to DIR/status/ID.json. A status that cannot be written
// (a full disk) is returned with `unrecorded` saying why, never thrown: the other jobs go on.
JobStatus finish_job(const std::string& dir, const Job& job, int wait_status, double wall_seconds);

// Starts a worker (`exe sweep-worker DIR`) that runs `jobs` in one process, one after another: the jobs as
// JSON on its stdin, its own output in the first job's log (each job's goes to its own log as it begins),
// "begin ID" and "end STATUS-LINE" lines on `report` (a pipe's write end, its descriptor kWorkerReportFd
// in the worker). Throws std::runtime_error if it cannot be started.
inline constexpr int kWorkerReportFd = 3;
pid_t spawn_worker(const std::string& exe, const std::vector<Job>& jobs, const std::string& dir, int threads,
                   int report, ChildSetup setup = {});

}  // namespace tubeswarm
