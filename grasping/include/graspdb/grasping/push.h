// A push when nothing can be grasped (issue 14; the paper has no such
// fallback): the gripper, jaws closed and pointing down, descends beside a
// recognised object, slides it horizontally along the floor (away from a
// wall, out from under or off a neighbour) and withdraws straight up; then
// the cell scans again. Planned and checked like a reach: every segment
// against the box, the table, the height map, the recognised neighbours and
// the other arm; only the fingers may touch the target, and only in the
// push and the withdrawal. Executing it (sim/push_execution.h) is a guarded
// move: the push stops where the contact force reaches a stated limit.
//
// A lying cylinder (a can) is also rolled: the closed fingertips come down
// onto its top line, press it by a few millimetres and move across its axis,
// away from a wall it lies against. A slide cannot start there: the
// fingers have no room between the cylinder and the wall.
#pragma once

#include <string>
#include <vector>

#include "graspdb/grasping/pick.h"

namespace graspdb::grasping {

struct PushOptions {
  // Horizontal directions tried per object, evenly spaced from +x (W).
  int directions = 8;
  // The target is to slide this far past the first contact (m); less when
  // the way to the walls ahead is shorter, but at least min_distance.
  double distance = 0.05;
  double min_distance = 0.02;
  // The closed fingers start this far (m) behind the target's extent along
  // the push, and up to max_start_backoff further back (5 mm steps) where
  // that spot is not free.
  double start_gap = 0.01;
  double max_start_backoff = 0.03;
  // The fingertips push at this share of the target's height above its
  // lowest point (below its centre of mass, so it slides rather than tips
  // over the fingers), and at least floor_clearance (m) above the floor.
  double contact_height_share = 0.3;
  double floor_clearance = 0.012;
  // The descent begins with the fingertips this far (m) above the pile's top
  // and the walls.
  double above_clearance = 0.05;
  // The TCP moves no faster than this along the stroke (m/s): a slow push
  // keeps the force a guarded move reads close to the force it stops at.
  double speed = 0.03;
  // The contact force (N, summed over the gripper's contacts) at which the
  // execution stops the stroke and backs out: a guarded move, as a cell with
  // a wrist force sensor runs it. A 0.3 kg part slides at 2 N on friction
  // 0.7; 15 N leaves room for a neighbour riding on it and stays under the
  // 40 N the fingers grip with.
  double max_contact_force = 15.0;
  // Rolls of lying cylinders (an object whose surface lies within 2 mm of a
  // cylinder primitive's axis, the axis within 10 degrees of horizontal,
  // resting on the floor): the fingertips are commanded roll_press (m)
  // below the top line, deeper than a drive limited to roll_force (N) goes
  // at the simulated 3000 N/m, so the can is pressed with roll_force
  // whatever the pose error; then they travel across the axis: twice the
  // roll's distance upright (the can rolls under them at half their speed),
  // the distance leaning (their front edge pushes it from behind). A
  // roll's guarded move watches the horizontal force and lag only: the
  // press is meant, the drive bounds it.
  bool roll = true;
  double roll_press = 0.005;
  double roll_force = 8.0;
  int max_planned = 12;  // candidates that reach the planner before giving up
  // Pushes tried before that did not move their object (a caller's memory
  // between scans): a candidate whose object's centre lies within 2 cm of
  // one's and whose direction is within 30 degrees of its is skipped, so a
  // jammed object is not pushed the same way again.
  struct Tried {
    Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();
  };
  std::vector<Tried> failed;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

enum class PushKind { kSlide, kRoll };
inline constexpr const char* kPushKindNames[] = {"slide", "roll"};
inline const char* PushKindToString(PushKind kind) { return EnumName(kPushKindNames, kind); }

enum class PushStatus { kOk, kNoPush, kTimeout, kInvalidRequest };
inline constexpr const char* kPushStatusNames[] = {"ok", "no_push", "timeout", "invalid_request"};
inline const char* PushStatusToString(PushStatus status) { return EnumName(kPushStatusNames, status); }

struct PushResult {
  PushStatus status = PushStatus::kOk;
  std::string message;  // why, unless kOk
  int object = -1;      // index into the request's RecognitionResult::objects
  int arm = 0;          // 0: the world's arm; 1: its second_arm
  PushKind kind = PushKind::kSlide;
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();  // horizontal, unit
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();       // the target's surface centre when planned
  double distance = 0;                                      // m the target is to slide
  // The TCP (G, in W) where the stroke begins and ends.
  Eigen::Isometry3d X_WStart = Eigen::Isometry3d::Identity(), X_WEnd = Eigen::Isometry3d::Identity();
  // over_box, to_pregrasp (above the start), descend, push, withdraw, in
  // path order on one clock; the jaws stay closed throughout. A roll's
  // descent ends just above the top line; its push segment presses and
  // then travels.
  std::vector<TimedPath> segments;
  double max_contact_force = 0;  // N: PushOptions::max_contact_force (roll_force for a roll), for the executor
  int candidates = 0;            // (object, direction) pairs with a free start and stroke
  int planned = 0;               // of those, reaching the planner
  double planning_s = 0;
  explicit operator bool() const { return status == PushStatus::kOk; }
};

// Plans a push of one of the request's recognised objects (only_object, if
// set): candidates ranked by the free way ahead of the object (to the
// walls, and over what the height map holds) and towards the box's centre,
// the first with a collision-free plan. The request must carry its
// recognition; its deadline (or options' max_seconds) bounds the call, and
// the second arm is tried when the first finds none.
PushResult PlanPush(const PickRequest& request, const PushOptions& options = {});

}  // namespace graspdb::grasping
