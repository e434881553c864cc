// Pruning of grasp candidates against the object itself with FCL.
#include <memory>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include "graspdb/compiler/grasps.h"

namespace graspdb::compiler {

std::vector<Grasp> PruneGrasps(const std::vector<Grasp>& candidates, const TriangleMesh& mesh, const MeshQuery& query,
                               const Gripper& gripper, PruneReport* report) {
  using Bvh = fcl::BVHModel<fcl::OBBRSSd>;
  auto model = std::make_shared<Bvh>();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) triangles.emplace_back(size_t(f[0]), size_t(f[1]), size_t(f[2]));
  model->beginModel();
  model->addSubModel(vertices, triangles);
  model->endModel();
  const fcl::CollisionObjectd object(model, fcl::Transform3d::Identity());

  *report = PruneReport{};
  report->sampled = candidates.size();
  std::vector<Grasp> kept;
  for (const Grasp& g : candidates) {
    const double opening = gripper.ApproachOpening(g.width);
    if (opening > gripper.max_opening) {
      ++report->too_wide;
      continue;
    }
    // A box translated along G's z sweeps exactly the box stretched along z:
    // one test per gripper box covers the whole approach.
    bool collides = false;
    for (const GripperBox& box : gripper.CollisionBoxes(opening)) {
      const double sweep = (g.X_OG.translation() - g.X_OPre.translation()).norm();
      Eigen::Vector3d half = box.half_extents;
      half.z() += sweep / 2;
      const Eigen::Vector3d center_G = box.center_G - Eigen::Vector3d(0, 0, sweep / 2);
      auto shape = std::make_shared<fcl::Boxd>(2 * half);
      fcl::Transform3d X_OB = fcl::Transform3d::Identity();
      X_OB.linear() = g.X_OG.linear();
      X_OB.translation() = g.X_OG * center_G;
      const fcl::CollisionObjectd swept(shape, X_OB);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(&object, &swept, request, result);
      // FCL tests surfaces: a box wholly inside the solid touches no triangle.
      if (result.isCollision() || query.Inside(X_OB.translation())) {
        collides = true;
        break;
      }
    }
    if (collides) {
      ++report->colliding;
      continue;
    }
    kept.push_back(g);
  }
  report->kept = kept.size();
  return kept;
}

}  // namespace graspdb::compiler
