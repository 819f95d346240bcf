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

nlohmann::json job_json(const Job& j) {
  return {{"id", j.id}, {"args", j.args}, {"out_dir", j.out_dir}, {"inputs", j.inputs}};
}

Job job_from(const nlohmann::json& j) {
  return {j.at("id").get<std::string>(), j.at("args").get<std::vector<std::string>>(),
          j.at("out_dir").get<std::string>(), j.at("inputs").get<std::string>()};
}

std::string status_line(const JobStatus& s) {
  const nlohmann::json j = {{"exit", s.exit}, {"wall_seconds", s.wall_seconds}, {"inputs", s.inputs},
                            {"host", s.host}, {"error", s.error}, {"unrecorded", s.unrecorded}};
  return j.dump();  // one line: a newline in the error is escaped
}

JobStatus status_from(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line);
  JobStatus s;
  s.exit = j.at("exit").get<int>();
  s.wall_seconds = j.at("wall_seconds").get<double>();
  s.inputs = j.at("inputs").get<std::string>();
  s.host = j.at("host").get<std::string>();
  s.error = j.at("error").get<std::string>();
  s.unrecorded = j.at("unrecorded").get<std::string>();
  return s;
}

void check_job_folders(const std::string& dir) {
  check_folder_target(dir + "/status", "the status folder");
  check_folder_target(dir + "/logs", "the log folder");
}

std::string status_path(const std::string& dir, const std::string& id) { return dir + "/status/" + id + ".json"; }
std::string log_path(const std::string& dir, const std::string& id) { return dir + "/logs/" + id + ".log"; }
std::string worker_log_path(const std::string& dir, const std::string& id) { return dir + "/logs/" + id + ".worker.log"; }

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

pid_t spawn_worker(const std::string& exe, const std::vector<Job>& jobs, const std::string& dir, int threads,
                   int report, ChildSetup setup) {
  nlohmann::json list = nlohmann::json::array();
  for (const Job& j : jobs) list.push_back(job_json(j));
  const std::string text = list.dump() + "\n";
  job_folder(dir, "logs", "the log folder");
  const std::string log = log_path(dir, jobs.front().id);
  const int fd = create_new_file(log);  // what the worker says before its first job begins (it then starts again)
  if (fd < 0) throw std::runtime_error("cannot write " + log + ": " + std::strerror(errno));
  int in[2] = {-1, -1};
  if (::pipe2(in, O_CLOEXEC) != 0) {
    ::close(fd);
    throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
  }
  setup.in = in[0];
  setup.out = setup.err = fd;
  setup.extra.push_back({report, kWorkerReportFd});
  const std::vector<std::string> args = {exe, "sweep-worker", dir, "--threads", std::to_string(threads),
                                         "--report-fd", std::to_string(kWorkerReportFd)};
  pid_t pid = -1;
  try {
    pid = start_child(args, setup);  // SIGTERM if the sweep dies: its run stops, marked incomplete
  } catch (...) {
    for (int d : {fd, in[0], in[1]}) ::close(d);
    throw;
  }
  ::close(fd);
  ::close(in[0]);
  // The worker reads its list before anything else; if it died first, the write fails and so does its first job.
  for (size_t written = 0; written < text.size();) {
    const ssize_t n = ::write(in[1], text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  ::close(in[1]);
  return pid;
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

}  // namespace tubeswarm
