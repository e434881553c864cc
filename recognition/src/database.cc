// Loading of artifacts for the runtime.
#include "graspdb/recognition/database.h"

namespace graspdb::recognition {

schema::LoadResult Database::Load(const std::string& path, Database* database) {
  std::shared_ptr<const schema::MappedArtifact> mapped;
  schema::LoadResult result = schema::MappedArtifact::Open(path, schema::ReadOptions{}, &mapped);
  if (result) database->mapped_ = std::move(mapped);
  return result;
}

}  // namespace graspdb::recognition
