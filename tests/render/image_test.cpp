// PNG files: what is written is read back unchanged; failures name the file and leave nothing behind.
#include <filesystem>

#include <gtest/gtest.h>

#include "render/image.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

namespace fs = std::filesystem;

TEST(Image, APngReadsBackPixelForPixel) {
  Image image(7, 5);
  for (size_t k = 0; k < image.rgba.size(); ++k) image.rgba[k] = static_cast<std::uint8_t>(k * 37 % 256);
  const fs::path dir = test::temp_dir("png");
  for (int level : {kFastPngCompression, 9}) {
    const std::string path = (dir / ("a" + std::to_string(level) + ".png")).string();
    write_png(path, image, level);
    const Image back = read_png(path);
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.rgba, image.rgba);
    EXPECT_EQ(back.pixel(6, 4), image.pixel(6, 4));
  }
  EXPECT_FALSE(fs::exists(dir / "a1.png.partial"));
  fs::remove_all(dir);
}

TEST(Image, AnUnwritablePathIsAnErrorNamingItAndLeavesNothing) {
  const fs::path dir = test::temp_dir("png_bad");
  const std::string path = (dir / "no_such_folder" / "f.png").string();
  try {
    write_png(path, Image(2, 2));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(Image, ANonPngFileIsAnErrorNamingIt) {
  const fs::path dir = test::temp_dir("png_not");
  const std::string path = test::write_file(dir / "not.png", "this is not a PNG file at all, just text");
  try {
    read_png(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not.png"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tubeswarm
