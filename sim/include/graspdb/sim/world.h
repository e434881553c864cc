// The simulated world: the transport box (primitives::TransportBox, origin
// at the floor centre, z up, frame W) and a depth camera placed to look
// into it.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspdb/compiler/mesh.h"
#include "graspdb/primitives/camera.h"
#include "graspdb/primitives/transport_box.h"

namespace graspdb::sim {

// The box's floor and walls (five closed boxes) standing on a 3 x 3 m table
// top under the floor, in W: what the sensor sees around the objects.
compiler::TriangleMesh BoxMesh(const primitives::TransportBox& box);

// A camera (intrinsics) and where it is: X_WC, the optical frame C in W.
struct PlacedCamera {
  primitives::Camera camera;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();

  // Kinect v1 geometry looking straight down from `height` above the floor
  // centre (x of C along +x of W, so y of C is -y of W).
  static PlacedCamera KinectLookingDown(double height);
  [[nodiscard]] bool IsValid(std::string* error) const;
};

}  // namespace graspdb::sim
