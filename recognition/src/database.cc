// Loading of artifacts for the runtime.
#include "graspdb/runtime/database.h"

namespace graspdb::runtime {

schema::LoadResult Database::Load(const std::string& path, Database* database) {
  std::shared_ptr<const schema::MappedArtifact> mapped;
  schema::LoadResult result = schema::MappedArtifact::Open(path, schema::ReadOptions{}, &mapped);
  if (result) database->mapped_ = std::move(mapped);
  return result;
}

}  // namespace graspdb::runtime
