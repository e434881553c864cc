// CGAL AABB tree over the mesh triangles.
#include "graspdb/compiler/mesh_query.h"

#include <algorithm>
#include <cmath>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace graspdb::compiler {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 ToCgal(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

struct MeshQuery::Impl {
  Triangles triangles;
  Tree tree;
};

MeshQuery::MeshQuery(const TriangleMesh& mesh) : mesh_(mesh), impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(mesh.faces.size());
  for (const Eigen::Vector3i& f : mesh.faces)
    impl_->triangles.emplace_back(ToCgal(mesh.vertices[size_t(f[0])]), ToCgal(mesh.vertices[size_t(f[1])]),
                                  ToCgal(mesh.vertices[size_t(f[2])]));
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

MeshQuery::~MeshQuery() = default;

Eigen::Vector3d MeshQuery::ClosestPoint(const Eigen::Vector3d& p, size_t* face) const {
  const auto [point, primitive] = impl_->tree.closest_point_and_primitive(ToCgal(p));
  if (face) *face = size_t(primitive - impl_->triangles.begin());
  return {point.x(), point.y(), point.z()};
}

double MeshQuery::Distance(const Eigen::Vector3d& p) const {
  return std::sqrt(CGAL::to_double(impl_->tree.squared_distance(ToCgal(p))));
}

std::vector<std::pair<double, int>> MeshQuery::LineCrossingsX(const Eigen::Vector3d& origin) const {
  // A line far longer than the mesh, as a segment (the tree has no line query
  // with primitive ids for all kernels).
  const Eigen::AlignedBox3d box = mesh_.Bounds();
  const double reach = box.diagonal().norm() + (origin - box.center()).norm() + 1.0;
  const Kernel::Segment_3 segment(ToCgal(origin - reach * Eigen::Vector3d::UnitX()),
                                  ToCgal(origin + reach * Eigen::Vector3d::UnitX()));
  std::vector<Tree::Primitive_id> hits;
  impl_->tree.all_intersected_primitives(segment, std::back_inserter(hits));
  std::vector<std::pair<double, int>> raw;
  for (const auto& id : hits) {
    const size_t f = size_t(id - impl_->triangles.begin());
    const Eigen::Vector3d n = mesh_.FaceNormal(f);
    if (std::abs(n.x()) < 1e-12) continue;  // the line runs inside the triangle's plane: no crossing
    // Intersection parameter with the triangle's plane.
    const Eigen::Vector3d& a = mesh_.vertices[size_t(mesh_.faces[f][0])];
    const double s = (a - origin).dot(n) / n.x();
    raw.emplace_back(s, n.x() < 0 ? +1 : -1);  // entering where the outward normal faces the line
  }
  std::sort(raw.begin(), raw.end());
  // A line through a shared edge or vertex hits several triangles at the same
  // point: equal signs there are one crossing, mixed signs a touch (none).
  std::vector<std::pair<double, int>> crossings;
  const double merge = 1e-9 * (1.0 + box.diagonal().norm());
  for (size_t i = 0; i < raw.size();) {
    size_t j = i;
    int sum_pos = 0, sum_neg = 0;
    while (j < raw.size() && raw[j].first - raw[i].first <= merge) {
      (raw[j].second > 0 ? sum_pos : sum_neg)++;
      ++j;
    }
    if (sum_pos > 0 && sum_neg == 0) crossings.emplace_back(raw[i].first, +1);
    if (sum_neg > 0 && sum_pos == 0) crossings.emplace_back(raw[i].first, -1);
    i = j;
  }
  return crossings;
}

bool MeshQuery::Inside(const Eigen::Vector3d& p) const {
  int winding = 0;
  for (const auto& [s, sign] : LineCrossingsX(p))
    if (s < 0) winding += sign;
  return winding > 0;
}

}  // namespace graspdb::compiler
