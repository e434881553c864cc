// Reading whole files in tests.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace graspdb::testing {

// The bytes of the file at `path` (empty if it cannot be read).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace graspdb::testing
