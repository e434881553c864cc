// Simulated scenes: time per 10-object scene (physics settle and rendering
// separately), interpenetration and visibility of the piles, and the noise
// statistics measured against the model they follow. Prints Markdown tables.
//   scene_bench [--scenes N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <vector>

#include "graspdb/sim/scene.h"

namespace {

using namespace graspdb::sim;

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v.back();
}

std::string Row(const char* name, const std::vector<double>& v, double scale, const char* unit) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "| %s | %.1f | %.1f | %.1f | %s |", name, Quantile(v, 0.5) * scale,
                Quantile(v, 0.95) * scale, *std::max_element(v.begin(), v.end()) * scale, unit);
  return buf;
}

// Measured sigma and mean of the floor's depth in the middle of an empty box.
std::pair<double, double> FloorNoise(double h, const KinectNoise& noise, uint64_t seed) {
  const graspdb::compiler::TriangleMesh mesh = BoxMesh(graspdb::primitives::TransportBox());
  const PlacedCamera placed = PlacedCamera::KinectLookingDown(h);
  const graspdb::primitives::Camera& camera = placed.camera;
  DepthImage clean;
  RenderDepth(placed, {RenderInstance{&mesh, Eigen::Isometry3d::Identity(), 0}}, &clean);
  const std::vector<float> depth = ApplyKinectNoise(clean, camera, noise, seed);
  double sum = 0, sum2 = 0;
  size_t n = 0;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const size_t i = size_t(v) * camera.width + u;
      const double x = (u - camera.cx) * h / camera.fx, y = (v - camera.cy) * h / camera.fy;
      if (std::abs(x) > 0.25 || std::abs(y) > 0.15 || !std::isfinite(depth[i])) continue;
      sum += depth[i] - h;
      sum2 += (depth[i] - h) * (depth[i] - h);
      ++n;
    }
  const double mean = sum / double(n);
  return {std::sqrt(sum2 / double(n) - mean * mean), mean};
}

std::string Fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 20;
  for (int i = 1; i + 1 < argc; i += 2)
    if (std::strcmp(argv[i], "--scenes") == 0) scenes = std::max(1, std::atoi(argv[i + 1]));
  ModelLibrary library(std::string(GRASPDB_SOURCE_DIR) + "/models/objects/catalog.json");
  const auto load_start = std::chrono::steady_clock::now();
  for (const char* m : {"dumbbell", "pipe_tee", "pipe_elbow", "can", "box"}) library.Get(m, 1.0);
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();

  std::vector<double> create, settle, simulated, render, noise, truth, penetration, fractions;
  int at_rest = 0, partly = 0, objects = 0;
  const PlacedCamera camera = PlacedCamera::KinectLookingDown(1.0);
  for (int s = 1; s <= scenes; ++s) {
    SceneRequest r;
    r.library = &library;
    r.catalog = library.catalog();
    r.seed = uint64_t(s);
    r.objects = {{"dumbbell", 3}, {"pipe_tee", 3}, {"pipe_elbow", 2}, {"can", 1}, {"box", 1}};
    const auto t0 = std::chrono::steady_clock::now();
    const auto scene = Scene::Create(r);
    create.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    settle.push_back(scene->last_settle().wall_seconds);
    simulated.push_back(scene->last_settle().simulated_seconds);
    at_rest += scene->last_settle().at_rest;
    const Scan scan = RenderScan(*scene, camera, KinectNoise{}, uint64_t(s) * 7919 + 1);
    render.push_back(scan.render_seconds);
    noise.push_back(scan.noise_seconds);
    truth.push_back(scan.truth_seconds);
    penetration.push_back(scene->MaxInterpenetration());
    for (const auto& t : scan.truth) {
      fractions.push_back(t.visible_fraction);
      partly += t.visible_fraction >= 0.2 && t.visible_fraction <= 0.8;
      ++objects;
    }
  }
  std::cout << "Scenes of 10 objects (3 dumbbell, 3 pipe_tee, 2 pipe_elbow, 1 can, 1 box), seeds 1.." << scenes
            << "; models loaded once in " << Fmt(load_s) << " s.\n\n";
  std::cout << "| stage | median | p95 | max | unit |\n|---|---|---|---|---|\n";
  std::cout << Row("scene creation (drop + settle, wall)", create, 1000, "ms") << "\n";
  std::cout << Row("physics settle (wall)", settle, 1000, "ms") << "\n";
  std::cout << Row("simulated time to rest", simulated, 1, "s") << "\n";
  std::cout << Row("depth render (z-buffer)", render, 1000, "ms") << "\n";
  std::cout << Row("sensor noise", noise, 1000, "ms") << "\n";
  std::vector<double> frame;
  for (size_t i = 0; i < render.size(); ++i) frame.push_back(render[i] + noise[i]);
  std::cout << Row("frame: render + noise", frame, 1000, "ms") << "\n";
  std::cout << Row("ground truth (one render per object)", truth, 1000, "ms") << "\n";
  std::cout << Row("max interpenetration (meshes)", penetration, 1e6, "µm") << "\n";
  std::cout << "\n"
            << at_rest << " of " << scenes << " scenes came to rest within the time limit; visible fraction median "
            << Fmt(Quantile(fractions, 0.5)) << ", " << partly << " of " << objects << " objects 20-80 % visible.\n\n";

  std::cout << "| distance (m) | sigma(z) model (mm) | measured, quantisation off (mm) | error | measured, "
               "quantisation on (mm) "
               "| error | quantisation step (mm) | mean bias (mm) |\n|---|---|---|---|---|---|---|---|\n";
  for (double h : {0.6, 0.8, 1.0, 1.2, 1.5}) {
    KinectNoise off, on;
    off.quantization = false;
    const double s_off = FloorNoise(h, off, 42).first;
    const auto [s_on, m_on] = FloorNoise(h, on, 42);
    const double model = KinectNoise::AxialSigma(h);
    char buf[300];
    std::snprintf(buf, sizeof buf, "| %.1f | %.3f | %.3f | %+.1f %% | %.3f | %+.1f %% | %.3f | %+.3f |", h,
                  model * 1000, s_off * 1000, 100 * (s_off / model - 1), s_on * 1000, 100 * (s_on / model - 1),
                  on.QuantizationStep(h, 525.0) * 1000, m_on * 1000);
    std::cout << buf << "\n";
  }
  return 0;
}
