// A planned pick executed in the physics engine (DESIGN.md §4, issue 7):
// the gripper is a physical body driven along the plan's TCP path, its
// fingers close with contact physics and a force limit, and the result is
// judged on the simulated truth. The arm itself is not simulated: it is
// checked kinematically against the true geometry at every step (see
// docs/SIMULATION.md for why).
#pragma once

#include <string>
#include <vector>

#include "graspdb/runtime/pick.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim {

struct ExecutionOptions {
  double lift_required = 0.10;  // m the target must rise by the end of the lift
  double hold_required = 2.0;   // s both fingers must hold it after the lift
  double disturbance = 0.02;    // m a neighbour may move before it counts as disturbed
  // The close command aims this far (m, per jaw) inside the object's width,
  // so the servo presses on at its force limit.
  double squeeze = 0.01;
  double release_settle = 0.5;  // s of physics after letting go, before the gripper leaves
  double arm_check_step = 0.01;  // m of TCP travel between kinematic checks of the arm
  double contact_gap = 0.02;     // s: a shorter break in the fingers' contact is not letting go
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct ExecutionResult {
  bool success = false;
  std::string failure;  // why not (empty on success)
  double lifted = 0;    // m the target rose by the end of the lift
  double held_s = 0;    // s both fingers held it without a break (see contact_gap), from the lift's end to the release
  bool carried_out = false;      // let go outside the box
  std::vector<size_t> disturbed;  // other objects that moved more than options.disturbance
  std::vector<size_t> removed;    // objects outside the box afterwards, taken out of the scene (the target too)
  std::string arm_contact;        // the arm's first contact with the true geometry ("" if none)
  double simulated_s = 0, wall_s = 0;
};

// Executes `pick` (its segments on their clock, with its gripper events)
// for object `target` of the scene, which must have a gripper. `robot` is
// the arm with the gripper attached (its TCP defines G); X_WB its base.
// Afterwards the gripper is parked, the pile has re-settled, and objects
// outside the box are removed. Throws SimError on a plan without the
// segments and events a physical pick needs.
ExecutionResult ExecutePick(Scene* scene, int target, const runtime::RobotModel& robot,
                            const Eigen::Isometry3d& X_WB, const runtime::PickResult& pick,
                            const ExecutionOptions& options = {});

}  // namespace graspdb::sim
