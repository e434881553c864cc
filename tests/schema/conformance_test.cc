// The conformance corpus (tests/conformance/): each binary case with its text
// dump or expected error. The minimal case is rebuilt from code and must give
// the committed bytes exactly, so any change to the encoding shows up here.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "graspdb/schema/dump.h"
#include "graspdb/schema/reader.h"
#include "common/files.h"
#include "test_artifacts.h"

namespace graspdb::schema {
namespace {

const std::string kCorpus = std::string(GRASPDB_SOURCE_DIR) + "/tests/conformance/";

TEST(ConformanceTest, MinimalCaseBytesMatchTheCorpus) {
  const std::vector<unsigned char> bytes = testing::Serialize(testing::MakeMinimalArtifact());
  const std::string golden = testing::ReadFile(kCorpus + "minimal.graspdb");
  ASSERT_FALSE(golden.empty()) << "missing " << kCorpus
                               << "minimal.graspdb (regenerate: build/tests/make_conformance_corpus tests/conformance)";
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), golden)
      << "the encoding changed: if on purpose, regenerate the corpus (and bump the format version if the layout changed)";
}

TEST(ConformanceTest, MinimalCaseDumpMatchesTheCorpus) {
  Artifact a;
  const LoadResult r = ReadArtifactFile(kCorpus + "minimal.graspdb", &a);
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(DumpText(a), testing::ReadFile(kCorpus + "minimal.txt"));
}

// An older writer's minimal case: this reader reads it, as a file of its
// minor version, to today's facts (the dump apart from its version line).
void ExpectReadAsToday(const std::string& file, uint16_t minor) {
  Artifact a;
  const LoadResult r = ReadArtifactFile(kCorpus + file, &a);
  ASSERT_TRUE(r) << file << ": " << r.message;
  ArtifactView view;
  const std::string old_bytes = testing::ReadFile(kCorpus + file);
  ASSERT_TRUE(ParseArtifact(reinterpret_cast<const unsigned char*>(old_bytes.data()), old_bytes.size(), {}, &view));
  EXPECT_EQ(view.minor_version, minor) << file;
  const std::string now = DumpText(testing::MakeMinimalArtifact()), then = DumpText(a);
  EXPECT_EQ(then.substr(then.find('\n')), now.substr(now.find('\n'))) << file;
}

// minimal_1_0.graspdb: as the format 1.0 writer wrote it (before tilted side grasps).
TEST(ConformanceTest, AFormat10FileIsStillRead) { ExpectReadAsToday("minimal_1_0.graspdb", 0); }

// minimal_1_1.graspdb: as the format 1.1 writer wrote it (before tilted end grasps).
TEST(ConformanceTest, AFormat11FileIsStillRead) { ExpectReadAsToday("minimal_1_1.graspdb", 1); }

// Each damaged case names its expected status in damaged.txt: "FILE STATUS".
TEST(ConformanceTest, DamagedCasesGiveTheirStatus) {
  std::istringstream list(testing::ReadFile(kCorpus + "damaged.txt"));
  std::string file, status;
  int cases = 0;
  while (list >> file >> status) {
    if (file[0] == '#') {
      std::getline(list, file);
      continue;
    }
    Artifact a;
    const LoadResult r = ReadArtifactFile(kCorpus + file, &a);
    EXPECT_EQ(std::string(LoadStatusToString(r.status)),
              [&] {
                std::string s = status;
                for (char& c : s)
                  if (c == '_') c = ' ';
                return s;
              }())
        << file << ": " << r.message;
    ++cases;
  }
  EXPECT_GE(cases, 5);
}

}  // namespace
}  // namespace graspdb::schema
