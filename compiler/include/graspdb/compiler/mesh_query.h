// Distance, closest-point and inside/outside queries on a triangle mesh,
// backed by CGAL's AABB tree. Used for symmetry confirmation and the signed
// distance grid.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "graspdb/compiler/mesh.h"

namespace graspdb::compiler {

class MeshQuery {
 public:
  explicit MeshQuery(const TriangleMesh& mesh);
  ~MeshQuery();
  MeshQuery(const MeshQuery&) = delete;
  MeshQuery& operator=(const MeshQuery&) = delete;

  // Closest point on the surface; `face` receives its triangle.
  Eigen::Vector3d ClosestPoint(const Eigen::Vector3d& p, size_t* face = nullptr) const;
  double Distance(const Eigen::Vector3d& p) const;
  // Inside the closed mesh, by the crossings of a ray from `p` along +x.
  bool Inside(const Eigen::Vector3d& p) const;
  // Signed crossings of the line {origin + s x} with the surface, sorted by s:
  // (s, +1) where the line enters the solid, (s, -1) where it leaves.
  std::vector<std::pair<double, int>> LineCrossingsX(const Eigen::Vector3d& origin) const;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Impl;
  const TriangleMesh& mesh_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspdb::compiler
