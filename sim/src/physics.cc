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

std::string StaticBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return "    <geom type=\"box\" pos=\"" + Vec((lo + hi) / 2) + "\" size=\"" + Vec((hi - lo) / 2) + "\"/>\n";
}

// The gripper's parking place: far above the box, touching nothing.
const Eigen::Vector3d kGripperPark(0.0, 0.0, 3.0);

std::string GripperXml(const PhysicsGripper& g) {
  const Gripper& s = g.gripper;
  const double length = s.finger_size.z(), half_stroke = s.max_opening / 2;
  // Where the arm puts the TCP: a mocap body (moved kinematically, no
  // geometry). The gripper itself is a free body welded to it, so it has a
  // real velocity and friction on the fingers can carry what they hold (a
  // mocap body's contacts see no slip).
  std::string x = "    <body name=\"gripper_target\" mocap=\"true\" pos=\"" + Vec(kGripperPark) + "\"/>\n";
  x += "    <body name=\"gripper\" pos=\"" + Vec(kGripperPark) + "\">\n      <freejoint name=\"gripper\"/>\n";
  x += "      <geom name=\"gripper_palm\" type=\"box\" pos=\"" + Vec({0, 0, -length - s.palm_size.z() / 2}) +
       "\" size=\"" + Vec(s.palm_size / 2) + "\"/>\n";
  // Finger k slides along -y (left) or +y (right); its joint value is half
  // the jaws' opening, so its inner face sits at y = -+q.
  for (int k = 0; k < 2; ++k) {
    const double sign = k == 0 ? -1.0 : 1.0;
    const std::string name = k == 0 ? "finger_left" : "finger_right";
    x += "      <body name=\"" + name + "\" pos=\"" + Vec({0, 0, -length / 2}) + "\">\n";
    x += "        <joint name=\"" + name + "\" type=\"slide\" axis=\"" + Vec({0, sign, 0}) +
         "\" limited=\"true\" range=\"0 " + Num(half_stroke) + "\" damping=\"" + Num(g.finger_damping) + "\"/>\n";
    x += "        <geom name=\"" + name + "\" type=\"box\" mass=\"" + Num(g.finger_mass) + "\" pos=\"" +
         Vec({0, sign * s.finger_size.y() / 2, 0}) + "\" size=\"" + Vec(s.finger_size / 2) + "\"/>\n";
    x += "      </body>\n";
  }
  x += "    </body>\n";
  return x;
}

std::string ActuatorXml(const PhysicsGripper& g) {
  // A stiff weld: the gripper follows the TCP within a fraction of a millimetre.
  std::string x = "  <equality>\n    <weld body1=\"gripper_target\" body2=\"gripper\" solref=\"" +
                  Num(g.weld_timeconst) + " 1\" solimp=\"0.99 0.999 0.001 0.5 2\"/>\n  </equality>\n";
  x += "  <actuator>\n";
  for (const char* name : {"finger_left", "finger_right"})
    x += std::string("    <position joint=\"") + name + "\" kp=\"" + Num(g.finger_gain) +
         "\" ctrllimited=\"true\" ctrlrange=\"0 " + Num(g.gripper.max_opening / 2) +
         "\" forcelimited=\"true\" forcerange=\"" + Num(-g.finger_force) + " " + Num(g.finger_force) + "\"/>\n";
  return x + "  </actuator>\n";
}

std::string SceneXml(const primitives::TransportBox& box, const std::vector<const ObjectModel*>& objects,
                     const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& o,
                     const PhysicsGripper* gripper) {
  std::string x = "<mujoco model=\"graspdb_box\">\n  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n";
  x += "  <option timestep=\"" + Num(o.timestep) + "\" gravity=\"0 0 -9.81\" cone=\"elliptic\">\n";
  // Several contact points between convex shapes, or cylinders on a floor rock.
  x += "    <flag multiccd=\"enable\"/>\n  </option>\n";
  x += "  <default><geom solref=\"" + Num(o.solref_timeconst) + " 1\" solimp=\"0.99 0.999 0.0005 0.5 2\" friction=\"" +
       Num(o.friction) + " 0.005 0.0005\" density=\"" + Num(o.density) + "\" condim=\"6\"/></default>\n";
  x += "  <asset>\n";
  for (size_t i = 0; i < objects.size(); ++i)
    for (const CollisionShape& s : objects[i]->shapes)
      if (s.type == CollisionShape::Type::kConvexHull) {
        x += "    <mesh name=\"hull" + std::to_string(i) + "\" vertex=\"";
        for (const auto& v : objects[i]->mesh.vertices) x += Vec(v) + " ";
        x += "\"/>\n";
      }
  x += "  </asset>\n  <worldbody>\n";
  // The box: thicker than drawn, outward only, so nothing tunnels through.
  const double hx = box.inner_size.x() / 2, hy = box.inner_size.y() / 2, h = box.wall_height, t = 0.05;
  x += StaticBox({-hx - t, -hy - t, -0.1}, {hx + t, hy + t, 0.0});
  x += StaticBox({-hx - t, -hy - t, 0.0}, {-hx, hy + t, h});
  x += StaticBox({hx, -hy - t, 0.0}, {hx + t, hy + t, h});
  x += StaticBox({-hx, -hy - t, 0.0}, {hx, -hy, h});
  x += StaticBox({-hx, hy, 0.0}, {hx, hy + t, h});
  // The table the box stands on, where picked objects are put down.
  x += StaticBox({-1.5, -1.5, -box.floor_thickness - 0.05}, {1.5, 1.5, -box.floor_thickness});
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
  if (gripper) x += GripperXml(*gripper);
  x += "  </worldbody>\n";
  if (gripper) x += ActuatorXml(*gripper);
  return x + "</mujoco>\n";
}

}  // namespace

Physics::Physics(const primitives::TransportBox& box, const std::vector<const ObjectModel*>& objects,
                 const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& options,
                 const PhysicsGripper* gripper)
    : count_(objects.size()), options_(options) {
  const std::string xml = SceneXml(box, objects, X_WO, options, gripper);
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
    const int target = mj_name2id(model_, mjOBJ_BODY, "gripper_target");
    mocap_ = target < 0 ? -1 : model_->body_mocapid[target];
    const int free = mj_name2id(model_, mjOBJ_JOINT, "gripper");
    gripper_qpos_ = model_->jnt_qposadr[free];
    gripper_dof_ = model_->jnt_dofadr[free];
    const char* fingers[] = {"finger_left", "finger_right"};
    for (int k = 0; k < 2; ++k) {
      finger_body_[k] = mj_name2id(model_, mjOBJ_BODY, fingers[k]);
      const int joint = mj_name2id(model_, mjOBJ_JOINT, fingers[k]);
      finger_qpos_[k] = model_->jnt_qposadr[joint];
      finger_dof_[k] = model_->jnt_dofadr[joint];
    }
    if (gripper_body_ < 0 || mocap_ < 0 || finger_body_[0] < 0 || finger_body_[1] < 0)
      throw SimError("MuJoCo: the gripper did not build");
    finger_speed_ = gripper->finger_speed;
    SetGripperOpening(gripper->gripper.max_opening, true);
  }
  mj_forward(model_, data_);
}

void Physics::SetGripperPose(const Eigen::Isometry3d& X_WG, bool teleport) {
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

Eigen::Isometry3d Physics::GripperPose() const {
  const mjtNum* p = data_->qpos + gripper_qpos_;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

void Physics::DriveGripper() {
  // Gains for the gripper's 0.6 kg and about 3e-3 kg m^2: stiff enough to
  // follow the plan within millimetres, critically damped, stable at 1 ms.
  constexpr double kStiffness = 3000.0, kTurnStiffness = 50.0, kLever = 0.1;  // N/m, N m/rad, m
  const double mass = model_->body_subtreemass[gripper_body_];
  const double damping = 2 * std::sqrt(kStiffness * mass), turn_damping = 2 * std::sqrt(kTurnStiffness * 3e-3);
  const Eigen::Isometry3d X = GripperPose();
  const mjtNum* q = data_->mocap_quat + 4 * mocap_;
  const Eigen::Matrix3d R_goal = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  const Eigen::Vector3d p_goal(data_->mocap_pos[3 * mocap_], data_->mocap_pos[3 * mocap_ + 1],
                               data_->mocap_pos[3 * mocap_ + 2]);
  const mjtNum* v = data_->qvel + gripper_dof_;  // linear (W), then angular (body frame)
  const Eigen::Vector3d velocity(v[0], v[1], v[2]);
  const Eigen::Vector3d spin = X.linear() * Eigen::Vector3d(v[3], v[4], v[5]);
  auto capped = [](Eigen::Vector3d f, double limit) { return f.norm() > limit ? (f * (limit / f.norm())).eval() : f; };
  // Damped against the commanded motion, not against motion: following a
  // moving command costs no force.
  const Eigen::Vector3d goal_velocity = (p_goal - last_goal_) / model_->opt.timestep;
  last_goal_ = p_goal;
  const Eigen::Vector3d drive =
      capped(kStiffness * (p_goal - X.translation()) + damping * (goal_velocity - velocity), force_limit_);
  const Eigen::AngleAxisd error(R_goal * X.linear().transpose());
  const Eigen::Vector3d torque =
      capped(kTurnStiffness * error.angle() * error.axis() - turn_damping * spin, force_limit_ * kLever);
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

void Physics::ParkGripper() {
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
  for (int s = 0; s < steps; ++s) {
    if (has_gripper()) {
      // The servo target walks toward the goal at the gripper's speed.
      const double step = 0.5 * finger_speed_ * dt;  // per jaw
      for (int k = 0; k < 2; ++k) {
        const double goal = opening_goal_ / 2;
        data_->ctrl[k] += std::clamp(goal - data_->ctrl[k], -step, step);
      }
    }
    if (force_limit_ > 0) DriveGripper();
    mj_step(model_, data_);
  }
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
    for (int k = 0; k < window_steps; ++k) mj_step(model_, data_);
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

Eigen::Isometry3d Physics::Pose(size_t i) const {
  const int body = int(i) + 1;
  const mjtNum* p = data_->xpos + 3 * body;
  const mjtNum* q = data_->xquat + 4 * body;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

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
