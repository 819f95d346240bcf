// The local executor: a pool of `jobs` processes on this machine.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <deque>
#include <filesystem>
#include <map>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include "interrupt.hpp"
#include "output.hpp"
#include "sweep/executor.hpp"

namespace tubeswarm {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr auto kPoll = std::chrono::milliseconds(50);
constexpr double kStopGraceSeconds = 10.0;  // after a stop, before a job that has not stopped is killed

struct Running {
  size_t job;
  Clock::time_point start;
};

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A run that an earlier, killed call of this sweep left still writing a job's folder (the sweep's lock says
// no other sweep is here): asked to stop (SIGTERM), killed after the grace, and waited for, so that the
// job can run again. Only a tubeswarm is stopped: the same executable, by /proc/PID/exe.
void stop_earlier_runs(const std::vector<Job>& jobs, const ExecutorOptions& o, JobProgress& progress) {
  std::error_code ec;
  const fs::path self = fs::canonical(o.exe, ec);
  for (const Job& j : jobs) {
    const std::optional<pid_t> pid = output_folder_holder(j.out_dir);
    if (!pid) continue;
    std::string exe = fs::read_symlink("/proc/" + std::to_string(*pid) + "/exe", ec).string();
    if (exe.size() > 10 && exe.compare(exe.size() - 10, 10, " (deleted)") == 0) exe.resize(exe.size() - 10);  // rebuilt since
    if (exe != self.string()) continue;  // not a tubeswarm: its job fails, saying who holds the folder
    progress.note("stopping run " + j.id + " (pid " + std::to_string(*pid) + "), left running by an earlier call of this sweep");
    ::kill(*pid, SIGTERM);  // (else the job fails, saying the folder is in use)
    const Clock::time_point asked = Clock::now();
    bool killed = false;
    while (output_folder_holder(j.out_dir) && stop_signal == 0 && since(asked) < 2 * kStopGraceSeconds) {
      if (!killed && since(asked) > kStopGraceSeconds) {
        ::kill(*pid, SIGKILL);
        killed = true;
      }
      std::this_thread::sleep_for(kPoll);
    }
  }
}

}  // namespace

ExecutionReport run_local(const std::vector<Job>& jobs, const ExecutorOptions& o, JobProgress& progress) {
  ExecutionReport report;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int pool = std::max(1, o.jobs > 0 ? o.jobs : cores);
  const int threads = std::max(1, cores / pool);  // each run's share of the cores; results do not depend on it
  std::deque<size_t> queue;
  for (size_t k = 0; k < jobs.size(); ++k) queue.push_back(k);
  std::map<size_t, int> attempts;
  std::map<pid_t, Running> running;
  progress.started(jobs.size());
  stop_earlier_runs(jobs, o, progress);
  int passed_on = 0;
  Clock::time_point stop_at;
  while (!running.empty() || (!queue.empty() && stop_signal == 0)) {
    if (stop_signal != 0 && passed_on == 0) {  // each run stops as it would alone
      passed_on = stop_signal;
      stop_at = Clock::now();
      for (const auto& [pid, r] : running) ::kill(pid, passed_on);
    }
    if (passed_on != 0 && since(stop_at) > kStopGraceSeconds) {
      for (const auto& [pid, r] : running) ::kill(pid, SIGKILL);
      stop_at = Clock::now();
    }
    while (stop_signal == 0 && running.size() < static_cast<size_t>(pool) && !queue.empty()) {
      const size_t k = queue.front();
      queue.pop_front();
      clear_status(o.dir, jobs[k].id);
      try {
        running[spawn_job(o.exe, jobs[k], o.dir, threads)] = {k, Clock::now()};
      } catch (const std::exception& e) {  // its log cannot be made (a full disk): this job fails, the rest go on
        JobStatus s;
        s.exit = -1;
        s.inputs = jobs[k].inputs;
        s.error = e.what();
        s.unrecorded = "not started";
        report.unrecorded[jobs[k].id] = s;
        ++report.failed;
        progress.ended(jobs[k], s, false);
      }
      progress.running(running.size());
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(kPoll);
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    const size_t k = it->second.job;
    const JobStatus s = finish_job(o.dir, jobs[k], status, since(it->second.start));
    running.erase(it);
    if (!s.unrecorded.empty()) report.unrecorded[jobs[k].id] = s;  // the tables still show how it ended
    else report.unrecorded.erase(jobs[k].id);                       // a later attempt's status is on disk
    const bool again = s.exit != 0 && stop_signal == 0 && attempts[k]++ < o.retry;
    if (again) queue.push_back(k);
    else if (s.exit == 0) ++report.done;
    else ++report.failed;
    progress.ended(jobs[k], s, again);
    progress.running(running.size());
  }
  report.not_run = queue.size();
  report.stopped = stop_signal != 0;
  return report;
}

}  // namespace tubeswarm
