// A loaded grasp database: one compiled object model, read into memory and
// validated once. Immutable and cheap to copy (copies share the bytes), so
// one Database can serve every thread of the robot's process.
#pragma once

#include <memory>
#include <string>

#include "graspdb/schema/reader.h"

namespace graspdb::recognition {

namespace detail {
struct SampleCells;  // recognition's own (verification.h)
}  // namespace detail

class Database {
 public:
  Database() = default;

  // Reads and fully validates the artifact at `path`. The runtime never reads
  // a mesh: everything it needs is in the artifact.
  [[nodiscard]] static schema::LoadResult Load(const std::string& path, Database* database);

  bool loaded() const { return loaded_ != nullptr; }
  // The model name the artifact carries in meta.name.
  std::string name() const { return loaded_ ? loaded_->view().Meta("name") : std::string(); }
  const schema::ArtifactView& artifact() const { return loaded_->view(); }
  const std::string& path() const { return loaded_->path(); }
  // The model's surface samples grouped by cells, built once at load (the
  // workspace test of every pose in every scan uses them).
  const detail::SampleCells& sample_cells() const { return *sample_cells_; }

 private:
  std::shared_ptr<const schema::LoadedArtifact> loaded_;
  std::shared_ptr<const detail::SampleCells> sample_cells_;
};

}  // namespace graspdb::recognition
