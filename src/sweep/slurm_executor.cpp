// The Slurm executor: a job array of the cluster's own scheduler (sbatch, squeue, scancel), one array task
// per chunk of jobs, each task `tubeswarm sweep-task DIR SUBMISSION TASK`. The sweep's folder must be on a
// file system every node sees at the same path: the tasks write their runs and status files into it.
#include <algorithm>
#include <charconv>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "base/file_system.hpp"
#include "base/interrupt.hpp"
#include "base/process.hpp"
#include "base/stopwatch.hpp"
#include "sweep/executor.hpp"

namespace tubeswarm {

namespace {

namespace fs = std::filesystem;

constexpr long kMaxArrayTasks = 1000;        // when scontrol does not tell the cluster's MaxArraySize (1001 by default)
constexpr double kCancelWaitSeconds = 60.0;  // after scancel, for the tasks to leave
constexpr double kListingGraceSeconds = 30.0;    // a job squeue does not list yet, after sbatch
const std::set<std::string> kEndedStates = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL",
                                            "OUT_OF_MEMORY", "PREEMPTED", "BOOT_FAIL", "DEADLINE", "REVOKED"};

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

std::string submission_file(const std::string& dir, int n) { return dir + "/slurm/submission-" + std::to_string(n) + ".json"; }

// The next free submission number in DIR/slurm.
int next_submission(const std::string& dir) {
  int n = 0;
  while (fs::exists(submission_file(dir, n))) ++n;
  return n;
}

// The job script: fixed text and the task's command, each word of it shell-quoted. Nothing the user wrote
// stands on a line of its own: the sbatch options, the folder among them, go on sbatch's command line
// (sbatch_arguments), one argument each, where no newline or space in them can start another option.
std::string sbatch_script(const ExecutorOptions& o, int submission, size_t tasks) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# tubeswarm: submission " << submission << " of a sweep (" << tasks << " array tasks; its sbatch options are\n"
    << "# on sbatch's command line). Task K runs the jobs listed under tasks[K] in slurm/submission-" << submission
    << ".json, one after another.\n"
    << "exec " << shell_quoted(o.exe) << " sweep-task " << shell_quoted(o.dir) << " " << submission
    << " \"$SLURM_ARRAY_TASK_ID\"\n";
  return s.str();
}

// sbatch's command line for the script: the array, the task logs, the defaults unless --slurm-opt gives them,
// then every --slurm-opt as one --KEY=VALUE argument (check_slurm_options has checked them).
std::vector<std::string> sbatch_arguments(const ExecutorOptions& o, size_t tasks, const std::string& script_path) {
  std::vector<std::string> a = {"sbatch", "--parsable", "--array=0-" + std::to_string(tasks - 1),
                                "--output=" + o.dir + "/slurm/task-%A_%a.out"};
  for (const char* line : {"job-name=tubeswarm", "ntasks=1", "cpus-per-task=1"}) {
    const std::string key = std::string(line).substr(0, std::string(line).find('='));
    bool given = false;
    for (const std::string& kv : o.slurm_options) given = given || kv.substr(0, kv.find('=')) == key;
    if (!given) a.push_back(std::string("--") + line);
  }
  for (const std::string& kv : o.slurm_options) a.push_back("--" + kv);
  a.push_back(script_path);
  return a;
}

}  // namespace

std::optional<SlurmRequestProblem> check_slurm_options(const std::vector<std::string>& options, const std::string& dir) {
  for (const std::string& kv : options) {
    const size_t eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    const bool ok = !key.empty() && key.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") == std::string::npos &&
                    key.front() != '-' && key != "array" && key != "output" && key != "error" && key != "parsable" &&
                    key != "wrap" && std::none_of(kv.begin(), kv.end(), [](char c) { return std::iscntrl(static_cast<unsigned char>(c)); });
    if (!ok)
      return SlurmRequestProblem{"--slurm-opt", kv,
                                 "expected KEY=VALUE for one of sbatch's long options, such as partition=short, "
                                 "time=00:30:00, account=lab or mem=2G, with no control character (array, output, "
                                 "error, parsable and wrap are tubeswarm's own)"};
  }
  // The folder is a file name pattern on sbatch's --output: % would start one of its patterns.
  if (std::any_of(dir.begin(), dir.end(), [](char c) { return std::iscntrl(static_cast<unsigned char>(c)) || c == '%'; }))
    return SlurmRequestProblem{"--out", dir,
                               "expected a folder name without control characters or % for --executor slurm (sbatch "
                               "reads % in its --output file names as a pattern)"};
  return std::nullopt;
}

namespace {

// squeue's view of an array: each task's state, by task number (none for a task Slurm has forgotten, long
// ended); nullopt if squeue failed for another reason than not knowing the job (the error in `error`).
std::optional<std::map<int, std::string>> task_states(const std::string& job_id, std::string& error) {
  std::map<int, std::string> states;
  const Captured r = capture({"squeue", "-h", "-r", "-j", job_id, "--states=all", "-o", "%K %T"});
  if (!r.ok) {
    if (r.err.find("Invalid job id") != std::string::npos) return states;
    error = trimmed(r.err);
    return std::nullopt;
  }
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string task, state;
    if (!(fields >> task >> state)) continue;
    if (task.empty() || task.find_first_not_of("0123456789") != std::string::npos) continue;  // "N/A": the array's pending rest
    int number = 0;
    if (std::from_chars(task.data(), task.data() + task.size(), number).ec != std::errc()) continue;  // not one of ours
    states[number] = state;
  }
  return states;
}

// slurm/submission-N.job: the Slurm job id of submission N, written as soon as sbatch answers.
std::string job_id_file(const std::string& dir, int n) { return dir + "/slurm/submission-" + std::to_string(n) + ".job"; }

// The Slurm jobs that an earlier, killed call of this sweep left on the cluster (the sweep's lock says no
// other call is following them): cancelled, and waited for until they leave, so that no run is run twice
// at once and the runs they finished are kept. Returns what could not be made sure of.
std::vector<std::string> cancel_earlier_jobs(const ExecutorOptions& o, JobProgress& progress) {
  std::vector<std::string> problems;
  for (int n = 0; fs::exists(submission_file(o.dir, n)); ++n) {
    std::ifstream in(job_id_file(o.dir, n));
    std::string job_id;
    if (!(in >> job_id) || job_id.find_first_not_of("0123456789") != std::string::npos) continue;
    const auto live = [&] {
      std::string error;
      const auto states = task_states(job_id, error);
      if (!states) return true;  // squeue failed: not known to have ended
      for (const auto& [task, state] : *states)
        if (!kEndedStates.count(state)) return true;
      return false;
    };
    if (!live()) continue;
    progress.note("cancelling Slurm job " + job_id + ", left running by an earlier call of this sweep");
    capture({"scancel", job_id});
    const Clock::time_point asked = Clock::now();
    while (live() && stop_signal == 0 && seconds_since(asked) < kCancelWaitSeconds)
      std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(1000 * o.poll_seconds)));
    if (live())
      problems.push_back("Slurm job " + job_id + " of an earlier call of this sweep did not leave within " +
                         std::to_string(static_cast<int>(kCancelWaitSeconds)) + " s of scancel: its runs may run twice");
  }
  return problems;
}

// How many tasks an array may have on this cluster: its MaxArraySize N allows task numbers 0..N-1
// (`scontrol show config`); kMaxArrayTasks when scontrol cannot say.
long max_array_tasks() {
  const Captured r = capture({"scontrol", "show", "config"});
  std::istringstream in(r.ok ? r.out : "");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MaxArraySize", 0) != 0 || line.find('=') == std::string::npos) continue;
    std::string value = line.substr(line.find('=') + 1);
    value.erase(0, value.find_first_not_of(' '));
    value = trimmed(value);
    long n = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
    if (ec == std::errc() && end == value.data() + value.size() && n > 0) return n;
  }
  return kMaxArrayTasks;
}

// The jobs in chunks of about kTaskSeconds each (or runs_per_task), and no more than `max_tasks` tasks: past
// that, more jobs to a task, all in one array.
std::vector<std::vector<Job>> array_tasks(const std::vector<Job>& jobs, const ExecutorOptions& o, long max_tasks,
                                          long& per_task) {
  per_task = o.runs_per_task > 0 ? o.runs_per_task
                                 : std::max(1L, static_cast<long>(kTaskSeconds / std::max(o.seconds_per_job, 1e-3)));
  per_task = std::max(per_task, (static_cast<long>(jobs.size()) + max_tasks - 1) / max_tasks);
  std::vector<std::vector<Job>> tasks;
  for (size_t k = 0; k < jobs.size(); k += static_cast<size_t>(per_task))
    tasks.emplace_back(jobs.begin() + static_cast<long>(k),
                       jobs.begin() + static_cast<long>(std::min(jobs.size(), k + static_cast<size_t>(per_task))));
  return tasks;
}

// Once every task has ended: each job done, failed with a status, or never run by a task that ended (its
// status then says so); a task that ended badly without finishing any run is a problem of the report.
// Returns the jobs to run again (--retry).
std::vector<Job> collect_ended(const std::vector<std::vector<Job>>& tasks, const std::map<int, std::string>& states,
                               const std::string& job_id, const ExecutorOptions& o, std::map<std::string, int>& attempts,
                               JobProgress& progress, ExecutionReport& report) {
  std::vector<Job> retry;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const auto it = states.find(static_cast<int>(t));
    const std::string state = it == states.end() ? "ENDED" : it->second;
    for (const Job& j : tasks[t]) {
      const std::optional<JobStatus> s = read_status(o.dir, j.id);
      if (s && s->exit == 0) {
        ++report.done;
        continue;
      }
      if (!s) {
        JobStatus lost;
        lost.exit = -1;
        lost.inputs = j.inputs;
        lost.error = "array task " + job_id + "_" + std::to_string(t) + " ended (" + state +
                     ") before this run finished; its log: " + o.dir + "/slurm/task-" + job_id + "_" +
                     std::to_string(t) + ".out";
        write_status(o.dir, j.id, lost);  // the table shows why it did not finish
        const bool again = stop_signal == 0 && attempts[j.id] < o.retry;
        progress.ended(j, lost, again);
      }
      if (stop_signal == 0 && attempts[j.id]++ < o.retry) retry.push_back(j);
      else ++report.failed;
    }
    if (state != "COMPLETED" && state != "ENDED") {
      bool wrote = false, all_done = true;
      for (const Job& j : tasks[t]) {
        const std::optional<JobStatus> s = read_status(o.dir, j.id);
        wrote = wrote || s.has_value();
        all_done = all_done && s && s->exit == 0;
      }
      const std::string task = "array task " + job_id + "_" + std::to_string(t) + " ended " + state;
      const std::string log = o.dir + "/slurm/task-" + job_id + "_" + std::to_string(t) + ".out";
      if (!wrote)
        report.problems.push_back(task + " without finishing a run: if it was not cancelled, check that " + o.dir +
                                  " is on a file system every node shares (" + log + " says more)");
      else if (all_done && stop_signal == 0)  // its runs ended well, then the task did not: never silent
        report.problems.push_back(task + " after its runs had finished; " + log + " says why");
    }
  }
  return retry;
}

// Writes the submission's description (slurm/submission-N.json: its tasks' jobs and sbatch's command line,
// which the script alone no longer holds) and its script, submits it, and keeps its job id for a resume
// after a kill -9. Returns the job id.
std::string submit(const std::vector<std::vector<Job>>& tasks, const std::vector<Job>& jobs, int submission,
                   const std::string& script, const std::string& script_path, const std::vector<std::string>& sbatch,
                   const ExecutorOptions& o, JobProgress& progress, ExecutionReport& report) {
  nlohmann::json description = {{"submission", submission}, {"sbatch", sbatch}, {"tasks", nlohmann::json::array()}};
  for (const auto& t : tasks) {
    nlohmann::json list = nlohmann::json::array();
    for (const Job& j : t) list.push_back(job_json(j));
    description["tasks"].push_back(list);
  }
  fs::create_directories(o.dir + "/slurm");
  write_atomically(submission_file(o.dir, submission), description.dump(1) + "\n");
  write_atomically(script_path, script);
  for (const Job& j : jobs) clear_status(o.dir, j.id);

  const Captured submitted = capture(sbatch);
  if (!submitted.ok)
    throw std::runtime_error("sbatch refused " + script_path + ": " + trimmed(submitted.err.empty() ? submitted.out : submitted.err));
  const std::string job_id = trimmed(submitted.out.substr(0, submitted.out.find(';')));  // "ID;cluster" on federations
  try {
    write_atomically(job_id_file(o.dir, submission), job_id + "\n");  // for a resume after a kill -9
  } catch (const std::exception& e) {  // the job runs on: follow it, but a resume cannot find it
    report.problems.push_back(std::string(e.what()) + ": a resume after a kill -9 would not find Slurm job " + job_id);
  }
  progress.note("submitted Slurm job " + job_id + ": " + std::to_string(jobs.size()) + " runs in " +
                std::to_string(tasks.size()) + " array tasks (squeue -j " + job_id + ")");
  return job_id;
}

}  // namespace

// Longer than most: the following loop keeps its ways to end (every task ended, squeue failing for longer than
// --slurm-patience, a stop whose scancel did not take) beside the one poll of squeue that decides them.
ExecutionReport run_slurm(const std::vector<Job>& all, const ExecutorOptions& o, JobProgress& progress) {
  ExecutionReport report;
  std::vector<Job> jobs = all;
  std::map<std::string, int> attempts;
  progress.started(jobs.size());
  if (!o.dry_run) {
    report.problems = cancel_earlier_jobs(o, progress);
    const auto finished = [&](const Job& j) { return job_done(o.dir, j); };  // by the cancelled job, meanwhile
    report.done += static_cast<size_t>(std::count_if(jobs.begin(), jobs.end(), finished));
    jobs.erase(std::remove_if(jobs.begin(), jobs.end(), finished), jobs.end());
  }
  const long max_tasks = jobs.empty() ? kMaxArrayTasks : max_array_tasks();
  while (!jobs.empty() && stop_signal == 0) {
    long per_task = 0;
    const std::vector<std::vector<Job>> tasks = array_tasks(jobs, o, max_tasks, per_task);

    const int submission = o.dry_run ? 0 : next_submission(o.dir);
    const std::string script = sbatch_script(o, submission, tasks.size());
    const std::string script_path = o.dir + "/slurm/submission-" + std::to_string(submission) + ".sbatch";
    const std::vector<std::string> sbatch = sbatch_arguments(o, tasks.size(), script_path);
    if (o.dry_run) {
      std::cout << "# " << jobs.size() << " runs in " << tasks.size() << " array tasks of at most " << per_task
                << " (not submitted: --dry-run)\n#";
      for (const std::string& a : sbatch) std::cout << " " << shell_quoted(a);
      std::cout << "\n" << script;
      report.not_run = jobs.size();
      return report;
    }
    const std::string job_id = submit(tasks, jobs, submission, script, script_path, sbatch, o, progress, report);

    // Follow it: each job's status file as it appears, each task's state from squeue.
    std::set<std::string> reported;
    const Clock::time_point submitted_at = Clock::now();
    Clock::time_point last_answer = submitted_at;
    bool cancelled = false;
    Captured cancel;
    Clock::time_point cancelled_at;
    for (;;) {
      if (stop_signal != 0 && !cancelled) {
        cancel = capture({"scancel", job_id});  // a stopped sweep leaves nothing running on the cluster
        cancelled = true;
        cancelled_at = Clock::now();
        if (!cancel.ok)
          report.problems.push_back("scancel " + job_id + " failed (" + trimmed(cancel.err) + "): Slurm job " + job_id +
                                    " may still be running");
      }
      std::string squeue_error;
      const std::optional<std::map<int, std::string>> seen = task_states(job_id, squeue_error);
      if (!seen && cancelled) {  // stopped: squeue cannot confirm the end, and a stop does not wait for it
        if (cancel.ok)
          report.problems.push_back("Slurm job " + job_id + " was cancelled, but squeue fails (" + squeue_error +
                                    "), so its end is not confirmed");
        report.not_run += jobs.size() - reported.size();
        jobs.clear();
        break;
      }
      if (!seen) {  // the controller may be restarting: keep asking, for a while
        if (seconds_since(last_answer) > o.squeue_patience_seconds) {
          report.problems.push_back("squeue has failed for more than " +
                                    std::to_string(std::lround(o.squeue_patience_seconds)) + " s (" + squeue_error +
                                    "); Slurm job " + job_id + " may still be running: "
                                    "run the same command again later to collect and resume it");
          jobs.clear();
          break;
        }
        // In short steps, so that a stop signal is acted on at once.
        for (double slept = 0.0; slept < o.poll_seconds && stop_signal == 0; slept += 0.1)
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      last_answer = Clock::now();
      const std::map<int, std::string>& states = *seen;
      size_t running = 0;
      bool all_ended = true;
      for (size_t t = 0; t < tasks.size(); ++t) {
        const auto it = states.find(static_cast<int>(t));
        if (it == states.end()) continue;  // forgotten by Slurm: ended long ago
        if (it->second == "RUNNING") ++running;
        all_ended = all_ended && kEndedStates.count(it->second) != 0;
      }
      for (const auto& t : tasks)
        for (const Job& j : t)
          if (!reported.count(j.id))
            if (const std::optional<JobStatus> s = read_status(o.dir, j.id)) {
              reported.insert(j.id);
              const bool again = s->exit != 0 && attempts[j.id] < o.retry;
              progress.ended(j, *s, again);
            }
      progress.running(running);
      // A job not yet listed right after sbatch is not one that ended.
      if (states.empty() && seconds_since(submitted_at) < kListingGraceSeconds) all_ended = false;
      if (all_ended) {
        jobs = collect_ended(tasks, states, job_id, o, attempts, progress, report);
        break;
      }
      if (cancelled && seconds_since(cancelled_at) > kCancelWaitSeconds) {
        report.problems.push_back("Slurm job " + job_id + " did not end within " +
                                  std::to_string(static_cast<int>(kCancelWaitSeconds)) + " s of scancel");
        report.not_run += jobs.size() - reported.size();
        jobs.clear();
        break;
      }
      // Sleep in short steps, so that a stop signal is acted on at once.
      for (double slept = 0.0; slept < o.poll_seconds && (stop_signal == 0 || cancelled); slept += 0.1)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  report.not_run += jobs.size();
  report.stopped = stop_signal != 0;
  return report;
}

namespace {

// A line per ended run in the task's output (slurm/task-JOB_TASK.out).
class TaskLines : public JobProgress {
 public:
  void ended(const Job& job, const JobStatus& s, bool) override {
    std::printf("%s: exit %d in %.2f s%s%s\n", job.id.c_str(), s.exit, s.wall_seconds, s.error.empty() ? "" : ": ",
                s.error.c_str());
    if (!s.unrecorded.empty())  // the sweep then sees it as not run, and says which task's output tells why
      std::printf("%s: its status could not be written: %s\n", job.id.c_str(), s.unrecorded.c_str());
    std::fflush(stdout);
  }
};

}  // namespace

int run_slurm_task(const std::string& exe, const std::string& dir, int submission, int task) {
  // The folder must be writable from this node: say so plainly if it is not.
  try {
    const std::string probe = dir + "/status/.probe." + std::to_string(::getpid());
    fs::create_directories(dir + "/status");
    write_atomically(probe, "");
    fs::remove(probe);
  } catch (const std::exception& e) {
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    std::fprintf(stderr,
                 "tubeswarm sweep-task: cannot write in %s from node %s (%s): the sweep's folder must be on a file "
                 "system that every node shares, at the same path\n", dir.c_str(), host, e.what());
    return 1;
  }
  std::ifstream in(submission_file(dir, submission));
  if (!in) {
    std::fprintf(stderr, "tubeswarm sweep-task: no %s: the sweep's folder must be on a file system that every node "
                 "shares, at the same path\n", submission_file(dir, submission).c_str());
    return 1;
  }
  const nlohmann::json description = nlohmann::json::parse(in);
  const nlohmann::json& tasks = description.at("tasks");
  if (task < 0 || static_cast<size_t>(task) >= tasks.size()) {
    std::fprintf(stderr, "tubeswarm sweep-task: submission %d has %zu tasks, not %d\n", submission, tasks.size(), task);
    return 1;
  }
  int threads = 1;
  if (const char* cpus = std::getenv("SLURM_CPUS_PER_TASK")) threads = std::max(1, std::atoi(cpus));
  std::vector<Job> jobs;
  for (const nlohmann::json& j : tasks[static_cast<size_t>(task)]) jobs.push_back(job_from(j));
  // The task's runs through a pool of one: a sweep's runs in workers of several runs each (a run that
  // crashes one loses none of the others), a batch's renders a process each.
  ExecutorOptions o;
  o.exe = exe;
  o.dir = dir;
  o.jobs = 1;
  o.threads = threads;
  const bool runs = std::all_of(jobs.begin(), jobs.end(), [](const Job& j) { return !j.args.empty() && j.args[0] == "run"; });
  o.runs_per_worker = runs ? kRunsPerWorker : 0;
  TaskLines lines;
  const ExecutionReport r = run_local(jobs, o, lines);
  for (const std::string& p : r.problems) std::fprintf(stderr, "tubeswarm sweep-task: %s\n", p.c_str());
  if (r.stopped) return 128 + stop_signal;
  return r.failed == 0 && r.unrecorded.empty() && r.problems.empty() ? 0 : 1;  // a problem ends the task FAILED
}

}  // namespace tubeswarm
