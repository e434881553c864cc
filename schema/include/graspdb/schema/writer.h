// Serializes an Artifact into format 1.0 bytes (schema/FORMAT.md).
#pragma once

#include <string>
#include <vector>

#include "graspdb/schema/types.h"

namespace graspdb::schema {

// Deterministic: equal artifacts give equal bytes (sorted meta, zeroed
// padding, canonical quaternions, no time stamps). The bytes are validated
// with the reader before they are returned, so the writer never produces a
// file the reader rejects; on failure returns false with a one-line `error`.
[[nodiscard]] bool SerializeArtifact(const Artifact& artifact, std::vector<unsigned char>* bytes, std::string* error);

// SerializeArtifact, then an atomic write (temporary file + rename).
[[nodiscard]] bool WriteArtifactFile(const std::string& path, const Artifact& artifact, std::string* error);

}  // namespace graspdb::schema
