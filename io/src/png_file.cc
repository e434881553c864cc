// PNG encoding through libpng, into memory so callers can land files together.
#include "graspdb/io/png_file.h"

#include <png.h>

#include <csetjmp>

namespace graspdb::io {
namespace {

void AppendToString(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}

// The libpng calls alone. libpng reports errors by longjmp, so this frame
// holds no object with a destructor and no local that changes after setjmp
// (-Wclobbered); the caller owns the output string and the structs.
bool WriteImage(png_structp png, png_infop info, int width, int height, const unsigned char* rgb, std::string* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, AppendToString, nullptr);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int v = 0; v < height; ++v) png_write_row(png, const_cast<png_bytep>(rgb + size_t(v) * size_t(width) * 3));
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

bool EncodePngRgb(int width, int height, const std::vector<unsigned char>& rgb, std::string* png_bytes,
                  std::string* error) {
  if (width <= 0 || height <= 0 || rgb.size() != size_t(width) * size_t(height) * 3) {
    *error = "PNG: the image is not width x height RGB pixels";
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    *error = "libpng: out of memory";
    return false;
  }
  std::string out;
  const bool written = WriteImage(png, info, width, height, rgb.data(), &out);
  png_destroy_write_struct(&png, &info);
  if (!written) {
    *error = "libpng: encoding failed";
    return false;
  }
  *png_bytes = std::move(out);
  return true;
}

}  // namespace graspdb::io
