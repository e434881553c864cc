// The camera's pose corrected from the box (recognition/camera_correction.h)
// on simulated piles of 10 objects with Kinect v1 noise: for each injected
// camera error (exactly MM and DEG in random directions), the error left
// after the check (median, p95, max over the scenes), the outcomes, and the
// time per scan. Piles in the shipped 0.6 x 0.4 m box and dense ones (all
// objects dropped over a quarter of its floor, which hides more of it).
// Prints a Markdown table.
//   camera_correction_bench [--scenes 30] [--first-seed 2001]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>

#include "graspdb/recognition/camera_correction.h"
#include "graspdb/sim/box_clearing.h"
#include "graspdb/sim/scene.h"

namespace {

using namespace graspdb;
using Clock = std::chrono::steady_clock;

struct Injected {
  double mm, deg;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 30;
  uint64_t first_seed = 2001;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--scenes"))
      scenes = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--first-seed"))
      first_seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  const std::string source = GRASPDB_SOURCE_DIR;
  const std::vector<std::string> models = {"box", "can", "dumbbell", "pipe_elbow", "pipe_tee"};
  // Within the bound, just beyond it, and gross (a camera knocked, a wrong
  // cell file): the last must be refused, never "corrected" a little.
  const std::vector<Injected> errors = {{0, 0},  {2, 0.2}, {5, 0.5},  {10, 1.0}, {20, 0},
                                        {0, 2.0}, {40, 0},  {100, 0}, {0, 5.0},  {60, 3.0}};
  sim::ModelLibrary library(source + "/models/objects/catalog.json");
  std::printf(
      "| piles | injected | scans | corrected / kept / refused (bound, box not found) / not observable "
      "| used though over 15 mm or 1.5 deg off | error left (mm): median, p95, max | (deg): median, p95, max "
      "| ms per scan: median, p95 |\n|---|---|---|---|---|---|---|---|\n");
  for (const double drop_area : {1.0, 0.25}) {
    std::vector<recognition::ScanCloud> clouds;
    for (int s = 0; s < scenes; ++s) {
      sim::SceneRequest request;
      request.library = &library;
      request.catalog = library.catalog();
      for (const std::string& m : models) request.objects.push_back({m, 2});
      request.seed = first_seed + uint64_t(s);
      request.drop_area = drop_area;
      const auto scene = sim::Scene::Create(request);
      clouds.push_back(sim::ToScanCloud(
          sim::RenderScan(*scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), request.seed)));
    }
    for (const Injected& e : errors) {
      std::mt19937_64 rng(first_seed * 31 + uint64_t(e.mm * 10 + e.deg * 100));
      std::vector<double> left_mm, left_deg, ms;
      std::map<recognition::CameraCorrectionStatus, int> outcomes;
      int unsafe = 0;  // scans the check let through (corrected or kept) with the pose still beyond the bound
      for (const recognition::ScanCloud& truth : clouds) {
        recognition::ScanCloud cloud = truth;
        cloud.X_WC = sim::Perturb(truth.X_WC, {e.mm / 1000, e.deg * M_PI / 180}, rng);
        const Clock::time_point start = Clock::now();
        const recognition::CameraCorrectionResult r = recognition::CorrectCameraPose(cloud, primitives::TransportBox());
        ms.push_back(std::chrono::duration<double>(Clock::now() - start).count() * 1000);
        ++outcomes[r.status];
        if (!r) continue;
        left_mm.push_back((r.X_WC.translation() - truth.X_WC.translation()).norm() * 1000);
        left_deg.push_back(Eigen::AngleAxisd(r.X_WC.linear().transpose() * truth.X_WC.linear()).angle() * 180 / M_PI);
        unsafe += left_mm.back() > 15 || left_deg.back() > 1.5;
      }
      using S = recognition::CameraCorrectionStatus;
      std::printf(
          "| %s | %.0f mm / %.1f deg | %d | %d / %d / %d (%d, %d) / %d | %d | %.2f, %.2f, %.2f | %.3f, %.3f, %.3f "
          "| %.0f, %.0f |\n",
          drop_area > 0.5 ? "standard" : "dense (a quarter of the floor)", e.mm, e.deg, scenes, outcomes[S::kCorrected],
          outcomes[S::kWithinTolerance] + outcomes[S::kTooFewBoxPoints],
          outcomes[S::kBeyondBound] + outcomes[S::kBoxNotFound], outcomes[S::kBeyondBound], outcomes[S::kBoxNotFound],
          outcomes[S::kUnobservable], unsafe, Percentile(left_mm, 0.5), Percentile(left_mm, 0.95), Percentile(left_mm, 1.0),
          Percentile(left_deg, 0.5), Percentile(left_deg, 0.95), Percentile(left_deg, 1.0), Percentile(ms, 0.5),
          Percentile(ms, 0.95));
      std::fflush(stdout);
    }
  }
  return 0;
}
