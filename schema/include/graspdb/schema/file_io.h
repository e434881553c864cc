// File helpers shared by every tool that writes or maps artifacts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace graspdb::schema {

// Writes `size` bytes to `path` atomically: a temporary file in the same
// directory is written, flushed to disk and renamed over `path`, so readers
// see either the old file or the whole new one. Returns false and sets
// `error` (one line naming the file) on failure, leaving `path` untouched.
[[nodiscard]] bool WriteFileAtomically(const std::string& path, const void* data, std::size_t size, std::string* error);
[[nodiscard]] bool WriteFileAtomically(const std::string& path, std::string_view text, std::string* error);

// Several files that belong together (an artifact and its dump, a
// catalogue's artifacts, a report and its outputs): all are written to
// temporary files first and renamed only when every write succeeded; while
// they are renamed, each old file is kept under a second name (a hard link)
// and put back if a later rename fails. So a failed write leaves every
// target as it was (a crash in the middle of the renames can still leave a
// mix, and the backups beside the targets).
[[nodiscard]] bool WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& path_and_bytes,
                                        std::string* error);

// The whole contents of a file, read into memory, 8-byte aligned (so that
// f64 fields can be read in place). Not memory-mapped: a mapping shows
// later writes to the file through, and a truncation of the file ends in
// SIGBUS on the next access; a copy cannot change under its reader. Move-only.
class FileBytes {
 public:
  // Reads `path`; on failure returns false with a one-line `error`. An empty
  // file reads successfully with size() == 0.
  [[nodiscard]] bool Open(const std::string& path, std::string* error);

  const unsigned char* data() const { return reinterpret_cast<const unsigned char*>(words_.get()); }
  std::size_t size() const { return size_; }

 private:
  std::unique_ptr<std::uint64_t[]> words_;
  std::size_t size_ = 0;
};

}  // namespace graspdb::schema
