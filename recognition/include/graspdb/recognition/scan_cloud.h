// A depth scan as recognition takes it, in memory: points in the camera
// frame C (+z forward, +x right, +y down) and the camera's pose in the world
// W. Files (PCD) are read and written by graspdb::io.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspdb/primitives/camera.h"

namespace graspdb::recognition {

struct ScanCloud {
  int width = 0;                          // points per row
  int height = 0;                         // rows; 1 for an unorganized cloud
  std::vector<Eigen::Vector3f> points_C;  // row-major; NaN where the sensor saw nothing
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  bool has_viewpoint = false;  // false: X_WC was not given and is assumed identity
  // When the sensor captured it, as the camera driver stamps it (not a file
  // time); PickRequest::max_scan_age checks it.
  std::optional<std::chrono::system_clock::time_point> captured_at;

  std::size_t size() const { return points_C.size(); }
  bool organized() const { return height > 1; }
  std::size_t CountValid() const;
};

// Intrinsics of an organized cloud from its own points: least squares of
// u z = fx x + cx z and v z = fy y + cy z over the valid pixels. False if
// there are too few points or they do not fit a pinhole camera.
bool EstimateIntrinsics(const ScanCloud& scan, primitives::Camera* camera);

}  // namespace graspdb::recognition
