// Reading a parallel-jaw gripper description (JSON, see
// models/grippers/README.md for the fields).
#pragma once

#include <string>

#include "graspdb/schema/types.h"

namespace graspdb::compiler {

// Parses and validates the file; throws CompileError naming `path` and the
// offending field on any problem.
Gripper LoadGripper(const std::string& path);

// The same from text already in memory (`name` is used in messages).
Gripper ParseGripper(const std::string& json_text, const std::string& name);

}  // namespace graspdb::compiler
