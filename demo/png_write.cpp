#include "png_write.h"

#include "atomic_file.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <string>
#include <vector>

bool write_png_rgb(const char* path, uint32_t width, uint32_t height, const uint8_t* rgba) {
  lrc::tools::AtomicFile out(path);
  FILE* file = out.file();
  if (!file) {
    std::fprintf(stderr, "lrc-demo: %s\n", out.error().c_str());
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::vector<uint8_t> row(size_t(width) * 3);
  volatile bool ok = png && info;                 // volatile: survives the longjmp
  if (ok && setjmp(png_jmpbuf(png))) ok = false;  // libpng reports errors by longjmp
  if (ok) {
    png_init_io(png, file);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (uint32_t y = 0; y < height; ++y) {
      const uint8_t* src = rgba + size_t(y) * width * 4;
      for (uint32_t x = 0; x < width; ++x) {
        row[x * 3 + 0] = src[x * 4 + 0];
        row[x * 3 + 1] = src[x * 4 + 1];
        row[x * 3 + 2] = src[x * 4 + 2];
      }
      png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  if (!ok) {
    std::fprintf(stderr, "lrc-demo: failed to encode %s\n", path);
    return false;  // out's destructor removes the temporary
  }
  const std::string problem = out.commit();
  if (!problem.empty()) std::fprintf(stderr, "lrc-demo: %s\n", problem.c_str());
  return problem.empty();
}
