// Human- and machine-readable renderings of an artifact, and a semantic diff.
#pragma once

#include <string>
#include <vector>

#include "graspdb/schema/file_format.h"
#include "graspdb/schema/types.h"

namespace graspdb::schema {

struct DumpOptions {
  // Also print every surface sample and distance-grid value (otherwise their
  // count and CRC-32C stand for them, which keeps review diffs short).
  bool full = false;
};

// Stable text: one fact per line, fixed precision, in canonical order, fit
// for `git diff` through textconv. FORMAT.md "Text dump" defines the lines.
std::string DumpText(const Artifact& artifact, const DumpOptions& options = {});

inline const FileFormat kArtifactDumpFormat{"artifact_dump", 1, 0};

// One JSON object: format ("graspdb.artifact_dump/1.0"), artifact_version,
// meta, gripper, primitives, edges, symmetries, grasps (X_OG and X_OPre as
// 4x4 row-major arrays, in the object frame O), surface, distance_grid.
std::string DumpJson(const Artifact& artifact);

struct DiffOptions {
  double tolerance = 1e-6;  // metres for lengths, radians for angles, unitless for scores
};

// What differs between two artifacts, as lines starting with "+ " (only in
// `after`), "- " (only in `before`) or "~ " (changed beyond the tolerance).
// Primitives are matched by type and geometry, not index; edges and grasps
// follow that matching; grasps are matched by their keys.
struct DiffResult {
  std::vector<std::string> lines;
  bool same() const { return lines.empty(); }
};
DiffResult Diff(const Artifact& before, const Artifact& after, const DiffOptions& options = {});

}  // namespace graspdb::schema
