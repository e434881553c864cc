// The format tag every JSON file of graspdb carries, "format":
// "graspdb.<kind>/<major>.<minor>", and the rule by which readers accept it
// (docs/FILES.md "Versions"): the same major at a minor no newer than the
// reader's; files of the spelling before this rule ("graspdb-<kind>/1") as
// <major>.0. Standard library only, like the rest of graspdb::schema.
#pragma once

#include <string>
#include <string_view>

namespace graspdb::schema {

struct FileFormat {
  std::string kind;  // e.g. "world"
  int major = 0, minor = 0;
  std::string ToString() const;  // "graspdb.world/1.0"
};

// Parses a format tag; false if it is not of either spelling.
bool ParseFileFormat(std::string_view tag, FileFormat* format);

// True if a reader of `reader` (kind, major, minor) reads a file tagged
// `tag`; otherwise false with one line saying what was expected and found.
[[nodiscard]] bool CheckFileFormat(std::string_view tag, const FileFormat& reader, std::string* error);

}  // namespace graspdb::schema
