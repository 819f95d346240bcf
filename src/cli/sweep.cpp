// tubeswarm sweep: a spec's runs (sweep_plan.hpp) through an executor (local or Slurm), then the tables,
// plots and report (aggregate.hpp). Resumable: a run is kept if its status file says it ended well with the
// same inputs, so the same command again reruns only what failed, stopped or changed.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <csignal>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "base/file_system.hpp"
#include "base/process.hpp"
#include "base/stopwatch.hpp"
#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "engine/controllers/plugin.hpp"
#include "engine/simulation.hpp"
#include "load/scene_error.hpp"
#include "load/scene_loader.hpp"
#include "load/yaml_reader.hpp"  // printable()
#include "run/output.hpp"
#include "run/run.hpp"
#include "sweep/aggregate.hpp"
#include "sweep/executor.hpp"
#include "sweep/sweep_plan.hpp"

namespace tubeswarm::cli {

namespace {

namespace fs = std::filesystem;

constexpr long kCalibrationSteps = 20;      // steps timed to size Slurm tasks
constexpr double kFixedRunSeconds = 0.04;   // [s] a run's load and outputs in a worker (docs/sweeps.md)
constexpr const char* kLockName = ".tubeswarm-sweep";
// What a sweep writes in its folder; anything else there is not ours and the folder is refused.
const std::set<std::string> kSweepNames = {"sweep.json", "runs", "status", "logs", "slurm", "plots", "renders",
                                           "runs.csv", "points.csv", "report.md", kLockName};
const std::set<std::string> kSweepFolders = {"runs", "status", "logs", "slurm", "plots", "renders"};

// The sweep's folder, held by one sweep at a time: a flock on DIR/.tubeswarm-sweep.
class SweepFolder {
 public:
  explicit SweepFolder(const std::string& dir) {
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
      throw SceneError("command line (--out " + dir + ")", "", "is a file: expected a folder for the sweep");
    const std::string flag = "command line (--out " + dir + ")";
    if (const Entry e = entry_at(dir); e == Entry::Link || e == Entry::Other)
      throw SceneError(flag, "", "is " + entry_words(e) + ": expected a real folder for the sweep (it deletes and " +
                                     "writes through no link it did not make)");
    // Each entry is what a sweep makes there, a folder where it keeps folders: a link in its place would
    // have the sweep delete and write in the link's target.
    if (fs::is_directory(dir, ec))
      for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (!kSweepNames.count(name) && name.rfind("sweep.json.tmp.", 0) != 0)
          throw SceneError(flag, "", "the folder holds " + name + ", which no sweep wrote: expected a new folder or an earlier sweep's");
        const Entry is = entry_at(e.path().string()), expected = kSweepFolders.count(name) ? Entry::Folder : Entry::File;
        if (is != expected)
          throw SceneError(flag, "", "the folder holds " + name + " as " + entry_words(is) + ", where a sweep keeps " +
                                         entry_words(expected) + ": move it away or choose another --out");
      }
    fs::create_directories(dir);
    fd_ = ::open((dir + "/" + kLockName).c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot write in " + dir + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
      throw SceneError("command line (--out " + dir + ")", "", "another sweep is running in this folder");
  }
  ~SweepFolder() { ::close(fd_); }
  SweepFolder(const SweepFolder&) = delete;
  SweepFolder& operator=(const SweepFolder&) = delete;

 private:
  int fd_ = -1;
};

Job run_job_of(const SweepSpec& spec, const SweepRun& run, const std::string& dir) {
  Job job{run.id, {"run", spec.scene, "--out", dir + "/runs/" + run.id, "--quiet"}, dir + "/runs/" + run.id, run.inputs};
  for (const std::string& o : run.overrides) job.args.insert(job.args.end(), {"--set", o});
  return job;
}

Job render_job_of(const SweepSpec& spec, const SweepRun& run, const std::string& dir) {
  Job job{"render-" + run.id, {"render", spec.scene, "--out", dir + "/renders/" + run.id, "--quiet"},
          dir + "/renders/" + run.id, digest("render\n" + run.inputs)};
  for (const std::string& o : run.overrides) job.args.insert(job.args.end(), {"--set", o});
  return job;
}

// A bar with done/failed/running and ETA on a terminal; otherwise a line per ended job.
class SweepProgress : public JobProgress {
 public:
  SweepProgress(size_t total, size_t already, bool quiet)
      : total_(total), done_(already), quiet_(quiet), terminal_(!quiet && ::isatty(STDERR_FILENO)) {}
  void started(size_t jobs) override { to_run_ = jobs; }
  void running(size_t jobs) override {
    running_ = jobs;
    draw();
  }
  void ended(const Job& job, const JobStatus& s, bool again) override {
    if (s.exit == 0) ++done_, ++ran_;
    else if (!again) ++failed_;
    if (quiet_) return;
    clear();
    if (s.exit == 0) {
      std::fprintf(stderr, "done   %s in %.2f s%s\n", job.id.c_str(), s.wall_seconds, outcome(job).c_str());
    } else {
      std::fprintf(stderr, "%s %s (exit %d)%s%s\n", again ? "RETRY " : "FAILED", job.id.c_str(), s.exit,
                   s.error.empty() ? "" : ": ", s.error.c_str());
    }
    draw();
  }
  void note(const std::string& line) override {
    if (quiet_) return;
    clear();
    std::fprintf(stderr, "%s\n", line.c_str());
    draw();
  }
  void finish() { clear(); }

 private:
  // ": 4 exits, 0 contacts" from the run's summary.
  static std::string outcome(const Job& job) {
    std::ifstream in(job.out_dir + "/summary.json");
    try {
      const nlohmann::json j = nlohmann::json::parse(in);
      const long contacts = j.at("contacts").at("robot_robot").get<long>() + j.at("contacts").at("robot_wall").get<long>();
      return ": " + std::to_string(j.at("exited").get<long>()) + " exits, " + std::to_string(contacts) + " contacts";
    } catch (const std::exception&) {
      return "";
    }
  }
  void clear() {
    if (terminal_ && drawn_) std::fprintf(stderr, "\r%110s\r", "");
    drawn_ = false;
  }
  void draw() {
    if (!terminal_) return;
    const double fraction = total_ > 0 ? static_cast<double>(done_ + failed_) / static_cast<double>(total_) : 1.0;
    const int filled = static_cast<int>(fraction * kProgressBarWidth);
    const double elapsed = seconds_since(start_);
    const size_t left = to_run_ > ran_ + failed_ ? to_run_ - ran_ - failed_ : 0;
    const std::string eta = ran_ + failed_ > 0 ? duration_text(elapsed / static_cast<double>(ran_ + failed_) * static_cast<double>(left)) : "?";
    std::fprintf(stderr, "\r[%s%s] %zu/%zu done, %zu failed, %zu running, elapsed %s, ETA %s   ",
                 std::string(filled, '#').c_str(), std::string(kProgressBarWidth - filled, '.').c_str(), done_, total_, failed_,
                 running_, duration_text(elapsed).c_str(), eta.c_str());
    drawn_ = true;
  }

  size_t total_, done_, failed_ = 0, running_ = 0, to_run_ = 0, ran_ = 0;
  bool quiet_, terminal_, drawn_ = false;
  Clock::time_point start_ = Clock::now();
};

// Seconds a run of the spec's first point will take: kCalibrationSteps timed in this process, scaled to the
// run's steps, plus the fixed cost of a process. Sizes Slurm tasks to about kTaskSeconds.
double estimate_run_seconds(const SweepSpec& spec, const SweepRun& first) {
  const Scene scene = load_scene(spec.scene, set_overrides(first.overrides));
  State state = initial_state(scene);
  const long steps = std::min(kCalibrationSteps, scene.total_steps());
  const auto start = Clock::now();
  run(scene, state, {}, steps);
  return seconds_since(start) / static_cast<double>(std::max(1L, steps)) * static_cast<double>(scene.total_steps()) +
         kFixedRunSeconds;
}

nlohmann::json manifest(const SweepSpec& spec, const SweepPlan& plan, const SweepOptions& o,
                        const std::vector<RunOutcomeRow>& outcomes, const std::vector<Job>& renders) {
  nlohmann::json points = nlohmann::json::array();
  for (const SweepPoint& p : plan.points) {
    nlohmann::json values = nlohmann::json::object();
    for (const SweepValue& v : p.values) values[v.path] = v.value;
    points.push_back({{"id", p.id}, {"values", values}});
  }
  nlohmann::json runs = nlohmann::json::array();
  for (size_t k = 0; k < plan.runs.size(); ++k) {
    const SweepRun& r = plan.runs[k];
    const std::optional<JobStatus> s = read_status(o.out_dir, r.id);
    nlohmann::json j = {{"id", r.id}, {"point", plan.points[static_cast<size_t>(r.point)].id}, {"repetition", r.repetition},
                        {"seed", r.seed}, {"overrides", r.overrides}, {"inputs", r.inputs},
                        {"status", outcomes[k].status}, {"output", "runs/" + r.id}};
    if (s && s->inputs == r.inputs) {
      j["exit"] = s->exit;
      j["wall_seconds"] = s->wall_seconds;
      j["host"] = s->host;
      if (!s->error.empty()) j["error"] = s->error;
    }
    runs.push_back(j);
  }
  nlohmann::json rendered = nlohmann::json::array();
  for (const Job& r : renders) {
    const std::optional<JobStatus> s = read_status(o.out_dir, r.id);
    rendered.push_back({{"id", r.id}, {"output", fs::relative(r.out_dir, o.out_dir).string()},
                        {"status", job_done(o.out_dir, r) ? "done" : s ? "failed" : "not run"}});
  }
  return {{"tubeswarm_version", TUBESWARM_VERSION},
          {"spec", {{"file", spec.file}, {"digest", plan.spec_digest}, {"text", spec.text}}},
          {"scene", {{"file", spec.scene}, {"digest", plan.scene_digest}}},
          {"parameters", spec.parameters()},
          {"repetitions", spec.repetitions},
          {"seed", spec.seed},
          {"jitter", spec.repetitions > 1 && !spec.unseeded_placements.empty() ? spec.jitter : 0.0},
          {"executor", o.executor},
          {"points", points},
          {"runs", runs},
          {"renders", rendered}};
}

// Each run's outcome from its status file: done (and its summary there), failed, stopped or not run.
// How each job ended: its status file, or what this process saw where that file could not be written.
std::vector<RunOutcomeRow> outcomes_of(const std::vector<Job>& jobs, const std::string& dir,
                                       const std::map<std::string, JobStatus>& unrecorded = {}) {
  std::vector<RunOutcomeRow> rows;
  for (const Job& j : jobs) {
    const auto seen = unrecorded.find(j.id);
    const std::optional<JobStatus> s = seen != unrecorded.end() ? seen->second : read_status(dir, j.id);
    RunOutcomeRow r;
    if (!s || s->inputs != j.inputs) r.status = "not run";
    else if (s->exit == 0 && fs::exists(j.out_dir + "/summary.json")) r.status = "done";
    else if (s->exit > 128 && is_stop_signal(s->exit - 128)) r.status = "stopped";
    else r.status = "failed";
    if (s && s->inputs == j.inputs) {
      r.exit = s->exit;
      r.error = s->exit == 0 ? "" : s->error;
      if (!s->unrecorded.empty()) r.error += (r.error.empty() ? "" : "; ") + std::string("status not recorded: ") + s->unrecorded;
    }
    rows.push_back(r);
  }
  return rows;
}

// DIR/plots/<metric>_vs_<parameter>.png by tools/sweep_plots.py; the names of the files made.
std::vector<std::string> sweep_plots(const std::string& dir, bool quiet) {
  if (!run_python_script("sweep_plots.py", {dir}, quiet)) return {};
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir + "/plots", ec))
    if (e.path().extension() == ".png") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string command_line(const SweepOptions& o) {
  std::string c = "tubeswarm sweep " + o.spec + " --out " + o.out_dir;
  if (o.executor != "local") c += " --executor " + o.executor;
  if (o.render != "none") c += " --render " + o.render;
  return c;
}

}  // namespace

namespace {

// The executor's own checks, before anything is written: --slurm-opt, and Slurm's client commands on PATH.
void check_executor(const SweepOptions& o) {
  refuse_slurm_options(o.slurm_options, o.executor == "slurm" ? fs::absolute(o.out_dir).string() : "");
  if (o.executor == "slurm" && !o.dry_run)
    for (const char* program : {"sbatch", "squeue", "scancel"})
      if (!find_program(program))
        throw SceneError("command line (--executor slurm)", "",
                         std::string(program) + " is not on PATH: run the sweep where Slurm's client commands are "
                         "(a login node), or use --executor local");
}

// --dry-run: the manifest and, for Slurm, its script; nothing written, nothing run.
int dry_run(const SweepSpec& spec, const SweepPlan& plan, const std::vector<Job>& jobs, const SweepOptions& o,
            ExecutorOptions e) {
  std::printf("%s\n", manifest(spec, plan, o, std::vector<RunOutcomeRow>(plan.runs.size(), {"not run", "", 0}), {}).dump(1).c_str());
  if (o.executor == "slurm") {
    // Timing a run steps its controller: a dry run does not run plugin code, so it plans one run a task.
    if (e.runs_per_task == 0)
      e.seconds_per_job = spec.plugin_files.empty() ? estimate_run_seconds(spec, plan.runs.front()) : kTaskSeconds;
    JobProgress none;
    run_slurm(jobs, e, none);
  }
  return 0;
}

// What decides a run's outputs beyond its overrides: the scene's text and the bytes of every plugin it
// loads, so that a library rebuilt between a sweep and its resume runs again.
std::string sweep_inputs(const SweepSpec& spec) {
  std::string inputs = read_yaml_file(spec.scene, "scene file");
  for (const std::string& plugin : spec.plugin_files) {
    std::ifstream in(plugin, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read the plugin library " + plugin + ", which the sweep's runs load");
    inputs += "\nplugin " + plugin + " " + digest(std::string(std::istreambuf_iterator<char>(in), {}));
  }
  return inputs;
}

// What an earlier sweep in this folder left that this plan does not have: gone, so the tables are this plan's.
void forget_other_runs(const std::string& dir, const std::vector<Job>& jobs) {
  std::set<std::string> ids;
  for (const Job& j : jobs) ids.insert(j.id);
  std::error_code ec;
  for (const char* sub : {"runs", "renders"})
    for (const fs::directory_entry& d : fs::directory_iterator(dir + "/" + sub, ec))
      if (!ids.count(d.path().filename().string())) fs::remove_all(d.path());
  for (const fs::directory_entry& d : fs::directory_iterator(dir + "/status", ec)) {
    std::string id = d.path().stem().string();
    if (id.rfind("render-", 0) == 0) id = id.substr(7);
    if (!ids.count(id)) fs::remove(d.path());
  }
}

// Renders of the worst run of each point (--render worst), or of every run (all), as far as not done yet;
// their failures are added to `report`. Returns every render the sweep has, done or not.
std::vector<Job> render_runs(const SweepSpec& spec, const SweepPlan& plan, const std::vector<RunOutcomeRow>& outcomes,
                             const SweepTables& tables, const SweepOptions& o, const ExecutorOptions& e,
                             ExecutionReport& report) {
  std::vector<Job> renders;
  for (size_t k = 0; k < plan.runs.size(); ++k) {
    const bool worst = std::find(tables.worst.begin(), tables.worst.end(), plan.runs[k].id) != tables.worst.end();
    if (outcomes[k].status == "done" && (o.render == "all" || worst)) renders.push_back(render_job_of(spec, plan.runs[k], o.out_dir));
  }
  std::vector<Job> pending;
  for (const Job& r : renders)
    if (!job_done(o.out_dir, r)) pending.push_back(r);
  if (pending.empty()) return renders;
  fs::create_directories(o.out_dir + "/renders");
  if (!o.quiet) std::fprintf(stderr, "rendering %zu runs (--render %s)\n", pending.size(), o.render.c_str());
  SweepProgress render_progress(renders.size(), renders.size() - pending.size(), o.quiet);
  ExecutorOptions render_options = e;
  render_options.runs_per_worker = 0;  // a render takes minutes and loads the renderer: a process each
  if (o.runs_per_task == 0) render_options.runs_per_task = 1;  // a render takes minutes: one a task
  const ExecutionReport r = o.executor == "slurm" ? run_slurm(pending, render_options, render_progress)
                                                  : run_local(pending, render_options, render_progress);
  render_progress.finish();
  report.failed += r.failed;
  for (const std::string& p : r.problems) std::fprintf(stderr, "tubeswarm: %s\n", p.c_str());
  report.problems.insert(report.problems.end(), r.problems.begin(), r.problems.end());  // said; they fail the sweep
  return renders;
}

// Writes runs.csv, points.csv, sweep.json, the plots and report.md. Every table is tried, a full disk or a
// file-size limit failing one leaves the others; each failure is said, and the unwritten ones returned (the
// exit status is then kOutputFailed).
std::vector<std::string> write_sweep_tables(const SweepSpec& spec, const SweepPlan& plan,
                                            const std::vector<RunOutcomeRow>& outcomes, const SweepTables& tables,
                                            const std::vector<Job>& renders, const ExecutionReport& report,
                                            const SweepOptions& o, std::vector<std::string>& plots) {
  std::vector<std::string> unwritten;
  const auto write = [&](const std::string& name, const std::string& text) {
    try {
      write_atomically(o.out_dir + "/" + name, text);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "tubeswarm: %s\n", e.what());
      unwritten.push_back(name);
    }
  };
  if (!report.unrecorded.empty())
    std::fprintf(stderr, "tubeswarm: the status of %zu runs could not be written (%s); the tables show how they "
                 "ended, and the same command again runs them again\n", report.unrecorded.size(),
                 report.unrecorded.begin()->second.unrecorded.c_str());
  write("runs.csv", tables.runs_csv);
  write("points.csv", tables.points_csv);
  write("sweep.json", manifest(spec, plan, o, outcomes, renders).dump(1) + "\n");
  plots = sweep_plots(o.out_dir, o.quiet);
  write("report.md", sweep_report(spec, plan, outcomes, tables, plots, command_line(o)));

  return unwritten;
}

}  // namespace

// A sweep from end to end: plan, folder, runs, renders, tables, summary; each step a call or a few lines.
int run_sweep(SweepOptions o) {
  if (o.out_dir.empty()) throw SceneError("command line (--out)", "", "expected the sweep's folder, got an empty path");
  const SweepSpec spec = load_sweep_spec(o.spec, !o.dry_run);  // a dry run runs nothing, plugin code included
  check_executor(o);
  o.out_dir = fs::absolute(o.out_dir).lexically_normal().string();
  while (o.out_dir.size() > 1 && o.out_dir.back() == '/') o.out_dir.pop_back();
  const SweepPlan plan = plan_sweep(spec, sweep_inputs(spec), TUBESWARM_VERSION);
  std::vector<Job> jobs;
  for (const SweepRun& r : plan.runs) jobs.push_back(run_job_of(spec, r, o.out_dir));

  ExecutorOptions e;
  e.exe = self_path();
  e.dir = o.out_dir;
  e.jobs = o.jobs;
  e.retry = o.retry;
  e.runs_per_task = o.runs_per_task;
  e.slurm_options = o.slurm_options;
  e.squeue_patience_seconds = static_cast<double>(o.slurm_patience);
  e.dry_run = o.dry_run;
  e.owns_job_folders = true;  // the sweep's lock holds runs/ and renders/
  e.runs_per_worker = kRunsPerWorker;  // a process's start spread over many runs

  if (o.dry_run) return dry_run(spec, plan, jobs, o, e);

  const SweepFolder folder(o.out_dir);
  forget_other_runs(o.out_dir, jobs);
  fs::create_directories(o.out_dir + "/runs");

  std::vector<Job> to_run;
  for (const Job& j : jobs)
    if (!job_done(o.out_dir, j)) to_run.push_back(j);
  const size_t kept = jobs.size() - to_run.size();
  write_atomically(o.out_dir + "/sweep.json", manifest(spec, plan, o, outcomes_of(jobs, o.out_dir), {}).dump(1) + "\n");
  if (!o.quiet) {
    std::fprintf(stderr, "%s: %zu points x %ld repetitions = %zu runs; %zu done before, %zu to run (%s)\n",
                 spec.file.c_str(), plan.points.size(), spec.repetitions, jobs.size(), kept, to_run.size(),
                 o.executor == "slurm" ? "on Slurm"
                                           : ("local, " + std::to_string(std::clamp<size_t>(o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency()), 1, std::max<size_t>(1, to_run.size()))) + " at once").c_str());
    if (spec.repetitions > 1 && !spec.unseeded_placements.empty())
      std::fprintf(stderr, "  placements the seed does not move are jittered by up to %g m, so that repetitions differ\n",
                   spec.jitter);
  }

  const auto start = Clock::now();
  SweepProgress progress(jobs.size(), kept, o.quiet);
  ExecutionReport report;
  if (!to_run.empty()) {
    if (o.executor == "slurm" && e.runs_per_task == 0) e.seconds_per_job = estimate_run_seconds(spec, plan.runs.front());
    report = o.executor == "slurm" ? run_slurm(to_run, e, progress) : run_local(to_run, e, progress);
  }
  progress.finish();
  for (const std::string& p : report.problems) std::fprintf(stderr, "tubeswarm: %s\n", p.c_str());

  std::vector<RunOutcomeRow> outcomes = outcomes_of(jobs, o.out_dir, report.unrecorded);
  SweepTables tables = sweep_tables(o.out_dir, spec, plan, outcomes);

  const std::vector<Job> renders = o.render != "none" && stop_signal == 0
                                        ? render_runs(spec, plan, outcomes, tables, o, e, report)
                                        : std::vector<Job>{};

  std::vector<std::string> plots;
  const std::vector<std::string> unwritten = write_sweep_tables(spec, plan, outcomes, tables, renders, report, o, plots);

  size_t done = 0, failed = 0, open = 0;
  for (const RunOutcomeRow& r : outcomes) {
    if (r.status == "done") ++done;
    else if (r.status == "failed") ++failed;
    else ++open;
  }
  if (!o.quiet) {
    for (size_t k = 0; k < plan.runs.size(); ++k)
      if (outcomes[k].status == "failed")
        std::printf("FAILED %s (exit %d): %s\n", plan.runs[k].id.c_str(), outcomes[k].exit, outcomes[k].error.c_str());
    std::printf("%zu of %zu runs done (%zu this time, in %s), %zu failed, %zu not finished; ", done, jobs.size(),
                done - kept, duration_text(seconds_since(start)).c_str(), failed, open);
    if (unwritten.empty())
      std::printf("wrote %s/runs.csv, points.csv, report.md, sweep.json%s\n", o.out_dir.c_str(), plots.empty() ? "" : " and plots/");
    else
      std::printf("could not write %zu of the 4 tables in %s (said above)\n", unwritten.size(), o.out_dir.c_str());
  }
  if (stop_signal != 0) {
    std::fprintf(stderr, "tubeswarm: sweep stopped by %s; %zu runs not finished: the same command again resumes it\n",
                 signal_name(stop_signal).c_str(), open);
    return 128 + stop_signal;
  }
  if (!unwritten.empty()) return kOutputFailed;
  // A problem beyond the runs fails it too: a worker or Slurm task that ended badly after its runs, an earlier
  // call's Slurm job that did not leave, a render left unrun.
  return failed + open > 0 || report.failed > 0 || !report.problems.empty() ? kBatchFailed : 0;
}

namespace {

// Writes all of `line` on `fd` (the executor's pipe): a line cut short would be read as another.
void report_line(int fd, const std::string& line) {
  for (size_t written = 0; written < line.size();) {
    const ssize_t n = ::write(fd, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the executor is gone: the status files still tell
    written += static_cast<size_t>(n);
  }
}

}  // namespace

int run_sweep_worker(const std::string& dir, int threads, int report_fd) {
  const nlohmann::json list = nlohmann::json::parse(std::string(std::istreambuf_iterator<char>(std::cin), {}));
  // The worker's own log, for what it says between and after its runs (a done run's log is deleted).
  const std::string own_log = list.empty() ? std::string() : worker_log_path(dir, job_from(list.front()).id);
  int between = -1;
  for (const nlohmann::json& j : list) {
    if (stop_signal != 0) break;  // the runs not begun stay not run, as in a pool that stops
    const Job job = job_from(j);
    report_line(report_fd, "begin " + job.id + "\n");
    std::fflush(stdout);
    std::cout.flush();
    // Its output in its own log, as a process of its own would have it.
    const std::string log = log_path(dir, job.id);
    check_folder_target(dir + "/logs", "the log folder");  // before each run: never a log through a link
    const int fd = create_new_file(log);
    if (fd < 0) throw std::runtime_error("cannot write " + log + ": " + std::strerror(errno));
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
    std::vector<std::string> args = {self_path()};
    args.insert(args.end(), job.args.begin(), job.args.end());
    args.insert(args.end(), {"--threads", std::to_string(threads)});
    std::vector<const char*> argv;
    for (const std::string& a : args) argv.push_back(a.c_str());
    const Clock::time_point start = Clock::now();
    const int code = run_command_line(static_cast<int>(argv.size()), argv.data());
    std::fflush(stdout);
    std::cout.flush();
    std::cerr.flush();
    const JobStatus s = finish_job(dir, job, W_EXITCODE(code & 0xff, 0), seconds_since(start));
    report_line(report_fd, "end " + status_line(s) + "\n");
    if (between < 0) {
      check_folder_target(dir + "/logs", "the log folder");
      between = create_new_file(own_log);
    }
    if (between >= 0) {
      ::dup2(between, STDOUT_FILENO);
      ::dup2(between, STDERR_FILENO);
    }
    // Plugin code may stay loaded after its run: the runs not begun go to a fresh worker, as alone.
    if (PluginLibrary::loaded_in_this_process()) break;
  }
  return stop_signal != 0 ? 128 + stop_signal : 0;
}

int run_sweep_task(const std::string& dir, int submission, int task) {
  return run_slurm_task(self_path(), dir, submission, task);
}

namespace {

const bool registered_sweep = register_command({6, true, [](CLI::App& app) {
  auto s = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a sweep spec (a grid and random points of scene fields, repetitions with their own seeds) "
               "locally or on Slurm: DIR/sweep.json, DIR/runs/<id>/, DIR/runs.csv, DIR/points.csv, DIR/plots/, "
               "DIR/report.md (docs/sweeps.md). The same command again resumes it; exit status 1 if a run failed or the executor reports a problem (said on stderr)");
  cmd->add_option("spec", s->spec, "Sweep spec (YAML); see docs/sweeps.md")->required();
  cmd->add_option("--out", s->out_dir, "Output folder (created if missing; an earlier sweep's is resumed)")->required();
  cmd->add_option("--executor", s->executor, "local: processes on this machine (default); slurm: a job array")
      ->check(one_of({"local", "slurm"}));
  cmd->add_option("--jobs,-j", s->jobs, "local: runs at once (default: one per core)")->check(whole_number_in(1, 256));
  cmd->add_option("--render", s->render, "none (default), worst: render each point's worst run, all: every run")
      ->check(one_of({"none", "worst", "all"}));
  cmd->add_option("--retry", s->retry, "Run a failed run again up to N times (default 0)")->check(whole_number_in(0, 100));
  cmd->add_option("--runs-per-task", s->runs_per_task,
                  "slurm: runs per array task (default: about a minute's worth, from 20 timed steps)")
      ->check(whole_number_in(1, 100000));
  cmd->add_option("--slurm-opt", s->slurm_options,
                  "slurm: an sbatch option for every task, e.g. partition=short, time=00:30:00, account=lab, mem=2G "
                  "(repeatable)")->type_name("KEY=VALUE");
  add_slurm_patience_flag(*cmd, s->slurm_patience);
  cmd->add_flag("--dry-run", s->dry_run, "Print the manifest (and, for slurm, the sbatch script); run nothing");
  cmd->add_flag("--quiet,-q", s->quiet, "Print only errors");
  return std::pair{cmd, CommandAction([s] { return run_sweep(*s); })};
}});

struct WorkerFlags {
  std::string dir;
  int threads = 1, report_fd = kWorkerReportFd;
};

const bool registered_worker = register_command({8, false, [](CLI::App& app) {
  auto f = std::make_shared<WorkerFlags>();
  CLI::App* cmd = app.add_subcommand("sweep-worker", "Several runs of a sweep in one process (its executor starts it)");
  cmd->group("");
  cmd->add_option("dir", f->dir)->required();
  cmd->add_option("--threads", f->threads)->check(whole_number_in(1, 1024));
  cmd->add_option("--report-fd", f->report_fd)->check(whole_number_in(3, 1 << 20));
  return std::pair{cmd, CommandAction([f] { return run_sweep_worker(f->dir, f->threads, f->report_fd); })};
}});

struct TaskFlags {
  std::string dir;
  int submission = 0, task = 0;
};

const bool registered_task = register_command({7, false, [](CLI::App& app) {
  auto f = std::make_shared<TaskFlags>();
  CLI::App* cmd = app.add_subcommand("sweep-task", "One Slurm array task of a sweep (the sbatch script runs it)");
  cmd->group("");
  cmd->add_option("dir", f->dir)->required();
  cmd->add_option("submission", f->submission)->required()->check(whole_number_in(0, 1 << 20));
  cmd->add_option("task", f->task)->required()->check(whole_number_in(0, 1 << 20));
  return std::pair{cmd, CommandAction([f] { return run_sweep_task(f->dir, f->submission, f->task); })};
}});

}  // namespace

}  // namespace tubeswarm::cli
