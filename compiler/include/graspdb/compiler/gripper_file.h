// Reading a parallel-jaw gripper description (JSON; docs/FILES.md lists the
// fields).
#pragma once

#include <string>

#include "graspdb/schema/file_format.h"
#include "graspdb/schema/types.h"

namespace graspdb::compiler {

// The gripper file this graspdb reads (docs/FILES.md).
inline const schema::FileFormat kGripperFormat{"gripper", 1, 0};

// Parses and validates the file; throws CompileError naming `path` and the
// offending field on any problem.
Gripper LoadGripper(const std::string& path);

// The same from text already in memory (`name` is used in messages).
Gripper ParseGripper(const std::string& json_text, const std::string& name);

}  // namespace graspdb::compiler
