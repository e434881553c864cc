// Reaching motions (DESIGN.md §1, §4 Planning): joint-space segments planned
// with OMPL (LBKPIECE1 with a workspace projection, or RRTConnect), the
// straight grasp segment as IK along the Cartesian line, path
// simplification, and time parameterisation under the arm's limits.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graspdb/grasping/collision_world.h"
#include "graspdb/grasping/inverse_kinematics.h"
#include "graspdb/grasping/trajectory.h"
#include "graspdb/schema/enum_names.h"

namespace graspdb::grasping {

enum class PlannerKind { kLbkpiece, kRrtConnect };
inline constexpr const char* kPlannerKindNames[] = {"lbkpiece", "rrtconnect"};
inline const char* PlannerKindToString(PlannerKind kind) { return EnumName(kPlannerKindNames, kind); }

// The segments of a pick's plan, in path order: to the waypoint over the
// box, to the pre-grasp, the straight approach to the grasp, the lift out of
// the pile, and the carry to the place and down onto the table. A push's
// plan (push.h) goes over the box and to above its start too, then descends
// straight down beside the target, pushes it along the floor and withdraws
// straight up.
enum class Segment { kOverBox, kToPregrasp, kApproach, kLift, kRetreat, kDescend, kPush, kWithdraw };
inline constexpr const char* kSegmentNames[] = {"over_box", "to_pregrasp", "approach", "lift",
                                                "retreat",  "descend",     "push",     "withdraw"};
inline const char* SegmentToString(Segment segment) { return EnumName(kSegmentNames, segment); }

// How a segment's waypoints become a motion (TimeParameterize).
struct TimingOptions {
  // false: the timing before issue 16, kept to compare against: a stop at
  // every waypoint, each step the slowest joint's trapezoid, and JointsAt
  // linear between waypoints.
  bool time_optimal = true;
  // rad: how far the blends of a joint-space segment (planned by OMPL) may
  // cut a corner. The blended path is checked again; where it collides, the
  // blends shrink (a quarter, a sixteenth), and at last the motion stops at
  // every waypoint.
  double max_deviation = 0.05;
  // rad, for the straight lines (approach, lift, descend, push, withdraw):
  // about a millimetre at the TCP, so that the gripper keeps to its line
  // where it may touch the target.
  double line_max_deviation = 0.001;
  double sample_period = 0.01;  // s between the samples a plan carries (pick.json's rate)
  // rad: how far the chords the collision check follows along a blend may
  // depart from its arc (about 0.3 mm at a point 2.5 m of levers away).
  double check_sagitta = 1e-4;
  // While the jaws hold the object (the lift, the retreat), the joints
  // accelerate at most this share of their limits: at the full limits, in
  // physics, a can slipped out in a carry and a tee turned in the jaws onto
  // link 7 (docs/BENCHMARKS.md, "Pick motion").
  double holding_acceleration_share = 0.5;
  TrajectoryOptions trajectory;  // the integration (its max_deviation is set from the two above)
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct PlanningOptions {
  PlannerKind planner = PlannerKind::kLbkpiece;
  double segment_time_limit = 2.0;  // s per joint-space segment
  // Planner iterations per segment (termination-condition checks); with the
  // time limit, whichever comes first. A segment solved before either is
  // reproducible from `seed`.
  unsigned max_iterations = 5000000;
  // Every random number of a planned segment (sampler, planner, its trees,
  // the path simplifier) comes from this, the segment and the number of
  // segments the same ReachPlanner planned before it: nothing process-wide,
  // so a plan does not depend on what ran before it or on other threads.
  uint32_t seed = 1;
  double max_link_step = 0.01;   // m: no collision point moves more between two checked states
  double projection_cell = 0.2;  // m: LBKPIECE's grid on the projected (wrist) position
  bool wrist_projection = true;  // false: OMPL's default projection (for the comparison only)
  // rad: the planners' largest step (0 = OMPL's default, a fifth of the
  // space's extent, about 3 rad here, which makes LBKPIECE1 ten times slower).
  double range = 0.3;
  double line_step = 0.005;      // m along the straight grasp segment
  double max_joint_jump = 0.15;  // rad between neighbouring line points
  bool simplify = true;
  // Try the straight joint-space move before the planner (a planner would
  // only add detours to a free straight move); off to compare planners.
  bool straight_first = true;
  TimingOptions timing;
  [[nodiscard]] bool IsValid(std::string* error) const;
  // The same, timed the previous way (TimingOptions::time_optimal off): its
  // segments' polylines are what is checked and followed.
  PlanningOptions WithPreviousTiming() const {
    PlanningOptions untimed = *this;
    untimed.timing.time_optimal = false;
    return untimed;
  }
};

// The motion along a segment, sampled (TimeParameterize): every
// sample_period from the segment's start and at its end, with the joints'
// velocities and accelerations there.
struct JointSamples {
  std::vector<double> t;                // s from the segment's start
  std::vector<JointVector> q, qd, qdd;  // rad, rad/s, rad/s²
  bool empty() const { return t.empty(); }
};

// A joint path: its waypoints as planned, when the motion passes each, and
// the motion itself. What was checked for collision is the motion: with
// samples, the path they follow (a straight line's polyline itself may
// never have been checked: PolylineCheck::kLeftToTiming); without samples,
// the polyline. Execute the samples (JointsAt), not the waypoints.
struct TimedPath {
  Segment segment = Segment::kOverBox;
  std::vector<JointVector> joints;  // rad: the waypoints
  // s from the segment's start: when the motion passes each waypoint, or the
  // middle of the blend that cuts its corner.
  std::vector<double> times;
  // The motion; empty with TimingOptions::time_optimal off (then JointsAt is
  // linear between waypoints).
  JointSamples samples;
  // rad: how far its blends may cut a corner (0: it stops at every waypoint).
  double max_deviation = 0;
  double start = 0;  // s: when the segment begins on its plan's clock
  double duration() const { return times.empty() ? 0.0 : times.back(); }
};

// The joints a plan commands at time t: between two samples the quintic
// that matches their positions, velocities and accelerations (so positions
// and velocities are continuous), or linear between waypoints for a path
// without samples. For one path, t is from its own start; for a plan's
// segments, on the plan's clock, standing at a segment's last waypoint until
// the next segment begins.
JointVector JointsAt(const TimedPath& path, double t);
JointVector JointsAt(const std::vector<TimedPath>& segments, double t);

// The check a blended path must pass before it is used (a planner's dense
// check of the joints, PathValid).
using PathCheck = std::function<bool(const std::vector<JointVector>& joints)>;

// What the caller checked of path->joints before timing it.
enum class PolylineCheck {
  kDone,          // every straight step between waypoints is free: only the blends are checked
  kLeftToTiming,  // nothing: the path the motion follows is checked where it goes
};

// Times path->joints under the robot's joint velocity and acceleration
// limits and fills times and samples. Time-optimal along the waypoints with
// blends of at most `max_deviation` rad where `path_free` accepts the path
// the motion follows (tried at the deviation, a quarter and a sixteenth of
// it, then at the deviation under 80 % and 60 % of the velocity limits where
// the integration refused its own motion); otherwise rest to rest along each
// straight step, on the polyline itself. With options.time_optimal off, the
// previous timing (no samples).
//
// With kDone, the blends alone are checked (between them the motion lies on
// the polyline). With kLeftToTiming, the whole blended path is checked, and
// the polyline only where that is refused: false, path untimed, when the
// polyline collides too (or there is no `path_free` to check it with).
bool TimeParameterize(const RobotModel& robot, TimedPath* path, const TimingOptions& options = {},
                      double max_deviation = 0, const PathCheck& path_free = {},
                      PolylineCheck polyline = PolylineCheck::kDone);

// The same motion at 1/factor its speed (factor >= 1: slower): times scaled,
// velocities divided by factor and accelerations by its square.
void StretchTime(double factor, TimedPath* path);

// The path backwards from its end (the same joints and limits), beginning at
// `start` on the plan's clock.
TimedPath Reversed(const TimedPath& path, double start);

// The failure probability of each segment kind: a Beta prior updated by the
// outcomes seen so far (what a caller keeps between picks).
class SegmentFailureModel {
 public:
  SegmentFailureModel();
  double Probability(Segment segment) const;
  void Record(Segment segment, bool failed);
  // The segments, most likely to fail first (ties by name).
  std::vector<Segment> Order(std::vector<Segment> segments) const;

 private:
  struct Counts {
    double prior = 0.1, weight = 4.0;
    int trials = 0, failures = 0;
  };
  std::map<Segment, Counts> counts_;
};

enum class SegmentStatus {
  kOk,
  kStartInCollision,  // the segment's first configuration collides
  kGoalInCollision,   // its last one does
  kNoPath,            // the planner found none within its time and iteration limits
  kOutOfReach,        // the straight line leaves the arm's reach or joint limits
  kJointJump,         // the straight line needs a jump between neighbouring IK solutions
  kInCollision,       // the straight line collides
};
inline constexpr const char* kSegmentStatusNames[] = {
    "ok", "start_in_collision", "goal_in_collision", "no_path", "out_of_reach", "joint_jump", "in_collision"};
inline const char* SegmentStatusToString(SegmentStatus status) { return EnumName(kSegmentStatusNames, status); }

struct SegmentOutcome {
  SegmentStatus status = SegmentStatus::kOk;
  std::string message;  // why, unless kOk
  double seconds = 0;   // planning time
  TimedPath path;
  explicit operator bool() const { return status == SegmentStatus::kOk; }
};

// Plans segments in one collision world (one target, one gripper opening).
class ReachPlanner {
 public:
  ReachPlanner(const CollisionWorld* world, const PlanningOptions& options);
  ~ReachPlanner();
  // Joint space, from q_from to q_to, with the whole arm checked (the
  // gripper may not touch the target).
  SegmentOutcome PlanJoint(Segment segment, const JointVector& q_from, const JointVector& q_to,
                           std::chrono::steady_clock::time_point deadline);
  // The TCP on the straight line from its pose at q_from to X_BG_to (base
  // frame B), the gripper allowed to touch the target.
  SegmentOutcome PlanLine(Segment segment, const JointVector& q_from, const Eigen::Isometry3d& X_BG_to,
                          const IkOptions& ik);
  // Dense check of a joint path: each step moves no collision point more
  // than options.max_link_step.
  bool PathValid(const std::vector<JointVector>& joints, bool allow_gripper_target) const;
  long states_checked() const;
  const CollisionWorld& world() const { return *world_; }
  const PlanningOptions& options() const { return options_; }

 private:
  struct Ompl;
  const CollisionWorld* world_;
  PlanningOptions options_;
  std::unique_ptr<Ompl> ompl_;
  uint64_t joint_plans_ = 0;  // PlanJoint calls so far: part of each segment's seed
};

}  // namespace graspdb::grasping
