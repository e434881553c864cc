// graspsim: simulated transport-box scenes with ground truth.
//   graspsim scene --objects dumbbell:6,pipe_tee:4 --seed 7 -o out/
//            [--scale S] [--camera-height METRES] [--noise on|off] [--catalog FILE]
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "graspdb/sim/scan_io.h"
#include "graspdb/sim/scene.h"

#ifndef GRASPDB_SOURCE_DIR
#error "GRASPDB_SOURCE_DIR must be defined by the build"
#endif

namespace {

using graspdb::sim::SimError;

const char kUsage[] =
    "usage: graspsim scene --objects MODEL:COUNT[,MODEL:COUNT...] -o DIR [--seed N] [--scale S]\n"
    "                      [--camera-height METRES] [--noise on|off] [--catalog FILE]\n"
    "  MODEL is a model of the catalogue (default models/objects/catalog.json) or a mesh file.\n"
    "  Writes DIR/scan.pcd, DIR/truth.json, DIR/depth.png, DIR/labels.png.\n";

double Number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) throw SimError(flag + " expects a number, got '" + text + "'");
  return v;
}

int Scene(int argc, char** argv) {
  graspdb::sim::SceneRequest request;
  request.catalog = std::string(GRASPDB_SOURCE_DIR) + "/models/objects/catalog.json";
  std::string out, objects;
  double height = 1.0;
  bool noise = true;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) throw SimError("option " + a + " needs a value (see graspsim --help)");
    const std::string v = argv[++i];
    if (a == "--objects")
      objects = v;
    else if (a == "-o")
      out = v;
    else if (a == "--seed") {
      const double s = Number(a, v);
      if (s < 0 || s != std::floor(s) || s > 1e15) throw SimError("--seed expects a whole number, got '" + v + "'");
      request.seed = uint64_t(s);
    } else if (a == "--scale")
      request.scale = Number(a, v);
    else if (a == "--camera-height")
      height = Number(a, v);
    else if (a == "--catalog")
      request.catalog = v;
    else if (a == "--noise") {
      if (v != "on" && v != "off") throw SimError("--noise expects on or off, got '" + v + "'");
      noise = v == "on";
    } else
      throw SimError("unknown option " + a + " (see graspsim --help)");
  }
  if (objects.empty()) throw SimError("scene needs --objects MODEL:COUNT,...");
  if (out.empty()) throw SimError("scene needs -o DIR");
  if (!(height >= 0.5 && height <= 3.0))
    throw SimError("--camera-height must be in [0.5, 3] m, got " + std::to_string(height));
  request.objects = graspdb::sim::ParseObjectList(objects);
  graspdb::sim::PrepareOutputDirectory(out);

  const auto scene = graspdb::sim::Scene::Create(request);
  const graspdb::sim::Camera camera = graspdb::sim::Camera::KinectLookingDown(height);
  graspdb::sim::KinectNoise kinect;
  kinect.enabled = noise;
  // The noise seed follows the scene seed, so one seed fixes the whole scan.
  const graspdb::sim::Scan scan = graspdb::sim::RenderScan(*scene, camera, kinect, request.seed * 7919 + 1);
  graspdb::sim::WriteScanFiles(out, scan);
  const auto& s = scene->last_settle();
  std::cout << "scene: " << scan.truth.size() << " objects settled in " << s.simulated_seconds << " s simulated ("
            << s.wall_seconds << " s wall" << (s.at_rest ? "" : ", time limit reached") << "), rendered in "
            << scan.render_seconds * 1000 << " ms + sensor noise " << scan.noise_seconds * 1000 << " ms; wrote " << out
            << "/{scan.pcd,truth.json,depth.png,labels.png}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = argv[1];
  try {
    if (command == "scene") return Scene(argc, argv);
    if (command == "--help" || command == "help" || command == "-h") {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "graspsim: unknown command '" << command << "'\n" << kUsage;
  } catch (const SimError& e) {
    std::cerr << "graspsim: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "graspsim: internal error: " << e.what() << "\n";
  }
  return 2;
}
