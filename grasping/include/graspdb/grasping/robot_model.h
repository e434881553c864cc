// A serial arm read from a URDF (urdfdom): the chain of joints from the
// root link to a tip link, forward kinematics, the TCP Jacobian, limits and
// collision geometry. The gripper is mounted on the tip (the flange) from the
// artifact's gripper description, which is the one its grasps were made for.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspdb/schema/types.h"

namespace graspdb::grasping {

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1>;

// A URDF collision shape of a link, in the link frame L.
struct CollisionShape {
  // kConvex: a mesh's convex hull, converted offline (robot_collision_file.h).
  enum class Type { kSphere, kCylinder, kBox, kConvex };
  Type type = Type::kSphere;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  // shape frame (cylinder axis = z)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          // sphere (r), cylinder (r, length), box (x, y, z full)
  // kConvex only: the hull's vertices in S and its outward triangles; `size`
  // is then the full extent of the vertices' bounding box, centred at
  // `hull_center_S`.
  std::vector<Eigen::Vector3d> hull_S;
  std::vector<Eigen::Vector3i> hull_faces;
  Eigen::Vector3d hull_center_S = Eigen::Vector3d::Zero();
};

// A sphere of the planner's conservative cover of a link's shapes, in L.
struct CollisionSphere {
  Eigen::Vector3d center_L = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

// A body moved by the chain: one URDF link (with its fixed children merged)
// or the gripper's palm and fingers.
struct RobotBody {
  std::string name;
  int joint = -1;  // the actuated joint that moves it (index into dof), -1 = base
  Eigen::Isometry3d X_JL = Eigen::Isometry3d::Identity();  // body frame in the joint's frame
  std::vector<CollisionShape> shapes;
  std::vector<CollisionSphere> spheres;
  // The URDF link's <inertial> (mass 0: none given; the gripper's bodies
  // have none): its centre of mass and its inertia about it, in L. Only the
  // simulated arm uses them (sim/, issue 16); planning is kinematic.
  double mass = 0.0;                                       // kg
  Eigen::Vector3d com_L = Eigen::Vector3d::Zero();         // m
  Eigen::Matrix3d inertia_L = Eigen::Matrix3d::Zero();     // kg m^2
};

struct RobotModelOptions {
  std::string tip_link;  // empty: the end of the longest chain of actuated joints
  // The robot's mesh collision geometry as `graspc robot` converted it
  // (robot_collision_file.h). Empty: LoadUrdf uses "<stem>.collision" beside
  // the URDF if it exists. A URDF with mesh collision geometry and no
  // converted file (or a stale one) is refused.
  std::string collision_file;
  // Spacing of the spheres that cover cylinders and boxes (m); smaller is
  // tighter and slower.
  double sphere_spacing = 0.04;
  // URDF has no acceleration limits: until SetJointLimits gives them (e.g.
  // from the robot package's joint_limits.yaml, io::ReadJointLimits), each
  // joint is assumed to reach its velocity limit within this time (s).
  double acceleration_time = 0.25;
  // Links whose covering spheres come this close (m) in the zero
  // configuration and in every one of always_close_samples random ones are
  // "always close" and not checked against each other, as an SRDF would list.
  double always_close_distance = 0.02;
  int always_close_samples = 500;
};

class RobotModel {
 public:
  // Reads the URDF at `path` (or the XML text). Fails, with a one-line
  // reason, on parse errors, a tree without actuated joints, a continuous,
  // prismatic or floating joint in the chain, missing limits, a link that
  // is drawn or has mass but no collision geometry, or mesh collision
  // geometry that has not been converted (RobotModelOptions::collision_file).
  [[nodiscard]] static bool LoadUrdf(const std::string& path, const RobotModelOptions& options, RobotModel* robot,
                                     std::string* error);
  [[nodiscard]] static bool ParseUrdf(const std::string& xml, const RobotModelOptions& options, RobotModel* robot,
                                      std::string* error);

  // Replaces the joint limits (per joint of the chain, in joint_names()
  // order; rad, rad/s, rad/s^2), e.g. by those of a robot package's
  // joint_limits.yaml. Position limits may only narrow the URDF's. False,
  // with the first offending joint named, on a wrong size, a non-finite or
  // non-positive velocity or acceleration, or a position range that is
  // empty or wider than the URDF's.
  [[nodiscard]] bool SetJointLimits(const JointVector& lower, const JointVector& upper, const JointVector& velocity,
                                    const JointVector& acceleration, std::string* error);

  // Mounts the gripper on the tip link: its TCP at X_FG (flange frame F =
  // the tip link's frame) and its palm and finger boxes as bodies; `held_G`
  // are boxes (in G) of an object it holds, a body "held_object" each.
  void AttachGripper(const Gripper& gripper, double opening, const std::vector<GripperBox>& held_G = {});

  const std::string& name() const { return name_; }
  int dof() const { return int(joint_names_.size()); }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const JointVector& lower() const { return lower_; }
  const JointVector& upper() const { return upper_; }
  const JointVector& max_velocity() const { return velocity_; }
  const JointVector& max_acceleration() const { return acceleration_; }
  // The URDF's effort limits (N m per joint): what a simulated joint drive may apply.
  const JointVector& max_effort() const { return effort_; }
  const std::vector<RobotBody>& bodies() const { return bodies_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  bool has_gripper() const { return gripper_bodies_ > 0; }
  // Bodies from this index on are the gripper's (palm, fingers).
  int gripper_body_begin() const { return int(bodies_.size()) - gripper_bodies_; }
  const Gripper& gripper() const { return gripper_; }
  double gripper_opening() const { return opening_; }  // as attached (m)
  // Bodies i, j whose collision is not checked: adjacent in the chain, or
  // links that are close in every configuration (found at load, as an SRDF
  // would list them).
  bool SkipPair(int i, int j) const;
  const std::vector<std::pair<int, int>>& always_close_pairs() const { return always_close_; }
  // For joint k, a bound on how far any collision point beyond it lies from
  // its axis (m): a step of |dq_k| moves such points at most |dq_k| * lever.
  const JointVector& lever() const { return lever_; }
  // Steps from a to b (at least 1) that move no collision point more than
  // max_step (m): sum_k |b_k - a_k| * lever_k / max_step, rounded up.
  int DenseSteps(const JointVector& a, const JointVector& b, double max_step) const;

  // The kinematic chain as loaded (for other solvers, e.g. a KDL chain):
  // joint k's frame in joint k-1's frame at q = 0 (k = 0: in B), its axis,
  // the flange in the last joint's frame and the TCP in the flange frame.
  const std::vector<Eigen::Isometry3d>& joint_origins() const { return X_PJ_; }
  const std::vector<Eigen::Vector3d>& joint_axes() const { return axis_; }
  const Eigen::Isometry3d& X_JF() const { return X_JF_; }
  const Eigen::Isometry3d& X_FG() const { return X_FG_; }

  bool WithinLimits(const JointVector& q) const;
  // Frames of the actuated joints (after their rotation by q), in the robot base frame B.
  void JointFrames(const JointVector& q, std::vector<Eigen::Isometry3d>* X_BJ) const;
  // Pose of every body in B.
  void BodyPoses(const JointVector& q, std::vector<Eigen::Isometry3d>* X_BL) const;
  Eigen::Isometry3d FlangePose(const JointVector& q) const;  // X_BF
  Eigen::Isometry3d TcpPose(const JointVector& q) const;     // X_BG (flange without a gripper)
  // Geometric Jacobian of the TCP in B (rows: linear velocity, angular velocity).
  Eigen::Matrix<double, 6, Eigen::Dynamic> TcpJacobian(const JointVector& q) const;

 private:
  void UpdateLevers();
  void FindAlwaysClosePairs();

  std::string name_;
  std::vector<std::string> joint_names_;
  // Joint k's frame in joint k-1's frame (k = 0: in B) at q = 0, and its axis in its own frame.
  std::vector<Eigen::Isometry3d> X_PJ_;
  std::vector<Eigen::Vector3d> axis_;
  Eigen::Isometry3d X_JF_ = Eigen::Isometry3d::Identity();  // flange in the last joint's frame
  Eigen::Isometry3d X_FG_ = Eigen::Isometry3d::Identity();
  JointVector lower_, upper_, velocity_, acceleration_, effort_, lever_;
  std::vector<RobotBody> bodies_;
  int gripper_bodies_ = 0;
  std::vector<std::pair<int, int>> always_close_;  // (i < j), sorted
  Gripper gripper_;
  double opening_ = 0;
  std::vector<std::string> warnings_;
  RobotModelOptions options_;
};

// Covers a shape with spheres (conservatively: every point of the shape is
// inside one), at most `spacing` apart along its long axis.
std::vector<CollisionSphere> CoverWithSpheres(const CollisionShape& shape, double spacing);

}  // namespace graspdb::grasping
