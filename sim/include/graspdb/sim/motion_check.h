// The independent check of a planned motion: the arm's and gripper's own
// URDF shapes (not the planner's spheres) swept densely against the true
// simulated geometry (object meshes and the box, not the height map), with
// FCL. It shares nothing with the planner's collision model but the robot's
// kinematics.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "graspdb/grasping/reach_planning.h"
#include "graspdb/primitives/transport_box.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim {

struct MotionCheckResult {
  bool colliding = false;
  std::string contact;  // "segment: body vs what", for the first contact
  int states = 0;       // configurations tested
};

// What else stands in the cell, as truth for the check: boxes in W
// (PickWorld::obstacles_W: fixtures), the objects put down on the table and
// the other arm's own shapes at its joints. Nothing may touch them.
struct CellObstacles {
  std::vector<primitives::OrientedBox> boxes_W;
  // Meshes where they lie (objects put down on the table); they must
  // outlive the call.
  std::vector<std::pair<const compiler::TriangleMesh*, Eigen::Isometry3d>> meshes_W;
  const grasping::RobotModel* other_arm = nullptr;  // its bodies (gripper too, if attached); null: none
  Eigen::Isometry3d X_WB_other = Eigen::Isometry3d::Identity();
  grasping::JointVector q_other;
};

// Tests every segment at states so close that no point of the arm, the
// gripper or the held object moves more than `max_step` (m) between two
// (RobotModel::DenseSteps, whose levers bound every point's motion), with
// every shape grown by max_step / 2: a point between two tested states is
// within max_step / 2 of where one of them put it, so no obstacle, however
// thin, lies between two tested states unseen. (The margin it states: the
// robot and the held object keep max_step / 2 clear of everything they may
// not touch; 2 mm at the default 4 mm.) The fingers may touch object
// `target` in the segment named "approach" (DESIGN.md §4), and in a push's
// "push" and "withdraw" (grasping/push.h: it slid away from where the
// fingers withdraw). In "lift" and
// "retreat" the target moves with the gripper as grasped at the end of the
// approach: the gripper may touch it, the arm may not; lifted off the pile
// it may brush the pile and what it touched when grasped (what it rests on:
// the box's floor or wall), as the planner lets it, but not the rest of the
// box or the cell; carried ("retreat") it may touch nothing. Nothing else may touch anything.
// `inflation` < 0 means max_step / 2; a tiny max_step with inflation 0 is
// (nearly) exact contact, the reference the tests compare with.
MotionCheckResult CheckMotion(const Scene& scene, int target, const grasping::RobotModel& robot,
                              const Eigen::Isometry3d& X_WB, const std::vector<grasping::TimedPath>& segments,
                              double max_step = 0.004, double inflation = -1, const CellObstacles* cell = nullptr);

// The arm's links (not the gripper, which the physics simulates), grown by
// `inflation` (m), against the scene's true geometry where it is at the time
// of the call: what pick execution checks whenever the arm may have moved
// 2 x inflation since the last check. The scene and robot must outlive it.
class ArmContactCheck {
 public:
  ArmContactCheck(const Scene& scene, const grasping::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                  double inflation);
  ~ArmContactCheck();
  // "link vs what" for the first contact at q, or "".
  std::string Contact(const grasping::JointVector& q);
  // Contact(q) whenever the step to q_next could take some arm point more
  // than 2 x inflation from where it was last checked (the levers bound
  // every point's motion; the first call always checks): nothing lies
  // between two checks unseen. "" when free or not due.
  std::string ContactAlong(const grasping::JointVector& q, const grasping::JointVector& q_next);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspdb::sim
