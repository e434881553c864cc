// Pose refinement by ICP (PCL): the model's visible surface samples onto
// scan points. Internal to graspdb::runtime.
#pragma once

#include <functional>

#include <Eigen/Geometry>

#include "graspdb/runtime/point_set.h"

namespace graspdb::runtime::detail {

struct IcpOptions {
  int iterations = 10;         // per stage
  double max_distance = 0.008;  // correspondence distance of the point-to-plane stage (m)
};

// The model's surface samples (world frame, with normals) that the camera
// would see with the object at X_WO.
using VisibleSamples = std::function<void(const Eigen::Isometry3d& X_WO, OrientedPoints* samples_W)>;

// Two stages. Point-to-plane first: fast and precise across surfaces, but
// blind along them (a lying can slides along its axis, a box seen from
// above across its top). Then point-to-point, whose nearest neighbours at
// the object's boundary pull it back into place. The visible samples are
// chosen again between the stages. Returns X_WO unchanged when there are
// fewer than 10 samples or target points.
Eigen::Isometry3d RefineWithIcp(const VisibleSamples& visible_samples, const OrientedPoints& target_W,
                                const Eigen::Isometry3d& X_WO, const IcpOptions& options);

}  // namespace graspdb::runtime::detail
