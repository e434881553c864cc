// Time-optimal motion along a joint path (issue 16, item 5): the waypoints
// joined by straight lines with a circular blend at every corner, no further
// than a stated deviation from it, and the fastest motion along that path
// whose joint velocities and accelerations stay within their limits
// everywhere. The method is Kunz & Stilman, "Time-Optimal Trajectory
// Generation for Path Following with Bounded Acceleration and Velocity"
// (RSS 2012), the one MoveIt uses: integrate the path speed forward at the
// largest acceleration and backward from the switching points of the limit
// curves at the smallest, in the phase plane (s, ds/dt). This is graspdb's own
// implementation, written from the paper; MoveIt's was read to understand it.
//
// The blended path cuts each corner: it is not the polyline a planner
// checked, so whoever uses it must check it again (TimeParameterize does).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "graspdb/grasping/robot_model.h"
#include "graspdb/schema/enum_names.h"

namespace graspdb::grasping {

struct TrajectoryOptions {
  // rad (Euclidean norm over the joints): how far a blend may pass from its
  // corner. 0: no blends; the motion then stops at every waypoint, on the
  // polyline itself.
  double max_deviation = 0.05;
  // s: the phase-plane integration step (the paper's and MoveIt's value).
  double time_step = 1e-3;
  // The limits the integration aims at are these shares of the true ones:
  // between integration steps the path's tangent and curvature change, so
  // what a step commands lies slightly off its value at the step's start.
  // The margin keeps the evaluated motion within the true limits (the
  // property test checks this over random paths).
  double velocity_share = 0.995;
  double acceleration_share = 0.97;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

enum class TrajectoryStatus {
  kOk,
  kBadInput,           // no waypoint, sizes that disagree, a non-finite value or a limit <= 0
  // The phase-plane integration did not close (a corner it cannot blend),
  // or what it gives exceeds a limit somewhere (checked on every step).
  kIntegrationFailed,
};
inline constexpr const char* kTrajectoryStatusNames[] = {"ok", "bad_input", "integration_failed"};
inline const char* TrajectoryStatusToString(TrajectoryStatus s) { return EnumName(kTrajectoryStatusNames, s); }

// At rest at the first waypoint at t = 0 and at the last at duration().
// Cheap to copy (the computed motion is shared and immutable).
class TimeOptimalTrajectory {
 public:
  static TimeOptimalTrajectory Compute(const std::vector<JointVector>& waypoints, const JointVector& max_velocity,
                                       const JointVector& max_acceleration, const TrajectoryOptions& options = {});

  TrajectoryStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  explicit operator bool() const { return status_ == TrajectoryStatus::kOk; }

  double duration() const;
  // t is clamped to [0, duration()].
  JointVector Position(double t) const;
  JointVector Velocity(double t) const;
  JointVector Acceleration(double t) const;
  // When the motion passes waypoint i, or the middle of the blend that cuts
  // its corner (non-decreasing; 0 for the first, duration() for the last).
  const std::vector<double>& waypoint_times() const;
  // The path the motion follows, as polylines for a collision check: one
  // per blend (from where it leaves its line to where it rejoins the next),
  // or with whole_path one through all of it, with chords no further than
  // max_sagitta (rad) from the arcs they cut.
  std::vector<std::vector<JointVector>> PathPolylines(double max_sagitta, bool whole_path) const;

 private:
  struct Motion;
  TrajectoryStatus status_ = TrajectoryStatus::kBadInput;
  std::string message_;
  std::shared_ptr<const Motion> motion_;
};

}  // namespace graspdb::grasping
