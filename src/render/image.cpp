#include "render/image.hpp"

#include <csetjmp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <png.h>

#include "base/file_system.hpp"

namespace tubeswarm {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors by longjmp to the setjmp of the function that called it (its documented way);
// the message is kept for the exception thrown after the jump. No C++ object lives across those setjmps.
thread_local char png_message[256];

[[noreturn]] void png_failure(png_structp png, png_const_charp message) {
  std::snprintf(png_message, sizeof png_message, "%s", message);
  png_longjmp(png, 1);
}

void write_png_file(std::FILE* file, const Image& image, int compression) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_failure, nullptr);
  if (png == nullptr) throw std::runtime_error("libpng could not start");
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(png_message);
  }
  {
    png_init_io(png, file);
    png_set_compression_level(png, compression);
    if (compression <= kFastPngCompression) png_set_filter(png, 0, PNG_FILTER_NONE);
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y)
      png_write_row(png, &image.rgba[static_cast<size_t>(y) * image.width * 4]);
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(&png, &info);
}

}  // namespace

void write_png(const std::string& path, const Image& image, int compression) {
  check_file_target(path, "the PNG file");
  const std::string temporary = path + ".partial";
  try {
    File file(create_new_stream(temporary));
    if (!file) throw std::runtime_error("cannot open for writing");
    write_png_file(file.get(), image, compression);
    if (std::fflush(file.get()) != 0) throw std::runtime_error("cannot write (is the disk full?)");
    file.reset();
    std::filesystem::rename(temporary, path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error(path + ": " + e.what());
  }
}

Image read_png(const std::string& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) throw std::runtime_error(path + ": cannot open");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, png_failure, nullptr);
  png_infop info = png_create_info_struct(png);
  Image image;  // allocated before the setjmp, so the jump skips no constructor or destructor
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path + ": " + png_message);
  }
  png_init_io(png, file.get());
  png_read_info(png, info);
  const int type = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) != 8 || (type != PNG_COLOR_TYPE_RGBA && type != PNG_COLOR_TYPE_RGB)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path + ": expected an 8-bit RGB or RGBA PNG");
  }
  if (type == PNG_COLOR_TYPE_RGB) png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  image.rgba.resize(static_cast<size_t>(image.width) * image.height * 4);
  for (int y = 0; y < image.height; ++y) png_read_row(png, &image.rgba[static_cast<size_t>(y) * image.width * 4], nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace tubeswarm
