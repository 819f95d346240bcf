// ffmpeg: found on PATH or a clear error; a video appears only once finished.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "render/video_encoder.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

TEST(VideoEncoder, WithoutFfmpegOnPathTheErrorSaysSoAndHowToGetIt) {
  const std::string path = std::getenv("PATH");
  ::setenv("PATH", "/nonexistent", 1);
  try {
    VideoEncoder video("/tmp/never.mp4", 64, 64, 10);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg is not on PATH"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("apt-get install ffmpeg"), std::string::npos) << e.what();
  }
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_FALSE(fs::exists("/tmp/never.mp4"));
}

TEST(VideoEncoder, AnUnfinishedVideoLeavesNothingBehind) {
  const fs::path dir = test::temp_dir("video");
  {
    VideoEncoder video((dir / "v.mp4").string(), 64, 64, 10);
    video.write(Image(64, 64));
  }
  EXPECT_TRUE(fs::is_empty(dir));
  {
    VideoEncoder video((dir / "v.mp4").string(), 64, 64, 10);
    EXPECT_THROW(video.write(Image(32, 32)), std::runtime_error);
    video.write(Image(64, 64));
    video.finish();
  }
  EXPECT_TRUE(fs::exists(dir / "v.mp4"));
  EXPECT_FALSE(fs::exists(dir / "v.mp4.partial"));
  EXPECT_FALSE(fs::exists(dir / "v.mp4.ffmpeg.log"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
