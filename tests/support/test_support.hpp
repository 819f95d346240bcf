// Shared helpers of the tests: scenes written inline, the command line run as a user would, temp files.
#pragma once

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <csignal>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#include <gtest/gtest.h>

#include "load/scene_error.hpp"
#include "load/scene_loader.hpp"

namespace tubeswarm::test {

// A straight open tube along +x from (0, 0), `length` long, symmetric half-width `radius`, with the robots
// given as a YAML placement list.
inline std::string straight_tube_yaml(double length, double radius, const std::string& placement,
                                      const std::string& extra = "") {
  std::ostringstream s;
  s << "tube:\n  curve:\n    - line: {from: [0, 0], to: [" << length << ", 0]}\n  radius: " << radius << "\n"
    << "robots:\n  placement:\n" << placement << extra;
  return s.str();
}

inline Scene scene_from(const std::string& yaml) { return load_scene_text(yaml, "inline.yaml"); }

// The message scene_from refuses `yaml` with, or "" if it loads.
inline std::string scene_refusal(const std::string& yaml) {
  try {
    scene_from(yaml);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

// The index of the edge of a polyline running along +x that spans x (-1 if none does).
inline int edge_under(const std::vector<Vec2>& polyline, double x) {
  for (size_t k = 0; k + 1 < polyline.size(); ++k)
    if (polyline[k].x() <= x && x <= polyline[k + 1].x()) return static_cast<int>(k);
  return -1;
}

// A fresh, empty folder under the system's temp folder.
inline std::filesystem::path temp_dir(const std::string& tag) {
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tubeswarm_" + tag + "_" + std::to_string(rd()) + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// The file's bytes; a file that cannot be read fails the test (a missing output is not an empty one).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ADD_FAILURE() << "cannot read " << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CommandResult {
  int status = -1;     // exit status, or -1 if it did not exit normally
  std::string output;  // stdout and stderr together
};

// Runs a shell command line; its stdout (and whatever it redirects there) is the output.
inline CommandResult run_shell(const std::string& cmd) {
  FILE* p = ::popen(cmd.c_str(), "r");
  CommandResult r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Runs the tubeswarm executable with `args` (already shell-quoted), in folder `dir` if one is given.
inline CommandResult run_tubeswarm_in(const std::string& dir, const std::string& args) {
  return run_shell((dir.empty() ? "" : "cd '" + dir + "' && ") + std::string(TUBESWARM_EXE) + " " + args + " 2>&1");
}

inline CommandResult run_tubeswarm(const std::string& args) { return run_tubeswarm_in("", args); }

// Starts the tubeswarm executable with `args` (not through a shell); returns its pid, or -1.
inline pid_t spawn_tubeswarm(std::vector<std::string> args) {
  args.insert(args.begin(), TUBESWARM_EXE);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  return ::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) == 0 ? pid : -1;
}

// How spawn_tubeswarm starts it beyond its arguments: in folder `cwd`, its stdout and stderr into file
// `output`, and each NAME=VALUE of `environment` in place of ours (each empty: as this process has it).
struct Spawned {
  std::string cwd, output;
  std::vector<std::string> environment;
};

// Starts the tubeswarm executable with `args`, no shell between (any text stays one argument); its pid, or -1.
inline pid_t spawn_tubeswarm(std::vector<std::string> args, const Spawned& how) {
  args.insert(args.begin(), TUBESWARM_EXE);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text = how.environment;
  for (char** e = environ; *e; ++e) {
    const std::string name = std::string(*e).substr(0, std::string(*e).find('='));
    bool replaced = false;
    for (const std::string& kv : how.environment) replaced = replaced || kv.substr(0, kv.find('=')) == name;
    if (!replaced) env_text.emplace_back(*e);
  }
  std::vector<char*> envp;
  for (std::string& kv : env_text) envp.push_back(kv.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  ::posix_spawn_file_actions_init(&actions);
  if (!how.cwd.empty()) ::posix_spawn_file_actions_addchdir_np(&actions, how.cwd.c_str());
  if (!how.output.empty()) {
    ::posix_spawn_file_actions_addopen(&actions, 1, how.output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  pid_t pid = -1;
  const int failed = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  ::posix_spawn_file_actions_destroy(&actions);
  return failed == 0 ? pid : -1;
}

// Waits up to `seconds` for `pid` to end; then its exit status (128 + signal if a signal killed it), or -1
// if it had not ended (it is killed then, so no test leaves a process behind).
inline int wait_exit(pid_t pid, double seconds) {
  int status = 0;
  for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    ::usleep(10'000);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

// Kills and reaps child `pid` at the end of its scope if it is still there: a test that fails an assertion
// midway leaves no process running into the next test. One the test has reaped itself is left alone.
struct KillOnExit {
  pid_t pid;
  ~KillOnExit() {
    siginfo_t info{};
    if (pid <= 0 || ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0) return;  // reaped
    if (info.si_pid == 0) ::kill(pid, SIGKILL);  // still running
    ::waitpid(pid, nullptr, 0);
  }
};

// Whether process `pid` is still running (a zombie waiting for its parent to reap it is not).
inline bool process_alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return !stat.empty() && stat.find(") Z") == std::string::npos;
}

// The CPU time process `pid` has used so far, from /proc/PID/stat (utime + stime): an event a test can wait
// on when the work it means to interrupt prints nothing (a placement of a million robots, bench's steps).
inline double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t close = stat.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(stat.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int k = 3; k <= 15 && fields >> field; ++k) {  // fields 14 and 15 (1-based), after state (3)
    if (k == 14) utime = std::stoull(field);
    if (k == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// The children of process `pid` (every thread's), from /proc.
inline std::vector<pid_t> children(pid_t pid) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    std::ifstream in(task.path() / "children");
    for (long child; in >> child;) out.push_back(static_cast<pid_t>(child));
  }
  return out;
}

// Whether process `pid` is blocked in system call `number` now (/proc/PID/syscall's first field), e.g.
// SYS_openat for an open() of a FIFO that no writer opens.
inline bool in_system_call(pid_t pid, long number) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/syscall");
  long current = -2;
  return in >> current && current == number;
}

// Waits for an event the test can see (a file, its content, a process state): `happened` is checked until it
// holds or `seconds` pass. The test goes on only on the event; the result says which event did not come, and
// `watched` (a pid, if given) ending first fails it at once with its exit status, instead of at the deadline.
// The 5 ms between checks is the poll's period, not a guess at how long anything takes.
template <class Condition>
::testing::AssertionResult await(Condition happened, const std::string& what, double seconds, pid_t watched = -1) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    if (happened()) return ::testing::AssertionSuccess();
    if (watched > 0) {
      // Peeked at, not reaped (WNOWAIT): the test's own wait for the process still gets its status.
      siginfo_t info{};
      if (::waitid(P_PID, static_cast<id_t>(watched), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == watched) {
        if (happened()) return ::testing::AssertionSuccess();  // the event and the end came together
        return ::testing::AssertionFailure()
               << "the process ended (" << (info.si_code == CLD_EXITED ? "exit " : "signal ") << info.si_status
               << ") before " << what;
      }
    }
    if (std::chrono::steady_clock::now() >= deadline)
      return ::testing::AssertionFailure() << what << " did not happen within " << seconds << " s";
    ::usleep(5'000);
  }
}

// Runs the tubeswarm executable with `args` as spawn_tubeswarm does (`how.output` must name a file), for at
// most `seconds` (then killed: status -1); its exit status and what it printed.
inline CommandResult run_tubeswarm_args(const std::vector<std::string>& args, const Spawned& how, double seconds = 300) {
  CommandResult r;
  const pid_t pid = spawn_tubeswarm(args, how);
  if (pid <= 0) return r;
  r.status = wait_exit(pid, seconds);
  std::ifstream in(how.output, std::ios::binary);
  r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

inline std::string source_path(const std::string& relative) {
  return std::string(TUBESWARM_SOURCE_DIR) + "/" + relative;
}

}  // namespace tubeswarm::test
