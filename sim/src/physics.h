// MuJoCo world of the transport box and rigid objects. Internal to graspdb::sim.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "graspdb/grasping/robot_model.h"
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

// The arm as physical bodies (issue 16, item 6): the robot model's chain
// (from its URDF: link shapes, masses and inertias, joint axes and limits,
// efforts) as nested MuJoCo bodies on hinges, based at X_WB, with the
// gripper riding on its flange at the mount the artifact's gripper states.
// Each joint is driven by a position-velocity servo toward the commanded
// (q, qd) with the commanded qdd and the model's gravity and Coriolis
// torques fed forward (computed torque), its torque capped at the URDF
// effort: what an industrial arm's joint controllers do. Its links collide
// with the box, the table and the objects, not with each other (the planner
// checks that).
struct PhysicsArm {
  const grasping::RobotModel* robot = nullptr;  // the chain; a gripper attached to it is ignored
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  grasping::JointVector q_start;  // where it stands, at rest, when built and when parked
  // Hz: each joint's closed-loop bandwidth (critically damped). 20 Hz is
  // within what a 1 ms explicit step keeps stable (omega dt = 0.13).
  double servo_frequency = 20.0;
  double damping_ratio = 1.0;
  // kg m^2 per joint: the geared motors' reflected inertia (an iiwa's is of
  // this order), which also steadies the wrist's small links under contact.
  double armature = 0.02;
};

class Physics {
 public:
  // One free body per object, at its initial pose X_WO; with `gripper`, also
  // the gripper, parked far above the box, or with `arm` too, on the arm's
  // flange with the arm at its start.
  Physics(const primitives::TransportBox& box, const std::vector<const ObjectModel*>& objects,
          const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& options,
          const PhysicsGripper* gripper = nullptr, const PhysicsArm* arm = nullptr);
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

  // The arm (only when built with one; then SetGripperPose is refused and
  // the gripper moves with the arm). Its servo's command: joints, their
  // velocities and accelerations.
  bool has_arm() const { return !arm_dofs_.empty(); }
  void CommandArm(const grasping::JointVector& q, const grasping::JointVector& qd, const grasping::JointVector& qdd);
  // Puts the arm at q, at rest, commanded to stay there.
  void PutArm(const grasping::JointVector& q);
  grasping::JointVector ArmJoints() const;  // where the joints are (rad)
  // The first contact of an arm link (not the gripper) with anything, named
  // ("link_3 on the box's +x wall"), or "" when none touches.
  std::string ArmLinkContact() const;
  // The same for the gripper's palm and fingers ("the palm on object 3"),
  // contacts with object `except_object` aside.
  std::string GripperContact(int except_object) const;
  // The largest share of its effort limit any joint's torque reached since
  // the last call (1: saturated).
  double TakeArmTorqueShare();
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
  // One time step: the finger servos' targets, the force-limited drive and
  // the arm's servo (fingers: only when `fingers`), then the physics.
  void StepOnce(bool fingers);
  // The arm servo's torques for the state mj_step1 left (computed torque).
  void DriveArm();
  // With a force limit: the arm's torques that drive its TCP as DriveGripper
  // drives the free gripper.
  void DriveArmCompliant();
  // Gravity and Coriolis added to `torque` (per dof of the model), each arm
  // joint's clamped at its effort and its share of the effort recorded.
  void ApplyArmTorques(const Eigen::VectorXd& torque);
  std::string ArmContact(bool gripper, int except_object) const;  // ArmLinkContact, GripperContact
  void FindArm();  // the arm's joints, actuators and link geoms in the built model
  Eigen::Isometry3d BodyPose(int body) const;  // in W, from the last kinematics

  std::vector<int> arm_dofs_, arm_qpos_, arm_actuators_;  // per joint
  std::vector<std::string> arm_geom_link_;                // by geom id: its arm link's name, or empty
  grasping::JointVector arm_q_, arm_qd_, arm_qdd_, arm_effort_;
  double arm_kp_ = 0, arm_kd_ = 0, arm_torque_share_ = 0;
  std::optional<grasping::RobotModel> arm_robot_;  // the chain with the gripper mounted (its TCP)
  PhysicsArm arm_;
  // The arm drives' work space, sized once by FindArm: each 1 ms step
  // allocates nothing.
  struct ArmScratch {
    Eigen::VectorXd acceleration, torque, qvel, qd_ref, qdd_ref, servo, feedforward, servo_torque, null_torque;
    Eigen::VectorXd jacp, jacr, six, six_b;  // MuJoCo's row-major 3 x nv Jacobians; 6-vectors
    Eigen::MatrixXd J, JT, MinvJT, JMinvJT;  // 6 x nv, nv x 6, nv x 6, 6 x 6
  } arm_scratch_;
};

}  // namespace graspdb::sim::detail
