#include "programs.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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
    for (const auto& [from, as] : setup.extra) ::dup2(from, as);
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

}  // namespace tubeswarm
