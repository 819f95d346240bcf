// H.264 video through ffmpeg: raw RGBA frames are piped to its stdin (platform.md: no PNG encoding on the
// way), and it writes an MP4 in yuv420p, the pixel format every player reads. The file appears under its
// name only once ffmpeg has finished it.
#pragma once

#include <string>
#include <sys/types.h>

#include "render/image.hpp"

namespace tubeswarm {

class VideoEncoder {
 public:
  // Starts ffmpeg; throws std::runtime_error if it is not on PATH or cannot start.
  VideoEncoder(const std::string& path, int width, int height, int fps);
  // An unfinished video is abandoned: ffmpeg is stopped and its partial file removed.
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Sends one frame; throws std::runtime_error with ffmpeg's own message if it has stopped.
  void write(const Image& frame);
  // Closes the pipe, waits for ffmpeg to finish the file and moves it into place.
  void finish();

  long frames() const { return frames_; }
  double seconds() const { return seconds_; }  // [s] spent sending frames and waiting for ffmpeg
  double ffmpeg_cpu_seconds() const { return ffmpeg_cpu_; }  // [s] ffmpeg's own user + system time, once finished

 private:
  std::string failure(const std::string& what) const;
  void abandon();

  std::string path_, partial_, log_;
  int width_, height_;
  int pipe_ = -1;
  pid_t pid_ = -1;
  long frames_ = 0;
  double seconds_ = 0.0;
  double ffmpeg_cpu_ = 0.0;
};

}  // namespace tubeswarm
