// Loading artifacts in the runtime, and the runtime's slimness.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include "graspdb/runtime/database.h"

namespace graspdb::runtime {
namespace {

std::string Shell(const std::string& command) {
  std::array<char, 4096> buf{};
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return out;
  while (fgets(buf.data(), int(buf.size()), pipe.get())) out += buf.data();
  return out;
}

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

// The runtime must stay slim: no mesh importer, no compiler.
TEST(RuntimeLinkTest, RuntimeLibraryLinksNeitherAssimpNorTheCompiler) {
  const std::string needed = Shell(std::string("readelf -d '") + GRASPDB_RUNTIME_LIBRARY + "' 2>&1");
  ASSERT_NE(needed.find("NEEDED"), std::string::npos) << "readelf gave no dynamic section:\n" << needed;
  EXPECT_EQ(needed.find("assimp"), std::string::npos) << needed;
  EXPECT_EQ(needed.find("graspdb_compiler"), std::string::npos) << needed;
  const std::string deps = Shell(std::string("ldd '") + GRASPDB_RUNTIME_LIBRARY + "' 2>&1");
  EXPECT_EQ(deps.find("assimp"), std::string::npos) << deps;
}

}  // namespace
}  // namespace graspdb::runtime
