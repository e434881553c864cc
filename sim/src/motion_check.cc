#include "graspdb/sim/motion_check.h"

#include <cmath>
#include <memory>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

namespace graspdb::sim {
namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<Bvh> MeshModel(const compiler::TriangleMesh& mesh) {
  auto model = std::make_shared<Bvh>();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  for (const Eigen::Vector3i& f : mesh.faces) triangles.emplace_back(f.x(), f.y(), f.z());
  model->beginModel();
  model->addSubModel(vertices, triangles);
  model->endModel();
  return model;
}

std::shared_ptr<fcl::CollisionGeometryd> Shape(const runtime::CollisionShape& s) {
  switch (s.type) {
    case runtime::CollisionShape::Type::kSphere:
      return std::make_shared<fcl::Sphered>(s.size.x());
    case runtime::CollisionShape::Type::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
    case runtime::CollisionShape::Type::kBox:
      return std::make_shared<fcl::Boxd>(s.size);
  }
  return nullptr;
}

}  // namespace

MotionCheckResult CheckMotion(const Scene& scene, int target, const runtime::RobotModel& robot,
                              const Eigen::Isometry3d& X_WB, const std::vector<runtime::TimedPath>& segments,
                              double max_step) {
  MotionCheckResult result;
  // The world: every present object's mesh and the box (with its table).
  struct Obstacle {
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::string name;
    bool is_target;
  };
  std::vector<Obstacle> obstacles;
  obstacles.push_back({std::make_unique<fcl::CollisionObjectd>(MeshModel(scene.box().Mesh())), "box", false});
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    const SceneObject& o = scene.objects()[i];
    if (!o.present) continue;
    obstacles.push_back({std::make_unique<fcl::CollisionObjectd>(MeshModel(o.model->mesh), o.X_WO),
                         o.model->name + "#" + std::to_string(i), int(i) == target});
  }
  // The robot's shapes, per body.
  struct Part {
    int body;
    Eigen::Isometry3d X_LS;
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  std::vector<Part> parts;
  const std::vector<runtime::RobotBody>& bodies = robot.bodies();
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].joint < 0) continue;  // the base stands on the table
    for (const runtime::CollisionShape& s : bodies[b].shapes)
      parts.push_back({int(b), s.X_LS, std::make_unique<fcl::CollisionObjectd>(Shape(s))});
  }
  std::vector<Eigen::Isometry3d> X_BL;
  auto collides = [&](const runtime::JointVector& q, const std::string& segment) {
    ++result.states;
    robot.BodyPoses(q, &X_BL);
    const bool fingers_may_touch = segment == "approach";
    for (Part& p : parts) {
      p.object->setTransform(X_WB * X_BL[p.body] * p.X_LS);
      p.object->computeAABB();
      const std::string& name = bodies[p.body].name;
      const bool finger = name.rfind("gripper_finger", 0) == 0;
      for (const Obstacle& o : obstacles) {
        if (o.is_target && finger && fingers_may_touch) continue;
        fcl::CollisionRequestd request;
        fcl::CollisionResultd contact;
        if (fcl::collide(p.object.get(), o.object.get(), request, contact) > 0) {
          result.contact = segment + ": " + name + " vs " + o.name;
          return true;
        }
      }
    }
    return false;
  };
  for (const runtime::TimedPath& segment : segments) {
    for (size_t i = 0; i < segment.joints.size(); ++i) {
      if (i == 0) {
        if (collides(segment.joints[0], segment.name)) return result.colliding = true, result;
        continue;
      }
      const runtime::JointVector& a = segment.joints[i - 1];
      const runtime::JointVector& b = segment.joints[i];
      const int n = robot.DenseSteps(a, b, max_step);
      for (int s = 1; s <= n; ++s)
        if (collides(a + (double(s) / n) * (b - a), segment.name)) return result.colliding = true, result;
    }
  }
  return result;
}

}  // namespace graspdb::sim
