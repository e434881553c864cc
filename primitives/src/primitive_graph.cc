// Edge attributes per type pair (FORMAT.md "EDGE") and graph construction.
#include "graspdb/primitives/primitive_graph.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "point_index.h"

namespace graspdb::primitives {
namespace {

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool undirected) {
  double c = a.dot(b);
  if (undirected) c = std::abs(c);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

PrimitiveEdge ComputeEdgeAttributes(const std::vector<Primitive>& primitives, uint32_t ia, uint32_t ib,
                                    const GraphOptions& options) {
  if (primitives[ib].type < primitives[ia].type || (primitives[ib].type == primitives[ia].type && ib < ia))
    std::swap(ia, ib);
  const Primitive& a = primitives[ia];
  const Primitive& b = primitives[ib];
  PrimitiveEdge e;
  e.a = ia;
  e.b = ib;
  const double tol = options.parallel_angle;
  const Eigen::Vector3d ab = b.position - a.position;
  using T = PrimitiveType;
  if (a.type == T::kPlane && b.type == T::kPlane) {
    e.angle = AngleBetween(a.direction, b.direction, false);
    if (e.angle < tol || e.angle > M_PI - tol) e.distance = std::abs(ab.dot(a.direction));
  } else if (a.type == T::kPlane && b.type == T::kCylinder) {
    e.angle = AngleBetween(a.direction, b.direction, true);
    const double along = b.direction.dot(a.direction);
    if (e.angle > M_PI / 2 - tol) {
      e.distance = ab.dot(a.direction);  // axis height above the plane, outward positive
    } else {
      e.position_b = -ab.dot(a.direction) / along;  // where the axis meets the plane
    }
  } else if (a.type == T::kPlane && b.type == T::kSphere) {
    e.distance = ab.dot(a.direction);
  } else if (a.type == T::kCylinder && b.type == T::kCylinder) {
    e.angle = AngleBetween(a.direction, b.direction, true);
    if (e.angle < tol) {
      e.distance = ab.cross(a.direction).norm();
      e.position_a = ab.dot(a.direction);
      e.position_b = -ab.dot(b.direction);
    } else {
      // Closest points of the two axis lines a.position + s da, b.position + t db.
      const Eigen::Vector3d& da = a.direction;
      const Eigen::Vector3d& db = b.direction;
      const double k = da.dot(db);
      const double denom = 1 - k * k;
      const double s = (ab.dot(da) - k * ab.dot(db)) / denom;
      const double t = (k * ab.dot(da) - ab.dot(db)) / denom;
      e.position_a = s;
      e.position_b = t;
      e.distance = ((a.position + s * da) - (b.position + t * db)).norm();
    }
  } else if (a.type == T::kCylinder && b.type == T::kSphere) {
    e.distance = ab.cross(a.direction).norm();
    e.position_a = ab.dot(a.direction);
  } else {  // sphere-sphere
    e.distance = ab.norm();
  }
  return e;
}

std::vector<PrimitiveEdge> BuildPrimitiveGraph(const std::vector<Primitive>& primitives,
                                               const std::vector<std::vector<int>>& supports,
                                               const OrientedPoints& points, const GraphOptions& options) {
  std::vector<std::unique_ptr<detail::PointIndex>> indices;
  std::vector<Eigen::AlignedBox3f> boxes(supports.size());
  indices.reserve(primitives.size());
  for (size_t k = 0; k < supports.size(); ++k) {
    indices.push_back(std::make_unique<detail::PointIndex>(points.positions, &supports[k]));
    for (int i : supports[k]) boxes[k].extend(points.positions[size_t(i)]);
  }
  std::vector<PrimitiveEdge> edges;
  for (uint32_t i = 0; i < primitives.size(); ++i) {
    for (uint32_t j = i + 1; j < primitives.size(); ++j) {
      // Supports whose bounding boxes are apart cannot be close.
      if (boxes[i].isEmpty() || boxes[j].isEmpty() || boxes[i].exteriorDistance(boxes[j]) > options.adjacency_distance)
        continue;
      // Query the smaller support against the larger one's tree.
      const bool i_small = supports[i].size() <= supports[j].size();
      const double gap = i_small ? indices[j]->MinDistance(points.positions, supports[i])
                                 : indices[i]->MinDistance(points.positions, supports[j]);
      if (!(gap <= options.adjacency_distance)) continue;
      PrimitiveEdge e = ComputeEdgeAttributes(primitives, i, j, options);
      e.gap = gap;
      edges.push_back(e);
    }
  }
  std::sort(edges.begin(), edges.end(), [](const PrimitiveEdge& x, const PrimitiveEdge& y) {
    return std::make_pair(x.a, x.b) < std::make_pair(y.a, y.b);
  });
  return edges;
}

}  // namespace graspdb::primitives
