#include "graspdb/sim/motion_check.h"

#include <cmath>
#include <limits>
#include <memory>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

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

// The shape grown by `inflation` on every side (a superset of the shape's
// points within `inflation`: exact for a sphere, the cylinder and box grown
// along each axis).
std::shared_ptr<fcl::CollisionGeometryd> Shape(const grasping::CollisionShape& s, double inflation = 0) {
  switch (s.type) {
    case grasping::CollisionShape::Type::kSphere:
      return std::make_shared<fcl::Sphered>(s.size.x() + inflation);
    case grasping::CollisionShape::Type::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x() + inflation, s.size.y() + 2 * inflation);
    case grasping::CollisionShape::Type::kBox:
      return std::make_shared<fcl::Boxd>(s.size + Eigen::Vector3d::Constant(2 * inflation));
    case grasping::CollisionShape::Type::kConvex: {
      // Not grown: a converted hull is tested by distance (Within).
      compiler::TriangleMesh hull;
      hull.vertices = s.hull_S;
      hull.faces = s.hull_faces;
      return MeshModel(hull);
    }
  }
  return nullptr;
}

// A robot shape against an obstacle: the primitives were grown by
// `inflation`, a hull is tested by distance.
bool ShapeTouches(const grasping::CollisionShape& s, const fcl::CollisionObjectd& shape,
                  const fcl::CollisionObjectd& obstacle, double inflation);

bool Touch(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd contact;
  return fcl::collide(&a, &b, request, contact) > 0;
}

// Are two meshes closer than `distance`? (FCL has no inflated meshes.)
bool Within(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b, double distance) {
  if (Touch(a, b)) return true;
  if (distance <= 0) return false;
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  return fcl::distance(&a, &b, request, result) < distance;
}

bool ShapeTouches(const grasping::CollisionShape& s, const fcl::CollisionObjectd& shape,
                  const fcl::CollisionObjectd& obstacle, double inflation) {
  return s.type == grasping::CollisionShape::Type::kConvex ? Within(shape, obstacle, inflation)
                                                           : Touch(shape, obstacle);
}

// The box in the TCP frame G that holds the target's mesh as grasped.
GripperBox HeldBox(const compiler::TriangleMesh& mesh, const Eigen::Isometry3d& X_GO) {
  Eigen::AlignedBox3d bounds_G;
  for (const Eigen::Vector3d& v : mesh.vertices) bounds_G.extend(X_GO * v);
  GripperBox box;
  box.center_G = bounds_G.center();
  box.half_extents = bounds_G.sizes() / 2;
  return box;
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
    const grasping::CollisionShape* shape;
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  std::vector<Part> parts;
  std::vector<Eigen::Isometry3d> X_BL;
  double inflation = 0;
  double moved_since_check = std::numeric_limits<double>::infinity();  // bound on any arm point's motion (m)
  grasping::JointVector q_before;
};

ArmContactCheck::ArmContactCheck(const Scene& scene, const grasping::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                                 double inflation)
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
      impl_->parts.push_back({b, &s, std::make_unique<fcl::CollisionObjectd>(Shape(s, inflation))});
    impl_->inflation = inflation;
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
    p.object->setTransform(m.X_WB * m.X_BL[size_t(p.body)] * p.shape->X_LS);
    p.object->computeAABB();
    const std::string& name = m.robot->bodies()[size_t(p.body)].name;
    if (ShapeTouches(*p.shape, *p.object, *m.box, m.inflation)) return name + " vs box";
    for (size_t i = 0; i < objects.size(); ++i)
      if (objects[i].present && ShapeTouches(*p.shape, *p.object, *m.objects[i], m.inflation))
        return name + " vs " + objects[i].model->name + "#" + std::to_string(i);
  }
  return "";
}

std::string ArmContactCheck::ContactAlong(const grasping::JointVector& q, const grasping::JointVector& q_next) {
  Impl& m = *impl_;
  const grasping::JointVector& lever = m.robot->lever();
  if (m.q_before.size() == q.size()) m.moved_since_check += (q - m.q_before).cwiseAbs().dot(lever);
  m.q_before = q;
  if (m.moved_since_check + (q_next - q).cwiseAbs().dot(lever) <= 2 * m.inflation) return "";
  m.moved_since_check = 0;
  return Contact(q);
}

MotionCheckResult CheckMotion(const Scene& scene, int target, const grasping::RobotModel& robot,
                              const Eigen::Isometry3d& X_WB, const std::vector<grasping::TimedPath>& segments,
                              double max_step, double inflation, const CellObstacles* cell) {
  MotionCheckResult result;
  // Between two tested states no point moves more than max_step, so each
  // point passes within max_step / 2 of where it was tested: shapes grown by
  // that much and tested at those states cannot step over an obstacle.
  if (inflation < 0) inflation = max_step / 2;
  // The world: every present object's mesh and the box (with its table).
  struct Obstacle {
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::string name;
    bool is_target;
    bool in_pile = false;  // an object in the box (not the box, not the cell)
  };
  std::vector<Obstacle> obstacles;
  obstacles.push_back({std::make_unique<fcl::CollisionObjectd>(MeshModel(BoxMesh(scene.box()))), "box", false});
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    const SceneObject& o = scene.objects()[i];
    if (!o.present) continue;
    obstacles.push_back({std::make_unique<fcl::CollisionObjectd>(MeshModel(o.model->mesh), o.X_WO),
                         o.model->name + "#" + std::to_string(i), int(i) == target, true});
  }
  if (cell) {
    for (size_t k = 0; k < cell->boxes_W.size(); ++k) {
      const primitives::OrientedBox& b = cell->boxes_W[k];
      obstacles.push_back({std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(2 * b.half_extents),
                                                                   b.X_WB),
                           "obstacle #" + std::to_string(k), false});
    }
    for (size_t k = 0; k < cell->meshes_W.size(); ++k)
      obstacles.push_back({std::make_unique<fcl::CollisionObjectd>(MeshModel(*cell->meshes_W[k].first),
                                                                   cell->meshes_W[k].second),
                           "an object put down before (#" + std::to_string(k) + ")", false});
    if (cell->other_arm) {
      std::vector<Eigen::Isometry3d> X_BL_other;
      cell->other_arm->BodyPoses(cell->q_other, &X_BL_other);
      const std::vector<grasping::RobotBody>& other = cell->other_arm->bodies();
      for (size_t b = 0; b < other.size(); ++b)
        for (const grasping::CollisionShape& s : other[b].shapes)
          obstacles.push_back({std::make_unique<fcl::CollisionObjectd>(Shape(s),
                                                                       cell->X_WB_other * X_BL_other[b] * s.X_LS),
                               "the other arm's " + other[b].name, false});
    }
  }
  // The robot's shapes, per body, grown by the inflation.
  struct Part {
    int body;
    const grasping::CollisionShape* shape;
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  std::vector<Part> parts;
  const std::vector<grasping::RobotBody>& bodies = robot.bodies();
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].joint < 0) continue;  // the base stands on the table
    if (bodies[b].name == "held_object") continue;  // the planner's stand-in; the mesh itself is checked
    for (const grasping::CollisionShape& s : bodies[b].shapes)
      parts.push_back({int(b), &s, std::make_unique<fcl::CollisionObjectd>(Shape(s, inflation))});
  }
  // After the approach the target rides in the jaws: in "lift" and
  // "retreat" it moves with the TCP as it was grasped (X_GO at the end of
  // the approach); the gripper may touch it, the arm may not. Lifting it off
  // the pile it may brush the pile and what it touched when grasped;
  // carried, it may touch nothing.
  int target_obstacle = -1;
  for (size_t k = 0; k < obstacles.size(); ++k)
    if (obstacles[k].is_target) target_obstacle = int(k);
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
  bool can_attach = false;
  for (const grasping::TimedPath& segment : segments)
    if (segment.segment == grasping::Segment::kApproach && !segment.joints.empty() && target_obstacle >= 0 &&
        robot.has_gripper()) {
      X_GO = (X_WB * robot.TcpPose(segment.joints.back())).inverse() * scene.objects()[size_t(target)].X_WO;
      can_attach = true;
    }
  // The held object's points move too: with its box attached, the carrying
  // robot's step count bounds them as well.
  grasping::RobotModel carrying = robot;
  if (can_attach)
    carrying.AttachGripper(robot.gripper(), robot.gripper_opening(),
                           {HeldBox(scene.objects()[size_t(target)].model->mesh, X_GO)});
  std::vector<bool> resting_on(obstacles.size(), false);  // what the held object touched when grasped
  bool resting_known = false;
  std::vector<Eigen::Isometry3d> X_BL;
  using grasping::Segment;
  auto collides = [&](const grasping::JointVector& q, Segment segment) {
    ++result.states;
    robot.BodyPoses(q, &X_BL);
    const std::string name = grasping::SegmentToString(segment);
    const bool held = can_attach && (segment == Segment::kLift || segment == Segment::kRetreat);
    // A push's fingers meet the target on the stroke, and stand where it was
    // (it slid away) when they withdraw.
    const bool fingers_may_touch =
        segment == Segment::kApproach || segment == Segment::kPush || segment == Segment::kWithdraw || held;
    if (held) {
      fcl::CollisionObjectd& t = *obstacles[size_t(target_obstacle)].object;
      t.setTransform(X_WB * robot.TcpPose(q) * X_GO);
      t.computeAABB();
      if (!resting_known) {
        resting_known = true;
        for (size_t k = 0; k < obstacles.size() && segment == Segment::kLift; ++k)
          resting_on[k] = !obstacles[k].is_target && Within(t, *obstacles[k].object, inflation);
      }
      for (size_t k = 0; k < obstacles.size(); ++k) {
        // Lifted off the pile it may brush the pile, as the planner lets it
        // (CollisionWorld::LetHeldObjectLeaveItsRest), and what it rested on.
        if (obstacles[k].is_target || (segment == Segment::kLift && (resting_on[k] || obstacles[k].in_pile))) continue;
        if (Within(t, *obstacles[k].object, inflation)) {
          result.contact = name + ": the held " + obstacles[size_t(target_obstacle)].name + " vs " + obstacles[k].name;
          return true;
        }
      }
    }
    for (Part& p : parts) {
      const std::string& body = bodies[p.body].name;
      p.object->setTransform(X_WB * X_BL[p.body] * p.shape->X_LS);
      p.object->computeAABB();
      const bool finger = body.rfind("gripper_finger", 0) == 0;
      const bool gripper = body.rfind("gripper_", 0) == 0;
      for (const Obstacle& o : obstacles) {
        if (o.is_target && ((finger && fingers_may_touch) || (gripper && held))) continue;
        if (ShapeTouches(*p.shape, *p.object, *o.object, inflation)) {
          result.contact = name + ": " + body + " vs " + o.name;
          return true;
        }
      }
    }
    return false;
  };
  for (const grasping::TimedPath& segment : segments) {
    const bool held = can_attach && (segment.segment == Segment::kLift || segment.segment == Segment::kRetreat);
    const grasping::RobotModel& moving = held ? carrying : robot;
    // The motion the arm follows: its samples (10 ms apart, a blend's chord
    // between two lies within qdd dt² / 8 of it, under 0.1 mm at the TCP),
    // or the waypoints of a plan timed the previous way.
    const std::vector<grasping::JointVector>& path = segment.samples.empty() ? segment.joints : segment.samples.q;
    for (size_t i = 0; i < path.size(); ++i) {
      if (i == 0) {
        if (collides(path[0], segment.segment)) return result.colliding = true, result;
        continue;
      }
      const grasping::JointVector& a = path[i - 1];
      const grasping::JointVector& b = path[i];
      const int n = moving.DenseSteps(a, b, max_step);
      for (int s = 1; s <= n; ++s)
        if (collides(a + (double(s) / n) * (b - a), segment.segment)) return result.colliding = true, result;
    }
  }
  return result;
}

}  // namespace graspdb::sim
