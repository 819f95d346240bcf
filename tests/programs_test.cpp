// Programs on PATH: found where they are executable, not found otherwise.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "programs.hpp"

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

}  // namespace
}  // namespace tubeswarm
