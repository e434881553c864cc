// Format tags of graspdb's JSON files and the versioning rule.
#include "graspdb/schema/file_format.h"

#include <cctype>

namespace graspdb::schema {
namespace {

// A whole number of 1 to 4 digits at the front of `text`, consumed.
bool TakeNumber(std::string_view* text, int* value) {
  size_t n = 0;
  while (n < text->size() && n < 5 && std::isdigit(static_cast<unsigned char>((*text)[n]))) ++n;
  if (n == 0 || n > 4) return false;
  *value = std::stoi(std::string(text->substr(0, n)));
  text->remove_prefix(n);
  return true;
}

bool ValidKind(std::string_view kind) {
  if (kind.empty() || kind.size() > 40) return false;
  for (char c : kind)
    if (!(std::islower(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

}  // namespace

std::string FileFormat::ToString() const {
  return "graspdb." + kind + "/" + std::to_string(major) + "." + std::to_string(minor);
}

bool ParseFileFormat(std::string_view tag, FileFormat* format) {
  // "graspdb.<kind>/<major>.<minor>", or the older "graspdb-<kind>/<major>".
  constexpr std::string_view kPrefix = "graspdb.", kOldPrefix = "graspdb-";
  const bool old = tag.substr(0, kOldPrefix.size()) == kOldPrefix;
  if (!old && tag.substr(0, kPrefix.size()) != kPrefix) return false;
  tag.remove_prefix(kPrefix.size());
  const size_t slash = tag.find('/');
  if (slash == std::string_view::npos || !ValidKind(tag.substr(0, slash))) return false;
  FileFormat f;
  f.kind = std::string(tag.substr(0, slash));
  tag.remove_prefix(slash + 1);
  if (!TakeNumber(&tag, &f.major)) return false;
  if (!old) {
    if (tag.empty() || tag.front() != '.') return false;
    tag.remove_prefix(1);
    if (!TakeNumber(&tag, &f.minor)) return false;
  }
  if (!tag.empty()) return false;
  *format = f;
  return true;
}

bool CheckFileFormat(std::string_view tag, const FileFormat& reader, std::string* error) {
  FileFormat file;
  const std::string expected = "\"format\": \"" + reader.ToString() + "\"";
  if (tag.empty()) {
    *error = "no \"format\": expected " + expected;
    return false;
  }
  if (!ParseFileFormat(tag, &file) || file.kind != reader.kind) {
    *error = "format \"" + std::string(tag) + "\" is not a " + reader.kind + " file (expected " + expected + ")";
    return false;
  }
  if (file.major != reader.major || file.minor > reader.minor) {
    *error = "format \"" + std::string(tag) + "\" is newer than or incompatible with what this graspdb reads (" +
             reader.ToString() + (reader.minor > 0 ? " and older minors" : "") + ")";
    return false;
  }
  return true;
}

}  // namespace graspdb::schema
