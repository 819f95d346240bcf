// What tubeswarm writes and deletes: never through a link it did not make, never over a device or a FIFO.
#include "base/file_system.hpp"

#include <filesystem>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "sweep_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

TEST(FileSystem, EntriesAreSeenWithoutFollowingLinks) {
  const fs::path dir = test::temp_dir("entries");
  test::write_file(dir / "file", "x");
  fs::create_directory(dir / "folder");
  fs::create_symlink(dir / "folder", dir / "link");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  EXPECT_EQ(entry_at((dir / "file").string()), Entry::File);
  EXPECT_EQ(entry_at((dir / "folder").string()), Entry::Folder);
  EXPECT_EQ(entry_at((dir / "link").string()), Entry::Link);
  EXPECT_EQ(entry_at((dir / "fifo").string()), Entry::Other);
  EXPECT_EQ(entry_at("/dev/null"), Entry::Other);
  EXPECT_EQ(entry_at((dir / "none").string()), Entry::None);
  EXPECT_NO_THROW(check_folder_target((dir / "folder").string(), "the output folder"));
  EXPECT_THROW(check_folder_target((dir / "link").string(), "the output folder"), std::runtime_error);
  EXPECT_NO_THROW(check_file_target((dir / "file").string(), "the PNG file"));
  EXPECT_THROW(check_file_target((dir / "fifo").string(), "the PNG file"), std::runtime_error);
  fs::remove_all(dir);
}

// A link left at a temporary's name (planted, or a crash's) is replaced by a new file; its target keeps
// its bytes.
TEST(FileSystem, ANewFileReplacesALinkAtItsNameAndNeverWritesThroughIt) {
  const fs::path dir = test::temp_dir("new_file");
  const std::string victim = test::write_file(dir / "victim", "precious");
  fs::create_symlink(victim, dir / "metrics.csv.tmp.1");
  const int fd = create_new_file((dir / "metrics.csv.tmp.1").string());
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::write(fd, "new", 3), 3);
  ::close(fd);
  EXPECT_EQ(test::read_file(victim), "precious");
  EXPECT_EQ(entry_at((dir / "metrics.csv.tmp.1").string()), Entry::File);
  EXPECT_EQ(test::read_file(dir / "metrics.csv.tmp.1"), "new");
  fs::remove_all(dir);
}

// run --out, preview --out and a sweep's own folders, given as links, devices, FIFOs or nothing: refused
// with exit 2, the link's target untouched.
TEST(FileSystem, OutputPathsThatAreLinksDevicesOrEmptyAreRefused) {
  const fs::path dir = test::temp_dir("out_links");
  fs::create_directory(dir / "target");
  const std::string victim = test::write_file(dir / "target/summary.json", "precious");
  fs::create_symlink(dir / "target", dir / "link");
  const std::string scene = test::source_path("scenes/paper_narrow.yaml");
  const auto run = test::run_tubeswarm("run " + scene + " --duration 0.1 --out '" + (dir / "link").string() + "'");
  EXPECT_EQ(run.status, 2) << run.output;
  EXPECT_NE(run.output.find("is a symbolic link"), std::string::npos) << run.output;
  EXPECT_EQ(test::read_file(victim), "precious");
  const auto empty = test::run_tubeswarm("run " + scene + " --duration 0.1 --out ''");
  EXPECT_EQ(empty.status, 2) << empty.output;
  EXPECT_NE(empty.output.find("an empty path"), std::string::npos) << empty.output;
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  for (const std::string& out : {(dir / "fifo").string(), std::string("/dev/null"), std::string("")}) {
    const auto preview = test::run_tubeswarm("preview " + scene + " --out '" + out + "'");
    EXPECT_EQ(preview.status, 2) << out << ": " << preview.output;
    EXPECT_EQ(preview.output.rfind("tubeswarm: command line (--out", 0), 0u) << preview.output;
  }
  EXPECT_EQ(entry_at((dir / "fifo").string()), Entry::Other);  // still the FIFO
  fs::remove_all(dir);
}

// A sweep folder whose runs/ or status/ is a link: the sweep once deleted the files in the link's target
// when the plan changed. Now it refuses the folder and deletes nothing.
TEST(FileSystem, ASweepFolderWhoseRunsOrStatusIsALinkIsRefusedAndNothingIsDeleted) {
  const fs::path dir = test::temp_dir("sweep_links");
  const std::string spec = test::small_spec(dir, 0.2);
  ASSERT_EQ(test::run_tubeswarm("sweep '" + spec + "' --out '" + (dir / "out").string() + "' -q").status, 0);
  for (const std::string sub : {"runs", "status", "logs", "plots"}) {
    fs::create_directories(dir / "victim");
    const std::string victim = test::write_file(dir / "victim/p999-r00.json", "precious");
    fs::rename(dir / "out" / sub, dir / (sub + ".real"));
    fs::create_symlink(dir / "victim", dir / "out" / sub);
    const auto r = test::run_tubeswarm("sweep '" + test::small_spec(dir, 0.3) + "' --out '" + (dir / "out").string() + "' -q");
    EXPECT_EQ(r.status, 2) << sub << ": " << r.output;
    EXPECT_NE(r.output.find("holds " + sub + " as a symbolic link"), std::string::npos) << r.output;
    EXPECT_EQ(test::read_file(victim), "precious") << sub;
    fs::remove(dir / "out" / sub);
    fs::rename(dir / (sub + ".real"), dir / "out" / sub);
  }
  // The sweep's folder itself as a link.
  fs::create_symlink(dir / "out", dir / "out_link");
  const auto linked = test::run_tubeswarm("sweep '" + spec + "' --out '" + (dir / "out_link").string() + "' -q");
  EXPECT_EQ(linked.status, 2) << linked.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
