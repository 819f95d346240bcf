#include "sweep/job.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "base/file_system.hpp"
#include "base/process.hpp"
#include "base/stopwatch.hpp"

namespace tubeswarm {

namespace fs = std::filesystem;

namespace {

std::string host_name() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

// DIR/NAME, a real folder, made if missing: a status or log is never written or deleted through a link
// standing there (a batch's folder is not refused for one beforehand, as a sweep's is).
std::string job_folder(const std::string& dir, const char* name, const char* what) {
  const std::string folder = dir + "/" + name;
  check_folder_target(folder, what);
  fs::create_directories(folder);
  return folder;
}

}  // namespace

void check_job_folders(const std::string& dir) {
  check_folder_target(dir + "/status", "the status folder");
  check_folder_target(dir + "/logs", "the log folder");
}

std::string status_path(const std::string& dir, const std::string& id) { return dir + "/status/" + id + ".json"; }
std::string log_path(const std::string& dir, const std::string& id) { return dir + "/logs/" + id + ".log"; }

std::optional<JobStatus> read_status(const std::string& dir, const std::string& id) {
  std::ifstream in(status_path(dir, id));
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    JobStatus s;
    s.exit = j.at("exit").get<int>();
    s.wall_seconds = j.at("wall_seconds").get<double>();
    s.inputs = j.at("inputs").get<std::string>();
    s.host = j.value("host", "");
    s.error = j.value("error", "");
    return s;
  } catch (const std::exception&) {
    return std::nullopt;  // not one of ours, or cut short: the job runs again
  }
}

bool job_done(const std::string& dir, const Job& job) {
  const std::optional<JobStatus> s = read_status(dir, job.id);
  return s && s->exit == 0 && s->inputs == job.inputs && fs::exists(job.out_dir + "/summary.json");
}

void write_status(const std::string& dir, const std::string& id, const JobStatus& s) {
  const nlohmann::json j = {{"id", id}, {"exit", s.exit}, {"wall_seconds", s.wall_seconds}, {"inputs", s.inputs},
                            {"host", s.host}, {"error", s.error}};
  job_folder(dir, "status", "the status folder");
  write_atomically(status_path(dir, id), j.dump(1) + "\n");
}

void clear_status(const std::string& dir, const std::string& id) {
  check_folder_target(dir + "/status", "the status folder");
  std::error_code ignored;
  fs::remove(status_path(dir, id), ignored);
}

pid_t spawn_job(const std::string& exe, const Job& job, const std::string& dir, int threads,
                const std::vector<std::string>& extra_args, ChildSetup setup) {
  std::vector<std::string> args = {exe};
  args.insert(args.end(), job.args.begin(), job.args.end());
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  args.insert(args.end(), {"--threads", std::to_string(threads)});
  job_folder(dir, "logs", "the log folder");
  const std::string log = log_path(dir, job.id);
  const int fd = create_new_file(log);  // whatever stood at the name, a link included, replaced, never written through
  if (fd < 0) throw std::runtime_error("cannot write " + log + ": " + std::strerror(errno));
  setup.out = setup.err = fd;
  try {
    const pid_t pid = start_child(args, setup);  // SIGTERM if the sweep dies: the run stops, marked incomplete
    ::close(fd);
    return pid;
  } catch (...) {
    ::close(fd);
    throw;
  }
}

JobStatus finish_job(const std::string& dir, const Job& job, int wait_status, double wall_seconds) {
  JobStatus s;
  s.exit = exit_code(wait_status);
  s.wall_seconds = wall_seconds;
  s.inputs = job.inputs;
  s.host = host_name();
  const std::string log = log_path(dir, job.id);
  if (s.exit == 0) {
    std::error_code ignored;
    fs::remove(log, ignored);
  } else {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) s.error = line;
    if (s.error.empty()) s.error = ended_how(wait_status);
  }
  try {
    write_status(dir, job.id, s);
  } catch (const std::exception& e) {
    s.unrecorded = e.what();
  }
  return s;
}

JobStatus run_job(const std::string& exe, const Job& job, const std::string& dir, int threads) {
  clear_status(dir, job.id);
  const Clock::time_point start = Clock::now();
  const pid_t pid = spawn_job(exe, job, dir, threads);
  const int status = *wait_child(pid, {.pass_on_stop = true});  // the run stops as it would alone
  return finish_job(dir, job, status, seconds_since(start));
}

}  // namespace tubeswarm
