// Executors: what runs a sweep's (or a batch's) jobs. `local` keeps the one pool of processes on this machine;
// `slurm` submits a job array to the cluster's scheduler and follows it. Both leave each job's status
// file (job.hpp), retry failed jobs, stop cleanly on SIGINT/SIGTERM and report through JobProgress.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sweep/job.hpp"

namespace tubeswarm {

// [s] how long squeue may fail (a controller restarting) before a sweep stops following its job; the
// default of --slurm-patience.
inline constexpr long kSqueuePatienceSeconds = 300;

struct ExecutorOptions {
  std::string exe;              // tubeswarm itself, which each job runs
  std::string dir;              // the sweep's folder: status/, logs/, slurm/
  int jobs = 0;                 // local: processes at once; 0: one per core
  int retry = 0;                // a failed job runs again up to this many times
  bool job_progress = false;    // local: each job also gets --progress-fd and reports "t duration" lines (renders)
  bool owns_job_folders = false;  // local: the caller's lock covers the jobs' folders (a sweep's does), so a
                                  // tubeswarm still writing one was left by an earlier, killed call and is stopped
  long runs_per_worker = 0;     // local: up to this many run jobs in one worker process (sweep-worker); 0 or 1:
                                // a process per job (renders, a batch's scenes)
  int threads = 0;              // local: each job's --threads; 0: the cores shared among the pool
  std::vector<std::string> thread_variables;  // local: set to each job's share of the cores unless already set
                                              // (LP_NUM_THREADS, for llvmpipe's rasteriser threads)
  long runs_per_task = 0;       // slurm: jobs per array task; 0: about kTaskSeconds' worth
  double seconds_per_job = 0.0; // slurm: the estimate that sizes tasks
  std::vector<std::string> slurm_options;  // KEY=VALUE, each one --KEY=VALUE argument of sbatch
  bool dry_run = false;         // slurm: print the script, submit nothing
  double poll_seconds = 2.0;    // slurm: between looks at squeue
  double squeue_patience_seconds = kSqueuePatienceSeconds;  // slurm: squeue failing this long ends the following
};

inline constexpr double kTaskSeconds = 60.0;  // [s] how long a Slurm array task should last
// A sweep's runs per worker process, at most: enough to spread a process's start over many runs, and few enough
// that a pool's last workers end together (a worker takes at most 1/kWorkersPerSlot of what is left per slot).
inline constexpr long kRunsPerWorker = 25;
inline constexpr long kWorkersPerSlot = 4;

// What an executor tells as it goes (the sweep's progress bar and lines).
class JobProgress {
 public:
  virtual ~JobProgress() = default;
  virtual void started(size_t jobs) { (void)jobs; }
  virtual void running(size_t jobs) { (void)jobs; }
  // How far a running job is: its simulated time t of `duration` (ExecutorOptions::job_progress).
  virtual void advanced(const Job& job, double t, double duration) { (void)job, (void)t, (void)duration; }
  // A job ended; `again` if it will run again (--retry).
  virtual void ended(const Job& job, const JobStatus& status, bool again) { (void)job, (void)status, (void)again; }
  virtual void note(const std::string& line) { (void)line; }
  // Between looks at the jobs (local: every 50 ms), for a display that shows the time.
  virtual void waiting() {}
};

struct ExecutionReport {
  size_t done = 0, failed = 0, not_run = 0;
  bool stopped = false;                // a stop signal ended it early
  std::vector<std::string> problems;   // what went wrong beyond a job's own failure (a task that wrote nothing)
  std::map<std::string, JobStatus> unrecorded;  // by job id: ended, but the status file could not be written
};

// Runs `jobs` (the ones not done yet) and returns when each has ended for good or a stop signal came.
ExecutionReport run_local(const std::vector<Job>& jobs, const ExecutorOptions& options, JobProgress& progress);
// What is wrong with a Slurm request: the flag, its value as given, and what is expected.
struct SlurmRequestProblem {
  std::string flag, value, expected;
};
// Nothing if every --slurm-opt is KEY=VALUE of a long sbatch option tubeswarm leaves to the user, with no
// control character, and `dir` can stand in sbatch's --output; else the first problem (the one check, for
// sweeps and batches alike, before anything is written).
std::optional<SlurmRequestProblem> check_slurm_options(const std::vector<std::string>& options, const std::string& dir);

ExecutionReport run_slurm(const std::vector<Job>& jobs, const ExecutorOptions& options, JobProgress& progress);

// A Slurm array task: the jobs of task `task` of submission `submission` in DIR, one after another
// (`tubeswarm sweep-task`, which the sbatch script runs). Returns the task's exit status.
int run_slurm_task(const std::string& exe, const std::string& dir, int submission, int task);

}  // namespace tubeswarm
