// MuJoCo world built from MJCF text in a virtual file system.
#include "physics.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace graspdb::sim::detail {
namespace {

// The force-limited drive, of the free gripper (DriveGripper) and of the
// arm's TCP (DriveArmCompliant): gains for the gripper's 0.6 kg and about
// 3e-3 kg m^2, stiff enough to follow the plan within millimetres,
// critically damped, stable at 1 ms. Its torque is capped at the force
// limit times the lever.
constexpr double kDriveStiffness = 3000.0;   // N/m
constexpr double kDriveTurnStiffness = 50.0;  // N m/rad
constexpr double kDriveLever = 0.1;           // m

Eigen::Vector3d Capped(const Eigen::Vector3d& v, double limit) {
  const double norm = v.norm();
  return norm > limit ? Eigen::Vector3d(v * (limit / norm)) : v;
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

// Who meets whom (MuJoCo: geoms a, b collide when contype_a & conaffinity_b
// or contype_b & conaffinity_a). Objects, the table and the free gripper
// are 1/1. The arm and the gripper on it (2/1) meet those but not each
// other; the objects' box (4/1) meets the objects and the free gripper, not
// the arm; the arm's box (8/2) meets the arm only.
const char* kArmContact = " contype=\"2\" conaffinity=\"1\"";
const char* kObjectBox = " contype=\"4\" conaffinity=\"1\"";
const char* kArmBox = " contype=\"8\" conaffinity=\"2\"";

std::string StaticBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::string& name,
                      const char* contact = "") {
  return "    <geom name=\"" + name + "\" type=\"box\" pos=\"" + Vec((lo + hi) / 2) + "\" size=\"" +
         Vec((hi - lo) / 2) + "\"" + contact + "/>\n";
}

// The gripper's parking place: far above the box, touching nothing.
const Eigen::Vector3d kGripperPark(0.0, 0.0, 3.0);

// The gripper's bodies: without `X_JG` a free body welded to a mocap
// target; with it, a child of the arm's last link at X_JG (its TCP frame G
// in that joint's frame J), indented by `indent`.
std::string GripperXml(const PhysicsGripper& g, const Eigen::Isometry3d* X_JG = nullptr,
                       const std::string& indent = "    ") {
  const Gripper& s = g.gripper;
  const double length = s.finger_size.z(), half_stroke = s.max_opening / 2;
  const std::string contact = X_JG ? kArmContact : "";
  std::string x;
  if (X_JG) {
    x = indent + "<body name=\"gripper\" pos=\"" + Vec(X_JG->translation()) + "\" quat=\"" + Quat(X_JG->linear()) +
        "\">\n";
  } else {
    // Where the arm puts the TCP: a mocap body (moved kinematically, no
    // geometry). The gripper itself is a free body welded to it, so it has a
    // real velocity and friction on the fingers can carry what they hold (a
    // mocap body's contacts see no slip).
    x = indent + "<body name=\"gripper_target\" mocap=\"true\" pos=\"" + Vec(kGripperPark) + "\"/>\n";
    x += indent + "<body name=\"gripper\" pos=\"" + Vec(kGripperPark) + "\">\n" + indent +
         "  <freejoint name=\"gripper\"/>\n";
  }
  x += indent + "  <geom name=\"gripper_palm\" type=\"box\" pos=\"" + Vec({0, 0, -length - s.palm_size.z() / 2}) +
       "\" size=\"" + Vec(s.palm_size / 2) + "\"" + contact + "/>\n";
  // Finger k slides along -y (left) or +y (right); its joint value is half
  // the jaws' opening, so its inner face sits at y = -+q.
  for (int k = 0; k < 2; ++k) {
    const double sign = k == 0 ? -1.0 : 1.0;
    const std::string name = k == 0 ? "finger_left" : "finger_right";
    x += indent + "  <body name=\"" + name + "\" pos=\"" + Vec({0, 0, -length / 2}) + "\">\n";
    x += indent + "    <joint name=\"" + name + "\" type=\"slide\" axis=\"" + Vec({0, sign, 0}) +
         "\" limited=\"true\" range=\"0 " + Num(half_stroke) + "\" damping=\"" + Num(g.finger_damping) + "\"/>\n";
    x += indent + "    <geom name=\"" + name + "\" type=\"box\" mass=\"" + Num(g.finger_mass) + "\" pos=\"" +
         Vec({0, sign * s.finger_size.y() / 2, 0}) + "\" size=\"" + Vec(s.finger_size / 2) + "\"" + contact + "/>\n";
    x += indent + "  </body>\n";
  }
  x += indent + "</body>\n";
  return x;
}

// The mass, centre of mass and inertia about it (in J) of the bodies that
// joint `joint` moves (-1: the base), from their URDF inertials.
struct JointInertial {
  double mass = 0;
  Eigen::Vector3d com_J = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_J = Eigen::Matrix3d::Zero();
};
JointInertial InertialOf(const grasping::RobotModel& robot, int joint, int body_end) {
  JointInertial in;
  for (int b = 0; b < body_end; ++b) {
    const grasping::RobotBody& body = robot.bodies()[size_t(b)];
    if (body.joint != joint || body.mass <= 0) continue;
    in.com_J = (in.mass * in.com_J + body.mass * (body.X_JL * body.com_L)) / (in.mass + body.mass);
    in.mass += body.mass;
  }
  for (int b = 0; b < body_end; ++b) {
    const grasping::RobotBody& body = robot.bodies()[size_t(b)];
    if (body.joint != joint || body.mass <= 0) continue;
    const Eigen::Matrix3d R = body.X_JL.linear();
    const Eigen::Vector3d d = body.X_JL * body.com_L - in.com_J;  // parallel axes
    in.inertia_J += R * body.inertia_L * R.transpose() +
                    body.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return in;
}

// One link shape as a geom in the frame J of its joint's body (a convex
// hull as a mesh asset `mesh`, its vertices put in J: MuJoCo re-centres a
// mesh geom that is given a pose).
std::string ShapeGeom(const grasping::CollisionShape& shape, const Eigen::Isometry3d& X_JS, const std::string& name,
                      const std::string& mesh, const std::string& indent, std::string* assets) {
  using Type = grasping::CollisionShape::Type;
  const std::string head = indent + "<geom name=\"" + name + "\"" + kArmContact;
  const std::string pose = " pos=\"" + Vec(X_JS.translation()) + "\" quat=\"" + Quat(X_JS.linear()) + "\"";
  switch (shape.type) {
    case Type::kSphere:
      return head + " type=\"sphere\" size=\"" + Num(shape.size.x()) + "\"" + pose + "/>\n";
    case Type::kCylinder:
      return head + " type=\"cylinder\" size=\"" + Num(shape.size.x()) + " " + Num(shape.size.y() / 2) + "\"" + pose +
             "/>\n";
    case Type::kBox:
      return head + " type=\"box\" size=\"" + Vec(shape.size / 2) + "\"" + pose + "/>\n";
    case Type::kConvex: {
      *assets += "    <mesh name=\"" + mesh + "\" vertex=\"";
      for (const Eigen::Vector3d& v : shape.hull_S) *assets += Vec(X_JS * v) + " ";
      *assets += "\"/>\n";
      return head + " type=\"mesh\" mesh=\"" + mesh + "\"/>\n";
    }
  }
  return "";
}

// The arm's chain as nested bodies from its base at X_WB, the gripper on
// the flange; its mesh assets go to `assets`.
std::string ArmXml(const PhysicsArm& arm, const grasping::RobotModel& robot, const PhysicsGripper& gripper,
                   std::string* assets) {
  const int body_end = robot.has_gripper() ? robot.gripper_body_begin() : int(robot.bodies().size());
  std::string x;
  auto geoms = [&](int joint, const Eigen::Isometry3d& X_FJ, const std::string& indent) {
    std::string g;
    for (int b = 0; b < body_end; ++b) {
      const grasping::RobotBody& body = robot.bodies()[size_t(b)];
      if (body.joint != joint) continue;
      for (size_t k = 0; k < body.shapes.size(); ++k) {
        const std::string name = "arm:" + body.name + ":" + std::to_string(k);
        g += ShapeGeom(body.shapes[k], X_FJ * body.X_JL * body.shapes[k].X_LS, name, "hull_" + name, indent, assets);
      }
    }
    return g;
  };
  // The base's links stand in the world (static, at X_WB).
  x += geoms(-1, arm.X_WB, "    ");
  std::string indent = "    ", closing;
  for (int k = 0; k < robot.dof(); ++k) {
    const Eigen::Isometry3d X = k == 0 ? arm.X_WB * robot.joint_origins()[0] : robot.joint_origins()[size_t(k)];
    const std::string joint = robot.joint_names()[size_t(k)];
    const JointInertial in = InertialOf(robot, k, body_end);
    if (!(in.mass > 0))
      throw SimError("the simulated arm needs the masses of the links joint '" + joint +
                     "' moves (URDF <inertial>); none is given");
    if (!(robot.max_effort()[k] > 0))
      throw SimError("the simulated arm needs joint '" + joint + "''s effort limit (URDF <limit effort>)");
    x += indent + "<body name=\"arm:" + joint + "\" pos=\"" + Vec(X.translation()) + "\" quat=\"" + Quat(X.linear()) +
         "\">\n";
    x += indent + "  <joint name=\"arm:" + joint + "\" type=\"hinge\" axis=\"" + Vec(robot.joint_axes()[size_t(k)]) +
         "\" limited=\"true\" range=\"" + Num(robot.lower()[k]) + " " + Num(robot.upper()[k]) + "\" armature=\"" +
         Num(arm.armature) + "\"/>\n";
    const Eigen::Matrix3d& I = in.inertia_J;
    x += indent + "  <inertial pos=\"" + Vec(in.com_J) + "\" mass=\"" + Num(in.mass) + "\" fullinertia=\"" +
         Num(I(0, 0)) + " " + Num(I(1, 1)) + " " + Num(I(2, 2)) + " " + Num(I(0, 1)) + " " + Num(I(0, 2)) + " " +
         Num(I(1, 2)) + "\"/>\n";
    x += geoms(k, Eigen::Isometry3d::Identity(), indent + "  ");
    closing = indent + "</body>\n" + closing;
    indent += "  ";
  }
  const Eigen::Isometry3d X_JG = robot.X_JF() * robot.X_FG();
  x += GripperXml(gripper, &X_JG, indent);
  return x + closing;
}

std::string ActuatorXml(const PhysicsGripper& g, const grasping::RobotModel* arm) {
  std::string x;
  // A stiff weld: the gripper follows the TCP within a fraction of a millimetre.
  if (!arm)
    x = "  <equality>\n    <weld body1=\"gripper_target\" body2=\"gripper\" solref=\"" + Num(g.weld_timeconst) +
        " 1\" solimp=\"0.99 0.999 0.001 0.5 2\"/>\n  </equality>\n";
  x += "  <actuator>\n";
  for (const char* name : {"finger_left", "finger_right"})
    x += std::string("    <position joint=\"") + name + "\" kp=\"" + Num(g.finger_gain) +
         "\" ctrllimited=\"true\" ctrlrange=\"0 " + Num(g.gripper.max_opening / 2) +
         "\" forcelimited=\"true\" forcerange=\"" + Num(-g.finger_force) + " " + Num(g.finger_force) + "\"/>\n";
  // The arm's joint torques, which its servo computes (Physics::DriveArm),
  // within the URDF's effort limits.
  for (int k = 0; arm && k < arm->dof(); ++k) {
    const std::string effort = Num(arm->max_effort()[k]);
    x += "    <motor joint=\"arm:" + arm->joint_names()[size_t(k)] + "\" ctrllimited=\"true\" ctrlrange=\"-" + effort +
         " " + effort + "\"/>\n";
  }
  return x + "  </actuator>\n";
}

std::string SceneXml(const primitives::TransportBox& box, const std::vector<const ObjectModel*>& objects,
                     const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& o,
                     const PhysicsGripper* gripper, const PhysicsArm* arm, const grasping::RobotModel* arm_robot) {
  // Inertias from the geoms where a body states none (the objects, the
  // gripper), the arm's links from their URDF inertials.
  std::string x = "<mujoco model=\"graspdb_box\">\n  <compiler angle=\"radian\" inertiafromgeom=\"auto\"/>\n";
  x += "  <option timestep=\"" + Num(o.timestep) + "\" gravity=\"0 0 -9.81\" cone=\"elliptic\">\n";
  // Several contact points between convex shapes, or cylinders on a floor rock.
  x += "    <flag multiccd=\"enable\"/>\n  </option>\n";
  x += "  <default><geom solref=\"" + Num(o.solref_timeconst) + " 1\" solimp=\"0.99 0.999 0.0005 0.5 2\" friction=\"" +
       Num(o.friction) + " 0.005 0.0005\" density=\"" + Num(o.density) + "\" condim=\"6\"/></default>\n";
  std::string assets, arm_bodies;
  if (gripper && arm) arm_bodies = ArmXml(*arm, *arm_robot, *gripper, &assets);
  x += "  <asset>\n" + assets;
  for (size_t i = 0; i < objects.size(); ++i)
    for (const CollisionShape& s : objects[i]->shapes)
      if (s.type == CollisionShape::Type::kConvexHull) {
        x += "    <mesh name=\"hull" + std::to_string(i) + "\" vertex=\"";
        for (const auto& v : objects[i]->mesh.vertices) x += Vec(v) + " ";
        x += "\"/>\n";
      }
  x += "  </asset>\n  <worldbody>\n";
  // The box the objects meet: thicker than drawn, outward only, so nothing
  // tunnels through in a drop (1 cm walls let a box jitter on the rim).
  // Contype 4: the free gripper meets it too, the arm does not.
  const double hx = box.inner_size.x() / 2, hy = box.inner_size.y() / 2, h = box.wall_height, t = 0.05;
  x += StaticBox({-hx - t, -hy - t, -0.1}, {hx + t, hy + t, 0.0}, "the box's floor (for the objects)", kObjectBox);
  x += StaticBox({-hx - t, -hy - t, 0.0}, {-hx, hy + t, h}, "the box's -x wall (for the objects)", kObjectBox);
  x += StaticBox({hx, -hy - t, 0.0}, {hx + t, hy + t, h}, "the box's +x wall (for the objects)", kObjectBox);
  x += StaticBox({-hx, -hy - t, 0.0}, {hx, -hy, h}, "the box's -y wall (for the objects)", kObjectBox);
  x += StaticBox({-hx, hy, 0.0}, {hx, hy + t, h}, "the box's +y wall (for the objects)", kObjectBox);
  // The box the arm meets: as the truth and the planner have it, 1 cm
  // walls and floor. Against the thick one, the simulated arm's palm stopped
  // on the phantom 4 cm outside a wall in the retreat (the welded gripper
  // was dragged through it unnoticed). Contype 8 meets the arm's geoms only.
  if (arm) {
    const double w = box.wall_thickness, f = box.floor_thickness;
    x += StaticBox({-hx - w, -hy - w, -f}, {hx + w, hy + w, 0.0}, "the box's floor", kArmBox);
    x += StaticBox({-hx - w, -hy - w, 0.0}, {-hx, hy + w, h}, "the box's -x wall", kArmBox);
    x += StaticBox({hx, -hy - w, 0.0}, {hx + w, hy + w, h}, "the box's +x wall", kArmBox);
    x += StaticBox({-hx, -hy - w, 0.0}, {hx, -hy, h}, "the box's -y wall", kArmBox);
    x += StaticBox({-hx, hy, 0.0}, {hx, hy + w, h}, "the box's +y wall", kArmBox);
  }
  // The table the box stands on, where picked objects are put down.
  x += StaticBox({-1.5, -1.5, -box.floor_thickness - 0.05}, {1.5, 1.5, -box.floor_thickness}, "the table");
  for (size_t i = 0; i < objects.size(); ++i) {
    x += "    <body name=\"o" + std::to_string(i) + "\" pos=\"" + Vec(X_WO[i].translation()) + "\" quat=\"" +
         Quat(X_WO[i].linear()) + "\">\n      <freejoint/>\n";
    for (const CollisionShape& s : objects[i]->shapes) {
      switch (s.type) {
        case CollisionShape::Type::kSphere:
          x += "      <geom type=\"sphere\" size=\"" + Num(s.radius) + "\" pos=\"" + Vec(s.X_OS.translation()) +
               "\"/>\n";
          break;
        case CollisionShape::Type::kCylinder:
          x += "      <geom type=\"cylinder\" size=\"" + Num(s.radius) + " " + Num(s.half_length) + "\" pos=\"" +
               Vec(s.X_OS.translation()) + "\" quat=\"" + Quat(s.X_OS.linear()) + "\"/>\n";
          break;
        case CollisionShape::Type::kConvexHull:
          x += "      <geom type=\"mesh\" mesh=\"hull" + std::to_string(i) + "\"/>\n";
          break;
      }
    }
    x += "    </body>\n";
  }
  // After the objects, whose bodies are 1..n.
  if (gripper) x += arm ? arm_bodies : GripperXml(*gripper);
  x += "  </worldbody>\n";
  if (gripper) x += ActuatorXml(*gripper, arm ? arm_robot : nullptr);
  return x + "</mujoco>\n";
}

}  // namespace

Physics::Physics(const primitives::TransportBox& box, const std::vector<const ObjectModel*>& objects,
                 const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& options,
                 const PhysicsGripper* gripper, const PhysicsArm* arm)
    : count_(objects.size()), options_(options) {
  if (arm) {
    if (!gripper) throw SimError("MuJoCo: an arm needs the gripper it carries");
    if (!arm->robot) throw SimError("MuJoCo: the arm has no robot model");
    if (arm->q_start.size() != arm->robot->dof() || !arm->robot->WithinLimits(arm->q_start))
      throw SimError("MuJoCo: the arm's start joints are not " + std::to_string(arm->robot->dof()) +
                     " values within its limits");
    if (!(arm->servo_frequency > 0 && arm->servo_frequency <= 100 && arm->damping_ratio > 0 && arm->armature >= 0))
      throw SimError("MuJoCo: the arm's servo needs a frequency in (0, 100] Hz, a positive damping ratio and armature >= 0");
    arm_ = *arm;
    arm_robot_ = *arm->robot;
    arm_robot_->AttachGripper(gripper->gripper, gripper->gripper.max_opening);
  }
  const std::string xml = SceneXml(box, objects, X_WO, options, gripper, arm, arm ? &*arm_robot_ : nullptr);
  // MuJoCo loads from files only; its virtual file system holds the text.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "graspdb_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, int(xml.size())) != 0)
    throw SimError("MuJoCo: cannot create the scene file");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  model_ = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model_ == nullptr) throw SimError(std::string("MuJoCo could not build the scene: ") + error);
  data_ = mj_makeData(model_);
  if (gripper) {
    gripper_body_ = mj_name2id(model_, mjOBJ_BODY, "gripper");
    if (!arm) {
      const int target = mj_name2id(model_, mjOBJ_BODY, "gripper_target");
      mocap_ = target < 0 ? -1 : model_->body_mocapid[target];
      const int free = mj_name2id(model_, mjOBJ_JOINT, "gripper");
      gripper_qpos_ = free < 0 ? -1 : model_->jnt_qposadr[free];
      gripper_dof_ = free < 0 ? -1 : model_->jnt_dofadr[free];
    }
    const char* fingers[] = {"finger_left", "finger_right"};
    for (int k = 0; k < 2; ++k) {
      finger_body_[k] = mj_name2id(model_, mjOBJ_BODY, fingers[k]);
      const int joint = mj_name2id(model_, mjOBJ_JOINT, fingers[k]);
      finger_qpos_[k] = model_->jnt_qposadr[joint];
      finger_dof_[k] = model_->jnt_dofadr[joint];
    }
    if (gripper_body_ < 0 || (!arm && (mocap_ < 0 || gripper_qpos_ < 0)) || finger_body_[0] < 0 ||
        finger_body_[1] < 0)
      throw SimError("MuJoCo: the gripper did not build");
    finger_speed_ = gripper->finger_speed;
    SetGripperOpening(gripper->gripper.max_opening, true);
  }
  if (arm) FindArm();
  mj_forward(model_, data_);
}

void Physics::FindArm() {
  const grasping::RobotModel& robot = *arm_robot_;
  for (int k = 0; k < robot.dof(); ++k) {
    const int joint = mj_name2id(model_, mjOBJ_JOINT, ("arm:" + robot.joint_names()[size_t(k)]).c_str());
    if (joint < 0) throw SimError("MuJoCo: the arm did not build");
    arm_qpos_.push_back(model_->jnt_qposadr[joint]);
    arm_dofs_.push_back(model_->jnt_dofadr[joint]);
    arm_actuators_.push_back(2 + k);  // after the two fingers'
  }
  arm_geom_link_.assign(size_t(model_->ngeom), "");
  for (int g = 0; g < model_->ngeom; ++g) {
    const char* name = mj_id2name(model_, mjOBJ_GEOM, g);
    if (!name || std::strncmp(name, "arm:", 4) != 0) continue;
    const std::string link(name + 4);
    arm_geom_link_[size_t(g)] = link.substr(0, link.rfind(':'));
  }
  arm_effort_ = robot.max_effort();
  const int nv = model_->nv;
  for (Eigen::VectorXd* v : {&arm_scratch_.acceleration, &arm_scratch_.torque, &arm_scratch_.qvel, &arm_scratch_.qd_ref,
                             &arm_scratch_.qdd_ref, &arm_scratch_.servo, &arm_scratch_.feedforward,
                             &arm_scratch_.servo_torque, &arm_scratch_.null_torque})
    v->setZero(nv);
  arm_scratch_.jacp.setZero(3 * nv);
  arm_scratch_.jacr.setZero(3 * nv);
  arm_scratch_.J.setZero(6, nv);
  arm_scratch_.JT.setZero(nv, 6);
  arm_scratch_.MinvJT.setZero(nv, 6);
  arm_scratch_.JMinvJT.setZero(6, 6);
  arm_scratch_.six.setZero(6);
  arm_scratch_.six_b.setZero(6);
  // Computed torque: the error obeys e'' + kd e' + kp e = 0 per joint.
  const double omega = 2 * M_PI * arm_.servo_frequency;
  arm_kp_ = omega * omega;
  arm_kd_ = 2 * arm_.damping_ratio * omega;
  PutArm(arm_.q_start);
}

void Physics::PutArm(const grasping::JointVector& q) {
  if (!has_arm()) throw SimError("MuJoCo: this world has no arm");
  if (q.size() != arm_robot_->dof()) throw SimError("MuJoCo: the arm has " + std::to_string(arm_robot_->dof()) + " joints");
  for (size_t k = 0; k < arm_dofs_.size(); ++k) {
    data_->qpos[arm_qpos_[k]] = q[int(k)];
    data_->qvel[arm_dofs_[k]] = 0;
  }
  // The fingers ride along at rest.
  for (int k = 0; k < 2; ++k) data_->qvel[finger_dof_[k]] = 0;
  arm_q_ = q;
  arm_qd_ = arm_qdd_ = grasping::JointVector::Zero(q.size());
  mj_forward(model_, data_);
}

void Physics::CommandArm(const grasping::JointVector& q, const grasping::JointVector& qd,
                         const grasping::JointVector& qdd) {
  if (!has_arm()) throw SimError("MuJoCo: this world has no arm");
  const int n = arm_robot_->dof();
  if (q.size() != n || qd.size() != n || qdd.size() != n || !q.allFinite() || !qd.allFinite() || !qdd.allFinite())
    throw SimError("MuJoCo: an arm command needs " + std::to_string(n) + " finite joints, velocities, accelerations");
  arm_q_ = q, arm_qd_ = qd, arm_qdd_ = qdd;
}

grasping::JointVector Physics::ArmJoints() const {
  grasping::JointVector q(int(arm_qpos_.size()));
  for (size_t k = 0; k < arm_qpos_.size(); ++k) q[int(k)] = data_->qpos[arm_qpos_[k]];
  return q;
}

double Physics::TakeArmTorqueShare() {
  const double share = arm_torque_share_;
  arm_torque_share_ = 0;
  return share;
}

std::string Physics::ArmLinkContact() const { return ArmContact(false, -1); }

std::string Physics::GripperContact(int except_object) const { return ArmContact(true, except_object); }

std::string Physics::ArmContact(bool gripper, int except_object) const {
  auto part = [&](int geom) -> std::string {  // the arm link or gripper part a geom belongs to, or ""
    if (!arm_geom_link_[size_t(geom)].empty()) return gripper ? "" : arm_geom_link_[size_t(geom)];
    if (!gripper) return "";
    const int body = model_->geom_bodyid[geom];
    if (body == gripper_body_) return "the palm";
    if (body == finger_body_[0]) return "the left finger";
    if (body == finger_body_[1]) return "the right finger";
    return "";
  };
  for (int c = 0; c < data_->ncon; ++c) {
    const int g1 = data_->contact[c].geom1, g2 = data_->contact[c].geom2;
    const std::string p1 = part(g1), p2 = part(g2);
    if (p1.empty() == p2.empty()) continue;  // neither is ours, or both (never: they do not collide)
    const int other = p1.empty() ? g1 : g2;
    const int body = model_->geom_bodyid[other];
    std::string what;
    if (body == 0) {
      const char* name = mj_id2name(model_, mjOBJ_GEOM, other);
      what = name ? name : "the world";
    } else if (body <= int(count_)) {
      if (body - 1 == except_object) continue;
      what = "object " + std::to_string(body - 1);
    } else {
      continue;  // the arm and the gripper on each other
    }
    return (p1.empty() ? p2 : p1) + " on " + what;
  }
  return "";
}

void Physics::DriveArm() {
  // After mj_step1: qM and qfrc_bias (gravity, Coriolis) are those of the
  // state this step integrates from.
  ArmScratch& w = arm_scratch_;
  w.acceleration.setZero();
  for (size_t k = 0; k < arm_dofs_.size(); ++k) {
    const int i = int(k);
    const double e = arm_q_[i] - data_->qpos[arm_qpos_[k]], e_dot = arm_qd_[i] - data_->qvel[arm_dofs_[k]];
    w.acceleration[arm_dofs_[k]] = arm_qdd_[i] + arm_kp_ * e + arm_kd_ * e_dot;
  }
  mj_mulM(model_, data_, w.torque.data(), w.acceleration.data());
  ApplyArmTorques(w.torque);
}

void Physics::ApplyArmTorques(const Eigen::VectorXd& torque) {
  for (size_t k = 0; k < arm_dofs_.size(); ++k) {
    const int dof = arm_dofs_[k];
    const double limit = arm_effort_[int(k)];
    const double tau = torque[dof] + data_->qfrc_bias[dof];
    arm_torque_share_ = std::max(arm_torque_share_, std::abs(tau) / limit);
    data_->ctrl[arm_actuators_[k]] = std::clamp(tau, -limit, limit);
  }
}

void Physics::SetGripperPose(const Eigen::Isometry3d& X_WG, bool teleport) {
  if (has_arm()) throw SimError("the gripper rides on the arm: command the arm's joints");
  const Eigen::Quaterniond q(X_WG.linear());
  for (int k = 0; k < 3; ++k) data_->mocap_pos[3 * mocap_ + k] = X_WG.translation()[k];
  data_->mocap_quat[4 * mocap_ + 0] = q.w();
  data_->mocap_quat[4 * mocap_ + 1] = q.x();
  data_->mocap_quat[4 * mocap_ + 2] = q.y();
  data_->mocap_quat[4 * mocap_ + 3] = q.z();
  if (!teleport) return;
  // The body too, at rest: the weld would otherwise fling it there.
  mjtNum* qpos = data_->qpos + gripper_qpos_;
  for (int k = 0; k < 3; ++k) qpos[k] = X_WG.translation()[k];
  qpos[3] = q.w(), qpos[4] = q.x(), qpos[5] = q.y(), qpos[6] = q.z();
  for (int k = 0; k < 6; ++k) data_->qvel[gripper_dof_ + k] = 0;
  mj_forward(model_, data_);
}

void Physics::LimitGripperForce(double newtons) {
  if (has_arm()) {  // the arm's servo turns into a force-limited drive of its TCP (DriveArmCompliant)
    force_limit_ = std::max(0.0, newtons);
    last_goal_ = (arm_.X_WB * arm_robot_->TcpPose(arm_q_)).translation();
    return;
  }
  force_limit_ = std::max(0.0, newtons);
  model_->eq_active[0] = force_limit_ > 0 ? 0 : 1;  // the gripper's weld is the only equality
  last_goal_ = Eigen::Vector3d(data_->mocap_pos[3 * mocap_], data_->mocap_pos[3 * mocap_ + 1],
                               data_->mocap_pos[3 * mocap_ + 2]);
  if (force_limit_ > 0) return;
  for (int k = 0; k < 6; ++k) data_->xfrc_applied[6 * gripper_body_ + k] = 0;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const mjtNum* q = data_->mocap_quat + 4 * mocap_;
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(data_->mocap_pos[3 * mocap_], data_->mocap_pos[3 * mocap_ + 1],
                                    data_->mocap_pos[3 * mocap_ + 2]);
  SetGripperPose(X, true);
}

Eigen::Isometry3d Physics::BodyPose(int body) const {
  const mjtNum* p = data_->xpos + 3 * body;
  const mjtNum* q = data_->xquat + 4 * body;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

Eigen::Isometry3d Physics::GripperPose() const {
  // On the arm the body's frame is G, where the last step's kinematics put it.
  if (has_arm()) return BodyPose(gripper_body_);
  const mjtNum* p = data_->qpos + gripper_qpos_;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

void Physics::DriveGripper() {
  const double mass = model_->body_subtreemass[gripper_body_];
  const double damping = 2 * std::sqrt(kDriveStiffness * mass), turn_damping = 2 * std::sqrt(kDriveTurnStiffness * 3e-3);
  const Eigen::Isometry3d X = GripperPose();
  const mjtNum* q = data_->mocap_quat + 4 * mocap_;
  const Eigen::Matrix3d R_goal = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  const Eigen::Vector3d p_goal(data_->mocap_pos[3 * mocap_], data_->mocap_pos[3 * mocap_ + 1],
                               data_->mocap_pos[3 * mocap_ + 2]);
  const mjtNum* v = data_->qvel + gripper_dof_;  // linear (W), then angular (body frame)
  const Eigen::Vector3d velocity(v[0], v[1], v[2]);
  const Eigen::Vector3d spin = X.linear() * Eigen::Vector3d(v[3], v[4], v[5]);
  // Damped against the commanded motion, not against motion: following a
  // moving command costs no force.
  const Eigen::Vector3d goal_velocity = (p_goal - last_goal_) / model_->opt.timestep;
  last_goal_ = p_goal;
  const Eigen::Vector3d drive =
      Capped(kDriveStiffness * (p_goal - X.translation()) + damping * (goal_velocity - velocity), force_limit_);
  const Eigen::AngleAxisd error(R_goal * X.linear().transpose());
  const Eigen::Vector3d torque =
      Capped(kDriveTurnStiffness * error.angle() * error.axis() - turn_damping * spin, force_limit_ * kDriveLever);
  // xfrc_applied acts at the body's centre of mass: the drive acts at the
  // TCP (its moment about the centre added), its weight is carried there.
  const Eigen::Vector3d com = Eigen::Map<const Eigen::Vector3d>(data_->xipos + 3 * gripper_body_);
  const Eigen::Vector3d weight = mass * Eigen::Map<const Eigen::Vector3d>(model_->opt.gravity);
  const Eigen::Vector3d force = drive - weight, moment = torque + (X.translation() - com).cross(drive);
  for (int k = 0; k < 3; ++k) {
    data_->xfrc_applied[6 * gripper_body_ + k] = force[k];
    data_->xfrc_applied[6 * gripper_body_ + 3 + k] = moment[k];
  }
}

void Physics::DriveArmCompliant() {
  // An impedance at the TCP, as DriveGripper gives the free gripper: a
  // spring-damper toward the commanded TCP (FK of the commanded joints)
  // whose force is capped at force_limit_ and torque at force_limit_ x
  // 0.1 m, so nothing the TCP meets is pushed harder than that. The arm's
  // own motion along the plan is fed forward in joint space (M qdd_ref,
  // gravity and Coriolis), which costs no contact force; a joint servo
  // acts only in the null space of the TCP (the seventh joint's freedom),
  // through the dynamically consistent projection.
  ArmScratch& w = arm_scratch_;
  const int nv = model_->nv;
  const Eigen::Isometry3d X = GripperPose();
  const Eigen::Isometry3d X_goal = arm_.X_WB * arm_robot_->TcpPose(arm_q_);
  Eigen::Vector3d tcp = X.translation();
  mj_jac(model_, data_, w.jacp.data(), w.jacr.data(), tcp.data(), gripper_body_);
  for (int c = 0; c < nv; ++c)
    for (int r = 0; r < 3; ++r) w.J(r, c) = w.jacp[r * nv + c], w.J(r + 3, c) = w.jacr[r * nv + c];
  w.JT = w.J.transpose();
  mj_solveM(model_, data_, w.MinvJT.data(), w.JT.data(), 6);  // column-major: 6 vectors of nv
  // The TCP's apparent inertia, damped near singularities.
  w.JMinvJT.noalias() = w.J * w.MinvJT;
  const Eigen::Matrix<double, 6, 6> inertia = (w.JMinvJT + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity()).inverse();
  const double mass = inertia.topLeftCorner<3, 3>().trace() / 3, turn_inertia = inertia.bottomRightCorner<3, 3>().trace() / 3;
  w.qvel = Eigen::Map<const Eigen::VectorXd>(data_->qvel, nv);
  w.qd_ref.setZero();
  w.qdd_ref.setZero();
  w.servo.setZero();
  for (size_t k = 0; k < arm_dofs_.size(); ++k) {
    const int dof = arm_dofs_[k], i = int(k);
    w.qd_ref[dof] = arm_qd_[i];
    w.qdd_ref[dof] = arm_qdd_[i];
    w.servo[dof] = arm_kp_ * (arm_q_[i] - data_->qpos[arm_qpos_[k]]) + arm_kd_ * (arm_qd_[i] - w.qvel[dof]);
  }
  w.six.noalias() = w.J * w.qvel;
  const Eigen::Matrix<double, 6, 1> twist = w.six;
  w.six.noalias() = w.J * w.qd_ref;
  const Eigen::Matrix<double, 6, 1> goal_twist = w.six;
  const Eigen::AngleAxisd error(X_goal.linear() * X.linear().transpose());
  Eigen::Matrix<double, 6, 1> wrench;
  wrench.head<3>() = Capped(kDriveStiffness * (X_goal.translation() - X.translation()) +
                                2 * std::sqrt(kDriveStiffness * mass) * (goal_twist.head<3>() - twist.head<3>()),
                            force_limit_);
  wrench.tail<3>() = Capped(kDriveTurnStiffness * error.angle() * error.axis() -
                                2 * std::sqrt(kDriveTurnStiffness * turn_inertia) * twist.tail<3>(),
                            force_limit_ * kDriveLever);
  // M qdd_ref and M servo, the latter projected off the TCP: N^T = I - J^T Jbar^T, Jbar = M^-1 J^T inertia.
  mj_mulM(model_, data_, w.feedforward.data(), w.qdd_ref.data());
  mj_mulM(model_, data_, w.servo_torque.data(), w.servo.data());
  w.six.noalias() = w.MinvJT.transpose() * w.servo_torque;
  w.six_b.noalias() = inertia * w.six;
  w.null_torque.noalias() = w.J.transpose() * w.six_b;
  w.null_torque = w.servo_torque - w.null_torque;
  w.torque.noalias() = w.J.transpose() * wrench;
  w.torque += w.null_torque;
  w.torque = w.feedforward + w.torque;
  ApplyArmTorques(w.torque);
}

void Physics::ParkGripper() {
  if (has_arm()) {
    force_limit_ = 0;
    PutArm(arm_.q_start);
    return;
  }
  if (force_limit_ > 0) LimitGripperForce(0.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = kGripperPark;
  SetGripperPose(X, true);
}

void Physics::SetGripperOpening(double opening, bool snap) {
  const double half = std::clamp(opening / 2, 0.0, model_->actuator_ctrlrange[1]);
  opening_goal_ = 2 * half;
  if (!snap) return;
  for (int k = 0; k < 2; ++k) {
    data_->ctrl[k] = half;
    data_->qpos[finger_qpos_[k]] = half;
    data_->qvel[finger_dof_[k]] = 0.0;
  }
  mj_forward(model_, data_);
}

double Physics::GripperOpening() const { return data_->qpos[finger_qpos_[0]] + data_->qpos[finger_qpos_[1]]; }

bool Physics::GripperAtRest() const {
  constexpr double kStill = 0.002;  // m/s per finger
  for (int k = 0; k < 2; ++k)
    if (std::abs(data_->ctrl[k] - opening_goal_ / 2) > 1e-9 || std::abs(data_->qvel[finger_dof_[k]]) > kStill)
      return false;
  return true;
}

std::pair<bool, bool> Physics::FingerContacts(size_t i) const {
  const int object = int(i) + 1;
  bool touch[2] = {false, false};
  for (int c = 0; c < data_->ncon; ++c) {
    const int a = model_->geom_bodyid[data_->contact[c].geom1], b = model_->geom_bodyid[data_->contact[c].geom2];
    for (int k = 0; k < 2; ++k)
      if ((a == finger_body_[k] && b == object) || (b == finger_body_[k] && a == object)) touch[k] = true;
  }
  return {touch[0], touch[1]};
}

Eigen::Vector3d Physics::SumGripperContacts(double* magnitudes) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  if (magnitudes) *magnitudes = 0;
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& contact = data_->contact[c];
    const int a = model_->geom_bodyid[contact.geom1], b = model_->geom_bodyid[contact.geom2];
    auto gripper = [&](int body) { return body == gripper_body_ || body == finger_body_[0] || body == finger_body_[1]; };
    if (gripper(a) == gripper(b)) continue;  // neither, or the gripper's own parts
    mjtNum force[6];
    mj_contactForce(model_, data_, c, force);  // in the contact frame: normal, then the two tangents
    // The frame's rows are the normal (from geom1 to geom2) and the two
    // tangents; the force is geom1's on geom2.
    const Eigen::Matrix3d frame = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(contact.frame);
    const Eigen::Vector3d on_geom2 = frame.transpose() * Eigen::Vector3d(force[0], force[1], force[2]);
    total += gripper(b) ? on_geom2 : Eigen::Vector3d(-on_geom2);
    if (magnitudes) *magnitudes += on_geom2.norm();
  }
  return total;
}

double Physics::GripperContactForce() const {
  double magnitudes = 0;
  SumGripperContacts(&magnitudes);
  return magnitudes;
}

Eigen::Vector3d Physics::GripperContactForceW() const { return SumGripperContacts(nullptr); }

double Physics::timestep() const { return model_->opt.timestep; }

void Physics::Step(double seconds) {
  const double dt = model_->opt.timestep;
  const int steps = std::max(0, int(std::lround(seconds / dt)));
  for (int s = 0; s < steps; ++s) StepOnce(true);
}

void Physics::StepOnce(bool fingers) {
  const double dt = model_->opt.timestep;
  if (fingers && has_gripper()) {
    // The servo target walks toward the goal at the gripper's speed.
    const double step = 0.5 * finger_speed_ * dt;  // per jaw
    for (int k = 0; k < 2; ++k) {
      const double goal = opening_goal_ / 2;
      data_->ctrl[k] += std::clamp(goal - data_->ctrl[k], -step, step);
    }
  }
  if (!has_arm()) {
    if (fingers && force_limit_ > 0) DriveGripper();
    mj_step(model_, data_);
    return;
  }
  // The arm's torques depend on the state the step starts from.
  mj_step1(model_, data_);
  if (force_limit_ > 0) DriveArmCompliant();
  else DriveArm();
  mj_step2(model_, data_);
  // A command's velocity and acceleration hold for one step: without a new
  // command the arm stays where it was last sent.
  arm_qd_.setZero(), arm_qdd_.setZero();
}

Physics::~Physics() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

double Physics::Settle(bool* at_rest) {
  // At rest when, over a window of rest_time, no body moved or turned more
  // than the rest speeds allow: displacement over a window, not the
  // instantaneous velocity, which contact chatter keeps from ever being zero.
  const double dt = model_->opt.timestep;
  const int window_steps = std::max(1, int(std::lround(options_.rest_time / dt)));
  std::vector<Eigen::Isometry3d> start(count_);
  auto active = [&](size_t i) {
    const int geom = model_->body_geomadr[int(i) + 1];
    return geom < 0 || model_->geom_contype[geom] != 0;  // removed bodies have no contacts
  };
  double t = 0.0;
  *at_rest = false;
  while (t < options_.time_limit) {
    for (size_t i = 0; i < count_; ++i) start[i] = Pose(i);
    for (int k = 0; k < window_steps; ++k) StepOnce(false);
    t += window_steps * dt;
    double moved = 0.0, turned = 0.0;
    for (size_t i = 0; i < count_; ++i) {
      if (!active(i)) continue;
      const Eigen::Isometry3d now = Pose(i);
      moved = std::max(moved, (now.translation() - start[i].translation()).norm());
      turned = std::max(turned, Eigen::AngleAxisd(start[i].linear().transpose() * now.linear()).angle());
    }
    if (moved < options_.rest_speed * options_.rest_time && turned < options_.rest_spin * options_.rest_time) {
      *at_rest = true;
      break;
    }
  }
  return t;
}

Eigen::Isometry3d Physics::Pose(size_t i) const { return BodyPose(int(i) + 1); }

void Physics::Remove(size_t i) {
  const int body = int(i) + 1;
  for (int g = model_->body_geomadr[body]; g < model_->body_geomadr[body] + model_->body_geomnum[body]; ++g) {
    model_->geom_contype[g] = 0;
    model_->geom_conaffinity[g] = 0;
  }
  // Park it far below the box; without contacts it touches nothing.
  mjtNum* qpos = data_->qpos + model_->jnt_qposadr[model_->body_jntadr[body]];
  qpos[0] = 0;
  qpos[1] = 0;
  qpos[2] = -100.0 - double(i);
  mjtNum* qvel = data_->qvel + model_->jnt_dofadr[model_->body_jntadr[body]];
  for (int k = 0; k < 6; ++k) qvel[k] = 0;
  mj_forward(model_, data_);
}

}  // namespace graspdb::sim::detail
