// A planned pick executed in the physics engine (DESIGN.md §4, issue 7):
// the gripper is a physical body driven along the plan's TCP path, its
// fingers close with contact physics and a force limit, and the result is
// judged on the simulated truth. In a scene with a simulated arm
// (SceneRequest::arm) the arm's joints follow the plan's motion through
// their servos and the gripper rides on its flange; otherwise the gripper
// body follows the plan's TCP path. Either way the arm is also checked
// kinematically against the true geometry (the put-down objects and cell
// obstacles are not physical bodies), where it is at every step.
#pragma once

#include <string>
#include <vector>

#include "graspdb/grasping/pick.h"
#include "graspdb/schema/enum_names.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim {

struct ExecutionOptions {
  double lift_required = 0.10;  // m the target must rise by the end of the lift
  double hold_required = 2.0;   // s both fingers must hold it after the lift
  double disturbance = 0.02;    // m a neighbour may move before it counts as disturbed
  // The close command aims this far (m, per jaw) inside the object's width,
  // so the servo presses on at its force limit.
  double squeeze = 0.01;
  double release_settle = 0.5;   // s of physics after letting go, before the gripper leaves
  // Bound on any arm point's motion between two checks of the arm against
  // the scene (m); the arm is grown by half of it (ArmContactCheck).
  double arm_check_step = 0.004;
  double contact_gap = 0.02;     // s: a shorter break in the fingers' contact is not letting go
  // The jaws report a hold, as a real gripper's "object detected" does, when
  // they stand at least this far (m) outside their close command: closing on
  // nothing they reach it, on the object they stop at its width, a squeeze
  // (2 x 1 cm) outside. Read when the lift starts and through lift and carry.
  double hold_detect_margin = 0.005;
  // A hold not reported when the lift starts: open, back out along the
  // approach and stop (kNotConfirmed), as a cell that checks its grasp
  // does, instead of lifting and carrying an empty gripper.
  bool confirm_hold = true;
  // The arm waits at the grasp, before the lift, until the gripper reports
  // its close done (Scene::GripperAtRest), for at most this long (s): the
  // plan's dwell is for jaws that close from just outside the object, and a
  // wider approach opening takes longer (0.085 to 0.02 m: 0.65 s at 0.1 m/s).
  double max_close_wait = 1.0;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

// How an executed pick ended, judged on the truth.
enum class ExecutionStatus {
  kHeld,           // lifted, held and carried out of the box as required
  kArmTouched,     // an arm link touched the scene: in physics, or (kinematically) the true geometry
  kNotLifted,      // the object did not rise as far as ExecutionOptions::lift_required
  kNotHeld,        // both fingers did not hold it for ExecutionOptions::hold_required
  kNotCarriedOut,  // it did not end outside the box
  kNotConfirmed,   // the jaws reported no hold when the lift was to start: backed out (confirm_hold)
};
inline constexpr const char* kExecutionStatusNames[] = {"held",     "arm_touched",     "not_lifted",
                                                        "not_held", "not_carried_out", "not_confirmed"};
inline const char* ExecutionStatusToString(ExecutionStatus status) { return EnumName(kExecutionStatusNames, status); }

struct ExecutionResult {
  ExecutionStatus status = ExecutionStatus::kHeld;
  std::string message;  // why not (empty on success)
  double lifted = 0;    // m the target rose by the end of the lift
  double held_s = 0;    // s both fingers held it without a break (see contact_gap), from the lift's end to the release
  bool carried_out = false;       // let go outside the box
  std::vector<size_t> disturbed;  // other objects that moved more than options.disturbance
  std::vector<size_t> removed;    // objects outside the box afterwards, taken out of the scene (the target too)
  std::string arm_contact;        // the arm's first contact with the true geometry ("" if none)
  // With the simulated arm (Scene::has_arm): how closely it followed the
  // plan (largest joint error, rad; largest and RMS TCP position error, m,
  // every time step), and the largest share of a joint's effort limit its
  // servo asked for (> 1: saturated, the torque was capped).
  bool arm_simulated = false;
  double tracking_joint_max = 0, tracking_tcp_max = 0, tracking_tcp_rms = 0, arm_torque_share = 0;
  // Where the TCP error was largest: the plan's part ("approach", "lift",
  // "hold", ...), when (s on the plan's clock), and what the gripper
  // touched then besides the target ("" if nothing).
  std::string tracking_worst_in, tracking_worst_contact;
  double tracking_worst_s = -1;
  // The same where the TCP error first exceeded 2 mm ("" and -1: never).
  std::string tracking_lag_in, tracking_lag_contact;
  double tracking_lag_s = -1;
  // What the jaws reported (ExecutionOptions::hold_detect_margin): a hold
  // when the lift started, and when (s on the plan's clock, -1: never) and
  // in which part ("lift", "hold", "carry") they reported losing it.
  bool hold_confirmed = false;
  double drop_reported_s = -1;
  std::string drop_reported_in;
  double simulated_s = 0, wall_s = 0;
  explicit operator bool() const { return status == ExecutionStatus::kHeld; }
};

// Executes `pick` (its segments on their clock, with its gripper events)
// for object `target` of the scene, which must have a gripper. `robot` is
// the arm with the gripper attached (its TCP defines G); X_WB its base.
// Afterwards the gripper is parked, the pile has re-settled, and objects
// outside the box are removed. Throws SimError on a plan without the
// segments and events a physical pick needs.
ExecutionResult ExecutePick(Scene* scene, int target, const grasping::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                            const grasping::PickResult& pick, const ExecutionOptions& options = {});

}  // namespace graspdb::sim
