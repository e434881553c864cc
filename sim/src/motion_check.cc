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

std::shared_ptr<fcl::CollisionGeometryd> Shape(const grasping::CollisionShape& s) {
  switch (s.type) {
    case grasping::CollisionShape::Type::kSphere:
      return std::make_shared<fcl::Sphered>(s.size.x());
    case grasping::CollisionShape::Type::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
    case grasping::CollisionShape::Type::kBox:
      return std::make_shared<fcl::Boxd>(s.size);
  }
  return nullptr;
}

bool Touch(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd contact;
  return fcl::collide(&a, &b, request, contact) > 0;
}

}  // namespace

struct ArmContactCheck::Impl {
  const Scene* scene;
  const grasping::RobotModel* robot;
  Eigen::Isometry3d X_WB;
  std::unique_ptr<fcl::CollisionObjectd> box;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;  // per scene object
  struct Part {
    int body;
    Eigen::Isometry3d X_LS;
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  std::vector<Part> parts;
  std::vector<Eigen::Isometry3d> X_BL;
};

ArmContactCheck::ArmContactCheck(const Scene& scene, const grasping::RobotModel& robot, const Eigen::Isometry3d& X_WB)
    : impl_(std::make_unique<Impl>()) {
  impl_->scene = &scene;
  impl_->robot = &robot;
  impl_->X_WB = X_WB;
  impl_->box = std::make_unique<fcl::CollisionObjectd>(MeshModel(BoxMesh(scene.box())));
  for (const SceneObject& o : scene.objects())
    impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(MeshModel(o.model->mesh)));
  const std::vector<grasping::RobotBody>& bodies = robot.bodies();
  for (int b = 0; b < robot.gripper_body_begin(); ++b) {
    if (bodies[size_t(b)].joint < 0) continue;  // the base stands on the table
    for (const grasping::CollisionShape& s : bodies[size_t(b)].shapes)
      impl_->parts.push_back({b, s.X_LS, std::make_unique<fcl::CollisionObjectd>(Shape(s))});
  }
}

ArmContactCheck::~ArmContactCheck() = default;

std::string ArmContactCheck::Contact(const grasping::JointVector& q) {
  Impl& m = *impl_;
  const std::vector<SceneObject>& objects = m.scene->objects();
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].present) {
      m.objects[i]->setTransform(objects[i].X_WO);
      m.objects[i]->computeAABB();
    }
  m.robot->BodyPoses(q, &m.X_BL);
  for (Impl::Part& p : m.parts) {
    p.object->setTransform(m.X_WB * m.X_BL[size_t(p.body)] * p.X_LS);
    p.object->computeAABB();
    const std::string& name = m.robot->bodies()[size_t(p.body)].name;
    if (Touch(*p.object, *m.box)) return name + " vs box";
    for (size_t i = 0; i < objects.size(); ++i)
      if (objects[i].present && Touch(*p.object, *m.objects[i]))
        return name + " vs " + objects[i].model->name + "#" + std::to_string(i);
  }
  return "";
}

MotionCheckResult CheckMotion(const Scene& scene, int target, const grasping::RobotModel& robot,
                              const Eigen::Isometry3d& X_WB, const std::vector<grasping::TimedPath>& segments,
                              double max_step) {
  MotionCheckResult result;
  // The world: every present object's mesh and the box (with its table).
  struct Obstacle {
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::string name;
    bool is_target;
  };
  std::vector<Obstacle> obstacles;
  obstacles.push_back({std::make_unique<fcl::CollisionObjectd>(MeshModel(BoxMesh(scene.box()))), "box", false});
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
  const std::vector<grasping::RobotBody>& bodies = robot.bodies();
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].joint < 0) continue;  // the base stands on the table
    for (const grasping::CollisionShape& s : bodies[b].shapes)
      parts.push_back({int(b), s.X_LS, std::make_unique<fcl::CollisionObjectd>(Shape(s))});
  }
  // After the approach the target rides in the jaws: in "lift" and
  // "retreat" it moves with the TCP as it was grasped (X_GO at the end of
  // the approach); the gripper may touch it, the arm may not. Lifting it off
  // the pile it may touch what it rested on; carried, it may touch nothing.
  int target_obstacle = -1;
  for (size_t k = 0; k < obstacles.size(); ++k)
    if (obstacles[k].is_target) target_obstacle = int(k);
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
  bool can_attach = false;
  for (const grasping::TimedPath& segment : segments)
    if (segment.segment == grasping::Segment::kApproach && !segment.joints.empty() && target_obstacle >= 0) {
      X_GO = (X_WB * robot.TcpPose(segment.joints.back())).inverse() * scene.objects()[size_t(target)].X_WO;
      can_attach = true;
    }
  std::vector<Eigen::Isometry3d> X_BL;
  using grasping::Segment;
  auto collides = [&](const grasping::JointVector& q, Segment segment) {
    ++result.states;
    robot.BodyPoses(q, &X_BL);
    const std::string name = grasping::SegmentToString(segment);
    const bool held = can_attach && (segment == Segment::kLift || segment == Segment::kRetreat);
    const bool fingers_may_touch = segment == Segment::kApproach || held;
    if (held) {
      fcl::CollisionObjectd& t = *obstacles[size_t(target_obstacle)].object;
      t.setTransform(X_WB * robot.TcpPose(q) * X_GO);
      t.computeAABB();
      if (segment == Segment::kRetreat)
        for (const Obstacle& o : obstacles) {
          if (o.is_target) continue;
          if (Touch(t, *o.object)) {
            result.contact = name + ": the held " + obstacles[size_t(target_obstacle)].name + " vs " + o.name;
            return true;
          }
        }
    }
    for (Part& p : parts) {
      const std::string& body = bodies[p.body].name;
      if (body == "held_object") continue;  // the planner's stand-in; the mesh itself is checked
      p.object->setTransform(X_WB * X_BL[p.body] * p.X_LS);
      p.object->computeAABB();
      const bool finger = body.rfind("gripper_finger", 0) == 0;
      const bool gripper = body.rfind("gripper_", 0) == 0;
      for (const Obstacle& o : obstacles) {
        if (o.is_target && ((finger && fingers_may_touch) || (gripper && held))) continue;
        if (Touch(*p.object, *o.object)) {
          result.contact = name + ": " + body + " vs " + o.name;
          return true;
        }
      }
    }
    return false;
  };
  for (const grasping::TimedPath& segment : segments) {
    for (size_t i = 0; i < segment.joints.size(); ++i) {
      if (i == 0) {
        if (collides(segment.joints[0], segment.segment)) return result.colliding = true, result;
        continue;
      }
      const grasping::JointVector& a = segment.joints[i - 1];
      const grasping::JointVector& b = segment.joints[i];
      const int n = robot.DenseSteps(a, b, max_step);
      for (int s = 1; s <= n; ++s)
        if (collides(a + (double(s) / n) * (b - a), segment.segment)) return result.colliding = true, result;
    }
  }
  return result;
}

}  // namespace graspdb::sim
