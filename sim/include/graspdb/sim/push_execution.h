// A planned push (grasping/push.h) executed in the physics engine: the
// gripper body, jaws closed, follows the plan's TCP path; from the descent
// on it is driven as a compliant arm under a force limit carries it (at
// most the plan's max_contact_force beyond its own weight: what it can
// press on anything), not through the stiff weld of a pick. Along the
// stroke the contact force is read every step, as a wrist force sensor
// reads it, with how far the gripper lags its command; where either says
// the object does not give way the stroke stops and the gripper backs out
// the way it came (a guarded move). The arm is checked kinematically
// against the true geometry, as in pick execution.
#pragma once

#include <string>
#include <vector>

#include "graspdb/grasping/push.h"
#include "graspdb/schema/enum_names.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim {

struct PushExecutionOptions {
  double moved_required = 0.01;  // m the target's centre must move (horizontally) to count as pushed
  double disturbance = 0.02;     // m a neighbour may move before it counts as disturbed
  double arm_check_step = 0.004;  // m, as ExecutionOptions::arm_check_step
  // The stroke stops when the contact force reaches this share of the
  // plan's limit (the drive cannot press harder than the limit), or the
  // gripper lags its command by more than max_lag (m): the object does not
  // give way. A roll (grasping::PushKind::kRoll) presses its cylinder on
  // purpose: its force and lag are taken horizontally.
  double stop_force_share = 0.8;
  double max_lag = 0.005;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

enum class PushOutcome {
  kPushed,      // the target moved at least moved_required
  kNotMoved,    // it did not
  kArmTouched,  // the arm (not simulated) touched the scene's true geometry
};
inline constexpr const char* kPushOutcomeNames[] = {"pushed", "not_moved", "arm_touched"};
inline const char* PushOutcomeToString(PushOutcome outcome) { return EnumName(kPushOutcomeNames, outcome); }

struct PushExecution {
  PushOutcome outcome = PushOutcome::kPushed;
  std::string message;
  double moved = 0;             // m the target's centre moved, horizontally
  // N: the largest contact force on the gripper (summed over its
  // contacts) along the stroke until it ended or stopped, which a slide's
  // guard bounds (to the force of one time step past the limit; a roll's
  // guard reads the horizontal force held for 10 ms), and over the
  // whole execution: after a stop, what the push had pressed together can
  // spring back onto the retreating fingers for a few milliseconds.
  double stroke_peak_force = 0, peak_force = 0;
  // The stroke's peak of the force held for 10 ms (the least over each
  // 10 ms window), as a sensor filtered at 100 Hz reads it: without the
  // one-step spikes of a mesh settling on its contacts.
  double stroke_sustained_force = 0;
  bool force_limited = false;   // the stroke stopped: the force reached its share of the limit, or the lag max_lag
  double max_lag = 0;           // m: the largest distance between the gripper's TCP and its command, from the descent on
  double stopped_at_s = -1;     // when (s on the plan's clock), if it did
  std::vector<size_t> disturbed;  // other objects that moved more than options.disturbance
  std::vector<size_t> removed;    // objects outside the box afterwards, taken out of the scene
  std::string arm_contact;
  double simulated_s = 0, wall_s = 0;
  explicit operator bool() const { return outcome == PushOutcome::kPushed; }
};

// Executes `push` on object `target` of the scene (which must have a
// gripper); `robot` carries the gripper with its jaws closed, X_WB its base.
// Afterwards the gripper is parked, the pile has re-settled, and objects
// outside the box are removed. Throws SimError on a plan without its push
// segments.
PushExecution ExecutePush(Scene* scene, int target, const grasping::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                          const grasping::PushResult& push, const PushExecutionOptions& options = {});

}  // namespace graspdb::sim
