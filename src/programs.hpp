// The programs tubeswarm starts (its own runs, ffmpeg for videos, python3 for plots, Slurm's clients): found
// on PATH, and started by one function so that every child dies with tubeswarm.
#pragma once

#include <csignal>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <sys/types.h>

namespace tubeswarm {

// The full path of `program` on PATH, if it is there and executable.
std::optional<std::string> find_program(const std::string& program);

// How a child starts: its standard streams (-1: /dev/null; stderr may be the same as stdout), other
// descriptors it gets (from, as), its environment (empty: ours) and the signal it gets when tubeswarm
// dies, even by kill -9 (PR_SET_PDEATHSIG): SIGTERM lets a run stop as a stopped run does.
struct ChildSetup {
  int in = -1, out = -1, err = -1;
  std::vector<std::pair<int, int>> extra;
  std::vector<std::string> environment;
  int death_signal = SIGTERM;
};

// Starts the program at path args[0] with `args`; throws std::runtime_error ("cannot start PROGRAM: why")
// if it cannot be executed. The caller waits for the pid.
pid_t start_child(const std::vector<std::string>& args, const ChildSetup& setup);

}  // namespace tubeswarm
