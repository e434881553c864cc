// Validating reader of artifact files: every offset, count, checksum and value
// is checked before anything is handed out (schema/FORMAT.md, "Validation").
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "graspdb/schema/enum_names.h"
#include "graspdb/schema/file_io.h"
#include "graspdb/schema/types.h"

namespace graspdb::schema {

enum class LoadStatus {
  kOk,
  kCannotOpen,          // missing, unreadable, not a regular file
  kTruncated,           // shorter than its header or directory says
  kBadMagic,            // not an artifact
  kUnsupportedVersion,  // a major version this reader does not know
  kBadHeader,           // header fields inconsistent
  kBadDirectory,        // section directory inconsistent (layout, duplicates)
  kChecksumMismatch,    // a header, directory or section CRC-32C differs
  kMissingSection,      // a section format 1.0 requires is absent
  kBadSection,          // a section's size or record layout is wrong
  kBadValue,            // a record holds a value outside its domain
};
inline constexpr const char* kLoadStatusNames[] = {
    "ok",         "cannot open",           "truncated",         "bad magic",       "unsupported version",
    "bad header", "bad section directory", "checksum mismatch", "missing section", "bad section",
    "bad value"};
inline const char* LoadStatusToString(LoadStatus status) { return EnumName(kLoadStatusNames, status); }

struct ReadOptions {
  // Off only for fuzzing: lets mutated bytes reach the structural checks
  // instead of stopping at the first checksum.
  bool verify_checksums = true;
};

// Outcome of a load: a status and, unless kOk, one line saying what was
// expected and what was found.
struct [[nodiscard]] LoadResult {
  LoadStatus status = LoadStatus::kOk;
  std::string message;
  explicit operator bool() const { return status == LoadStatus::kOk; }
  std::string AsString() const;
};

// A validated, non-owning view of artifact bytes. Small sections are decoded
// into values; the surface samples and the distance grid stay in the bytes.
struct ArtifactView : ArtifactRecords {
  uint16_t major_version = 0;
  uint16_t minor_version = 0;
  SurfaceSamplesView surface;
  DistanceGridView distance_grid;

  Artifact ToArtifact() const;  // copies the viewed arrays
};

// Validates `size` bytes at `data` and fills `view`, which points into them.
LoadResult ParseArtifact(const unsigned char* data, std::size_t size, const ReadOptions& options, ArtifactView* view);

// An artifact file read into memory and validated once; immutable afterwards
// (later writes to the file do not show) and safe to share between threads.
class LoadedArtifact {
 public:
  // Messages of a failed open start with the path.
  static LoadResult Open(const std::string& path, const ReadOptions& options,
                         std::shared_ptr<const LoadedArtifact>* artifact);

  const ArtifactView& view() const { return view_; }
  const std::string& path() const { return path_; }
  std::size_t size_bytes() const { return file_.size(); }

 private:
  FileBytes file_;
  ArtifactView view_;
  std::string path_;
};

// Reads a whole artifact into owning values (tools and tests).
LoadResult ReadArtifactFile(const std::string& path, Artifact* artifact, const ReadOptions& options = {});

// The artifact format this library writes, "MAJOR.MINOR" (schema/FORMAT.md);
// it reads every earlier minor of the same major.
std::string ArtifactFormatVersion();

}  // namespace graspdb::schema
