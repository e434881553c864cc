// Serializes an Artifact into format 1.0 bytes (schema/FORMAT.md).
#pragma once

#include <string>
#include <vector>

#include "graspdb/schema/types.h"

namespace graspdb::schema {

// The value the writer stores for an f64 field (FORMAT.md "Canonical
// values"): +0.0 for either zero, and otherwise the double nearest to the
// value rounded to a multiple of 1e-10 (values up to 1e5 in magnitude; larger
// ones as they are). Why: computed values (sin, cos, fits) can differ in their
// last bits between machines, because glibc picks FMA code paths of its math
// functions by CPU, and zeros can come out as -0.0 on one and +0.0 on
// another. 1e-10 lies far below every tolerance (the finest is 1e-6) and far
// above those last bits (about 1e-16 of the value), so every machine stores the
// same bytes. Short decimals (a gripper's 0.085) are kept exactly.
double CanonicalF64(double value);
// The value the writer stores for an f32 field: +0.0f for either zero,
// otherwise unchanged (a float already drops 29 of a double's last bits).
float CanonicalF32(float value);

// Deterministic: equal artifacts give equal bytes (sorted meta, zeroed
// padding, canonical values, no time stamps); artifacts whose values differ
// only below the canonical precision do too. The bytes are validated
// with the reader before they are returned, so the writer never produces a
// file the reader rejects; on failure returns false with a one-line `error`.
[[nodiscard]] bool SerializeArtifact(const Artifact& artifact, std::vector<unsigned char>* bytes, std::string* error);

// SerializeArtifact, then an atomic write (temporary file + rename).
[[nodiscard]] bool WriteArtifactFile(const std::string& path, const Artifact& artifact, std::string* error);

}  // namespace graspdb::schema
