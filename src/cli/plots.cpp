// The plots are matplotlib's (Debian's python3-matplotlib), drawn by tools/plots.py.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "base/process.hpp"
#include "cli/commands.hpp"

namespace tubeswarm::cli {

namespace fs = std::filesystem;

std::string self_path() {
  std::error_code error;
  const fs::path p = fs::read_symlink("/proc/self/exe", error);
  return error ? std::string("tubeswarm") : p.string();
}

namespace {

// A script beside the executable (the build copies it there), else in the source tree it was built from.
std::string script_path(const std::string& name) {
  const fs::path beside = fs::path(self_path()).parent_path() / name;
  if (fs::exists(beside)) return beside.string();
  return std::string(TUBESWARM_SOURCE_DIR) + "/tools/" + name;
}

// TUBESWARM_PYTHON, else Debian's own python3 (which has python3-matplotlib), else python3 on PATH.
std::string python() {
  if (const char* p = std::getenv("TUBESWARM_PYTHON"); p != nullptr && *p != '\0') return p;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return find_program("python3").value_or("");
}

}  // namespace

bool run_python_script(const std::string& script, const std::vector<std::string>& script_args, bool quiet) {
  (void)quiet;
  const std::string interpreter = python();
  if (interpreter.empty()) {
    std::fprintf(stderr, "tubeswarm: no plots: python3 is not installed (apt-get install python3-matplotlib)\n");
    return false;
  }
  std::vector<std::string> args = {interpreter, script_path(script)};
  args.insert(args.end(), script_args.begin(), script_args.end());
  ChildSetup setup;
  setup.err = STDERR_FILENO;  // its messages are the user's
  pid_t pid = -1;
  try {
    pid = start_child(args, setup);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tubeswarm: no plots: %s\n", e.what());
    return false;
  }
  const int status = *wait_child(pid);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "tubeswarm: no plots: %s %s failed (see its message above)\n", interpreter.c_str(),
                 args[1].c_str());
    return false;
  }
  return true;
}

bool make_plots(const std::string& plot_dir, const std::vector<std::string>& runs, bool quiet) {
  std::vector<std::string> args = {"--out", plot_dir};
  if (quiet) args.push_back("--quiet");  // nor its note of a run without trajectories.h5
  args.insert(args.end(), runs.begin(), runs.end());
  if (!run_python_script("plots.py", args, quiet)) return false;
  // The space-time and lateral plots need trajectories.h5 (tools/plots.py says when a run has none).
  bool trajectories = false;
  for (const std::string& run : runs) trajectories = trajectories || fs::exists(run.substr(0, run.find('=')) + "/trajectories.h5");
  const char* from_trajectories = !trajectories ? "" : runs.size() > 1 ? ", spacetime_LABEL.png, lateral.png" : ", spacetime.png, lateral.png";
  if (!quiet) std::printf("wrote %s/amd%s.png, distances.png, density_error.png, exits.png%s\n", plot_dir.c_str(),
                          runs.size() > 1 ? "_comparison" : "", from_trajectories);
  return true;
}

}  // namespace tubeswarm::cli
