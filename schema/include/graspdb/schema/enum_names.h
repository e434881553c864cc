// Names of enum values, one table per enum: what every XToString and
// StringToX of graspdb looks up, so that the names live in one place.
#pragma once

#include <cstddef>
#include <string_view>
#include <utility>

namespace graspdb {

// The name of `value` in `table`, or "unknown".
template <typename Enum, std::size_t N>
const char* EnumName(const std::pair<Enum, const char*> (&table)[N], Enum value) {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  return "unknown";
}

// The value named `text`; false if the table has no such name.
template <typename Enum, std::size_t N>
bool EnumFromName(const std::pair<Enum, const char*> (&table)[N], std::string_view text, Enum* value) {
  for (const auto& [v, name] : table)
    if (text == name) {
      *value = v;
      return true;
    }
  return false;
}

}  // namespace graspdb
