// Pose refinement by ICP (PCL): scan points onto the model's surface
// samples. Internal to graspdb::runtime.
#pragma once

#include <Eigen/Geometry>

#include "graspdb/primitives/point_set.h"

namespace graspdb::recognition::detail {

struct IcpOptions {
  int iterations = 10;          // 0: no refinement
  double max_distance = 0.008;  // correspondence distance (m)
};

// Point-to-plane ICP (PCL) from scan points (world frame) onto the model's
// surface samples placed at X_WO, with the model's exact normals: scan
// normals, smoothed over a window, are biased on curved surfaces and at
// edges; the model's are not. Returns the refined X_WO, or X_WO unchanged
// when there are fewer than 10 points on either side.
Eigen::Isometry3d RefineWithIcp(const primitives::OrientedPoints& model_samples_W,
                                const primitives::OrientedPoints& scan_points_W, const Eigen::Isometry3d& X_WO,
                                const IcpOptions& options);

}  // namespace graspdb::recognition::detail
