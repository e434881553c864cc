// PNG encoding through libpng, into memory so callers can land files together.
#include "graspdb/io/png_file.h"

#include <png.h>

#include <csetjmp>

namespace graspdb::io {

bool EncodePngRgb(int width, int height, const std::vector<unsigned char>& rgb, std::string* png_bytes,
                  std::string* error) {
  if (width <= 0 || height <= 0 || rgb.size() != size_t(width) * size_t(height) * 3) {
    *error = "PNG: the image is not width x height RGB pixels";
    return false;
  }
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    *error = "libpng: out of memory";
    return false;
  }
  // libpng reports errors by longjmp: nothing with a destructor lives
  // between here and the end of the encoding.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    *error = "libpng: encoding failed";
    return false;
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int v = 0; v < height; ++v)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + size_t(v) * size_t(width) * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  *png_bytes = std::move(out);
  return true;
}

}  // namespace graspdb::io
