// Whole picks (recognition included) on several threads sharing one loaded
// database: 8 threads x 50 picks by default, every result compared with the
// same pick made on one thread (bench/concurrent_picks.h), and the time per
// pick and the throughput beside 1 thread. The scenes are simulated piles of
// 3 pipe tees, as in the concurrency test. Prints a Markdown table.
//   concurrency_bench [--threads 8] [--picks 50] [--scenes 4] [--first-seed 4]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "concurrent_picks.h"
#include "recognition_eval.h"
#include "graspdb/sim/scene.h"

namespace {

using namespace graspdb;

void Row(int threads, const bench::ConcurrentPicksResult& r) {
  std::printf("| %d | %d | %d | %.0f | %.0f | %.0f | %.1f |\n", threads, r.picks, r.mismatches,
              1000 * bench::Quantile(r.pick_s, 0.5), 1000 * bench::Quantile(r.pick_s, 0.95), 1000 * bench::Quantile(r.pick_s, 0.99),
              r.picks / r.threaded_s);
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 8, picks = 50, scenes = 4;
  uint64_t first_seed = 4;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--picks")) picks = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--scenes")) scenes = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--first-seed")) first_seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  const std::string source = GRASPDB_SOURCE_DIR;
  recognition::Database db;
  if (!recognition::Database::Load(source + "/databases/pipe_tee.graspdb", &db)) return 1;
  grasping::RobotModel robot;
  if (!bench::LoadShippedArm(source, &robot)) return 1;
  std::vector<recognition::ScanCloud> scans;
  for (int s = 0; s < scenes; ++s) {
    sim::SceneRequest request;
    request.objects = {{"pipe_tee", 3}};
    request.seed = first_seed + uint64_t(s);
    request.catalog = source + "/models/objects/catalog.json";
    const auto scene = sim::Scene::Create(request);
    scans.push_back(sim::ToScanCloud(
        sim::RenderScan(*scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), request.seed)));
  }
  std::printf("Whole picks (recognition included) on %d scenes of 3 pipe tees, one loaded database\n\n", scenes);
  std::printf("| threads | picks | results unlike 1 thread | median ms | p95 ms | p99 ms | picks/s |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const bench::ConcurrentPicksResult one = bench::RunConcurrentPicks(db, robot, scans, 1, picks, picks);
  Row(1, one);
  const bench::ConcurrentPicksResult many = bench::RunConcurrentPicks(db, robot, scans, threads, picks, picks);
  Row(threads, many);
  std::printf("\nreference picks without a plan: %d of %d\n", many.failures, scenes);
  if (many.mismatches) std::printf("first result unlike 1 thread: %s\n", many.first_mismatch.c_str());
  return one.mismatches || many.mismatches ? 2 : 0;
}
