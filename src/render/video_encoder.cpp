#include "render/video_encoder.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "base/file_system.hpp"
#include "base/interrupt.hpp"
#include "base/process.hpp"
#include "base/stopwatch.hpp"

namespace tubeswarm {

namespace fs = std::filesystem;

namespace {

constexpr const char* kEncoderPreset = "veryfast";  // 2.4x quicker than medium at 1080p (platform.md)
constexpr const char* kQuality = "20";             // x264's constant rate factor: visually lossless for flat art
constexpr double kStallSeconds = 60.0;     // an ffmpeg that takes no data for this long has hung
constexpr double kStoppingSeconds = 5.0;   // ... or for this long once a stop signal has come

// kStallSeconds, or TUBESWARM_FFMPEG_STALL_SECONDS (tests use a short one).
double stall_seconds() {
  const char* s = std::getenv("TUBESWARM_FFMPEG_STALL_SECONDS");
  const double v = s ? std::atof(s) : 0.0;
  return v > 0.0 ? v : kStallSeconds;
}

}  // namespace

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, int fps)
    : path_(path), partial_(path + ".partial"), log_(path + ".ffmpeg.log"), width_(width), height_(height) {
  const auto ffmpeg = find_program("ffmpeg");
  if (!ffmpeg)
    throw std::runtime_error("ffmpeg is not on PATH, so no video can be written (apt-get install ffmpeg); "
                             "PNG frames need no ffmpeg: --frames --no-video");
  // A dead ffmpeg must show as EPIPE from write(), not kill us: the command line catches SIGPIPE already
  // (its handler does nothing, and children start with the default); a program without it ignores it.
  struct sigaction pipe_action {};
  if (::sigaction(SIGPIPE, nullptr, &pipe_action) == 0 && pipe_action.sa_handler == SIG_DFL) std::signal(SIGPIPE, SIG_IGN);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe to ffmpeg: ") + std::strerror(errno));

  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  // The output as an absolute file: URL, so that no --out text ("http://...", "pipe:", "-y") is read by
  // ffmpeg as a protocol or an option.
  const std::string output = "file:" + fs::absolute(partial_).string();
  std::vector<std::string> args = {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgba", "-s", size, "-framerate", rate, "-i", "pipe:0",
                                   "-c:v", "libx264", "-preset", kEncoderPreset, "-crf", kQuality,
                                   "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", output};
  args[0] = *ffmpeg;
  const int log = create_new_file(log_);
  std::error_code stale;
  fs::remove(partial_, stale);  // a link or file left at the name: ffmpeg then creates the file anew
  ChildSetup setup;
  setup.in = fds[0];
  setup.err = log;  // -1 (not made): /dev/null
  setup.death_signal = SIGKILL;
  setup.own_process_group = true;  // a Ctrl-C at the terminal reaches tubeswarm only, which finishes the video
  try {
    pid_ = start_child(args, setup);
  } catch (...) {
    for (int fd : {fds[0], fds[1], log})
      if (fd >= 0) ::close(fd);
    std::error_code ignored;
    fs::remove(log_, ignored);
    throw;
  }
  ::close(fds[0]);
  if (log >= 0) ::close(log);
  pipe_ = fds[1];
  ::fcntl(pipe_, F_SETFL, O_NONBLOCK);  // writes wait in poll(), with a deadline
}

VideoEncoder::~VideoEncoder() { abandon(); }

void VideoEncoder::abandon() {
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    try {
      wait_child(pid_);
    } catch (const std::exception&) {
      // Already waited for: nothing is left to reap (abandon() runs from the destructor too, and must not throw).
    }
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
  const auto start = Clock::now();
  const auto* data = frame.rgba.data();
  size_t left = frame.rgba.size();
  // An ffmpeg that takes nothing for stall_seconds() (or for a few seconds once a stop was asked for) has
  // hung: give up rather than wait for ever.
  auto last_progress = Clock::now();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, data, left);
    if (n > 0) {
      data += n;
      left -= static_cast<size_t>(n);
      last_progress = Clock::now();
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      const double limit = stop_signal != 0 ? std::min(stall_seconds(), kStoppingSeconds) : stall_seconds();
      if (seconds_since(last_progress) < limit) {
        pollfd p{pipe_, POLLOUT, 0};
        ::poll(&p, 1, 100);
        continue;
      }
      const std::string message =
          failure("ffmpeg took no frame data for " + std::to_string(static_cast<int>(limit)) + " s: it has hung");
      abandon();
      throw std::runtime_error(message);
    }
    const std::string message = failure("ffmpeg stopped taking frames");
    abandon();
    throw std::runtime_error(message);
  }
  frames_ += 1;
  seconds_ += seconds_since(start);
}

void VideoEncoder::finish() {
  if (pipe_ < 0) return;
  const auto start = Clock::now();
  ::close(pipe_);
  pipe_ = -1;
  struct rusage usage {};
  // ffmpeg finishes the file once its input ends; one that does not within a deadline has hung.
  std::optional<int> ended;
  while (!(ended = wait_child(pid_, {.deadline_seconds = 0.01, .usage = &usage}))) {
    const double limit = stop_signal != 0 ? std::max(kStoppingSeconds, 2.0 * stall_seconds()) : 2.0 * stall_seconds();
    if (seconds_since(start) > limit) {
      const std::string message =
          failure("ffmpeg did not finish the video within " + std::to_string(static_cast<int>(limit)) + " s of its last frame");
      abandon();
      throw std::runtime_error(message);
    }
  }
  const int status = *ended;
  pid_ = -1;
  seconds_ += seconds_since(start);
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
