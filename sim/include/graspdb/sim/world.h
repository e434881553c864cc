// The simulated world: a transport box with its origin at the floor centre
// (z up, frame W) and a Kinect-v1-like depth camera looking into it.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspdb/compiler/mesh.h"

namespace graspdb::sim {

// An open box: floor top at z = 0, walls from z = 0 up to `wall_height`.
struct TransportBox {
  Eigen::Vector2d inner_size = Eigen::Vector2d(0.6, 0.4);  // x, y (m)
  double wall_height = 0.2;
  double wall_thickness = 0.01;
  double floor_thickness = 0.01;

  // Floor and walls (five closed boxes) standing on a 3 x 3 m table top
  // under the floor, in W: what the sensor sees around the objects.
  compiler::TriangleMesh Mesh() const;
  // Inside the box's inner volume (with `margin` of slack, m)?
  bool Contains(const Eigen::Vector3d& p_W, double margin) const;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

// A pinhole depth camera. Frame C is the optical frame: +z forward, +x
// right, +y down. Pixel (u, v) has its centre at image coordinates (u, v).
struct Camera {
  int width = 640;
  int height = 480;
  double fx = 525.0, fy = 525.0;
  double cx = 319.5, cy = 239.5;  // the image centre
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();

  // Kinect v1 geometry looking straight down from `height` above the floor
  // centre (x of C along +x of W, so y of C is -y of W).
  static Camera KinectLookingDown(double height);
  [[nodiscard]] bool IsValid(std::string* error) const;
};

}  // namespace graspdb::sim
