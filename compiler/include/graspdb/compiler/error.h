// The compiler's one exception type: its message is a single line that names
// the model (or gripper) file and the offending value.
#pragma once

#include <stdexcept>
#include <string>

namespace graspdb::compiler {

class CompileError : public std::runtime_error {
 public:
  explicit CompileError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace graspdb::compiler
