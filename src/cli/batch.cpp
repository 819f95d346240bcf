// tubeswarm batch: every scene rendered by a `tubeswarm render` process of its own, so that a scene that
// fails (bad input, a fault, a crash) cannot stop the others.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "file_system.hpp"
#include "output.hpp"
#include "programs.hpp"
#include "sweep/executor.hpp"
#include "sweep/sweep_plan.hpp"

extern char** environ;

namespace tubeswarm::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kChildProgressFd = 3;     // the descriptor a child writes its progress to
constexpr int kPollMilliseconds = 200;
constexpr int kBarWidth = 30;           // [characters] of the progress bar
constexpr double kStopGraceSeconds = 10.0;  // after a stop signal, before a render that has not stopped is killed

struct Job {
  std::string scene, name, dir, log;
  pid_t pid = -1;
  int progress = -1;      // read end of the child's progress pipe
  std::string pending;    // a progress line read in part
  double t = 0.0, duration = 0.0;
  bool finished = false;
  int status = 0;         // exit status; 128 + signal if killed
  Clock::time_point start;
  double wall = 0.0;      // [s]
  std::string error;      // the last line the child printed on stderr, if it failed
};

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }


// The environment of a child: ours, with llvmpipe's rasteriser threads shared out among the jobs.
std::vector<std::string> child_environment(int threads) {
  std::vector<std::string> env;
  bool has_lp = false;
  for (char** e = environ; *e != nullptr; ++e) {
    env.emplace_back(*e);
    has_lp = has_lp || env.back().rfind("LP_NUM_THREADS=", 0) == 0;
  }
  if (!has_lp) env.push_back("LP_NUM_THREADS=" + std::to_string(threads));
  return env;
}

void launch(Job& job, const BatchOptions& o, int threads) {
  prepare_output_dir(job.dir);  // for its log; the render takes the folder over
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
  std::vector<std::string> args = {self_path(), "render", job.scene, "--out", job.dir, "--quiet",
                                   "--progress-fd", std::to_string(kChildProgressFd),
                                   "--threads", std::to_string(threads)};
  args.insert(args.end(), o.render_args.begin(), o.render_args.end());
  const int log = create_new_file(job.log);  // whatever stood at the name, a link included, replaced
  if (log < 0) {
    const std::string why = std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error("cannot write " + job.log + ": " + why);
  }
  ChildSetup setup;
  setup.err = log;
  setup.extra = {{fds[1], kChildProgressFd}};
  setup.environment = child_environment(threads);
  try {
    job.pid = start_child(args, setup);  // SIGTERM if the batch dies: the render stops as a stopped one does
  } catch (...) {
    for (int fd : {fds[0], fds[1], log}) ::close(fd);
    throw;
  }
  ::close(fds[1]);
  ::close(log);
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  job.progress = fds[0];
  job.start = Clock::now();
}

void read_progress(Job& job) {
  char buffer[512];
  for (;;) {
    const ssize_t n = ::read(job.progress, buffer, sizeof buffer);
    if (n <= 0) return;
    job.pending.append(buffer, static_cast<size_t>(n));
    size_t end;
    while ((end = job.pending.find('\n')) != std::string::npos) {
      std::istringstream line(job.pending.substr(0, end));
      line >> job.t >> job.duration;
      job.pending.erase(0, end + 1);
    }
  }
}

void reap(Job& job, int status) {
  read_progress(job);
  ::close(job.progress);
  job.progress = -1;
  job.finished = true;
  job.wall = since(job.start);
  job.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(job.log);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) job.error = line;
  in.close();
  if (job.status == 0) {
    job.error.clear();
    std::error_code ignored;
    fs::remove(job.log, ignored);
  } else if (job.error.empty()) {
    job.error = WIFSIGNALED(status) ? std::string("killed by signal ") + strsignal(WTERMSIG(status))
                                    : "exit status " + std::to_string(job.status);
  }
}

struct Row {
  std::string scene, robots = "-", exits = "-", contacts = "-", wall, status, output;
};

Row table_row(const Job& job) {
  Row r;
  r.scene = job.scene;
  r.output = job.status == 0 || fs::exists(job.dir + "/summary.json") ? job.dir : "-";
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.1f", job.wall);
  r.wall = wall;
  r.status = job.status == 0 ? "ok" : job.status == 2 ? "bad input" : job.status == 3 ? "fault" : job.status >= 128 ? "stopped" : "failed";
  std::ifstream in(job.dir + "/summary.json");
  if (in) {
    try {
      const nlohmann::json j = nlohmann::json::parse(in);
      r.robots = std::to_string(j.at("robots").get<long>());
      r.exits = std::to_string(j.at("exited").get<long>());
      r.contacts = std::to_string(j.at("contacts").at("robot_robot").get<long>() + j.at("contacts").at("robot_wall").get<long>());
    } catch (const std::exception&) {
      // An interrupted child may leave no summary; its row keeps the dashes.
    }
  }
  return r;
}

void print_table(const std::vector<Row>& rows) {
  const std::vector<std::string> head = {"scene", "robots", "exits", "contacts", "wall [s]", "status", "output"};
  std::vector<size_t> width(head.size());
  auto cells = [](const Row& r) { return std::vector<std::string>{r.scene, r.robots, r.exits, r.contacts, r.wall, r.status, r.output}; };
  for (size_t c = 0; c < head.size(); ++c) width[c] = head[c].size();
  for (const Row& r : rows) {
    const auto v = cells(r);
    for (size_t c = 0; c < v.size(); ++c) width[c] = std::max(width[c], v[c].size());
  }
  auto print = [&](const std::vector<std::string>& v) {
    for (size_t c = 0; c < v.size(); ++c) {
      const bool numeric = c >= 1 && c <= 4;
      std::printf(numeric ? "%*s" : "%-*s", static_cast<int>(width[c]), v[c].c_str());
      std::printf(c + 1 < v.size() ? "  " : "\n");
    }
  };
  print(head);
  std::vector<std::string> rule;
  for (size_t w : width) rule.emplace_back(w, '-');
  print(rule);
  for (const Row& r : rows) print(cells(r));
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string duration_text(double seconds) {
  char text[32];
  const long s = std::lround(seconds);
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh %02ldm", s / 3600, s / 60 % 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm %02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

std::vector<std::string> scene_folder_names(const std::vector<std::string>& scenes) {
  // Taken from the start: what the batch itself writes beside the folders.
  std::set<std::string> taken = {"batch.csv", ".tubeswarm", "status", "logs", "slurm"};
  std::vector<std::string> names;
  for (const std::string& scene : scenes) {
    std::string stem = fs::path(scene).stem().string();
    stem.erase(0, stem.find_first_not_of('.'));  // no hidden folders, and neither "." nor ".."
    if (stem.empty()) stem = "scene";
    if (owned_output_name(stem)) stem = "scene_" + stem;
    std::string name = stem;
    for (int k = 2; taken.count(name) || name.rfind("batch.csv.tmp.", 0) == 0; ++k) name = stem + "_" + std::to_string(k);
    taken.insert(name);
    names.push_back(name);
  }
  return names;
}

namespace {

// The batch on Slurm: each scene's render a job of the array (one scene a task), followed as a sweep's runs
// are; the same table and batch.csv after.
int run_batch_on_slurm(const BatchOptions& o, std::vector<Job>& all) {
  const std::string dir = fs::absolute(o.out_dir).lexically_normal().string();
  std::vector<tubeswarm::Job> jobs;
  for (const Job& j : all) {
    tubeswarm::Job job{j.name, {"render", fs::absolute(j.scene).string(), "--out", dir + "/" + j.name, "--quiet"},
                       dir + "/" + j.name, ""};
    job.args.insert(job.args.end(), o.render_args.begin(), o.render_args.end());
    std::string key;
    for (const std::string& a : job.args) key += a + "\n";
    job.inputs = digest(key);
    jobs.push_back(std::move(job));
  }
  ExecutorOptions e;
  e.exe = self_path();
  e.dir = dir;
  e.runs_per_task = 1;  // a render lasts minutes
  e.slurm_options = o.slurm_options;
  struct Lines : JobProgress {
    bool quiet;
    explicit Lines(bool q) : quiet(q) {}
    void ended(const tubeswarm::Job& job, const JobStatus& s, bool) override {
      if (!quiet) std::fprintf(stderr, "%s %s in %.1f s%s%s\n", s.exit == 0 ? "done  " : "FAILED", job.id.c_str(),
                               s.wall_seconds, s.error.empty() ? "" : ": ", s.error.c_str());
    }
    void note(const std::string& line) override {
      if (!quiet) std::fprintf(stderr, "%s\n", line.c_str());
    }
  } lines(o.quiet);
  const ExecutionReport report = run_slurm(jobs, e, lines);
  for (const std::string& p : report.problems) std::fprintf(stderr, "tubeswarm: %s\n", p.c_str());
  for (size_t k = 0; k < all.size(); ++k) {
    const std::optional<JobStatus> s = read_status(dir, jobs[k].id);
    if (!s) continue;  // never ran: left out of the table, as a local batch's unstarted scenes are
    all[k].finished = true;
    all[k].status = s->exit < 0 ? 1 : s->exit;
    all[k].wall = s->wall_seconds;
    all[k].error = s->error;
  }
  return 0;
}

}  // namespace

int run_batch(const BatchOptions& o) {
  refuse_slurm_options(o.slurm_options, o.executor == "slurm" ? fs::absolute(o.out_dir).string() : "");
  const OutputFolder folder(o.out_dir, 0.0);  // one batch at a time in a folder
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = std::clamp(o.jobs > 0 ? o.jobs : cores, 1, static_cast<int>(o.scenes.size()));
  const int threads = std::max(1, cores / jobs);

  // Every folder decided, unique and apart from the batch's own files, before anything runs.
  std::vector<Job> all;
  const std::vector<std::string> names = scene_folder_names(o.scenes);
  for (size_t k = 0; k < o.scenes.size(); ++k) {
    Job j;
    j.scene = o.scenes[k];
    j.name = names[k];
    j.dir = (fs::path(o.out_dir) / j.name).string();
    j.log = (fs::path(j.dir) / "render.log").string();  // kept if the scene fails
    all.push_back(std::move(j));
  }

  const bool terminal = !o.quiet && ::isatty(STDERR_FILENO) && o.executor != "slurm";
  if (o.executor == "slurm") run_batch_on_slurm(o, all);
  const auto start = Clock::now();
  size_t next = 0, done = 0;
  std::vector<size_t> running;
  int forwarded = 0;                 // the stop signal passed on to the running renders
  Clock::time_point forwarded_at;
  while (o.executor != "slurm" && done < all.size()) {
    if (stop_signal != 0 && forwarded == 0) {  // each render stops as it would alone: outputs marked incomplete
      forwarded = stop_signal;
      forwarded_at = Clock::now();
      for (size_t k : running) ::kill(all[k].pid, forwarded);
    }
    if (forwarded != 0 && since(forwarded_at) > kStopGraceSeconds) {  // one that does not stop is killed
      for (size_t k : running) ::kill(all[k].pid, SIGKILL);
      forwarded_at = Clock::now();
    }
    while (stop_signal == 0 && running.size() < static_cast<size_t>(jobs) && next < all.size()) {
      launch(all[next], o, threads);
      running.push_back(next++);
    }
    if (running.empty()) break;  // stopped before the rest could start
    std::vector<pollfd> fds;
    for (size_t k : running) fds.push_back({all[k].progress, POLLIN, 0});
    ::poll(fds.data(), fds.size(), kPollMilliseconds);
    for (size_t k : running) read_progress(all[k]);
    for (auto it = running.begin(); it != running.end();) {
      Job& job = all[*it];
      int status = 0;
      if (::waitpid(job.pid, &status, WNOHANG) == job.pid) {
        reap(job, status);
        ++done;
        it = running.erase(it);
        if (!o.quiet) {
          if (terminal) std::fprintf(stderr, "\r%100s\r", "");
          std::fprintf(stderr, "%s %s in %.1f s%s%s\n", job.status == 0 ? "done  " : "FAILED", job.scene.c_str(), job.wall,
                       job.error.empty() ? "" : ": ", job.error.c_str());
        }
      } else {
        ++it;
      }
    }
    if (terminal) {
      double fraction = static_cast<double>(done);
      for (size_t k : running)
        if (all[k].duration > 0) fraction += std::min(1.0, all[k].t / all[k].duration);
      fraction /= static_cast<double>(all.size());
      const double elapsed = since(start);
      const int filled = static_cast<int>(fraction * kBarWidth);
      const std::string eta = fraction > 0.01 ? duration_text(elapsed * (1.0 - fraction) / fraction) : "?";
      std::fprintf(stderr, "\r[%s%s] %3.0f%%  %zu/%zu scenes done, %zu running, elapsed %s, ETA %s   ",
                   std::string(filled, '#').c_str(), std::string(kBarWidth - filled, '.').c_str(), 100.0 * fraction, done,
                   all.size(), running.size(), duration_text(elapsed).c_str(), eta.c_str());
    }
  }
  if (terminal) std::fprintf(stderr, "\r%110s\r", "");

  std::vector<Row> rows;
  std::string csv = "scene,robots,exits,contacts,wall_seconds,status,output,error\n";
  bool failed = false;
  for (const Job& job : all) {
    if (!job.finished) continue;
    rows.push_back(table_row(job));
    const Row& r = rows.back();
    failed = failed || job.status != 0;
    csv += csv_field(r.scene) + "," + r.robots + "," + r.exits + "," + r.contacts + "," + r.wall + "," + r.status + "," +
           csv_field(r.output) + "," + csv_field(job.error) + "\n";
  }
  print_table(rows);
  const size_t skipped = all.size() - rows.size();
  write_atomically((fs::path(o.out_dir) / "batch.csv").string(), csv);
  std::printf("%zu of %zu scenes rendered%s; table in %s/batch.csv\n",
              static_cast<size_t>(std::count_if(all.begin(), all.end(), [](const Job& j) { return j.finished && j.status == 0; })),
              all.size(), skipped > 0 ? (", " + std::to_string(skipped) + " not started (stopped)").c_str() : "",
              o.out_dir.c_str());
  if (stop_signal != 0) return 128 + stop_signal;
  return failed ? kBatchFailed : 0;
}

}  // namespace tubeswarm::cli
