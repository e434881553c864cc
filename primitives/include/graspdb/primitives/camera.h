// The one camera type of graspdb: a pinhole depth camera's intrinsics, and
// the Kinect v1 noise model that sets recognition's depth tolerances and the
// simulator's sensor. Frame C is the optical frame: +z forward, +x right, +y
// down. A camera's pose is not part of it: a scan carries its own X_WC.
#pragma once

#include <string>

#include <Eigen/Core>

namespace graspdb::primitives {

struct Camera {
  int width = 640, height = 480;  // px
  double fx = 525.0, fy = 525.0;  // focal lengths (px)
  double cx = 319.5, cy = 239.5;  // principal point (px): pixel (u, v) is centred at (u, v)

  // Pixel of a point in C, or false if it is behind the camera or off the image.
  bool Project(const Eigen::Vector3d& p_C, int* u, int* v) const;
  // The point in C that pixel (u, v) sees at depth z (m).
  Eigen::Vector3d Unproject(double u, double v, double z) const;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

// Kinect v1 axial depth noise, sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m
// (Nguyen, Izadi, Lovell 2012): the scale of recognition's depth tolerances,
// and what the simulator's sensor adds.
inline double KinectAxialSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

}  // namespace graspdb::primitives
