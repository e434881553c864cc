// Whole picks on 8 threads sharing one loaded database give exactly the
// results of the same picks on one thread (issue 15). CI also runs this
// under ThreadSanitizer (scripts/test.sh). The scenes are graspsim's: the
// directory GRASPDB_SCENES_DIR holds <seed>/scan.pcd for each scene.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "concurrent_picks.h"
#include "graspdb/io/pcd_file.h"

namespace graspdb {
namespace {

std::vector<recognition::ScanCloud> LoadScenes() {
  const char* dir = std::getenv("GRASPDB_SCENES_DIR");
  EXPECT_NE(dir, nullptr) << "GRASPDB_SCENES_DIR is not set (ctest sets it)";
  std::vector<recognition::ScanCloud> scans;
  if (!dir) return scans;
  std::vector<std::filesystem::path> paths;
  for (const auto& e : std::filesystem::directory_iterator(dir)) paths.push_back(e.path() / "scan.pcd");
  std::sort(paths.begin(), paths.end());
  for (const auto& p : paths) {
    recognition::ScanCloud scan;
    const io::ScanLoadResult r = io::LoadScanPcd(p.string(), &scan);
    EXPECT_TRUE(r) << p << ": " << r.message;
    scans.push_back(std::move(scan));
  }
  return scans;
}

TEST(ConcurrentPicksTest, EightThreadsOfTenPicksGiveTheSingleThreadedResults) {
  const std::vector<recognition::ScanCloud> scans = LoadScenes();
  ASSERT_EQ(scans.size(), 4u);
  recognition::Database db;
  ASSERT_TRUE(recognition::Database::Load(std::string(GRASPDB_SOURCE_DIR) + "/databases/pipe_tee.graspdb", &db));
  grasping::RobotModel robot;
  ASSERT_TRUE(bench::LoadShippedArm(GRASPDB_SOURCE_DIR, &robot));
  // Each thread's first pick recognises the objects too, 8 recognitions at
  // once, two on each scan (recognition is 90 % of a pick's time, 25 times
  // slower under TSan); 10 picks per thread (77 s under TSan with 20). Each
  // of those picks splits its own work over 2 threads (the reference runs
  // on one), so TSan sees ParallelFor inside concurrent picks too.
  const bench::ConcurrentPicksResult r = bench::RunConcurrentPicks(db, robot, scans, 8, 10, 1, 2);
  EXPECT_EQ(r.picks, 80);
  EXPECT_EQ(r.failures, 0) << "every scene has a pick: a failure would hide most of the work";
  EXPECT_EQ(r.mismatches, 0) << r.first_mismatch;
}

}  // namespace
}  // namespace graspdb
