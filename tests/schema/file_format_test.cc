// The format tag of graspdb's JSON files and the versioning rule (docs/FILES.md).
#include "graspdb/schema/file_format.h"

#include <gtest/gtest.h>

namespace graspdb::schema {
namespace {

TEST(FileFormatTest, ParsesBothSpellings) {
  FileFormat f;
  ASSERT_TRUE(ParseFileFormat("graspdb.world/1.3", &f));
  EXPECT_EQ(f.kind, "world");
  EXPECT_EQ(f.major, 1);
  EXPECT_EQ(f.minor, 3);
  EXPECT_EQ(f.ToString(), "graspdb.world/1.3");
  ASSERT_TRUE(ParseFileFormat("graspdb-gripper/1", &f));  // before the rule: read as 1.0
  EXPECT_EQ(f.ToString(), "graspdb.gripper/1.0");
  for (const char* bad : {"", "graspdb.world", "graspdb.world/", "graspdb.world/1", "graspdb.world/1.", "world/1.0",
                          "graspdb.World/1.0", "graspdb.world/1.0 ", "graspdb.world/x.0", "graspdb-world/1.0",
                          "graspdb.world/99999.0"})
    EXPECT_FALSE(ParseFileFormat(bad, &f)) << bad;
}

TEST(FileFormatTest, ReadsItsMajorUpToItsMinorAndRefusesTheRest) {
  const FileFormat reader{"pick", 1, 2};
  std::string error;
  for (const char* ok : {"graspdb.pick/1.0", "graspdb.pick/1.2", "graspdb-pick/1"})
    EXPECT_TRUE(CheckFileFormat(ok, reader, &error)) << ok << ": " << error;
  EXPECT_FALSE(CheckFileFormat("graspdb.pick/1.3", reader, &error));
  EXPECT_NE(error.find("graspdb.pick/1.3"), std::string::npos) << error;
  EXPECT_NE(error.find("graspdb.pick/1.2"), std::string::npos) << error;
  EXPECT_FALSE(CheckFileFormat("graspdb.pick/2.0", reader, &error));
  EXPECT_FALSE(CheckFileFormat("graspdb.world/1.0", reader, &error));
  EXPECT_NE(error.find("not a pick file"), std::string::npos) << error;
  EXPECT_FALSE(CheckFileFormat("", reader, &error));
  EXPECT_NE(error.find("no \"format\""), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one line";
}

}  // namespace
}  // namespace graspdb::schema
