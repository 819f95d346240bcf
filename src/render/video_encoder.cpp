#include "render/video_encoder.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace tubeswarm {

namespace fs = std::filesystem;

namespace {

constexpr const char* kEncoderPreset = "veryfast";  // 2.4x quicker than medium at 1080p (platform.md)
constexpr const char* kQuality = "20";             // x264's constant rate factor: visually lossless for flat art

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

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

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, int fps)
    : path_(path), partial_(path + ".partial"), log_(path + ".ffmpeg.log"), width_(width), height_(height) {
  const auto ffmpeg = find_program("ffmpeg");
  if (!ffmpeg)
    throw std::runtime_error("ffmpeg is not on PATH, so no video can be written (apt-get install ffmpeg); "
                             "PNG frames need no ffmpeg: --frames --no-video");
  std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg must show as EPIPE from write(), not kill us
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("cannot make a pipe to ffmpeg: ") + std::strerror(errno));
  ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);

  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgba", "-s", size, "-framerate", rate, "-i", "pipe:0",
                                   "-c:v", "libx264", "-preset", kEncoderPreset, "-crf", kQuality,
                                   "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", partial_};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // Its own process group: a Ctrl-C at the terminal reaches tubeswarm only, which then finishes the video.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  const int error = posix_spawn(&pid_, ffmpeg->c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(fds[0]);
  if (error != 0) {
    ::close(fds[1]);
    std::error_code ignored;
    fs::remove(log_, ignored);
    throw std::runtime_error("cannot start " + *ffmpeg + ": " + std::strerror(error));
  }
  pipe_ = fds[1];
}

VideoEncoder::~VideoEncoder() { abandon(); }

void VideoEncoder::abandon() {
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  std::error_code ignored;
  fs::remove(partial_, ignored);
  fs::remove(log_, ignored);
}

std::string VideoEncoder::failure(const std::string& what) const {
  std::ifstream in(log_);
  std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) log.pop_back();
  return path_ + ": " + what + (log.empty() ? "" : ": ffmpeg says: " + log);
}

void VideoEncoder::write(const Image& frame) {
  if (pipe_ < 0) throw std::runtime_error(path_ + ": the video is already finished");
  if (frame.width != width_ || frame.height != height_)
    throw std::runtime_error(path_ + ": a frame of the wrong size");
  const auto start = std::chrono::steady_clock::now();
  const auto* data = frame.rgba.data();
  size_t left = frame.rgba.size();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string message = failure("ffmpeg stopped taking frames");
      abandon();
      throw std::runtime_error(message);
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  frames_ += 1;
  seconds_ += since(start);
}

void VideoEncoder::finish() {
  if (pipe_ < 0) return;
  const auto start = std::chrono::steady_clock::now();
  ::close(pipe_);
  pipe_ = -1;
  int status = 0;
  struct rusage usage {};
  while (::wait4(pid_, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  seconds_ += since(start);
  ffmpeg_cpu_ = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string message = failure("ffmpeg failed");
    abandon();
    throw std::runtime_error(message);
  }
  std::error_code error;
  fs::rename(partial_, path_, error);
  if (error) {
    abandon();
    throw std::runtime_error(path_ + ": cannot move the finished video into place: " + error.message());
  }
  fs::remove(log_, error);
}

}  // namespace tubeswarm
