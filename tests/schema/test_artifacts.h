// Hand-made artifacts and byte surgery for the format tests. Offsets here are
// written from schema/FORMAT.md, not from the implementation's headers, so
// the tests check the specification.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "graspdb/schema/types.h"

namespace graspdb::testing {

// A small artifact with one of everything (two primitives, an edge, a
// symmetry, two grasps, four surface samples, a 3x2x2 distance grid).
Artifact MakeMinimalArtifact();

std::vector<unsigned char> Serialize(const Artifact& artifact);

// FORMAT.md offsets.
inline constexpr size_t kHeaderSize = 64;
inline constexpr size_t kOffMajor = 8;
inline constexpr size_t kOffMinor = 10;
inline constexpr size_t kOffFileSize = 16;
inline constexpr size_t kOffSectionCount = 32;
inline constexpr size_t kEntrySize = 32;

struct SectionEntry {
  std::string tag;
  uint64_t offset = 0, size = 0;
  uint32_t record_size = 0, record_count = 0;
};
std::vector<SectionEntry> Directory(const std::vector<unsigned char>& bytes);
const SectionEntry* Find(const std::vector<SectionEntry>& dir, const std::string& tag);

// Recomputes the header, directory and section CRCs after a mutation, so a
// test reaches the checks behind them.
void Reseal(std::vector<unsigned char>* bytes);

template <typename T>
void Put(std::vector<unsigned char>* bytes, size_t offset, T value) {
  std::memcpy(bytes->data() + offset, &value, sizeof(T));
}
template <typename T>
T Get(const std::vector<unsigned char>& bytes, size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

std::string TempDir();  // a fresh directory for this test process

}  // namespace graspdb::testing
