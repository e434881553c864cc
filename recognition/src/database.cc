// Loading of artifacts for the runtime.
#include "graspdb/recognition/database.h"

namespace graspdb::recognition {

schema::LoadResult Database::Load(const std::string& path, Database* database) {
  std::shared_ptr<const schema::LoadedArtifact> loaded;
  schema::LoadResult result = schema::LoadedArtifact::Open(path, schema::ReadOptions{}, &loaded);
  if (result) database->loaded_ = std::move(loaded);
  return result;
}

}  // namespace graspdb::recognition
