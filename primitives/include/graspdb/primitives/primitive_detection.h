// Detection of planes, cylinders and spheres in oriented points with CGAL's
// Efficient RANSAC (Schnabel, Wahl, Klein 2007), followed by a least-squares
// refit of every primitive, merging of fragments of the same primitive and
// the primitive's extent. The compiler runs it with tight tolerances on clean
// samples of a CAD mesh; the runtime runs it on scans.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "graspdb/primitives/point_set.h"
#include "graspdb/schema/types.h"

namespace graspdb::primitives {

struct DetectionOptions {
  // Largest point-to-surface distance of an inlier (m). Required: derive it
  // from the input (facet sag, sensor noise), there is no safe constant.
  double epsilon = -1.0;
  // Largest angle between a point's normal and the surface normal (rad).
  double normal_angle = 0.3;
  // Points closer than this are connected; a primitive's support is one
  // connected component (m). Required.
  double cluster_epsilon = -1.0;
  // Smallest support of a primitive (points).
  std::size_t min_points = 100;
  // Efficient RANSAC's probability of missing the largest remaining shape.
  double probability = 0.01;
  bool planes = true;
  bool cylinders = true;
  bool spheres = true;
  // Primitives whose radius falls outside [min_radius, max_radius] are dropped.
  double min_radius = 0.0;
  double max_radius = std::numeric_limits<double>::infinity();
  // Predetermined radii (from the loaded models). When a list is non-empty,
  // cylinders (spheres) are detected only with one of these radii: RANSAC
  // builds a candidate from fewer, surer samples and the refit keeps the
  // radius fixed. `radius_tolerance` is how far a sample pair's own radius
  // may differ from the nearest predetermined one (m).
  std::vector<double> cylinder_radii;
  std::vector<double> sphere_radii;
  double radius_tolerance = 0.004;
  // A surface seen as a narrow strip cannot tell close radii apart (a
  // 15 mm bar and a 20 mm pipe differ by 1 mm of sagitta across 20 mm):
  // other predetermined radii whose fit explains at least this share of
  // what the best one does are kept as alternatives.
  double alternative_radius_share = 0.7;
  // Fragments whose parameters agree within these tolerances and whose
  // supports touch (within 2 cluster_epsilon) are merged and refit.
  double merge_distance = -1.0;  // m; default 3 epsilon
  double merge_angle = 0.035;    // rad (2 degrees)
  // Surface area one input point stands for (m^2), to report primitive
  // areas; 0 leaves them 0.
  double area_per_point = 0.0;
  // CGAL's Efficient RANSAC draws from CGAL's thread-local default random
  // generator, which is seeded from the clock; it is reseeded with this value
  // on every call so equal input gives equal output.
  uint32_t seed = 1;

  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct DetectedPrimitive {
  Primitive primitive;       // in the frame of the input points
  std::vector<int> support;  // indices into the input, ascending
  // The same surface refit with other predetermined radii that fit it
  // nearly as well (DetectionOptions::alternative_radius_share), best first.
  std::vector<Primitive> alternatives;
};

struct DetectionResult {
  std::vector<DetectedPrimitive> primitives;
  std::size_t unassigned_points = 0;
  std::size_t merged_fragments = 0;  // fragments folded into another primitive
  std::size_t dropped_small = 0;     // shapes dropped below min_points after refit
};

// Detects primitives; output order is canonical (by type, then radius, then
// position), so equal input gives equal output. Planes take their normal sign
// from the input normals (outward); cylinder axes get a canonical sign.
DetectionResult DetectPrimitives(const OrientedPoints& points, const DetectionOptions& options);

// Fills a primitive's extent from its support: cylinder interval along the
// axis (position becomes its midpoint), plane convex polygon (position becomes
// its centroid), and the reference direction. `area_per_point` converts
// support counts to area.
void ComputeExtent(const OrientedPoints& points, const std::vector<int>& support, double area_per_point,
                   Primitive* primitive);

// Point-to-surface distance of `p` from the primitive's infinite surface.
double SurfaceDistance(const Primitive& primitive, const Eigen::Vector3d& p);

}  // namespace graspdb::primitives
