// Nearest-neighbour queries on a subset of oriented points, backed by PCL's
// FLANN k-d tree. Internal to graspdb::runtime.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "graspdb/primitives/point_set.h"

namespace graspdb::primitives::detail {

class PointIndex {
 public:
  // Indexes points[indices[i]] for all i (all points if `indices` is null).
  PointIndex(const std::vector<Eigen::Vector3f>& points, const std::vector<int>* indices = nullptr);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  bool empty() const;
  // Distance from `q` to the nearest indexed point (infinity if empty).
  double NearestDistance(const Eigen::Vector3f& q) const;
  // Smallest distance between any indexed point and any of points[others].
  double MinDistance(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& others) const;
  // Indices (into the original point array) of indexed points within `radius` of `q`.
  void RadiusSearch(const Eigen::Vector3f& q, double radius, std::vector<int>* found) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspdb::primitives::detail
