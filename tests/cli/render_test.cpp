// render, compare and batch as a user runs them: the files they write, their errors, Ctrl-C.
#include <algorithm>
#include <csignal>
#include <filesystem>
#include <thread>

#include <spawn.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "render/image.hpp"
#include "render_support.hpp"

extern char** environ;

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

// A short, small scene: 1 s at 10 fps of 160 x 96 frames.
std::string short_scene(const fs::path& dir, const std::string& name = "short.yaml") {
  return test::write_file(dir / name, test::straight_tube_yaml(20, 2,
                                                               "    - grid: {origin: [2, -1], rows: 2, columns: 3, spacing: [1.2, 1.2]}\n",
                                                               "simulation: {duration: 1}\nrender: {width: 160, height: 96, fps: 10}\n"));
}

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(test::read_file(path)); }

TEST(RenderCommand, WritesVideoFramesMetricsSummaryAndPlots) {
  const fs::path dir = test::temp_dir("render_cli");
  const auto r = test::run_tubeswarm("render '" + short_scene(dir) + "' --out '" + (dir / "out").string() + "' --frames");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path out = dir / "out";
  const auto v = test::probe_video(out / "video.mp4");
  EXPECT_EQ(v.at("codec_name"), "h264");
  EXPECT_EQ(v.at("nb_read_frames"), "11");
  EXPECT_EQ(v.at("width"), 160);
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_00010.png"));
  EXPECT_FALSE(fs::exists(out / "frames" / "frame_00011.png"));
  const auto summary = read_json(out / "summary.json");
  EXPECT_TRUE(summary.at("completed").get<bool>());
  EXPECT_EQ(summary.at("render").at("frames"), 11);
  EXPECT_EQ(summary.at("render").at("layer"), "density");
  EXPECT_TRUE(fs::exists(out / "metrics.csv"));
  for (const char* plot : {"amd.png", "distances.png", "density_error.png"}) {
    const Image image = read_png((out / "plots" / plot).string());
    EXPECT_GT(image.width, 400) << plot;
  }
  fs::remove_all(dir);
}

TEST(RenderCommand, RenderingDoesNotChangeTheRunsMetrics) {
  const fs::path dir = test::temp_dir("render_same");
  const std::string scene = short_scene(dir);
  ASSERT_EQ(test::run_tubeswarm("run '" + scene + "' --out '" + (dir / "run").string() + "' -q").status, 0);
  ASSERT_EQ(test::run_tubeswarm("render '" + scene + "' --out '" + (dir / "render").string() + "' --no-plots -q").status, 0);
  EXPECT_EQ(test::read_file(dir / "run" / "metrics.csv"), test::read_file(dir / "render" / "metrics.csv"));
  auto a = read_json(dir / "run" / "summary.json"), b = read_json(dir / "render" / "summary.json");
  for (auto* j : {&a, &b}) {
    j->erase("wall_seconds");
    j->erase("render");
  }
  EXPECT_EQ(a, b);
  fs::remove_all(dir);
}

TEST(RenderCommand, FlagsOverrideTheRenderBlock) {
  const fs::path dir = test::temp_dir("render_flags");
  const auto r = test::run_tubeswarm("render '" + short_scene(dir) + "' --out '" + (dir / "out").string() +
                                     "' --no-video --frames --no-plots --width 128 --height 64 --fps 5 --layer error "
                                     "--camera follow --samples 1 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto render = read_json(dir / "out" / "summary.json").at("render");
  EXPECT_EQ(render.at("frames"), 6);
  EXPECT_EQ(render.at("layer"), "error");
  EXPECT_EQ(render.at("camera"), "follow");
  EXPECT_EQ(read_png((dir / "out" / "frames" / "frame_00005.png").string()).width, 128);
  EXPECT_FALSE(fs::exists(dir / "out" / "video.mp4"));
  EXPECT_FALSE(fs::exists(dir / "out" / "plots"));
  fs::remove_all(dir);
}

TEST(RenderCommand, WithoutFfmpegItSaysSoAndPngFramesStillWork) {
  const fs::path dir = test::temp_dir("render_noffmpeg");
  const std::string scene = short_scene(dir), out = (dir / "out").string();
  const auto r = test::run_tubeswarm_in("", "render '" + scene + "' --out '" + out + "' -q; exit $?");
  ASSERT_EQ(r.status, 0) << r.output;  // with ffmpeg on PATH
  const std::string exe = TUBESWARM_EXE;
  auto without = [&](const std::string& args) { return test::run_shell("PATH=/nonexistent '" + exe + "' " + args + " 2>&1"); };
  const auto a = without("render '" + scene + "' --out '" + (dir / "a").string() + "'");
  EXPECT_EQ(a.status, 2) << a.output;
  EXPECT_NE(a.output.find("ffmpeg is not on PATH"), std::string::npos) << a.output;
  EXPECT_FALSE(fs::exists(dir / "a")) << "nothing is written before the error";
  const auto b = without("render '" + scene + "' --out '" + (dir / "b").string() + "' --frames --no-plots -q");
  EXPECT_EQ(b.status, 0) << b.output;
  EXPECT_NE(b.output.find("PNG frames only"), std::string::npos) << b.output;
  EXPECT_TRUE(fs::exists(dir / "b" / "frames" / "frame_00010.png"));
  EXPECT_FALSE(fs::exists(dir / "b" / "video.mp4"));
  fs::remove_all(dir);
}

TEST(RenderCommand, BadRenderFieldsNameTheFieldAndWriteNothing) {
  const fs::path dir = test::temp_dir("render_bad");
  const std::string scene = short_scene(dir);
  const auto odd = test::run_tubeswarm("render '" + scene + "' --out '" + (dir / "o").string() + "' --width 161");
  EXPECT_EQ(odd.status, 2);
  EXPECT_NE(odd.output.find("render.width"), std::string::npos) << odd.output;
  EXPECT_NE(odd.output.find("even"), std::string::npos) << odd.output;
  const auto layer = test::run_tubeswarm("render '" + scene + "' --out '" + (dir / "o").string() + "' --set render.layer=densty");
  EXPECT_EQ(layer.status, 2);
  EXPECT_NE(layer.output.find("did you mean 'density'?"), std::string::npos) << layer.output;
  const auto nothing = test::run_tubeswarm("render '" + scene + "' --out '" + (dir / "o").string() + "' --no-video");
  EXPECT_EQ(nothing.status, 2);
  EXPECT_NE(nothing.output.find("--no-video without --frames"), std::string::npos) << nothing.output;
  EXPECT_FALSE(fs::exists(dir / "o"));
  fs::remove_all(dir);
}

// --from 0.3 --to 0.7 at 10 fps: frames 3 to 7 (t = 0.3 .. 0.7 s), each the same bytes as in the whole
// render, a video of those 5, and the run's metrics those of the whole run.
TEST(RenderCommand, FromAndToWriteOnlyTheFramesOfThatWindowOfTheWholeRun) {
  const fs::path dir = test::temp_dir("render_window");
  const std::string scene = short_scene(dir);
  const fs::path whole = dir / "whole", part = dir / "part";
  ASSERT_EQ(test::run_tubeswarm("render '" + scene + "' --out '" + whole.string() + "' --frames --no-plots -q").status, 0);
  const auto r = test::run_tubeswarm("render '" + scene + "' --out '" + part.string() + "' --frames --no-plots --from 0.3 --to 0.7");
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(part / "frames")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names.front(), test::frame_name(3)) << "the first frame is t = 0.3 s";
  EXPECT_EQ(names.back(), test::frame_name(7));
  for (const std::string& name : names)
    EXPECT_EQ(test::read_file(part / "frames" / name), test::read_file(whole / "frames" / name)) << name;
  EXPECT_EQ(test::probe_video(part / "video.mp4").at("nb_read_frames"), "5");
  EXPECT_EQ(read_json(part / "summary.json").at("render").at("frames"), 5);
  EXPECT_EQ(test::read_file(part / "metrics.csv"), test::read_file(whole / "metrics.csv"));
  EXPECT_NE(r.output.find("frame_00003.png .. frame_00007.png"), std::string::npos) << r.output;
  // --from alone runs to the end; --to alone starts at 0.
  const auto from = test::run_tubeswarm("render '" + scene + "' --out '" + (dir / "from").string() + "' --frames --no-video --no-plots -q --from 0.85");
  ASSERT_EQ(from.status, 0) << from.output;
  EXPECT_TRUE(fs::exists(dir / "from" / "frames" / test::frame_name(9)));
  EXPECT_TRUE(fs::exists(dir / "from" / "frames" / test::frame_name(10)));
  EXPECT_FALSE(fs::exists(dir / "from" / "frames" / test::frame_name(8)));
  fs::remove_all(dir);
}

TEST(RenderCommand, BadFromAndToNameTheOptionAndWriteNothing) {
  const fs::path dir = test::temp_dir("render_window_bad");
  const std::string scene = short_scene(dir);
  const std::pair<std::string, std::string> cases[] = {
      {"--from -1", "command line (--from -1): expected a time in seconds from 0 to the run's duration, 1 s, got -1"},
      {"--from soon", "command line (--from soon): expected a time in seconds from 0 to the run's duration, 1 s, got 'soon', not a number"},
      {"--to nan", "command line (--to nan): expected a time in seconds"},
      {"--to 2", "command line (--to 2): expected a time in seconds from 0 to the run's duration, 1 s, got 2"},
      {"--from 0.5 --to 0.5", "command line (--from 0.5 --to 0.5): expected --to after --from (0.5 s), got 0.5"},
      {"--from 0.6 --to 0.2", "command line (--from 0.6 --to 0.2): expected --to after --from"},
      {"--from 1", "command line (--from 1): expected --from before the run's end, 1 s, got 1"},
      {"--from 0.31 --to 0.39", "command line (--from 0.31 --to 0.39): the window holds no frame: at 10 fps frames fall every 0.1 s"},
  };
  for (const auto& [flags, says] : cases) {
    const auto r = test::run_tubeswarm("render '" + scene + "' --out '" + (dir / "o").string() + "' " + flags);
    EXPECT_EQ(r.status, 2) << flags;
    EXPECT_NE(r.output.find(says), std::string::npos) << flags << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / "o")) << flags;
  }
  const auto help = test::run_tubeswarm("render --help");
  EXPECT_NE(help.output.find("--from"), std::string::npos);
  EXPECT_NE(help.output.find("--to"), std::string::npos);
  fs::remove_all(dir);
}

TEST(RenderCommand, CtrlCFinishesTheVideoSoFarAndMarksTheSummaryIncomplete) {
  const fs::path dir = test::temp_dir("render_sigint");
  const std::string scene = test::write_file(dir / "long.yaml",
      test::straight_tube_yaml(40, 2, "    - grid: {origin: [2, -1], rows: 2, columns: 3, spacing: [1.2, 1.2]}\n",
                               "simulation: {duration: 60}\nrender: {width: 160, height: 96, fps: 30}\n"));
  const fs::path out = dir / "out";
  const std::string exe = TUBESWARM_EXE, out_s = out.string();
  std::vector<std::string> args{exe, "render", scene, "--out", out_s, "-q", "--no-plots"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  // ffmpeg writes the file's header once it has the first frame: frames are being rendered.
  ASSERT_TRUE(test::await([&] {
    std::error_code ec;
    return fs::file_size(out / "video.mp4.partial", ec) > 0 && !ec;
  }, "ffmpeg writing video.mp4.partial", 60, pid));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto summary = read_json(out / "summary.json");
  EXPECT_FALSE(summary.at("completed").get<bool>());
  EXPECT_EQ(summary.at("stopped_by"), "SIGINT");
  const long frames = summary.at("render").at("frames").get<long>();
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, 1801);
  EXPECT_EQ(test::probe_video(out / "video.mp4").at("nb_read_frames"), std::to_string(frames));
  EXPECT_FALSE(fs::exists(out / "video.mp4.partial"));
  fs::remove_all(dir);
}

TEST(RenderCommand, AnFfmpegThatFailsIsReportedInItsOwnWordsAndLeavesNoVideo) {
  const fs::path dir = test::temp_dir("render_badffmpeg");
  const std::string scene = short_scene(dir);
  fs::create_directories(dir / "bin");
  test::write_file(dir / "bin" / "ffmpeg", "#!/bin/sh\necho 'fake ffmpeg: Unknown encoder libx264' >&2\nexit 1\n");
  fs::permissions(dir / "bin" / "ffmpeg", fs::perms::owner_all);
  const auto r = test::run_tubeswarm_in("", "render '" + scene + "' --out '" + (dir / "out").string() +
                                             "' --no-plots 2>&1; exit $?");
  ASSERT_EQ(r.status, 0) << "the real ffmpeg works: " << r.output;
  const std::string cmd = "PATH='" + (dir / "bin").string() + "':$PATH '" + std::string(TUBESWARM_EXE) + "' render '" +
                          scene + "' --out '" + (dir / "bad").string() + "' --no-plots 2>&1";
  const auto [status, output] = test::run_shell(cmd);
  EXPECT_EQ(status, 1) << output;
  EXPECT_NE(output.find("rendering failed"), std::string::npos) << output;
  EXPECT_NE(output.find("fake ffmpeg: Unknown encoder libx264"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "bad" / "video.mp4"));
  EXPECT_FALSE(fs::exists(dir / "bad" / "video.mp4.partial"));
  EXPECT_FALSE(fs::exists(dir / "bad" / "video.mp4.ffmpeg.log"));
  fs::remove_all(dir);
}

TEST(RenderCommand, FindsItsShadersAndPlotsWhereverItIsRunFrom) {
  const fs::path dir = test::temp_dir("render_anywhere");
  const std::string scene = short_scene(dir);
  const auto r = test::run_tubeswarm_in("/", "render '" + scene + "' --out '" + (dir / "out").string() + "' --no-video --frames -q");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "frames" / "frame_00010.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "plots" / "amd.png"));
  fs::remove_all(dir);
}

// The dynamic loader's list of what a command loaded (LD_DEBUG=files names every object it opens).
std::string loaded_libraries(const std::string& args) {
  return test::run_shell("LD_DEBUG=files " + std::string(TUBESWARM_EXE) + " " + args + " 2>&1 >/dev/null").output;
}

TEST(RenderModule, CommandsThatDrawNothingNeverLoadTheRenderer) {
  const fs::path dir = test::temp_dir("render_module_lazy");
  const std::string scene = short_scene(dir);
  for (const std::string& args : {std::string("--help"), "validate '" + scene + "'",
                                  "run '" + scene + "' --out '" + (dir / "run").string() + "' -q",
                                  "bench '" + scene + "' --steps 5"}) {
    const std::string loaded = loaded_libraries(args);
    EXPECT_NE(loaded.find("libtubeswarm_core"), std::string::npos) << args << ": LD_DEBUG printed nothing?\n" << loaded;
    EXPECT_EQ(loaded.find("libtubeswarm_render"), std::string::npos) << args;
    EXPECT_EQ(loaded.find("libOSMesa"), std::string::npos) << args;
    EXPECT_EQ(loaded.find("libLLVM"), std::string::npos) << args;
    EXPECT_EQ(loaded.find("libtubeswarm_trajectories"), std::string::npos) << args;
    EXPECT_EQ(loaded.find("libhdf5"), std::string::npos) << args;
  }
  const std::string with_trajectories = loaded_libraries("run '" + scene + "' --out '" + (dir / "h5").string() +
                                                         "' -q --set output.trajectories=true");
  EXPECT_NE(with_trajectories.find("libtubeswarm_trajectories"), std::string::npos);
  EXPECT_NE(with_trajectories.find("libhdf5"), std::string::npos);
  EXPECT_EQ(with_trajectories.find("libOSMesa"), std::string::npos);
  const std::string rendered = loaded_libraries("render '" + scene + "' --out '" + (dir / "render").string() + "' --frames --no-video --no-plots -q");
  EXPECT_NE(rendered.find("libtubeswarm_render"), std::string::npos);
  EXPECT_NE(rendered.find("libOSMesa"), std::string::npos);
  fs::remove_all(dir);
}

TEST(RenderModule, AMissingRendererIsNamedBeforeAnythingIsWritten) {
  const fs::path dir = test::temp_dir("render_module_missing");
  const std::string scene = short_scene(dir);
  fs::copy_file(TUBESWARM_EXE, dir / "tubeswarm");  // without libtubeswarm_render.so beside it
  const auto r = test::run_shell("'" + (dir / "tubeswarm").string() + "' render '" + scene + "' --out '" +
                                 (dir / "out").string() + "' --frames --no-video -q 2>&1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("cannot load the renderer " + (dir / "libtubeswarm_render.so").string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  const auto run = test::run_shell("'" + (dir / "tubeswarm").string() + "' run '" + scene + "' --out '" +
                                   (dir / "run").string() + "' -q 2>&1");
  EXPECT_EQ(run.status, 0) << run.output;  // everything else works without it
  fs::remove_all(dir);
}

TEST(CompareCommand, RunsBothControllersIntoOneVideoAndOneAmdPlot) {
  const fs::path dir = test::temp_dir("compare_cli");
  const auto r = test::run_tubeswarm("compare '" + short_scene(dir) + "' --out '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path out = dir / "out";
  EXPECT_EQ(read_json(out / "flow_adaptive" / "summary.json").at("controller"), "flow_adaptive");
  EXPECT_EQ(read_json(out / "baseline" / "summary.json").at("controller"), "baseline");
  EXPECT_EQ(test::probe_video(out / "video.mp4").at("nb_read_frames"), "11");
  EXPECT_GT(read_png((out / "plots" / "amd_comparison.png").string()).width, 400);
  EXPECT_NE(r.output.find("baseline"), std::string::npos);
  fs::remove_all(dir);
}

TEST(BatchCommand, AFailingSceneDoesNotStopTheOthersAndTheExitStatusSaysSo) {
  const fs::path dir = test::temp_dir("batch_cli");
  const std::string good = short_scene(dir, "good.yaml"), other = short_scene(dir, "other.yaml");
  const std::string bad = test::write_file(dir / "bad.yaml", "tube: {curve: [{line: {to: [10, 0]}}], radius: 2}\nrobots: 3\n");
  const auto r = test::run_tubeswarm("batch '" + good + "' '" + bad + "' '" + other + "' --out '" + (dir / "out").string() +
                                     "' --jobs 2 --no-plots");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("2 of 3 scenes rendered"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad input"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2:9"), std::string::npos) << "the child's message, with its place: " << r.output;
  EXPECT_EQ(test::probe_video(dir / "out" / "good" / "video.mp4").at("nb_read_frames"), "11");
  EXPECT_TRUE(fs::exists(dir / "out" / "other" / "summary.json"));
  const std::string csv = test::read_file(dir / "out" / "batch.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_NE(csv.find(",ok,"), std::string::npos);
  // The renders ran as jobs of the sweep's pool: how each ended in status/, a failed one's whole log in logs/.
  EXPECT_NE(test::read_file(dir / "out" / "logs" / "bad.log").find("bad.yaml:2:9"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out" / "logs" / "good.log")) << "a render that succeeded leaves no log";
  EXPECT_EQ(read_json(dir / "out" / "status" / "bad.json").at("exit"), 2);
  EXPECT_EQ(read_json(dir / "out" / "status" / "good.json").at("exit"), 0);
  fs::remove_all(dir);
}

// A batch's status/ or logs/ that is a link is refused before any render, and what it points at is left
// as it was: a status is never deleted, nor a log written, through a link tubeswarm did not make.
TEST(BatchCommand, AStatusOrLogFolderThatIsALinkIsRefusedAndItsTargetLeftAlone) {
  for (const char* sub : {"status", "logs"}) {
    const fs::path dir = test::temp_dir(std::string("batch_link_") + sub);
    const std::string bad = test::write_file(dir / "bad.yaml", "tube: {curve: [{line: {to: [10, 0]}}], radius: 2}\nrobots: 3\n");
    fs::create_directories(dir / "elsewhere");
    test::write_file(dir / "elsewhere" / "bad.json", "theirs");
    test::write_file(dir / "elsewhere" / "bad.log", "theirs");
    fs::create_directories(dir / "out");
    fs::create_directory_symlink(dir / "elsewhere", dir / "out" / sub);
    const auto r = test::run_tubeswarm("batch '" + bad + "' --out '" + (dir / "out").string() + "' --no-plots -q");
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("symbolic link"), std::string::npos) << sub << ": " << r.output;
    EXPECT_EQ(test::read_file(dir / "elsewhere" / "bad.json"), "theirs") << sub;
    EXPECT_EQ(test::read_file(dir / "elsewhere" / "bad.log"), "theirs") << sub;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "elsewhere"), fs::directory_iterator()), 2) << sub;
    fs::remove_all(dir);
  }
}

TEST(BatchCommand, AllGoodScenesExitZero) {
  const fs::path dir = test::temp_dir("batch_ok");
  const auto r = test::run_tubeswarm("batch '" + short_scene(dir) + "' --out '" + (dir / "out").string() +
                                     "' --no-video --frames --no-plots");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 of 1 scenes rendered"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "short" / "frames" / "frame_00010.png"));
  fs::remove_all(dir);
}

TEST(BatchCommand, CtrlCStopsEveryRenderPrintsTheTableAndExits130) {
  const fs::path dir = test::temp_dir("batch_sigint");
  const std::string body = test::straight_tube_yaml(40, 2, "    - grid: {origin: [2, -1], rows: 2, columns: 3, spacing: [1.2, 1.2]}\n",
                                                    "simulation: {duration: 600}\nrender: {width: 320, height: 180, fps: 60}\n");
  const std::string a = test::write_file(dir / "a.yaml", body), b = test::write_file(dir / "b.yaml", body),
                    c = test::write_file(dir / "c.yaml", body);
  const fs::path out = dir / "out";
  // Through a shell in its own process group, as a terminal's Ctrl-C reaches every process of the job.
  const std::string cmd = "setsid sh -c '\"" + std::string(TUBESWARM_EXE) + "\" batch " + a + " " + b + " " + c + " --out " +
                          out.string() + " --jobs 2 --no-plots > " + (dir / "log").string() + " 2>&1; echo $? > " +
                          (dir / "status").string() + "' & echo $!";
  FILE* p = ::popen(cmd.c_str(), "r");
  char pid_text[32] = {};
  ASSERT_NE(std::fgets(pid_text, sizeof pid_text, p), nullptr);
  ::pclose(p);
  const pid_t group = static_cast<pid_t>(std::stol(pid_text));
  const auto writing = [&](const char* name) {
    std::error_code ec;
    return fs::file_size(out / name / "video.mp4.partial", ec) > 0 && !ec;
  };
  ASSERT_TRUE(test::await([&] { return writing("a") && writing("b"); }, "ffmpeg writing a's and b's videos", 60));
  ::kill(-group, SIGINT);
  // The shell writes the status line once batch has ended: the event is the whole line.
  ASSERT_TRUE(test::await([&] {
    std::ifstream in(dir / "status");
    std::string line;
    return std::getline(in, line) && !in.eof();
  }, "the batch's exit status in " + (dir / "status").string(), 60));
  const std::string status = test::read_file(dir / "status"), log = test::read_file(dir / "log");
  EXPECT_EQ(status, "130\n") << log;
  EXPECT_NE(log.find("not started (stopped)"), std::string::npos) << log;
  EXPECT_NE(log.find("stopped"), std::string::npos) << log;
  for (const char* name : {"a", "b"}) {
    const auto summary = read_json(out / name / "summary.json");
    EXPECT_FALSE(summary.at("completed").get<bool>()) << name;
    EXPECT_EQ(test::probe_video(out / name / "video.mp4").at("nb_read_frames"), std::to_string(summary.at("render").at("frames").get<long>()));
  }
  EXPECT_FALSE(fs::exists(out / "c")) << "c was never started";
  fs::remove_all(dir);
}

// The simulation reaches its duration when duration x fps is not whole: frames are a view of the run.
TEST(RenderCommand, TheRunReachesItsDurationWhateverTheFrameRate) {
  const fs::path dir = test::temp_dir("render_duration");
  const std::string scene = short_scene(dir);
  for (const auto& [flags, duration] : {std::pair{"--duration 0.05 --width 64 --height 64", 0.05},
                                        std::pair{"--fps 7 --duration 2.9", 2.9}}) {
    const auto r = test::run_tubeswarm("render '" + scene + "' --out '" + (dir / "out").string() + "' --no-plots " + flags);
    ASSERT_EQ(r.status, 0) << r.output;
    const auto summary = read_json(dir / "out" / "summary.json");
    EXPECT_TRUE(summary.at("completed").get<bool>()) << flags;
    EXPECT_DOUBLE_EQ(summary.at("t_reached").get<double>(), duration) << flags;
    const std::string csv = test::read_file(dir / "out" / "metrics.csv");
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    EXPECT_DOUBLE_EQ(std::stod(last.substr(0, last.find(','))), duration) << flags << ": the final row";
  }
  fs::remove_all(dir);
}

// --out is a folder name, never an ffmpeg URL or option: the video lands in the folder of that name.
TEST(RenderCommand, AnOutputPathReachesFfmpegAsAFileOnly) {
  const fs::path dir = test::temp_dir("render_url");
  const std::string scene = short_scene(dir);
  for (const std::string out : {"http://127.0.0.1:9", "pipe:", "-y"}) {
    const auto r = test::run_tubeswarm_in(dir.string(), "render '" + scene + "' --out '" + out + "' --no-plots --duration 0.2 -q");
    EXPECT_EQ(r.status, 0) << out << ": " << r.output;
    EXPECT_TRUE(fs::is_regular_file(dir / fs::path(out) / "video.mp4")) << out;
    EXPECT_EQ(test::probe_video(dir / fs::path(out) / "video.mp4").at("codec_name"), "h264") << out;
  }
  fs::remove_all(dir);
}

// An ffmpeg that never reads its input: a clear error within the stall limit, and no ffmpeg left behind.
TEST(RenderCommand, AnFfmpegThatTakesNoFramesTimesOut) {
  const fs::path dir = test::temp_dir("render_stall");
  fs::create_directories(dir / "bin");
  test::write_file(dir / "bin" / "ffmpeg", "#!/bin/sh\necho $$ > " + (dir / "ffmpeg.pid").string() + "\nexec sleep 600\n");
  fs::permissions(dir / "bin" / "ffmpeg", fs::perms::owner_all);
  const auto r = test::run_shell("PATH='" + (dir / "bin").string() + ":/usr/bin:/bin' TUBESWARM_FFMPEG_STALL_SECONDS=1 '" +
                                 std::string(TUBESWARM_EXE) + "' render '" + short_scene(dir) + "' --out '" +
                                 (dir / "out").string() + "' --no-plots --width 320 --height 320 2>&1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("ffmpeg took no frame data for 1 s: it has hung"), std::string::npos) << r.output;
  const pid_t ffmpeg = static_cast<pid_t>(std::stol(test::read_file(dir / "ffmpeg.pid")));
  EXPECT_FALSE(test::process_alive(ffmpeg)) << "the stalled ffmpeg is still running";
  EXPECT_FALSE(fs::exists(dir / "out" / "video.mp4.partial"));
  fs::remove_all(dir);
}

// kill -9 of tubeswarm takes ffmpeg with it (PR_SET_PDEATHSIG); the next command into the folder clears
// what the killed one left.
TEST(RenderCommand, AKilledRenderTakesFfmpegAlongAndTheNextRunClearsItsLeftovers) {
  const fs::path dir = test::temp_dir("render_kill9");
  const fs::path out = dir / "out";
  const std::string scene = test::write_file(dir / "long.yaml", test::straight_tube_yaml(
      40, 2, "    - grid: {origin: [2, -1], rows: 2, columns: 3, spacing: [1.2, 1.2]}\n",
      "simulation: {duration: 600}\nrender: {width: 320, height: 180, fps: 60}\n"));
  const std::string o = out.string();
  const pid_t pid = test::spawn_tubeswarm({"render", scene, "--out", o, "--no-plots", "-q"});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  ASSERT_TRUE(test::await([&] {
    std::error_code ec;
    return fs::file_size(out / "video.mp4.partial", ec) > 0 && !ec;
  }, "ffmpeg writing video.mp4.partial", 60, pid));
  // ffmpeg is the child of tubeswarm.
  const std::vector<pid_t> children = test::children(pid);
  ASSERT_EQ(children.size(), 1u);
  const pid_t ffmpeg = children[0];
  ::kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(test::await([&] { return !test::process_alive(ffmpeg); }, "ffmpeg ending after tubeswarm's kill -9", 3));
  EXPECT_TRUE(fs::exists(out / "video.mp4.partial"));
  const auto r = test::run_tubeswarm("run '" + short_scene(dir) + "' --out '" + o + "' -q");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == ".tubeswarm" || name == "metrics.csv" || name == "contacts.csv" || name == "violations.csv" ||
                name == "stalls.csv" || name == "summary.json") << "left behind: " << name;
  }
  fs::remove_all(dir);
}

// Folders decided before anything runs: unique, and apart from batch.csv; each robot count from its own scene.
TEST(BatchCommand, SceneFoldersNeverClash) {
  const fs::path dir = test::temp_dir("batch_names");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  auto scene = [&](const fs::path& path, int columns) {
    return test::write_file(path, test::straight_tube_yaml(20, 2, "    - grid: {origin: [2, 0], rows: 1, columns: " +
                                                                     std::to_string(columns) + ", spacing: 1.2}\n",
                                                           "simulation: {duration: 0.1}\n"));
  };
  const std::vector<std::pair<std::string, int>> scenes = {
      {scene(dir / "a" / "good.yaml", 1), 1}, {scene(dir / "b" / "good.yaml", 2), 2}, {scene(dir / "good_2.yaml", 3), 3},
      {scene(dir / "x.yaml", 4), 4},          {scene(dir / "x.log.yaml", 5), 5},      {scene(dir / "batch.csv.yaml", 6), 6},
      {scene(dir / "..yaml", 7), 7},          {scene(dir / "plots.yaml", 8), 8}};
  std::string list;
  for (const auto& [path, n] : scenes) list += " '" + path + "'";
  const auto r = test::run_tubeswarm("batch" + list + " --out '" + (dir / "out").string() + "' --no-video --frames --no-plots -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> folders = {"good", "good_2", "good_2_2", "x", "x.log", "batch.csv_2", "scene", "scene_plots"};
  for (size_t k = 0; k < scenes.size(); ++k)
    EXPECT_EQ(read_json(dir / "out" / folders[k] / "summary.json").at("robots").get<int>(), scenes[k].second) << folders[k];
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "batch.csv"));
  fs::remove_all(dir);
}

// SIGTERM to batch alone (a scheduler's stop) reaches every render; a render blocked reading its scene
// stops too.
TEST(BatchCommand, SigtermReachesEveryRenderEvenOneBlockedOnItsScene) {
  const fs::path dir = test::temp_dir("batch_sigterm");
  const std::string body = test::straight_tube_yaml(40, 2, "    - grid: {origin: [2, -1], rows: 2, columns: 3, spacing: [1.2, 1.2]}\n",
                                                    "simulation: {duration: 600}\nrender: {width: 320, height: 180, fps: 60}\n");
  const std::string a = test::write_file(dir / "a.yaml", body);
  const std::string fifo = (dir / "blocked.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path out = dir / "out";
  const pid_t pid = test::spawn_tubeswarm({"batch", a, fifo, "--out", out.string(), "--jobs", "2", "--no-plots", "-q"});
  ASSERT_GT(pid, 0);
  test::KillOnExit reaper{pid};  // a failed assertion leaves no process behind
  // The second render is blocked opening its FIFO scene, and the first is rendering: both are under way.
  const auto blocked_on_fifo = [&] {
    for (pid_t child : test::children(pid)) {
      std::ifstream in("/proc/" + std::to_string(child) + "/cmdline");
      const std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (cmdline.find("blocked.yaml") != std::string::npos && test::in_system_call(child, SYS_openat)) return true;
    }
    return false;
  };
  ASSERT_TRUE(test::await([&] {
    std::error_code ec;
    return fs::file_size(out / "a" / "video.mp4.partial", ec) > 0 && !ec && blocked_on_fifo();
  }, "a's video under way and the other render blocked opening its FIFO", 60, pid));
  ::kill(pid, SIGTERM);
  ASSERT_EQ(test::wait_exit(pid, 30.0), 128 + SIGTERM) << "-1: batch still running 30 s after SIGTERM";
  const std::string csv = test::read_file(out / "batch.csv");
  EXPECT_NE(csv.find("a.yaml,6,"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_EQ(csv.find(",ok,"), std::string::npos) << "no render may be marked ok: " << csv;
  EXPECT_NE(csv.find("stopped by SIGTERM while opening the scene file"), std::string::npos) << csv;
  EXPECT_FALSE(read_json(out / "a" / "summary.json").at("completed").get<bool>());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
