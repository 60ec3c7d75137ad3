// WritePng (world.h): an RGB image as an 8-bit PNG, through libpng.
#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ssg/sim/world.h"

namespace ssg::sim {
namespace {

// libpng reports errors by longjmp; the message is kept here for the exception.
struct PngErrorState {
  std::jmp_buf jump;
  char message[256] = {};
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message);
  std::longjmp(state->jump, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

}  // namespace

void WritePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) {
    throw SimError("WritePng '" + path + "': image size " + std::to_string(width) + " x " +
                   std::to_string(height) + " px is not in [1, 65535]");
  }
  const size_t expected = static_cast<size_t>(width) * static_cast<size_t>(height) * 3;
  if (rgb.size() != expected) {
    throw SimError("WritePng '" + path + "': " + std::to_string(rgb.size()) +
                   " bytes given, a " + std::to_string(width) + " x " + std::to_string(height) +
                   " RGB image needs " + std::to_string(expected));
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    throw SimError("cannot write PNG '" + path + "': " + std::strerror(errno));
  }
  PngErrorState state;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, OnPngError, OnPngWarning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    throw SimError("cannot write PNG '" + path + "': libpng could not allocate its state");
  }
  // Set up before setjmp: the jump back from libpng's C frames skips no destructor.
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (int r = 0; r < height; ++r) {
    rows[r] = const_cast<png_bytep>(rgb.data() + static_cast<size_t>(r) * width * 3);
  }
  if (setjmp(state.jump) != 0) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    throw SimError("cannot write PNG '" + path + "': " + state.message);
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(file) != 0) {
    throw SimError("cannot write PNG '" + path + "': " + std::strerror(errno));
  }
}

}  // namespace ssg::sim
