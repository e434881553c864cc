// libFuzzer entry point: any bytes through the artifact reader, with checksums
// skipped (else nearly every mutation stops at the first CRC), then through
// the dump and diff if they parse.
#include <cstddef>
#include <cstdint>

#include "graspdb/schema/dump.h"
#include "graspdb/schema/reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  graspdb::schema::ReadOptions no_checksums;
  no_checksums.verify_checksums = false;
  graspdb::schema::ArtifactView view;
  if (graspdb::schema::ParseArtifact(data, size, no_checksums, &view)) {
    const graspdb::Artifact a = view.ToArtifact();
    (void)graspdb::schema::DumpText(a);
    (void)graspdb::schema::DumpJson(a);
    (void)graspdb::schema::Diff(a, a);
  }
  graspdb::schema::ArtifactView checked;
  (void)graspdb::schema::ParseArtifact(data, size, graspdb::schema::ReadOptions{}, &checked);
  return 0;
}
