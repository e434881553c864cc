// Least-squares fits of planes, cylinders and spheres to points. Efficient
// RANSAC only scores candidates built from a few points and never refits, so
// every detected primitive is refit here on its whole support.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace graspdb::primitives {

struct PlaneFit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // centroid of the points
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit; sign unspecified
  double rms = 0.0;
};
struct CylinderFit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // on the axis
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit
  double radius = 0.0;
  double rms = 0.0;
  bool converged = false;
};
struct SphereFit {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double rms = 0.0;
  bool converged = false;
};

// Total least squares (principal component analysis). Needs >= 3 points.
PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points);

// Geometric least squares (Levenberg-Marquardt on the point-to-surface
// distance) from an initial guess. With `fixed_radius` > 0 the radius is held
// at that value (primitives with predetermined parameters).
CylinderFit FitCylinder(const std::vector<Eigen::Vector3d>& points, const CylinderFit& initial,
                        double fixed_radius = 0.0);
SphereFit FitSphere(const std::vector<Eigen::Vector3d>& points, const SphereFit& initial, double fixed_radius = 0.0);

}  // namespace graspdb::primitives
