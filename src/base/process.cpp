#include "base/process.hpp"

#include <cerrno>
#include <chrono>
#include <thread>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "base/interrupt.hpp"
#include "base/stopwatch.hpp"

extern char** environ;

namespace tubeswarm {

std::optional<std::string> find_program(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + program;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return std::nullopt;
}

pid_t start_child(const std::vector<std::string>& args, const ChildSetup& setup) {
  // Everything the child needs is made before fork: between fork and exec only async-signal-safe calls.
  std::vector<std::string> copy = args, env = setup.environment;
  std::vector<char*> argv, envp;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  char* const* environment = env.empty() ? environ : envp.data();
  const int null = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  int report[2];  // exec's errno comes back through it; closed on a successful exec
  if (null < 0 || ::pipe2(report, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    if (null >= 0) ::close(null);
    throw std::runtime_error("cannot start " + args[0] + ": " + why);
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (setup.own_process_group) ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, setup.death_signal);
    struct sigaction by_default {};  // an ignored SIGPIPE or SIGXFSZ would be inherited through exec
    by_default.sa_handler = SIG_DFL;
    ::sigaction(SIGPIPE, &by_default, nullptr);
    ::sigaction(SIGXFSZ, &by_default, nullptr);
    if (::getppid() != parent) ::_exit(127);  // tubeswarm died before the line above took effect
    const int in = setup.in >= 0 ? setup.in : null, out = setup.out >= 0 ? setup.out : null,
              err = setup.err >= 0 ? setup.err : null;
    ::dup2(in, STDIN_FILENO);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(err == setup.out && err >= 0 ? STDOUT_FILENO : err, STDERR_FILENO);
    for (const auto& [from, as] : setup.extra) {
      if (from == as) ::fcntl(as, F_SETFD, 0);  // dup2 onto itself keeps close-on-exec: clear it instead
      else ::dup2(from, as);
    }
    ::execve(argv[0], argv.data(), environment);
    const int e = errno;
    [[maybe_unused]] const ssize_t n = ::write(report[1], &e, sizeof e);
    ::_exit(127);
  }
  const int fork_error = errno;
  ::close(report[1]);
  ::close(null);
  if (pid < 0) {
    ::close(report[0]);
    throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(fork_error));
  }
  int exec_error = 0;
  ssize_t n;
  while ((n = ::read(report[0], &exec_error, sizeof exec_error)) < 0 && errno == EINTR) {
  }
  ::close(report[0]);
  if (n == sizeof exec_error) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(exec_error));
  }
  return pid;
}

std::vector<std::string> environment_with_defaults(const std::vector<std::string>& defaults) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) env.emplace_back(*e);
  for (const std::string& d : defaults) {
    const std::string name = d.substr(0, d.find('=') + 1);
    bool set = false;
    for (const std::string& e : env) set = set || e.rfind(name, 0) == 0;
    if (!set) env.push_back(d);
  }
  return env;
}

std::optional<int> wait_child(pid_t pid, const WaitOptions& o) {
  constexpr auto kPoll = std::chrono::milliseconds(10);
  const bool blocking = o.deadline_seconds == std::numeric_limits<double>::infinity();
  const Clock::time_point start = Clock::now();
  bool passed_on = false;
  for (;;) {
    int status = 0;
    const pid_t done = ::wait4(pid, &status, blocking ? 0 : WNOHANG, o.usage);
    if (done == pid) return status;
    if (done < 0 && errno != EINTR) throw std::runtime_error("waiting for process " + std::to_string(pid) + ": " + std::strerror(errno));
    if (o.pass_on_stop && stop_signal != 0 && !passed_on) {  // it stops as it would alone, its outputs marked incomplete
      ::kill(pid, stop_signal);
      passed_on = true;
    }
    if (!blocking) {
      if (seconds_since(start) >= o.deadline_seconds) return std::nullopt;
      std::this_thread::sleep_for(kPoll);
    }
  }
}

int exit_code(int wait_status) {
  return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
}

std::string ended_how(int wait_status) {
  return WIFSIGNALED(wait_status) ? std::string("killed by signal ") + strsignal(WTERMSIG(wait_status))
                                  : "exit status " + std::to_string(exit_code(wait_status));
}

Captured capture(const std::vector<std::string>& args) {
  Captured r;
  const std::optional<std::string> program = find_program(args[0]);
  if (!program) {
    r.err = args[0] + " is not on PATH";
    return r;
  }
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error("cannot make a pipe: " + why);
  }
  std::vector<std::string> with_path = args;
  with_path[0] = *program;
  ChildSetup setup;
  setup.out = out[1];
  setup.err = err[1];
  pid_t pid = -1;
  try {
    pid = start_child(with_path, setup);
  } catch (const std::exception& e) {
    for (int fd : {out[0], out[1], err[0], err[1]}) ::close(fd);
    r.err = e.what();
    return r;
  }
  ::close(out[1]);
  ::close(err[1]);
  // Both streams read as they come, so that neither can fill its pipe while the other is read.
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  std::string* into[2] = {&r.out, &r.err};
  char buffer[4096];
  for (int open = 2; open > 0;) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        into[k]->append(buffer, static_cast<size_t>(n));
        continue;
      }
      ::close(fds[k].fd);
      fds[k].fd = -1;  // poll skips it
      --open;
    }
  }
  for (const pollfd& p : fds)
    if (p.fd >= 0) ::close(p.fd);
  const std::optional<int> status = wait_child(pid);
  r.ok = status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0;
  return r;
}

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace tubeswarm
