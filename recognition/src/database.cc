// Loading of artifacts for the runtime.
#include "graspdb/recognition/database.h"

#include "verification.h"

namespace graspdb::recognition {

schema::LoadResult Database::Load(const std::string& path, Database* database) {
  std::shared_ptr<const schema::LoadedArtifact> loaded;
  schema::LoadResult result = schema::LoadedArtifact::Open(path, schema::ReadOptions{}, &loaded);
  if (!result) return result;
  database->sample_cells_ =
      std::make_shared<const detail::SampleCells>(detail::GroupSamples(loaded->view(), detail::kSampleCell));
  database->loaded_ = std::move(loaded);
  return result;
}

}  // namespace graspdb::recognition
