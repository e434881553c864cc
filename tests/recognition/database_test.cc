// Loading artifacts in the runtime.
#include <gtest/gtest.h>

#include <string>

#include "graspdb/recognition/database.h"

namespace graspdb::recognition {
namespace {

TEST(DatabaseTest, LoadsAShippedArtifact) {
  Database db;
  const auto r = Database::Load(std::string(GRASPDB_SOURCE_DIR) + "/databases/dumbbell.graspdb", &db);
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(db.name(), "dumbbell");
  EXPECT_FALSE(db.artifact().grasps.empty());
  const Database copy = db;  // copies share the mapping
  EXPECT_EQ(&copy.artifact(), &db.artifact());
}

TEST(DatabaseTest, MissingAndCorruptFilesAreStatusesNotCrashes) {
  Database db;
  EXPECT_EQ(Database::Load("/nonexistent.graspdb", &db).status, schema::LoadStatus::kCannotOpen);
  EXPECT_FALSE(db.loaded());
  const std::string corpus = std::string(GRASPDB_SOURCE_DIR) + "/tests/conformance/";
  EXPECT_EQ(Database::Load(corpus + "future_major.graspdb", &db).status, schema::LoadStatus::kUnsupportedVersion);
  EXPECT_EQ(Database::Load(corpus + "bitflip.graspdb", &db).status, schema::LoadStatus::kChecksumMismatch);
  EXPECT_FALSE(db.loaded());
}

}  // namespace
}  // namespace graspdb::recognition
