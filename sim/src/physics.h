// MuJoCo world of the transport box and rigid objects. Internal to graspdb::sim.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "graspdb/schema/types.h"
#include "graspdb/sim/object_model.h"
#include "graspdb/sim/world.h"

struct mjModel_;
struct mjData_;

namespace graspdb::sim::detail {

struct PhysicsOptions {
  double timestep = 0.001;  // s
  // Contact stiffness and impedance: a stiff contact (time constant 4 ms)
  // with a narrow impedance transition keeps resting penetration well under
  // a millimetre (measured on the meshes by the tests).
  double solref_timeconst = 0.004;
  double friction = 0.7;
  double density = 700.0;  // kg/m^3, a plastic part
  // At rest when, over `rest_time`, no body moved or turned faster than
  // these on average (m/s, rad/s, s).
  double rest_speed = 0.005;
  double rest_spin = 0.05;
  double rest_time = 0.2;
  double time_limit = 8.0;  // simulated seconds per settle
};

// The parallel-jaw gripper as a physical body: the palm is a mocap body
// (moved kinematically, as a stiff arm moves it), the fingers slide along
// its y axis, each driven by a position servo whose force saturates at
// `finger_force`: they close until the contact force reaches the limit.
struct PhysicsGripper {
  Gripper gripper;             // geometry in G (+z approach, +y closing)
  double finger_force = 40.0;  // N per finger (a Robotiq 2F-85 grips with 20-235 N)
  // N/m of the finger servo: stiff enough that the close command (1 cm
  // inside the object per jaw) asks for more than the limit, so the jaws
  // press at the limit.
  double finger_gain = 5000.0;
  double finger_mass = 0.05;      // kg per finger
  double finger_damping = 20.0;   // N s/m on each finger's slide
  double finger_speed = 0.1;      // m/s: the servo target moves no faster (a real gripper's closing speed)
  double weld_timeconst = 0.005;  // s: how stiffly the gripper body follows the commanded TCP
};

class Physics {
 public:
  // One free body per object, at its initial pose X_WO; with `gripper`, also
  // the gripper, parked far above the box.
  Physics(const primitives::TransportBox& box, const std::vector<const ObjectModel*>& objects,
          const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& options,
          const PhysicsGripper* gripper = nullptr);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  // Steps until every body rests or the time limit passes; returns the
  // simulated time and whether it came to rest.
  double Settle(bool* at_rest);
  Eigen::Isometry3d Pose(size_t i) const;
  // Takes an object out of the world (far away, no contacts, no gravity).
  void Remove(size_t i);
  size_t size() const { return count_; }

  // The gripper (only when built with one). Commands its TCP frame G to
  // X_WG (in W): the gripper body follows through a stiff weld, or is put
  // there at rest (`teleport`). The fingers follow their servo.
  bool has_gripper() const { return gripper_body_ >= 0; }
  void SetGripperPose(const Eigen::Isometry3d& X_WG, bool teleport);
  void ParkGripper();  // far above the box, touching nothing
  // newtons > 0: the weld lets go, and the gripper is driven toward its
  // commanded pose by a spring-damper whose force (beyond carrying its own
  // weight) is at most `newtons`, its torque at most newtons x 0.1 m: a
  // compliant arm under a force limit, which pushes on what stops it with
  // no more than that. 0: the stiff weld again (the gripper is put at its
  // commanded pose).
  void LimitGripperForce(double newtons);
  // The gripper's TCP where it is (W), not where it was commanded.
  Eigen::Isometry3d GripperPose() const;
  // The servo target: jaws `opening` apart (m); `snap` also puts the fingers there at once.
  void SetGripperOpening(double opening, bool snap);
  double GripperOpening() const;  // the jaws' distance now (m)
  // The close or open command is done, as a real gripper reports it: the
  // servo target has reached its goal and the fingers are still (stopped on
  // an object, pressing at the force limit, or at the goal).
  bool GripperAtRest() const;
  // Which fingers (left -y, right +y) touch object i now.
  std::pair<bool, bool> FingerContacts(size_t i) const;
  // The magnitude of every contact force on the gripper's palm and fingers
  // from anything else, summed (N): what a wrist force sensor bounds.
  double GripperContactForce() const;
  // Their vector sum on the gripper, in W (N).
  Eigen::Vector3d GripperContactForceW() const;
  // Steps the world for `seconds` (rounded to whole time steps).
  void Step(double seconds);
  double timestep() const;

 private:
  // The gripper's contacts with anything else: their forces on it summed as
  // vectors in W (returned) and, if asked, as magnitudes.
  Eigen::Vector3d SumGripperContacts(double* magnitudes) const;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  size_t count_ = 0;
  PhysicsOptions options_;
  int gripper_body_ = -1, finger_body_[2] = {-1, -1}, finger_qpos_[2] = {-1, -1}, finger_dof_[2] = {-1, -1};
  int mocap_ = -1, gripper_qpos_ = -1, gripper_dof_ = -1;
  double opening_goal_ = 0.0;
  double finger_speed_ = 0.1;  // where the servo target is heading (m between the jaws)
  double force_limit_ = 0.0;   // N: > 0 while the force-limited drive replaces the weld
  Eigen::Vector3d last_goal_ = Eigen::Vector3d::Zero();  // the drive's commanded position one step before (W)
  // Before each step of the force-limited drive: its force and torque on the gripper.
  void DriveGripper();
};

}  // namespace graspdb::sim::detail
