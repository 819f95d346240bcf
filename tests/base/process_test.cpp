// The process layer: programs on PATH found where they are executable; children started, waited for with a
// deadline or passing a stop on, their output captured, their end said.
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "base/interrupt.hpp"
#include "base/process.hpp"
#include "base/stopwatch.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

TEST(Programs, FindsProgramsOnPath) {
  EXPECT_TRUE(find_program("sh").has_value());
  EXPECT_FALSE(find_program("no-such-program-tubeswarm").has_value());
}

TEST(Programs, SkipsFilesThatAreNotExecutableAndFolders) {
  const fs::path dir = fs::temp_directory_path() / "tubeswarm_programs_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "ffmpeg-folder");
  std::ofstream(dir / "plain") << "#!/bin/sh\n";
  const std::string path = std::getenv("PATH");
  ::setenv("PATH", (":" + dir.string() + ":/bin").c_str(), 1);
  EXPECT_FALSE(find_program("plain").has_value());          // not executable
  EXPECT_FALSE(find_program("ffmpeg-folder").has_value());  // a folder
  fs::permissions(dir / "plain", fs::perms::owner_all);
  EXPECT_EQ(find_program("plain"), (dir / "plain").string());
  ::setenv("PATH", path.c_str(), 1);
  fs::remove_all(dir);
}

TEST(Process, CaptureReadsBothStreamsWhicheverFillsFirst) {
  // 1 MB on stderr before anything on stdout: read one stream after the other, the child would block on a
  // full stderr pipe while we wait on stdout.
  const Captured c = capture({"sh", "-c", "head -c 1000000 /dev/zero >&2; printf out; exit 0"});
  EXPECT_TRUE(c.ok);
  EXPECT_EQ(c.out, "out");
  EXPECT_EQ(c.err.size(), 1000000u);
  const Captured failed = capture({"sh", "-c", "echo why >&2; exit 3"});
  EXPECT_FALSE(failed.ok);
  EXPECT_EQ(failed.err, "why\n");
  const Captured missing = capture({"no-such-program-tubeswarm"});
  EXPECT_FALSE(missing.ok);
  EXPECT_EQ(missing.err, "no-such-program-tubeswarm is not on PATH");
}

TEST(Process, WaitChildKeepsItsDeadlineAndSaysHowTheChildEnded) {
  const pid_t pid = start_child({*find_program("sleep"), "5"}, {});
  const Clock::time_point start = Clock::now();
  EXPECT_FALSE(wait_child(pid, {.deadline_seconds = 0.2}).has_value()) << "still running at its deadline";
  EXPECT_LT(seconds_since(start), 2.0);
  ::kill(pid, SIGKILL);
  const std::optional<int> status = wait_child(pid);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(exit_code(*status), 128 + SIGKILL);
  EXPECT_EQ(ended_how(*status), std::string("killed by signal ") + strsignal(SIGKILL));
  const pid_t three = start_child({*find_program("sh"), "-c", "exit 3"}, {});
  const int s = *wait_child(three);
  EXPECT_EQ(exit_code(s), 3);
  EXPECT_EQ(ended_how(s), "exit status 3");
  EXPECT_THROW(wait_child(three), std::runtime_error) << "already waited for: not ours any more";
}

TEST(Process, AStopSignalIsPassedOnToTheChildOnce) {
  const pid_t pid = start_child({*find_program("sleep"), "30"}, {});
  stop_signal = SIGTERM;  // as the handler would set it
  const Clock::time_point start = Clock::now();
  const std::optional<int> status = wait_child(pid, {.deadline_seconds = 10.0, .pass_on_stop = true});
  stop_signal = 0;
  ASSERT_TRUE(status.has_value()) << "the child did not get the stop";
  EXPECT_TRUE(WIFSIGNALED(*status));
  EXPECT_EQ(WTERMSIG(*status), SIGTERM);
  EXPECT_LT(seconds_since(start), 5.0);
}

TEST(Process, EnvironmentDefaultsFillOnlyWhatIsNotSet) {
  ::setenv("TUBESWARM_TEST_SET", "mine", 1);
  ::unsetenv("TUBESWARM_TEST_UNSET");
  const std::vector<std::string> env = environment_with_defaults({"TUBESWARM_TEST_SET=default", "TUBESWARM_TEST_UNSET=4"});
  auto count = [&](const std::string& entry) { return std::count(env.begin(), env.end(), entry); };
  EXPECT_EQ(count("TUBESWARM_TEST_SET=mine"), 1);
  EXPECT_EQ(count("TUBESWARM_TEST_SET=default"), 0);
  EXPECT_EQ(count("TUBESWARM_TEST_UNSET=4"), 1);
  ::unsetenv("TUBESWARM_TEST_SET");
}

// shell_quoted's word is the text itself to a real shell: sh prints each hostile value back unchanged, one
// argument each, and nothing in them runs (no file appears).
TEST(Process, AShellQuotedWordIsItsTextToARealShell) {
  const fs::path dir = fs::temp_directory_path() / ("tubeswarm_quoted_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string marker = (dir / "ran").string();
  const std::vector<std::string> words = {"it's", "$(touch " + marker + ")", "`touch " + marker + "`", "a b\tc",
                                          "; touch " + marker, "\"double\" & '", "'", "", "%j\\n$HOME*?[x]", "line\nnext"};
  std::string command = "printf '%s\\0'";
  for (const std::string& w : words) command += " " + shell_quoted(w);
  const Captured r = capture({"sh", "-c", command});
  ASSERT_TRUE(r.ok) << r.err;
  std::vector<std::string> back;
  for (size_t at = 0; at < r.out.size();) {
    const size_t end = r.out.find('\0', at);
    back.push_back(r.out.substr(at, end - at));
    at = end + 1;
  }
  EXPECT_EQ(back, words);
  EXPECT_FALSE(fs::exists(marker));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
