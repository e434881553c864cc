// A loaded grasp database: one compiled object model, memory-mapped and
// validated once. Immutable and cheap to copy (copies share the mapping), so
// one Database can serve every thread of the robot's process.
#pragma once

#include <memory>
#include <string>

#include "graspdb/schema/reader.h"

namespace graspdb::recognition {

class Database {
 public:
  Database() = default;

  // Maps and fully validates the artifact at `path`. The runtime never reads
  // a mesh: everything it needs is in the artifact.
  [[nodiscard]] static schema::LoadResult Load(const std::string& path, Database* database);

  bool loaded() const { return mapped_ != nullptr; }
  // The model name the artifact carries in meta.name.
  std::string name() const { return mapped_ ? mapped_->view().Meta("name") : std::string(); }
  const schema::ArtifactView& artifact() const { return mapped_->view(); }
  const std::string& path() const { return mapped_->path(); }

 private:
  std::shared_ptr<const schema::MappedArtifact> mapped_;
};

}  // namespace graspdb::recognition
