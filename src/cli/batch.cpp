// tubeswarm batch: every scene rendered by a `tubeswarm render` process of its own, so that a scene that
// fails (bad input, a fault, a crash) cannot stop the others. The processes are jobs of the sweep's
// executors (sweep/executor.hpp): the local pool, with each render's progress read from a pipe, or Slurm.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "base/digest.hpp"
#include "base/file_system.hpp"
#include "base/stopwatch.hpp"
#include "cli/command.hpp"
#include "cli/commands.hpp"
#include "cli/flags.hpp"
#include "run/output.hpp"
#include "sweep/executor.hpp"
#include "sweep/job.hpp"

namespace tubeswarm::cli {

namespace {

namespace fs = std::filesystem;

constexpr double kBarSeconds = 0.2;  // between redraws of the bar

// A scene of the batch: its file, its folder, and how its render ended (once it has).
struct SceneJob {
  std::string scene, name, dir;
  bool finished = false;
  int status = 0;         // exit status; 128 + signal if killed
  double wall = 0.0;      // [s]
  std::string error;      // the last line the render printed on stderr, if it failed
};

struct Row {
  std::string scene, robots = "-", exits = "-", contacts = "-", wall, status, output;
};

Row table_row(const SceneJob& job) {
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

// What the batch shows as its renders go: a line as each ends, and on a terminal a bar with the share of
// simulated time rendered and an ETA.
class BatchProgress : public JobProgress {
 public:
  BatchProgress(const std::map<std::string, std::string>& scene_of, bool quiet, bool terminal)
      : scene_of_(scene_of), quiet_(quiet), terminal_(terminal) {}
  ~BatchProgress() override {
    if (terminal_) std::fprintf(stderr, "\r%110s\r", "");
  }
  void started(size_t jobs) override { jobs_ = jobs; }
  void running(size_t jobs) override {
    running_ = jobs;
    draw(false);
  }
  void advanced(const Job& job, double t, double duration) override {
    if (duration > 0) share_[job.id] = std::min(1.0, t / duration);
    draw(false);
  }
  void ended(const Job& job, const JobStatus& s, bool) override {
    share_.erase(job.id);
    ++done_;
    if (running_ > 0) --running_;  // running() follows with the count, within the bar's throttle
    if (quiet_) return;
    if (terminal_) std::fprintf(stderr, "\r%100s\r", "");
    std::fprintf(stderr, "%s %s in %.1f s%s%s\n", s.exit == 0 ? "done  " : "FAILED", scene_of_.at(job.id).c_str(),
                 s.wall_seconds, s.error.empty() ? "" : ": ", s.error.c_str());
    draw(true);
  }
  void note(const std::string& line) override {
    if (!quiet_) std::fprintf(stderr, "%s\n", line.c_str());
  }
  void waiting() override { draw(false); }  // the elapsed time moves on while renders load their scenes

 private:
  void draw(bool now) {
    if (!terminal_ || jobs_ == 0 || (!now && seconds_since(drawn_) < kBarSeconds)) return;
    drawn_ = Clock::now();
    double fraction = static_cast<double>(done_);
    for (const auto& [id, share] : share_) fraction += share;
    fraction /= static_cast<double>(jobs_);
    const double elapsed = seconds_since(start_);
    const int filled = static_cast<int>(fraction * kProgressBarWidth);
    const std::string eta = fraction > 0.01 ? duration_text(elapsed * (1.0 - fraction) / fraction) : "?";
    std::fprintf(stderr, "\r[%s%s] %3.0f%%  %zu/%zu scenes done, %zu running, elapsed %s, ETA %s   ",
                 std::string(filled, '#').c_str(), std::string(kProgressBarWidth - filled, '.').c_str(), 100.0 * fraction, done_,
                 jobs_, running_, duration_text(elapsed).c_str(), eta.c_str());
  }

  const std::map<std::string, std::string>& scene_of_;
  const bool quiet_, terminal_;
  const Clock::time_point start_ = Clock::now();
  Clock::time_point drawn_{};
  size_t jobs_ = 0, running_ = 0, done_ = 0;
  std::map<std::string, double> share_;  // by job id: how far each running render is
};

}  // namespace

int run_batch(const BatchOptions& o) {
  refuse_slurm_options(o.slurm_options, o.executor == "slurm" ? fs::absolute(o.out_dir).string() : "");
  const OutputFolder folder(o.out_dir, 0.0);  // one batch at a time in a folder
  const std::string dir = fs::absolute(o.out_dir).lexically_normal().string();
  check_job_folders(dir);  // before any status is cleared or render started

  // Every folder decided, unique and apart from the batch's own files, before anything runs.
  std::vector<SceneJob> all;
  std::vector<Job> jobs;
  std::map<std::string, std::string> scene_of;  // job id -> scene file, for the progress lines
  const std::vector<std::string> names = scene_folder_names(o.scenes);
  for (size_t k = 0; k < o.scenes.size(); ++k) {
    SceneJob s;
    s.scene = o.scenes[k];
    s.name = names[k];
    s.dir = (fs::path(o.out_dir) / names[k]).string();
    // On Slurm, the paths as every node sees them; here, as given (outputs and messages name them so).
    const bool slurm = o.executor == "slurm";
    const std::string scene = slurm ? fs::absolute(s.scene).string() : s.scene, out = slurm ? dir + "/" + s.name : s.dir;
    Job job{s.name, {"render", scene, "--out", out, "--quiet"}, out, ""};
    job.args.insert(job.args.end(), o.render_args.begin(), o.render_args.end());
    std::string key;
    for (const std::string& a : job.args) key += a + "\n";
    job.inputs = digest(key);
    // A local batch renders every scene again: no status of an earlier one counts. On Slurm a scene an
    // earlier submission rendered with the same inputs is kept, as a resumed sweep keeps its runs.
    if (!slurm) clear_status(dir, job.id);
    scene_of[job.id] = o.executor == "slurm" ? job.id : s.scene;
    all.push_back(std::move(s));
    jobs.push_back(std::move(job));
  }

  ExecutorOptions e;
  e.exe = self_path();
  e.dir = dir;
  e.jobs = o.jobs;
  e.runs_per_task = 1;  // slurm: a render lasts minutes
  e.slurm_options = o.slurm_options;
  e.squeue_patience_seconds = static_cast<double>(o.slurm_patience);
  e.job_progress = true;
  e.thread_variables = {"LP_NUM_THREADS"};  // llvmpipe's rasteriser threads shared out among the renders
  const bool terminal = !o.quiet && ::isatty(STDERR_FILENO) && o.executor != "slurm";
  ExecutionReport report;
  {
    BatchProgress progress(scene_of, o.quiet, terminal);
    report = o.executor == "slurm" ? run_slurm(jobs, e, progress) : run_local(jobs, e, progress);
  }
  for (const std::string& p : report.problems) std::fprintf(stderr, "tubeswarm: %s\n", p.c_str());
  for (size_t k = 0; k < all.size(); ++k) {
    std::optional<JobStatus> s = read_status(dir, jobs[k].id);
    if (const auto u = report.unrecorded.find(jobs[k].id); u != report.unrecorded.end()) s = u->second;
    if (!s) continue;  // never ran (stopped first): left out of the table
    all[k].finished = true;
    all[k].status = s->exit < 0 ? 1 : s->exit;
    all[k].wall = s->wall_seconds;
    all[k].error = s->error;
  }

  std::vector<Row> rows;
  std::string csv = "scene,robots,exits,contacts,wall_seconds,status,output,error\n";
  bool failed = false;
  for (const SceneJob& job : all) {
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
              static_cast<size_t>(std::count_if(all.begin(), all.end(), [](const SceneJob& j) { return j.finished && j.status == 0; })),
              all.size(),
              skipped == 0 ? ""
              : stop_signal != 0 ? (", " + std::to_string(skipped) + " not started (stopped)").c_str()
                                 : (", " + std::to_string(skipped) + " not finished (see above)").c_str(),
              o.out_dir.c_str());
  if (stop_signal != 0) return 128 + stop_signal;
  // A scene that never finished, or a job the executor stopped following (squeue silent), is not a success.
  return failed || skipped > 0 || !report.problems.empty() ? kBatchFailed : 0;
}

namespace {

struct BatchFlags {
  BatchOptions batch;
  RenderOptions render;
  std::vector<std::string> overrides;
  std::optional<std::string> duration;
};

const bool registered_batch = register_command({5, true, [](CLI::App& app) {
  auto f = std::make_shared<BatchFlags>();
  BatchOptions& b = f->batch;
  CLI::App* cmd = app.add_subcommand(
      "batch", "Render many scenes in parallel, each into DIR/<scene>/ as `render` does; a progress bar, then a "
               "table (also DIR/batch.csv); exit status 1 if any scene failed");
  cmd->add_option("scenes", b.scenes, "Scene files (YAML)")->required();
  cmd->add_option("--out", b.out_dir, "Output folder (created if missing)")->required();
  cmd->add_option("--jobs,-j", b.jobs, "Scenes rendered at once (default: one per core)")->check(whole_number_in(1, 64));
  cmd->add_option("--set", f->overrides, "Override a field of every scene (repeatable)")->type_name("PATH=VALUE");
  cmd->add_option("--duration", f->duration, "Override simulation.duration [s] of every scene");
  add_render_options(*cmd, f->render);
  cmd->add_flag("--quiet,-q", b.quiet, "Print only the table and errors");
  cmd->add_option("--executor", b.executor, "local: processes on this machine (default); slurm: a job array, "
                  "one task per scene (the folder must be shared by the nodes)")
      ->check(one_of({"local", "slurm"}));
  cmd->add_option("--slurm-opt", b.slurm_options, "slurm: an sbatch option for every task (repeatable)")
      ->type_name("KEY=VALUE");
  add_slurm_patience_flag(*cmd, b.slurm_patience);
  return std::pair{cmd, CommandAction([f] {
    // Each `tubeswarm render` gets the same flags; it checks them (and its scene) itself.
    std::vector<std::string>& a = f->batch.render_args;
    for (const std::string& o : f->overrides) a.insert(a.end(), {"--set", o});
    if (f->duration) a.insert(a.end(), {"--duration", *f->duration});
    if (f->render.frames) a.push_back("--frames");
    if (f->render.no_video) a.push_back("--no-video");
    if (f->render.no_plots) a.push_back("--no-plots");
    f->render.add_args(a);
    return run_batch(f->batch);
  })};
}});

}  // namespace

}  // namespace tubeswarm::cli
