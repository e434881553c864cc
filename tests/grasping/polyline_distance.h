// The distance from a joint configuration to a polyline of waypoints, for
// the trajectory tests.
#pragma once

#include <algorithm>
#include <vector>

#include "graspdb/grasping/robot_model.h"

namespace graspdb::testing {

inline double DistanceToPolyline(const grasping::JointVector& q, const std::vector<grasping::JointVector>& waypoints) {
  double best = (q - waypoints.front()).norm();
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const grasping::JointVector d = waypoints[i] - waypoints[i - 1];
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((q - waypoints[i - 1]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (q - waypoints[i - 1] - u * d).norm());
  }
  return best;
}

}  // namespace graspdb::testing
