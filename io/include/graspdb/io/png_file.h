// PNG images (libpng), for people: the simulator's depth and label pictures.
#pragma once

#include <string>
#include <vector>

namespace graspdb::io {

// The PNG bytes of an 8-bit RGB image, row-major (3 bytes a pixel). False
// with `error` when libpng fails.
[[nodiscard]] bool EncodePngRgb(int width, int height, const std::vector<unsigned char>& rgb, std::string* png,
                                std::string* error);

}  // namespace graspdb::io
