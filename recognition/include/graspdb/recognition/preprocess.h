// Scan preprocessing (PCL): normals, crop to the workspace, subsample, drop
// outliers. The order follows the data: normals on the organized cloud
// first (integral images need the image structure), crop by masking, then
// subsample; unorganized clouds take the slower k-nearest-neighbour path.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "graspdb/primitives/point_set.h"
#include "graspdb/recognition/scan_cloud.h"

namespace graspdb::recognition {

struct PreprocessOptions {
  // Keep points inside this box of the world frame (default: the transport
  // box's inner volume, 4 mm off its floor and walls).
  bool crop = true;
  Eigen::AlignedBox3d workspace_W{Eigen::Vector3d(-0.296, -0.196, 0.004), Eigen::Vector3d(0.296, 0.196, 0.40)};
  int stride = 2;                     // organized clouds: every stride-th pixel of every stride-th row
  double voxel = 0.004;               // unorganized clouds: one point per voxel (m)
  double normal_depth_change = 0.02;  // integral images: neighbours further apart in depth are not averaged (relative)
  double normal_smoothing = 10.0;     // integral images: smoothing window (px)
  int normal_neighbours = 20;         // unorganized: k nearest neighbours for a normal
  int outlier_neighbours = 12;        // statistical outlier removal: neighbours ...
  double outlier_stddev = 3.0;        // ... and how many standard deviations make an outlier

  [[nodiscard]] bool IsValid(std::string* error) const;
};

// Points with unit normals (pointing towards the sensor) in the world frame,
// each remembering its index in the scan.
struct PreparedCloud {
  primitives::OrientedPoints points_W;
  std::vector<int> source;
};

// Buffers Preprocess() can keep between calls: a 640x480 scan's PCL copy
// and integral images take ~30 MB, and on a virtual machine faulting in that
// much fresh memory costs several times what computing the normals does.
// One per thread; optional.
class PreprocessWorkspace {
 public:
  PreprocessWorkspace();
  ~PreprocessWorkspace();
  PreprocessWorkspace(const PreprocessWorkspace&) = delete;
  PreprocessWorkspace& operator=(const PreprocessWorkspace&) = delete;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

PreparedCloud Preprocess(const ScanCloud& scan, const PreprocessOptions& options,
                         PreprocessWorkspace* workspace = nullptr);

}  // namespace graspdb::recognition
