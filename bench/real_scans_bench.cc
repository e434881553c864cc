// Primitive detection on real scans (../shared/data/scans): how many of the
// cylindrical objects of the labelled mOSD Kinect scans come out as
// cylinders, and what is found on PCL's stereo scan of a mug. The detection
// is DetectScanPrimitives with free radii, exactly what
// `grasprt primitives --radius-range 0.01:0.10 --crop off` runs.
//   real_scans_bench [--data DIR]
//
// A cylinder counts for an object when >= 50 % of its support carries that
// object's label (mOSD: label / 10 after setting table parts 1-9 to 1).
// Which mOSD objects are cylindrical was read off the scans' colour images
// (docs/BENCHMARKS.md lists them).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "graspdb/io/pcd_file.h"
#include "graspdb/recognition/recognition.h"

namespace {

using namespace graspdb;

struct Expected {
  int object;  // mOSD object label (label / 10)
  const char* what;
};

struct RealScan {
  const char* file;
  std::vector<Expected> cylinders;
};

const std::vector<RealScan> kScans = {
    {"mosd/learn33.pcd", {{2, "cookie tin"}, {3, "yellow round container"}, {5, "mug (front)"}, {6, "mug (back)"}}},
    {"mosd/learn39.pcd", {{2, "cookie tin"}, {3, "mug (front)"}, {4, "mug (back)"}, {5, "yellow container, handles"}}},
    {"mosd/test45.pcd", {{3, "can, red lid"}, {4, "white tin on a box"}, {7, "cookie tin under a box"}}},
};

recognition::PrimitivesResult Detect(const recognition::ScanCloud& scan) {
  recognition::PrimitivesRequest req;
  req.scan = &scan;
  req.options.preprocess.crop = false;  // no transport box: the table scene as it is
  req.min_radius = 0.01;
  req.max_radius = 0.10;
  return recognition::DetectScanPrimitives(req);
}

bool LoadXyz(const std::string& path, recognition::ScanCloud* scan) {
  const io::ScanLoadResult r = io::LoadScanPcd(path, scan);
  if (!r) std::cerr << "real_scans_bench: " << r.message << "\n";
  return bool(r);
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = std::string(GRASPDB_SOURCE_DIR) + "/../shared/data/scans";
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc)
      data = argv[++i];
    else {
      std::cerr << "usage: real_scans_bench [--data DIR]\n";
      return 2;
    }
  std::printf("| scan | object | visible points | found as cylinder | radius (mm) | support | on the object |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  int expected = 0, found = 0, expected_2000 = 0, found_2000 = 0;
  std::vector<double> ms;
  for (const RealScan& s : kScans) {
    const std::string path = data + "/" + s.file;
    pcl::PointCloud<pcl::PointXYZL> labelled;
    recognition::ScanCloud scan;
    if (pcl::io::loadPCDFile(path, labelled) != 0 || !LoadXyz(path, &scan)) {
      std::cerr << "real_scans_bench: cannot read " << path << "\n";
      return 1;
    }
    auto object_of = [&](int i) {
      const uint32_t l = labelled[size_t(i)].label;
      return l < 10 ? int(l > 0) : int(l / 10);
    };
    std::map<int, int> visible;
    for (size_t i = 0; i < labelled.size(); ++i)
      if (std::isfinite(labelled[i].z)) ++visible[object_of(int(i))];
    const recognition::PrimitivesResult r = Detect(scan);
    if (!r) {
      std::cerr << "real_scans_bench: " << path << ": " << r.message << "\n";
      return 1;
    }
    ms.push_back(1000 * r.total_s);
    for (const Expected& e : s.cylinders) {
      // The largest cylinder whose support is mostly this object.
      const primitives::DetectedPrimitive* best = nullptr;
      double best_share = 0;
      for (const auto& d : r.primitives) {
        if (d.primitive.type != PrimitiveType::kCylinder) continue;
        int on = 0;
        for (int i : d.support) on += object_of(i) == e.object;
        const double share = double(on) / double(d.support.size());
        if (share >= 0.5 && (!best || d.support.size() > best->support.size())) {
          best = &d;
          best_share = share;
        }
      }
      const int n = visible[e.object];
      ++expected;
      found += best != nullptr;
      if (n >= 2000) {
        ++expected_2000;
        found_2000 += best != nullptr;
      }
      if (best)
        std::printf("| %s | %d: %s | %d | yes | %.1f | %zu | %.0f %% |\n", s.file, e.object, e.what, n,
                    1000 * best->primitive.radius, best->support.size(), 100 * best_share);
      else
        std::printf("| %s | %d: %s | %d | **no** | | | |\n", s.file, e.object, e.what, n);
    }
  }
  std::printf(
      "\nmOSD: %d of %d cylindrical objects found as cylinders; %d of %d with >= 2000 visible points "
      "(target: all). Detection time per scan (preprocessing included): ",
      found, expected, found_2000, expected_2000);
  for (double m : ms) std::printf("%.0f ms ", m);
  std::printf("\n\n");

  // PCL's stereo scan of a mug on a table (no labels): the cylinders found
  // with a mug's radius (25-60 mm), largest first.
  const std::string mug = data + "/pcl/table_scene_mug_stereo_textured.pcd";
  recognition::ScanCloud scan;
  if (!LoadXyz(mug, &scan)) return 1;
  const recognition::PrimitivesResult r = Detect(scan);
  if (!r) {
    std::cerr << "real_scans_bench: " << mug << ": " << r.message << "\n";
    return 1;
  }
  std::printf(
      "| table_scene_mug_stereo_textured: cylinder | radius (mm) | support | centre in the camera frame (m) | axis "
      "|\n");
  std::printf("|---|---|---|---|---|\n");
  std::vector<const primitives::DetectedPrimitive*> round;
  for (const auto& d : r.primitives)
    if (d.primitive.type == PrimitiveType::kCylinder && d.primitive.radius >= 0.025 && d.primitive.radius <= 0.06)
      round.push_back(&d);
  std::sort(round.begin(), round.end(), [](auto* a, auto* b) { return a->support.size() > b->support.size(); });
  for (size_t k = 0; k < round.size() && k < 3; ++k) {
    const Primitive& p = round[k]->primitive;
    const Eigen::Vector3d c = scan.X_WC.inverse() * p.position, a = scan.X_WC.linear().transpose() * p.direction;
    std::printf("| %zu | %.1f | %zu | (%.3f, %.3f, %.3f) | (%.2f, %.2f, %.2f) |\n", k + 1, 1000 * p.radius,
                round[k]->support.size(), c.x(), c.y(), c.z(), a.x(), a.y(), a.z());
  }
  std::printf("\n%zu primitives in %.0f ms\n", r.primitives.size(), 1000 * r.total_s);
  return found_2000 == expected_2000 ? 0 : 1;
}
