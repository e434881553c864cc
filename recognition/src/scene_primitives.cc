// Primitive detection on a prepared scan.
#include "scene_primitives.h"

#include <algorithm>
#include <cmath>

namespace graspdb::recognition::detail {

using primitives::DetectedPrimitive;
using primitives::DetectionOptions;
using primitives::DetectionResult;
using primitives::OrientedPoints;

namespace {

std::vector<double> UniqueRadii(const std::vector<const Database*>& databases, PrimitiveType type,
                                const RecognitionOptions& o) {
  std::vector<double> radii;
  for (const Database* db : databases)
    for (const Primitive& p : db->artifact().primitives)
      if (p.type == type) {
        bool seen = false;
        for (double r : radii) seen = seen || SameRadius(r, p.radius, o);
        if (!seen) radii.push_back(p.radius);
      }
  std::sort(radii.begin(), radii.end());
  return radii;
}

}  // namespace

bool SameRadius(double a, double b, const RecognitionOptions& o) { return std::abs(a - b) < o.same_radius; }

void UseModelRadii(const std::vector<const Database*>& databases, const RecognitionOptions& o, DetectionOptions* det) {
  det->cylinder_radii = UniqueRadii(databases, PrimitiveType::kCylinder, o);
  det->sphere_radii = UniqueRadii(databases, PrimitiveType::kSphere, o);
  det->cylinders = !det->cylinder_radii.empty();
  det->spheres = !det->sphere_radii.empty();
}

DetectedPrimitive InScanIndices(DetectedPrimitive d, const PreparedCloud& prepared) {
  for (int& i : d.support) i = prepared.source[size_t(i)];
  return d;
}

DetectionOptions SceneDetectionOptions(const RecognitionOptions& o, const OrientedPoints& points,
                                       const Eigen::Isometry3d& X_WC) {
  DetectionOptions d;
  double eps = o.epsilon;
  if (eps <= 0) {
    // The noise at the scene's median depth sets the inlier band (every
    // seventh point is plenty for a median).
    std::vector<double> z;
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    for (size_t i = 0; i < points.size(); i += 7) z.push_back((X_CW * points.positions[i].cast<double>()).z());
    std::nth_element(z.begin(), z.begin() + long(z.size() / 2), z.end());
    eps = o.epsilon_sigmas * primitives::KinectAxialSigma(z.empty() ? 1.0 : z[z.size() / 2]) + o.epsilon_extra;
  }
  d.epsilon = eps;
  d.normal_angle = o.normal_angle;
  d.cluster_epsilon = o.cluster_epsilon;
  d.min_points = o.min_points;
  d.probability = o.ransac_probability;
  d.seed = o.seed;
  d.radius_tolerance = o.radius_tolerance;
  d.merge_distance = o.merge_distance_epsilons * eps;
  d.merge_angle = o.merge_angle;
  return d;
}

DetectionResult DetectRoundFirst(const OrientedPoints& points, const DetectionOptions& options,
                                 bool planes_see_round_points) {
  DetectionOptions round = options;
  round.planes = false;
  DetectionResult result;
  if (round.cylinders || round.spheres) result = DetectPrimitives(points, round);
  if (!options.planes) return result;
  // The plane pass's input: every point, or what the round pass left (then
  // with each point's index in `points`).
  OrientedPoints rest;
  std::vector<int> index;
  if (!planes_see_round_points) {
    std::vector<bool> taken(points.size(), false);
    for (const DetectedPrimitive& d : result.primitives)
      for (int i : d.support) taken[size_t(i)] = true;
    for (size_t i = 0; i < points.size(); ++i)
      if (!taken[i]) {
        rest.positions.push_back(points.positions[i]);
        rest.normals.push_back(points.normals[i]);
        index.push_back(int(i));
      }
  }
  DetectionOptions flat = options;
  flat.cylinders = flat.spheres = false;
  DetectionResult planes = DetectPrimitives(planes_see_round_points ? points : rest, flat);
  for (DetectedPrimitive& d : planes.primitives) {
    if (!planes_see_round_points)
      for (int& i : d.support) i = index[size_t(i)];
    result.primitives.push_back(std::move(d));
  }
  result.unassigned_points = planes.unassigned_points;
  result.merged_fragments += planes.merged_fragments;
  return result;
}

}  // namespace graspdb::recognition::detail
