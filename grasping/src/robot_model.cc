#include "graspdb/grasping/robot_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include <urdf_parser/urdf_parser.h>

#include "graspdb/grasping/robot_collision_file.h"
#include "urdf_parse.h"

namespace graspdb::grasping {
namespace {

// The largest extent (m) of a collision shape, and its farthest offset from
// its link: a robot cell's size.
constexpr double kMaxShapeExtent = 5.0;

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

bool IsActuated(const urdf::Joint& joint) {
  return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
         joint.type == urdf::Joint::PRISMATIC || joint.type == urdf::Joint::FLOATING ||
         joint.type == urdf::Joint::PLANAR;
}

// Actuated joints on the deepest path below `link`, and that path's leaf.
std::pair<int, int> Depth(const urdf::Link& link) {
  int best_joints = 0, best_links = 0;
  for (const auto& child : link.child_links) {
    auto [joints, links] = Depth(*child);
    joints += IsActuated(*child->parent_joint) ? 1 : 0;
    if (joints > best_joints || (joints == best_joints && links + 1 > best_links))
      best_joints = joints, best_links = links + 1;
  }
  return {best_joints, best_links};
}

// The converted hull of link `link`'s collision `index` into `s` (its origin
// already set), reading `file` into `converted` the first time. False with
// the reason (completing "link 'x': mesh collision geometry ...").
bool ConvexFromConversion(const std::string& file, const std::string& link, int index, const urdf::Mesh& mesh,
                          std::optional<std::vector<ConvertedMesh>>* converted, CollisionShape* s, std::string* why) {
  const std::string convert =
      "; convert the robot's collision meshes with `graspc robot ARM.urdf` (the runtime reads "
      "no meshes)";
  if (file.empty()) return *why = "has not been converted" + convert, false;
  if (!*converted) {
    std::vector<ConvertedMesh> meshes;
    std::string error;
    if (!ReadRobotCollision(file, &meshes, &error)) return *why = "cannot be read: " + error, false;
    *converted = std::move(meshes);
  }
  const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
  for (const ConvertedMesh& m : **converted) {
    if (m.link != link || m.collision_index != index) continue;
    if (m.filename != mesh.filename || !m.scale.isApprox(scale, 1e-12))
      return *why = "changed since " + file + " was written (" + m.filename + ")" + convert, false;
    s->type = CollisionShape::Type::kConvex;
    s->hull_S = m.hull;
    s->hull_faces = m.faces;
    Eigen::AlignedBox3d bounds;
    for (const Eigen::Vector3d& v : m.hull) bounds.extend(v);
    s->size = bounds.sizes();
    s->hull_center_S = bounds.center();
    return true;
  }
  return *why = "is not in " + file + convert, false;
}

}  // namespace

std::vector<CollisionSphere> CoverWithSpheres(const CollisionShape& shape, double spacing) {
  std::vector<CollisionSphere> spheres;
  auto add = [&](const Eigen::Vector3d& p_S, double r) { spheres.push_back({shape.X_LS * p_S, r}); };
  switch (shape.type) {
    case CollisionShape::Type::kSphere:
      add(Eigen::Vector3d::Zero(), shape.size.x());
      break;
    case CollisionShape::Type::kCylinder: {
      const double r = shape.size.x(), length = shape.size.y();
      const int n = std::max(1, int(std::ceil(length / spacing)));
      const double piece = length / n;
      // A sphere through the rim of its piece's two end circles.
      for (int i = 0; i < n; ++i)
        add(Eigen::Vector3d(0, 0, -0.5 * length + (i + 0.5) * piece), std::hypot(r, 0.5 * piece));
      break;
    }
    case CollisionShape::Type::kBox:
    case CollisionShape::Type::kConvex: {
      // A hull is covered as its bounding box (which holds it), keeping
      // only the cells that reach the hull: a cell whose sphere lies wholly
      // outside one face plane holds no hull point.
      const Eigen::Vector3d center =
          shape.type == CollisionShape::Type::kBox ? Eigen::Vector3d::Zero() : shape.hull_center_S;
      Eigen::Vector3i n;
      for (int a = 0; a < 3; ++a) n[a] = std::max(1, int(std::ceil(shape.size[a] / spacing)));
      const Eigen::Vector3d cell = shape.size.cwiseQuotient(n.cast<double>());
      for (int i = 0; i < n.x(); ++i)
        for (int j = 0; j < n.y(); ++j)
          for (int k = 0; k < n.z(); ++k) {
            const Eigen::Vector3d c =
                center - 0.5 * shape.size + cell.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
            const double r = 0.5 * cell.norm();
            bool reaches = true;
            for (const Eigen::Vector3i& f : shape.hull_faces) {
              const Eigen::Vector3d& a = shape.hull_S[size_t(f[0])];
              const Eigen::Vector3d normal =
                  (shape.hull_S[size_t(f[1])] - a).cross(shape.hull_S[size_t(f[2])] - a).normalized();
              if (normal.allFinite() && normal.dot(c - a) > r) {
                reaches = false;
                break;
              }
            }
            if (reaches) add(c, r);
          }
      break;
    }
  }
  return spheres;
}

bool RobotModel::LoadUrdf(const std::string& path, const RobotModelOptions& options, RobotModel* robot,
                          std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot read robot description " + path;
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  RobotModelOptions with_meshes = options;
  if (with_meshes.collision_file.empty()) {
    std::ifstream beside(RobotCollisionPathFor(path), std::ios::binary);
    if (beside) with_meshes.collision_file = RobotCollisionPathFor(path);
  }
  if (!ParseUrdf(text.str(), with_meshes, robot, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

bool RobotModel::ParseUrdf(const std::string& xml, const RobotModelOptions& options, RobotModel* robot,
                           std::string* error) {
  const urdf::ModelInterfaceSharedPtr model = detail::ParseUrdfQuietly(xml, error);
  if (!model) return false;
  if (!(options.sphere_spacing >= 0.005 && options.sphere_spacing <= 1.0)) {
    *error = "sphere_spacing must be in [0.005, 1] m, got " + std::to_string(options.sphere_spacing);
    return false;
  }
  if (!(options.acceleration_time > 0 && options.acceleration_time <= 10) || !(options.always_close_distance >= 0) ||
      options.always_close_samples < 0) {
    *error =
        "robot model options need acceleration_time in (0, 10] s, always_close_distance >= 0 m and "
        "always_close_samples >= 0";
    return false;
  }
  RobotModel r;
  r.name_ = model->getName();
  r.options_ = options;

  // The chain: from the root down to the tip link.
  std::vector<urdf::LinkConstSharedPtr> path;
  if (!options.tip_link.empty()) {
    urdf::LinkConstSharedPtr tip = model->getLink(options.tip_link);
    if (!tip) {
      *error = "no link named '" + options.tip_link + "'";
      return false;
    }
    for (; tip; tip = tip->getParent()) path.insert(path.begin(), tip);
  } else {
    for (urdf::LinkConstSharedPtr link = model->getRoot(); link;) {
      path.push_back(link);
      urdf::LinkConstSharedPtr next;
      std::pair<int, int> best{-1, -1};
      for (const auto& child : link->child_links) {
        auto d = Depth(*child);
        d.first += IsActuated(*child->parent_joint) ? 1 : 0;
        if (d > best) best = d, next = child;
      }
      link = next;
    }
  }

  // Walk the chain: fixed transforms accumulate into the next joint's origin.
  std::map<std::string, std::pair<int, Eigen::Isometry3d>> link_frame;  // link -> (joint, X_JL)
  Eigen::Isometry3d X_JL = Eigen::Isometry3d::Identity();
  int joint_index = -1;
  link_frame[path[0]->name] = {-1, X_JL};
  for (size_t i = 1; i < path.size(); ++i) {
    const urdf::Joint& joint = *path[i]->parent_joint;
    const Eigen::Isometry3d X_PJ = ToIsometry(joint.parent_to_joint_origin_transform);
    if (!X_PJ.matrix().allFinite() || X_PJ.translation().norm() > kMaxShapeExtent) {
      *error = "joint '" + joint.name + "' has an origin that is not finite or farther than " +
               std::to_string(int(kMaxShapeExtent)) + " m (URDF is in metres)";
      return false;
    }
    if (joint.type == urdf::Joint::FIXED) {
      X_JL = X_JL * X_PJ;
    } else if (joint.type == urdf::Joint::REVOLUTE) {
      if (!joint.limits || !(joint.limits->lower < joint.limits->upper) || !(joint.limits->velocity > 0) ||
          !std::isfinite(joint.limits->lower) || !std::isfinite(joint.limits->upper) ||
          !std::isfinite(joint.limits->velocity)) {
        *error = "joint '" + joint.name +
                 "' needs finite position limits (lower < upper) and a finite positive velocity limit";
        return false;
      }
      const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (!(axis.norm() > 0.5)) {
        *error = "joint '" + joint.name + "' has no axis";
        return false;
      }
      r.joint_names_.push_back(joint.name);
      r.X_PJ_.push_back(X_JL * X_PJ);
      r.axis_.push_back(axis.normalized());
      r.lower_.conservativeResize(r.dof());
      r.upper_.conservativeResize(r.dof());
      r.velocity_.conservativeResize(r.dof());
      r.effort_.conservativeResize(r.dof());
      r.effort_[r.dof() - 1] = std::isfinite(joint.limits->effort) ? std::max(0.0, joint.limits->effort) : 0.0;
      r.lower_[r.dof() - 1] = joint.limits->lower;
      r.upper_[r.dof() - 1] = joint.limits->upper;
      r.velocity_[r.dof() - 1] = joint.limits->velocity;
      X_JL = Eigen::Isometry3d::Identity();
      ++joint_index;
    } else {
      *error = "joint '" + joint.name + "' in the chain is not revolute or fixed (only those are supported)";
      return false;
    }
    link_frame[path[i]->name] = {joint_index, X_JL};
  }
  if (r.dof() == 0) {
    *error = "the chain from '" + path[0]->name + "' has no actuated joint";
    return false;
  }
  r.X_JF_ = X_JL;
  // URDF has no acceleration limits (RobotModelOptions::acceleration_time).
  r.acceleration_ = r.velocity_ / options.acceleration_time;

  // Every link of the tree becomes a body of the nearest chain joint above
  // it, as long as only fixed joints lie between.
  std::string refusal;                                  // the first link that cannot be checked
  std::optional<std::vector<ConvertedMesh>> converted;  // options.collision_file, read at the first mesh
  std::function<void(const urdf::Link&, int, const Eigen::Isometry3d&)> visit = [&](const urdf::Link& link, int joint,
                                                                                    const Eigen::Isometry3d& X_J) {
    RobotBody body;
    body.name = link.name;
    body.joint = joint;
    body.X_JL = X_J;
    if (link.inertial && std::isfinite(link.inertial->mass) && link.inertial->mass > 0) {
      const urdf::Inertial& in = *link.inertial;
      const Eigen::Isometry3d X_LI = ToIsometry(in.origin);
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (X_LI.matrix().allFinite() && I.allFinite()) {
        body.mass = in.mass;
        body.com_L = X_LI.translation();
        body.inertia_L = X_LI.linear() * I * X_LI.linear().transpose();
      }
    }
    for (const auto& c : link.collision_array) {
      if (!c || !c->geometry) continue;
      CollisionShape s;
      s.X_LS = ToIsometry(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::SPHERE:
          s.type = CollisionShape::Type::kSphere;
          s.size.x() = static_cast<const urdf::Sphere&>(*c->geometry).radius;
          break;
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
          s.type = CollisionShape::Type::kCylinder;
          s.size = Eigen::Vector3d(cyl.radius, cyl.length, 0);
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*c->geometry);
          s.type = CollisionShape::Type::kBox;
          s.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
          break;
        }
        case urdf::Geometry::MESH: {
          // Skipping it would plan motions through the link (issue 15);
          // the runtime reads no meshes, only their offline conversion.
          const auto& mesh = static_cast<const urdf::Mesh&>(*c->geometry);
          const int index = int(&c - &link.collision_array[0]);
          std::string why;
          if (!ConvexFromConversion(options.collision_file, link.name, index, mesh, &converted, &s, &why)) {
            if (refusal.empty()) refusal = "link '" + link.name + "': mesh collision geometry " + why;
            continue;
          }
          break;
        }
        default:
          if (refusal.empty()) refusal = "link '" + link.name + "': a collision geometry type graspdb does not know";
          continue;
      }
      // A shape beyond a robot cell's size (a URDF in millimetres, a typo)
      // would also be covered by millions of spheres: refused (found by the
      // URDF fuzzer, a 100 m box took seconds and gigabytes).
      if (!(s.size.allFinite() && (s.size.array() >= 0).all() && s.size.maxCoeff() <= kMaxShapeExtent &&
            s.X_LS.translation().allFinite() && s.X_LS.translation().norm() <= kMaxShapeExtent)) {
        if (refusal.empty())
          refusal = "link '" + link.name + "': collision geometry larger or farther than " +
                    std::to_string(int(kMaxShapeExtent)) + " m (URDF is in metres: is this one in millimetres?)";
        continue;
      }
      body.shapes.push_back(s);
      for (const auto& sphere : CoverWithSpheres(s, options.sphere_spacing)) body.spheres.push_back(sphere);
    }
    // A link that is drawn but has no collision geometry would move through
    // obstacles unchecked: refused, never assumed harmless.
    const bool has_mass = link.inertial && link.inertial->mass > 0;
    if (body.shapes.empty() && (!link.visual_array.empty() || has_mass) && refusal.empty())
      refusal = "link '" + link.name + "' has " + (link.visual_array.empty() ? "mass" : "visual geometry") +
                " but no collision geometry: it could not be checked; give it a <collision> (box, cylinder or sphere)";
    if (!body.shapes.empty()) r.bodies_.push_back(std::move(body));
    for (const auto& child : link.child_links) {
      const auto it = link_frame.find(child->name);
      if (it != link_frame.end()) {
        visit(*child, it->second.first, it->second.second);
      } else if (child->parent_joint->type == urdf::Joint::FIXED) {
        visit(*child, joint, X_J * ToIsometry(child->parent_joint->parent_to_joint_origin_transform));
      } else {
        r.warnings_.push_back("link '" + child->name + "' is off the chain behind an actuated joint: ignored");
      }
    }
  };
  visit(*path[0], -1, Eigen::Isometry3d::Identity());
  if (!refusal.empty()) {
    *error = refusal;
    return false;
  }
  r.UpdateLevers();
  r.FindAlwaysClosePairs();
  *robot = std::move(r);
  return true;
}

bool RobotModel::SetJointLimits(const JointVector& lower, const JointVector& upper, const JointVector& velocity,
                                const JointVector& acceleration, std::string* error) {
  const int n = dof();
  if (lower.size() != n || upper.size() != n || velocity.size() != n || acceleration.size() != n) {
    *error = "joint limits for " + std::to_string(n) + " joints are needed";
    return false;
  }
  for (int k = 0; k < n; ++k) {
    const std::string joint = "joint '" + joint_names_[size_t(k)] + "': ";
    if (!(std::isfinite(velocity[k]) && velocity[k] > 0) || !(std::isfinite(acceleration[k]) && acceleration[k] > 0)) {
      *error = joint + "velocity and acceleration limits must be finite and positive";
      return false;
    }
    if (!(lower[k] >= lower_[k] && upper[k] <= upper_[k] && lower[k] < upper[k])) {
      *error = joint + "position limits may only narrow the URDF's [" + std::to_string(lower_[k]) + ", " +
               std::to_string(upper_[k]) + "] rad";
      return false;
    }
  }
  lower_ = lower;
  upper_ = upper;
  velocity_ = velocity;
  acceleration_ = acceleration;
  return true;
}

void RobotModel::AttachGripper(const Gripper& gripper, double opening, const std::vector<GripperBox>& held_G) {
  bodies_.resize(bodies_.size() - gripper_bodies_);
  gripper_ = gripper;
  opening_ = opening;
  X_FG_ = gripper.X_FG;
  const char* names[] = {"gripper_palm", "gripper_finger_left", "gripper_finger_right"};
  std::vector<GripperBox> boxes = gripper.CollisionBoxes(opening);
  const size_t own = boxes.size();
  boxes.insert(boxes.end(), held_G.begin(), held_G.end());
  for (size_t i = 0; i < boxes.size(); ++i) {
    RobotBody body;
    body.name = i >= own ? "held_object" : i < 3 ? names[i] : "gripper_box";
    body.joint = dof() - 1;
    body.X_JL = X_JF_ * X_FG_;
    CollisionShape s;
    s.type = CollisionShape::Type::kBox;
    s.X_LS.translation() = boxes[i].center_G;
    s.size = 2.0 * boxes[i].half_extents;
    body.shapes.push_back(s);
    body.spheres = CoverWithSpheres(s, options_.sphere_spacing);
    bodies_.push_back(std::move(body));
  }
  gripper_bodies_ = int(boxes.size());
  UpdateLevers();
}

bool RobotModel::SkipPair(int i, int j) const {
  // A held object touches the jaws that hold it, and nothing else by
  // construction: it is checked against every link, the last two too (a
  // tee held by one end met link 7 in physics, issue 14).
  const bool held_i = bodies_[i].name == "held_object", held_j = bodies_[j].name == "held_object";
  if (held_i || held_j) return std::min(i, j) >= gripper_body_begin();
  // Bodies on one joint, or on neighbouring joints, touch by construction.
  // The gripper's bodies sit on the last joint, so this skips them against
  // the last two links only.
  if (std::abs(bodies_[i].joint - bodies_[j].joint) <= 1) return true;
  return std::binary_search(always_close_.begin(), always_close_.end(), std::make_pair(std::min(i, j), std::max(i, j)));
}

void RobotModel::FindAlwaysClosePairs() {
  // As a robot's SRDF would: link pairs that are within 2 cm of each other
  // in every one of 500 random configurations (and at zero) are built that
  // way (the base and the shoulder), and checking them would only reject
  // every configuration.
  always_close_.clear();
  const int n = int(bodies_.size());
  std::vector<std::pair<int, int>> candidates;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (std::abs(bodies_[i].joint - bodies_[j].joint) > 1) candidates.emplace_back(i, j);
  std::mt19937 rng(7);
  std::vector<Eigen::Isometry3d> X;
  for (int sample = 0; sample <= options_.always_close_samples && !candidates.empty(); ++sample) {
    JointVector q = JointVector::Zero(dof());
    if (sample > 0)
      for (int k = 0; k < dof(); ++k) q[k] = lower_[k] + (upper_[k] - lower_[k]) * (double(rng()) / double(rng.max()));
    BodyPoses(q, &X);
    std::vector<std::pair<int, int>> still_close;
    for (const auto& [i, j] : candidates) {
      bool close = false;
      for (const CollisionSphere& a : bodies_[i].spheres)
        for (const CollisionSphere& b : bodies_[j].spheres)
          close = close ||
                  (X[i] * a.center_L - X[j] * b.center_L).norm() < a.radius + b.radius + options_.always_close_distance;
      if (close) still_close.emplace_back(i, j);
    }
    candidates.swap(still_close);
  }
  always_close_ = candidates;  // sorted, as generated
}

void RobotModel::UpdateLevers() {
  lever_ = JointVector::Zero(dof());
  for (int k = 0; k < dof(); ++k) {
    for (const RobotBody& body : bodies_) {
      if (body.joint < k) continue;
      double chain = 0.0;  // joint k's origin to the body's joint origin, along the chain
      for (int m = k + 1; m <= body.joint; ++m) chain += X_PJ_[m].translation().norm();
      for (const CollisionSphere& s : body.spheres)
        lever_[k] = std::max(lever_[k], chain + (body.X_JL * s.center_L).norm() + s.radius);
    }
    // The TCP moves too, even without a gripper body.
    double chain = 0.0;
    for (int m = k + 1; m < dof(); ++m) chain += X_PJ_[m].translation().norm();
    lever_[k] = std::max(lever_[k], chain + (X_JF_ * X_FG_).translation().norm());
  }
}

int RobotModel::DenseSteps(const JointVector& a, const JointVector& b, double max_step) const {
  return std::max(1, int(std::ceil((b - a).cwiseAbs().dot(lever_) / max_step)));
}

bool RobotModel::WithinLimits(const JointVector& q) const {
  if (q.size() != dof()) return false;
  for (int k = 0; k < dof(); ++k)
    if (!(q[k] >= lower_[k] && q[k] <= upper_[k])) return false;
  return true;
}

void RobotModel::JointFrames(const JointVector& q, std::vector<Eigen::Isometry3d>* X_BJ) const {
  X_BJ->resize(dof());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int k = 0; k < dof(); ++k) {
    X = X * X_PJ_[k];
    X.linear() = X.linear() * Eigen::AngleAxisd(q[k], axis_[k]).toRotationMatrix();
    (*X_BJ)[k] = X;
  }
}

void RobotModel::BodyPoses(const JointVector& q, std::vector<Eigen::Isometry3d>* X_BL) const {
  std::vector<Eigen::Isometry3d> X_BJ;
  JointFrames(q, &X_BJ);
  X_BL->resize(bodies_.size());
  for (size_t i = 0; i < bodies_.size(); ++i)
    (*X_BL)[i] = bodies_[i].joint < 0 ? bodies_[i].X_JL : X_BJ[bodies_[i].joint] * bodies_[i].X_JL;
}

Eigen::Isometry3d RobotModel::FlangePose(const JointVector& q) const {
  std::vector<Eigen::Isometry3d> X_BJ;
  JointFrames(q, &X_BJ);
  return X_BJ.back() * X_JF_;
}

Eigen::Isometry3d RobotModel::TcpPose(const JointVector& q) const { return FlangePose(q) * X_FG_; }

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotModel::TcpJacobian(const JointVector& q) const {
  std::vector<Eigen::Isometry3d> X_BJ;
  JointFrames(q, &X_BJ);
  const Eigen::Vector3d p_tcp = (X_BJ.back() * X_JF_ * X_FG_).translation();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, dof());
  for (int k = 0; k < dof(); ++k) {
    const Eigen::Vector3d w = X_BJ[k].linear() * axis_[k];
    J.block<3, 1>(0, k) = w.cross(p_tcp - X_BJ[k].translation());
    J.block<3, 1>(3, k) = w;
  }
  return J;
}

}  // namespace graspdb::grasping
