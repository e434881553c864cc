// Deadlines that hold (issue 15): whole picks (recognition included) on
// simulated piles of 10 objects with the 5 shipped artifacts, each under a
// deadline from 10 ms to 2 s; how far past its deadline each call returns.
// Prints a Markdown table; exit 2 if any call returned more than 50 ms late.
//   deadline_bench [--scenes 50] [--first-seed 1001]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "concurrent_picks.h"
#include "recognition_eval.h"
#include "graspdb/grasping/pick.h"
#include "graspdb/sim/scene.h"

namespace {

using namespace graspdb;
using Clock = std::chrono::steady_clock;

}  // namespace

int main(int argc, char** argv) {
  int scenes = 50;
  uint64_t first_seed = 1001;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--scenes")) scenes = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--first-seed")) first_seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  const std::string source = GRASPDB_SOURCE_DIR;
  const std::vector<std::string> models = {"box", "can", "dumbbell", "pipe_elbow", "pipe_tee"};
  std::vector<recognition::Database> dbs(models.size());
  std::vector<const recognition::Database*> pointers;
  for (size_t m = 0; m < models.size(); ++m) {
    if (!recognition::Database::Load(source + "/databases/" + models[m] + ".graspdb", &dbs[m])) return 1;
    pointers.push_back(&dbs[m]);
  }
  grasping::RobotModel robot;
  if (!bench::LoadShippedArm(source, &robot)) return 1;
  const std::vector<double> deadlines_ms = {10, 20, 50, 100, 200, 500, 1000, 2000};
  std::vector<std::vector<double>> late_ms(deadlines_ms.size());  // return time - deadline
  std::vector<int> timeouts(deadlines_ms.size(), 0), planned(deadlines_ms.size(), 0);
  for (int s = 0; s < scenes; ++s) {
    sim::SceneRequest request;
    for (const std::string& m : models) request.objects.push_back({m, 2});
    request.seed = first_seed + uint64_t(s);
    request.catalog = source + "/models/objects/catalog.json";
    const auto scene = sim::Scene::Create(request);
    const recognition::ScanCloud scan = sim::ToScanCloud(
        sim::RenderScan(*scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), request.seed));
    for (size_t d = 0; d < deadlines_ms.size(); ++d) {
      grasping::PickRequest pick;
      pick.databases = pointers;
      pick.scan = &scan;
      pick.robot = &robot;
      pick.world = grasping::DefaultPickWorld(robot.dof());
      pick.recognition_options.preprocess.crop = true;
      const Clock::time_point start = Clock::now();
      pick.deadline = start + std::chrono::microseconds(long(deadlines_ms[d] * 1000));
      const grasping::PickResult r = grasping::Pick(pick);
      late_ms[d].push_back(1000 * std::chrono::duration<double>(Clock::now() - pick.deadline).count());
      if (late_ms[d].back() > 50)  // say where the time went
        std::fprintf(stderr, "seed %llu, deadline %.0f ms: %.0f ms late, %s: %s (recognition %.0f ms, selection %.0f ms, "
                     "ik %.0f ms, planning %.0f ms)\n",
                     (unsigned long long)request.seed, deadlines_ms[d], late_ms[d].back(),
                     grasping::PickStatusToString(r.status), r.message.c_str(), 1000 * r.recognition_s,
                     1000 * r.timings.selection_s, 1000 * r.timings.ik_s, 1000 * r.timings.planning_s);
      timeouts[d] += r.status == grasping::PickStatus::kTimeout;
      planned[d] += bool(r);
    }
  }
  std::printf("Whole picks under a deadline: %d scenes of 10 objects (seeds %llu-%llu), 5 artifacts\n\n", scenes,
              (unsigned long long)first_seed, (unsigned long long)(first_seed + scenes - 1));
  std::printf("| deadline ms | picks | planned | timeout | median ms past it | p99 ms past it | max ms past it | over +50 ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  int over = 0;
  for (size_t d = 0; d < deadlines_ms.size(); ++d) {
    const auto& v = late_ms[d];
    const int n_over = int(std::count_if(v.begin(), v.end(), [](double x) { return x > 50; }));
    over += n_over;
    std::printf("| %.0f | %zu | %d | %d | %.1f | %.1f | %.1f | %d |\n", deadlines_ms[d], v.size(), planned[d],
                timeouts[d], bench::Quantile(v, 0.5), bench::Quantile(v, 0.99), *std::max_element(v.begin(), v.end()), n_over);
  }
  std::printf("\nNegative: returned before the deadline (a plan, or no feasible grasp).\n");
  return over ? 2 : 0;
}
