// The local executor: the one pool of `jobs` processes on this machine, for sweeps and batches alike.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include "base/interrupt.hpp"
#include "base/process.hpp"
#include "base/stopwatch.hpp"
#include "run/output.hpp"
#include "sweep/executor.hpp"

namespace tubeswarm {

namespace {

namespace fs = std::filesystem;
constexpr int kPollMilliseconds = 50;
constexpr double kStopGraceSeconds = 10.0;  // after a stop, before a job that has not stopped is killed
constexpr int kChildProgressFd = 3;         // the descriptor a job writes its progress lines to

struct Running {
  std::vector<size_t> jobs;  // the job, or a worker's runs in the order it runs them
  Clock::time_point start;   // of jobs[ended]
  bool worker = false;       // a sweep-worker, which reports "begin ID" and "end STATUS" lines
  size_t ended = 0;          // a worker: how many of its jobs have ended
  bool begun = false;        // a worker: jobs[ended] has begun
  int progress = -1;         // read end of its progress pipe (job_progress) or of a worker's reports, else -1
  std::string pending;       // a line read in part
};

// A run that an earlier, killed call of this sweep left still writing a job's folder (the sweep's lock says
// no other sweep is here, and owns_job_folders that no one else writes there): asked to stop (SIGTERM),
// killed after the grace, and waited for, so that the job can run again. Only a tubeswarm is stopped: the same executable, by /proc/PID/exe.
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
    while (output_folder_holder(j.out_dir) && stop_signal == 0 && seconds_since(asked) < 2 * kStopGraceSeconds) {
      if (!killed && seconds_since(asked) > kStopGraceSeconds) {
        ::kill(*pid, SIGKILL);
        killed = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(kPollMilliseconds));
    }
  }
}

// Starts job k; with job_progress, its progress pipe's read end is kept in `r`.
pid_t start_job(const Job& job, const ExecutorOptions& o, int threads, Running& r) {
  ChildSetup setup;
  std::vector<std::string> extra_args;
  std::vector<std::string> defaults;
  for (const std::string& name : o.thread_variables) defaults.push_back(name + "=" + std::to_string(threads));
  if (!defaults.empty()) setup.environment = environment_with_defaults(defaults);
  int fds[2] = {-1, -1};
  if (o.job_progress) {
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
    setup.extra = {{fds[1], kChildProgressFd}};
    extra_args = {"--progress-fd", std::to_string(kChildProgressFd)};
  }
  try {
    const pid_t pid = spawn_job(o.exe, job, o.dir, threads, extra_args, setup);
    if (fds[1] >= 0) ::close(fds[1]);
    if (fds[0] >= 0) ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
    r.progress = fds[0];
    return pid;
  } catch (...) {
    for (int fd : fds)
      if (fd >= 0) ::close(fd);
    throw;
  }
}

// Starts a worker for the jobs `r.jobs`; its report pipe's read end is kept in `r`.
pid_t start_worker(const std::vector<Job>& jobs, const ExecutorOptions& o, int threads, Running& r) {
  ChildSetup setup;
  std::vector<std::string> defaults;
  for (const std::string& name : o.thread_variables) defaults.push_back(name + "=" + std::to_string(threads));
  if (!defaults.empty()) setup.environment = environment_with_defaults(defaults);
  std::vector<Job> batch;
  for (size_t k : r.jobs) batch.push_back(jobs[k]);
  int fds[2] = {-1, -1};
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
  try {
    const pid_t pid = spawn_worker(o.exe, batch, o.dir, threads, fds[1], setup);
    ::close(fds[1]);
    ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
    r.progress = fds[0];
    r.worker = true;
    return pid;
  } catch (...) {
    for (int fd : fds) ::close(fd);
    throw;
  }
}

// Reads what a job's pipe holds, each whole line given to `line`.
template <class OnLine>
void read_lines(Running& r, OnLine&& line) {
  if (r.progress < 0) return;
  char buffer[4096];
  for (ssize_t n; (n = ::read(r.progress, buffer, sizeof buffer)) > 0;) {
    r.pending.append(buffer, static_cast<size_t>(n));
    for (size_t end; (end = r.pending.find('\n')) != std::string::npos; r.pending.erase(0, end + 1))
      line(r.pending.substr(0, end));
  }
}

// How many of the `queued` jobs the next worker takes, at most runs_per_worker: with several slots a share of
// what is left per slot, so that the last workers are short and end together; alone, as many as it may.
size_t worker_share(size_t queued, int pool, long runs_per_worker) {
  const size_t share = pool == 1 ? queued : queued / (static_cast<size_t>(pool) * static_cast<size_t>(kWorkersPerSlot));
  return std::clamp<size_t>(share, 1, static_cast<size_t>(runs_per_worker));
}

}  // namespace

// Longer than most: the pool's one loop keeps a job's every way to end (its own exit, a worker's report, a
// worker that died in it) beside the one place that counts and retries it.
ExecutionReport run_local(const std::vector<Job>& jobs, const ExecutorOptions& o, JobProgress& progress) {
  ExecutionReport report;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int pool = std::clamp(o.jobs > 0 ? o.jobs : cores, 1, std::max<int>(1, static_cast<int>(jobs.size())));
  const int threads = o.threads > 0 ? o.threads : std::max(1, cores / pool);  // results do not depend on it
  const bool workers = o.runs_per_worker > 1 && !o.job_progress;
  std::deque<size_t> queue;
  for (size_t k = 0; k < jobs.size(); ++k) queue.push_back(k);
  std::map<size_t, int> attempts;
  std::map<pid_t, Running> running;
  progress.started(jobs.size());
  if (o.owns_job_folders) stop_earlier_runs(jobs, o, progress);
  // A job has ended for this attempt: counted, retried (--retry) or told.
  const auto ended = [&](size_t k, const JobStatus& s) {
    if (!s.unrecorded.empty()) report.unrecorded[jobs[k].id] = s;  // the tables still show how it ended
    else report.unrecorded.erase(jobs[k].id);                       // a later attempt's status is on disk
    const bool again = s.exit != 0 && stop_signal == 0 && attempts[k]++ < o.retry;
    if (again) queue.push_back(k);
    else if (s.exit == 0) ++report.done;
    else ++report.failed;
    progress.ended(jobs[k], s, again);
  };
  const auto read = [&](Running& r) {
    read_lines(r, [&](const std::string& line) {
      if (!r.worker) {  // "t duration"
        std::istringstream in(line);
        double t = 0.0, duration = 0.0;
        if (in >> t >> duration) progress.advanced(jobs[r.jobs.front()], t, duration);
      } else if (line.rfind("begin ", 0) == 0 && r.ended < r.jobs.size()) {
        r.begun = true;
        r.start = Clock::now();
      } else if (line.rfind("end ", 0) == 0 && r.ended < r.jobs.size()) {
        JobStatus s;
        try {
          s = status_from(line.substr(4));
        } catch (const std::exception&) {
          return;  // not a worker's line: its job is settled when the worker exits
        }
        r.begun = false;
        ended(r.jobs[r.ended++], s);
      }
    });
  };
  int passed_on = 0;
  Clock::time_point stop_at;
  while (!running.empty() || (!queue.empty() && stop_signal == 0)) {
    if (stop_signal != 0 && passed_on == 0) {  // each job stops as it would alone
      passed_on = stop_signal;
      stop_at = Clock::now();
      for (const auto& [pid, r] : running) ::kill(pid, passed_on);
    }
    if (passed_on != 0 && seconds_since(stop_at) > kStopGraceSeconds) {  // one that does not stop is killed
      for (const auto& [pid, r] : running) ::kill(pid, SIGKILL);
      stop_at = Clock::now();
    }
    while (stop_signal == 0 && running.size() < static_cast<size_t>(pool) && !queue.empty()) {
      Running r;
      r.start = Clock::now();
      const size_t take = workers ? worker_share(queue.size(), pool, o.runs_per_worker) : 1;
      for (size_t n = 0; n < take; ++n) {
        r.jobs.push_back(queue.front());
        queue.pop_front();
        clear_status(o.dir, jobs[r.jobs.back()].id);
      }
      try {
        const pid_t pid = workers ? start_worker(jobs, o, threads, r) : start_job(jobs[r.jobs.front()], o, threads, r);
        running[pid] = std::move(r);
      } catch (const std::exception& e) {  // its log cannot be made (a full disk): this job fails, the rest go on
        for (size_t n = r.jobs.size(); n-- > 1;) queue.push_front(r.jobs[n]);
        const size_t k = r.jobs.front();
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
    // Wait for progress or report lines, or a while: then look for jobs that ended.
    progress.waiting();
    std::vector<pollfd> fds;
    for (const auto& [pid, r] : running)
      if (r.progress >= 0) fds.push_back({r.progress, POLLIN, 0});
    if (fds.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(kPollMilliseconds));
    else ::poll(fds.data(), fds.size(), kPollMilliseconds);
    for (auto& [pid, r] : running) read(r);
    for (auto it = running.begin(); it != running.end();) {
      const std::optional<int> status = wait_child(it->first, {.deadline_seconds = 0.0});
      if (!status) {
        ++it;
        continue;
      }
      Running r = std::move(it->second);
      it = running.erase(it);
      read(r);
      if (r.progress >= 0) ::close(r.progress);
      // The job it was running when it ended (a crash, a kill), or, if it ended before beginning one, its
      // first: that job ends with the process's own status and the last line of its log, unless the worker
      // had written the job's status before it died (the status was cleared when the job was given to it).
      bool keep_worker_log = false;
      if (r.ended < r.jobs.size() && (r.begun || r.ended == 0 || !r.worker)) {
        const size_t k = r.jobs[r.ended++];
        const std::optional<JobStatus> written = r.worker ? read_status(o.dir, jobs[k].id) : std::nullopt;
        ended(k, written && written->inputs == jobs[k].inputs ? *written
                                                               : finish_job(o.dir, jobs[k], *status, seconds_since(r.start)));
      } else if (r.worker && exit_code(*status) != 0 && stop_signal == 0) {
        // Its runs had ended, then the process ended badly (a crash or a sanitizer's report at exit): never
        // silent. What it said then is in its own log, which is kept.
        report.problems.push_back("a sweep worker ended (" + ended_how(*status) + ") after its runs (" +
                                  jobs[r.jobs.front()].id + " to " + jobs[r.jobs[r.ended - 1]].id +
                                  ") had ended; " + worker_log_path(o.dir, jobs[r.jobs.front()].id) + " says more");
        keep_worker_log = true;
      }
      if (r.worker && !keep_worker_log) {  // the worker's own log (it made it) is deleted unless named above
        std::error_code ignored;
        fs::remove(worker_log_path(o.dir, jobs[r.jobs.front()].id), ignored);
      }
      for (size_t n = r.jobs.size(); n-- > r.ended;) queue.push_front(r.jobs[n]);  // not begun: run by another worker
      progress.running(running.size());
    }
  }
  report.not_run = queue.size();
  report.stopped = stop_signal != 0;
  return report;
}

}  // namespace tubeswarm
