// Names of enum values, one table per enum, so that the names live in one
// place. Two forms: an array of names declared beside an enum whose values
// run 0, 1, 2, ... (most of graspdb's), and a (value, name) table for the
// artifact's stored enums, whose values the format fixes (they start at 1).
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

// The name of `value` for an enum whose values run 0, 1, 2, ... in the order
// of `names` (declared beside the enum, so the header shows the names).
template <typename Enum, std::size_t N>
constexpr const char* EnumName(const char* const (&names)[N], Enum value) {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? names[i] : "unknown";
}

template <typename Enum, std::size_t N>
bool EnumFromName(const char* const (&names)[N], std::string_view text, Enum* value) {
  for (std::size_t i = 0; i < N; ++i)
    if (text == names[i]) {
      *value = static_cast<Enum>(i);
      return true;
    }
  return false;
}

}  // namespace graspdb
