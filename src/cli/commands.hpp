// What the command line's files share: the exit statuses, the stop signal, and the functions one command's
// file offers another (batch and sweep, plots, durations).
#pragma once

#include <csignal>
#include <string>
#include <vector>

#include "base/interrupt.hpp"
#include "sweep/executor.hpp"  // kSqueuePatienceSeconds

namespace tubeswarm::cli {

constexpr int kBadInput = 2;       // exit status for any bad input
constexpr int kRuntimeFault = 3;   // exit status when a robot's state became non-finite
constexpr int kBatchFailed = 1;    // exit status of a batch in which a scene failed
constexpr int kOutputFailed = 4;   // exit status when writing the outputs failed after the work began

using tubeswarm::stop_signal;  // interrupt.hpp

// "42s", "3m 05s", "1h 02m": a duration for progress lines.
std::string duration_text(double seconds);

// This executable's own path (for batch's children) and the folder it is in.
std::string self_path();

// Runs tools/plots.py (installed beside the executable) on run folders "DIR[=LABEL]" into plot_dir.
// Returns false, having said why on stderr, if it could not (no python3, no matplotlib).
bool make_plots(const std::string& plot_dir, const std::vector<std::string>& runs, bool quiet);

struct BatchOptions {
  std::vector<std::string> scenes;
  std::string out_dir;
  int jobs = 0;                             // 0: one per core
  std::vector<std::string> render_args;     // passed to each `tubeswarm render`
  bool quiet = false;
  std::string executor = "local";           // local, or slurm: one array task per scene (executor.hpp)
  std::vector<std::string> slurm_options;   // KEY=VALUE: #SBATCH --KEY=VALUE
  long slurm_patience = kSqueuePatienceSeconds;  // [s] slurm: squeue failing this long ends the following
};

// The folder in DIR of each scene: its file's stem, made unique with _2, _3, ... and kept apart from what
// the batch writes itself (batch.csv) and from names tubeswarm owns; decided before anything runs.
std::vector<std::string> scene_folder_names(const std::vector<std::string>& scenes);

// Renders every scene in its own `tubeswarm render` process, `jobs` at a time; prints progress and a
// table; returns the exit status (0 all succeeded, kBatchFailed if any failed).
int run_batch(const BatchOptions& options);

// Throws the located command-line error of check_slurm_options (sweep/executor.hpp), if there is one.
void refuse_slurm_options(const std::vector<std::string>& options, const std::string& dir);

struct SweepOptions {
  std::string spec, out_dir;
  std::string executor = "local";         // local or slurm
  std::string render = "none";            // none, worst or all
  int jobs = 0;                           // local: runs at once; 0: one per core
  int retry = 0;                          // a failed run runs again up to this many times
  long runs_per_task = 0;                 // slurm: runs per array task; 0: about a minute's worth
  std::vector<std::string> slurm_options; // KEY=VALUE: #SBATCH --KEY=VALUE
  long slurm_patience = kSqueuePatienceSeconds;  // [s] slurm: squeue failing this long ends the following
  bool dry_run = false, quiet = false;
};

// Runs a sweep spec into out_dir (resuming what is there), writes its tables, plots and report; returns
// the exit status (0 every run done, kBatchFailed if any failed or did not finish, 128 + signal if stopped).
int run_sweep(SweepOptions options);

// Parses a command line (argv[0] the program) and runs its command as `main` does, each error turned into its
// exit status: what a sweep's worker calls for each of its runs, one after another in one process.
int run_command_line(int argc, const char* const* argv);

// A sweep's worker (the hidden `tubeswarm sweep-worker DIR`): the runs listed on stdin (job.hpp), one after
// another in this process, each with its log and status file, a line on `report_fd` as each begins and ends.
int run_sweep_worker(const std::string& dir, int threads, int report_fd);

// One array task of a sweep submitted to Slurm (the hidden `tubeswarm sweep-task DIR SUBMISSION TASK`).
int run_sweep_task(const std::string& dir, int submission, int task);

// Runs `script` (installed beside the executable, else in the source tree's tools/) with Debian's python3
// and these arguments; false, having said why on stderr, if it could not.
bool run_python_script(const std::string& script, const std::vector<std::string>& args, bool quiet);

}  // namespace tubeswarm::cli
