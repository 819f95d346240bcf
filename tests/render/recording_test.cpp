// Recording: frames at the right times, panels laid out, PNG frames and an H.264 video checked by ffprobe.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "observers.hpp"
#include "render/image.hpp"
#include "render/recording.hpp"
#include "render_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

TEST(Recording, FramesRunFromZeroToTheDurationAtTheFrameRate) {
  Scene scene = test::scene_from(test::small_render_yaml("fps: 10") + "simulation: {duration: 1.25}\n");
  EXPECT_EQ(frame_count(scene), 13);  // t = 0, 0.1, ..., 1.2
  scene.render.fps = 4;
  EXPECT_EQ(frame_count(scene), 6);   // t = 0, 0.25, ..., 1.25
}

// Panels are laid out for the scale their fit cameras reach, turned or not: a tall tube (4 x 20 m) turned
// in two stacked 320 x 90 panels gets 16 px/m, upright side by side in 160 x 180 only 9; a square scene
// (10 x 10 m) gets 9 px/m stacked, 16 side by side.
TEST(Recording, TwoPanelsAreLaidOutForTheLargerScaleTheFitCameraReaches) {
  const Scene wide = test::scene_from(test::small_render_yaml("fps: 10"));
  const auto stacked = panel_layout(wide, 2, 320, 180);
  ASSERT_EQ(stacked.size(), 2u);
  EXPECT_EQ(stacked[0].width, 320);
  EXPECT_EQ(stacked[1].y, 90);
  const Scene tall = test::scene_from(
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [0, 20]}\n  radius: 2\n"
      "robots:\n  placement:\n    - positions: [[0, 2]]\n");
  const auto turned = panel_layout(tall, 2, 320, 180);
  EXPECT_EQ(turned[0].width, 320);
  EXPECT_EQ(turned[1].y, 90);
  const Scene square = test::scene_from(
      "tube:\n  curve:\n    - line: {from: [0, 0], to: [10, 0]}\n  radius: 5\n"
      "robots:\n  placement:\n    - positions: [[2, 0]]\n");
  const auto across = panel_layout(square, 2, 320, 180);
  EXPECT_EQ(across[0].height, 180);
  EXPECT_EQ(across[1].x, 160);
}

// The small scene in 160 x 96 frames at `fps`, for `duration` seconds.
Scene tiny_scene(int fps, int duration) {
  return test::scene_from(test::small_render_yaml("fps: " + std::to_string(fps), "width: 160, height: 96") +
                          "simulation: {duration: " + std::to_string(duration) + "}\n");
}

TEST(Recording, WritesAnH264VideoOfEveryFrameAndTheSameFramesAsPng) {
  const Scene scene = tiny_scene(10, 1);
  const fs::path dir = test::temp_dir("recording");
  std::vector<Take> takes;
  takes.push_back(start_take(scene, "flow_adaptive"));
  RecordingOptions options;
  options.video_path = (dir / "video.mp4").string();
  options.frames_dir = dir.string();
  const RecordingReport report = record(takes, options);
  EXPECT_EQ(report.frames, 11);
  EXPECT_FALSE(report.stopped);
  EXPECT_EQ(takes[0].state.step, scene.total_steps());
  const nlohmann::json v = test::probe_video(dir / "video.mp4");
  EXPECT_EQ(v.at("codec_name"), "h264");
  EXPECT_EQ(v.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(v.at("width"), 160);
  EXPECT_EQ(v.at("height"), 96);
  EXPECT_EQ(v.at("nb_read_frames"), "11");
  for (int k = 0; k < 11; ++k) {
    const Image frame = read_png((dir / test::frame_name(k)).string());
    EXPECT_EQ(frame.width, 160);
    EXPECT_EQ(frame.height, 96);
  }
  EXPECT_FALSE(fs::exists(dir / "frame_00011.png"));
  EXPECT_FALSE(fs::exists(dir / "video.mp4.partial"));
  fs::remove_all(dir);
}

TEST(Recording, AStopFinishesAValidVideoOfTheFramesSoFar) {
  const Scene scene = tiny_scene(10, 5);
  const fs::path dir = test::temp_dir("recording_stop");
  std::vector<Take> takes;
  takes.push_back(start_take(scene, "flow_adaptive"));
  RecordingOptions options;
  options.video_path = (dir / "video.mp4").string();
  long steps = 0;
  test::BeforeEachStep stop([&](State&) { return ++steps <= 120; });  // stop in the step to t = 1.21 s
  const RecordingReport report = record(takes, options, {&stop});
  EXPECT_TRUE(report.stopped);
  EXPECT_EQ(report.frames, 13);  // t = 0 .. 1.2 s
  EXPECT_EQ(takes[0].outcome, RunOutcome::Stopped);
  EXPECT_EQ(test::probe_video(dir / "video.mp4").at("nb_read_frames"), "13");
  fs::remove_all(dir);
}

TEST(Recording, TheSameSceneGivesTheSameFramesBitForBit) {
  const Scene scene = tiny_scene(5, 1);
  std::vector<std::string> frames[2];
  for (int run = 0; run < 2; ++run) {
    const fs::path dir = test::temp_dir("recording_same");
    std::vector<Take> takes;
    takes.push_back(start_take(scene, "flow_adaptive"));
    RecordingOptions options;
    options.frames_dir = dir.string();
    record(takes, options);
    for (int k = 0; k < 6; ++k) frames[run].push_back(test::read_file(dir / test::frame_name(k)));
    fs::remove_all(dir);
  }
  EXPECT_EQ(frames[0], frames[1]);
}

}  // namespace
}  // namespace tubeswarm
