// Drawing helpers the model, pick and clearing reports share: primitives as
// shapes, grasps as gripper outlines. Internal to graspdb::report.
#pragma once

#include <vector>

#include "graspdb/report/html_report.h"
#include "graspdb/schema/types.h"

namespace graspdb::report::detail {

// Each primitive, placed by X_WO: planes as their polygons, cylinders and spheres as surfaces.
void AddPrimitives(Layer* layer, const Eigen::Isometry3d& X_WO, const std::vector<Primitive>& primitives,
                   const Colour& colour, double opacity);

// A frame with z along `axis_W` through `p_W` (x and y chosen deterministically).
Eigen::Isometry3d FrameAlong(const Eigen::Vector3d& p_W, const Eigen::Vector3d& axis_W);

// The outline of the jaws at X_WG opened to `opening`: two fingers, the palm
// edge and a stem back along the approach; as line endpoints.
void AddGripperOutline(const Gripper& gripper, const Eigen::Isometry3d& X_WG, double opening,
                       std::vector<Eigen::Vector3f>* endpoints_W);

// The gripper's palm and fingers as boxes at X_WG.
void AddGripperBoxes(Layer* layer, const Gripper& gripper, const Eigen::Isometry3d& X_WG, double opening,
                     const Colour& colour, double opacity);

}  // namespace graspdb::report::detail
