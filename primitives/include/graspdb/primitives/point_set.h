// Oriented points: the input of primitive detection, from a mesh (compiler) or
// a depth scan (runtime). Positions and normals share one frame, which the
// caller names; normals are unit vectors pointing out of the surface (towards
// the sensor for scans).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace graspdb::primitives {

struct OrientedPoints {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }
};

}  // namespace graspdb::primitives
