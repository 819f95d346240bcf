// The processes tubeswarm starts (its own runs and renders, ffmpeg for videos, python3 for plots, Slurm's
// clients): found on PATH, started by one function so that every child dies with tubeswarm, and waited for,
// with a deadline or passing a stop on, by one other.
#pragma once

#include <csignal>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>
#include <sys/types.h>

namespace tubeswarm {

// The full path of `program` on PATH, if it is there and executable.
std::optional<std::string> find_program(const std::string& program);

// How a child starts: its standard streams (-1: /dev/null; stderr may be the same as stdout), other
// descriptors it gets (from, as), its environment (empty: ours), the signal it gets when tubeswarm dies,
// even by kill -9 (PR_SET_PDEATHSIG: SIGTERM lets a run stop as a stopped run does), and whether it leads a
// process group of its own (then a Ctrl-C at the terminal reaches tubeswarm only).
struct ChildSetup {
  int in = -1, out = -1, err = -1;
  std::vector<std::pair<int, int>> extra;
  std::vector<std::string> environment;
  int death_signal = SIGTERM;
  bool own_process_group = false;
};

// Starts the program at path args[0] with `args`; throws std::runtime_error ("cannot start PROGRAM: why")
// if it cannot be executed. The caller waits for the pid (wait_child).
pid_t start_child(const std::vector<std::string>& args, const ChildSetup& setup);

// Our environment, with each NAME=VALUE of `defaults` added where NAME is not set already.
std::vector<std::string> environment_with_defaults(const std::vector<std::string>& defaults);

struct WaitOptions {
  double deadline_seconds = std::numeric_limits<double>::infinity();  // [s] from the call
  bool pass_on_stop = false;  // a stop signal that comes meanwhile is sent on to the child, once
  rusage* usage = nullptr;    // the child's resource use, once it has ended
};
// The child's wait status once it has ended, or nothing if it is still running at the deadline.
std::optional<int> wait_child(pid_t pid, const WaitOptions& options = {});

// How tubeswarm reports a child's end: its exit status, or 128 + the signal that ended it; and in words
// ("exit status 3", "killed by signal Killed").
int exit_code(int wait_status);
std::string ended_how(int wait_status);

// A program (args[0], looked up on PATH) run to its end with its output captured: Slurm's clients.
struct Captured {
  bool ok = false;       // it started and exited with status 0
  std::string out, err;  // its stdout and stderr; err says why if it could not start
};
Captured capture(const std::vector<std::string>& args);

// `s` as one word of a POSIX shell command line, whatever it holds: in single quotes, each ' written '\''.
// The one quoting for the shell there is (the Slurm job script, the sbatch line --dry-run prints).
std::string shell_quoted(const std::string& s);

}  // namespace tubeswarm
