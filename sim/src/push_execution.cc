// Push execution in MuJoCo: the plan's TCP path drives the closed gripper,
// the stroke is a guarded move on the gripper's contact force, the arm is
// checked kinematically, the truth says how far the target went.
#include "graspdb/sim/push_execution.h"

#include <algorithm>
#include <chrono>
#include <deque>

#include "graspdb/sim/motion_check.h"
#include "outcome.h"

namespace graspdb::sim {
namespace {

using grasping::Segment;
using grasping::TimedPath;

// The way back from joints q at time tau of the stroke: the stroke's
// waypoints already passed, backwards and as slowly as the stroke went in
// (a fast reversal lets what the push compressed spring back onto the
// fingers), then the descent's motion backwards. Both are motions that
// were checked: the stroke's polyline (planned with the previous timing),
// and the descent's blended motion (its polyline may not have been:
// PolylineCheck::kLeftToTiming), so the way up reverses the motion, not
// the waypoints.
std::vector<TimedPath> BackOut(const grasping::RobotModel& robot, const TimedPath& push, const TimedPath& descend,
                               const grasping::JointVector& q, double tau, double start) {
  TimedPath back;
  back.segment = Segment::kWithdraw;
  back.joints.push_back(q);
  size_t passed = 0;
  for (size_t i = push.joints.size(); i-- > 0;)
    if (push.start + push.times[i] < tau) back.joints.push_back(push.joints[i]), ++passed;
  grasping::TimeParameterize(robot, &back);
  // The stroke's own pace over the part passed.
  const double pace = passed > 0 ? push.times[passed - 1] : 0.0;
  const double stretch = back.duration() > 0 ? std::max(1.0, pace / back.duration()) : 1.0;
  grasping::StretchTime(stretch, &back);
  back.start = start;
  TimedPath up = grasping::Reversed(descend, start + back.duration());
  up.segment = Segment::kWithdraw;
  return {back, up};
}

double Horizontal(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).head<2>().norm(); }

}  // namespace

bool PushExecutionOptions::IsValid(std::string* error) const {
  if (!(moved_required > 0 && disturbance > 0 && arm_check_step > 0 && stop_force_share > 0 &&
        stop_force_share <= 1 && max_lag > 0)) {
    *error =
        "push execution options: moved_required, disturbance, arm_check_step and max_lag must be positive, "
        "stop_force_share in (0, 1]";
    return false;
  }
  return true;
}

PushExecution ExecutePush(Scene* scene, int target, const grasping::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                          const grasping::PushResult& push, const PushExecutionOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw SimError(error);
  if (!scene->has_gripper()) throw SimError("push execution needs a scene with a gripper");
  if (target < 0 || size_t(target) >= scene->objects().size() || !scene->objects()[size_t(target)].present)
    throw SimError("push execution: no object " + std::to_string(target) + " in the box");
  const TimedPath* stroke = detail::FindSegment(push.segments, Segment::kPush);
  const TimedPath* descend = detail::FindSegment(push.segments, Segment::kDescend);
  if (!stroke || !descend || !detail::FindSegment(push.segments, Segment::kWithdraw) || !(push.max_contact_force > 0))
    throw SimError("push execution needs a plan with descend, push and withdraw segments and a force limit");
  for (const TimedPath& s : push.segments)
    if (s.joints.empty() || s.times.size() != s.joints.size()) throw SimError("a plan segment has no waypoints");

  PushExecution result;
  const double dt = scene->timestep();
  const size_t t_index = size_t(target);
  const std::vector<Eigen::Vector3d> start_centre = detail::Centres(*scene);
  ArmContactCheck arm(*scene, robot, X_WB, options.arm_check_step / 2);
  // The path the gripper follows: the plan, or from the force limit on the
  // way back out.
  std::vector<TimedPath> back_out;
  const double plan_end = push.segments.back().start + push.segments.back().duration();
  auto path_end = [&] { return back_out.empty() ? plan_end : back_out.back().start + back_out.back().duration(); };
  auto joints_at = [&](double t) {
    return grasping::JointsAt(back_out.empty() ? push.segments : back_out, std::min(t, path_end()));
  };
  const bool simulated_arm = scene->has_arm();
  if (simulated_arm) scene->PutArm(push.segments.front().joints.front());
  else scene->MoveGripper(X_WB * robot.TcpPose(push.segments.front().joints.front()), true);
  scene->CommandGripper(0.0, true);
  bool compliant = false;  // the force-limited drive engaged
  // A roll's guard reads the force filtered over kGuardWindow: a
  // rolling can's mesh drops over its facets' edges with one-step contact
  // spikes that are not a jam.
  constexpr double kGuardWindow = 0.01;  // s
  double over_since = -1;
  constexpr double kSustained = 0.01;  // s: PushExecution::stroke_sustained_force's window
  std::deque<double> window;           // the stroke's forces over the last kSustained
  for (double t = 0; t < path_end(); t += dt) {
    const grasping::JointVector q = joints_at(t);
    const Eigen::Isometry3d X_WG = X_WB * robot.TcpPose(q);
    // Until the descent the gripper is far above the pile: nothing but it
    // moves. From there on it is driven under the force limit.
    // A simulated arm follows the motion on its joint servos down to the
    // descent, then is driven at its TCP under the force limit.
    if (simulated_arm) {
      if (!compliant && !(back_out.empty() && t < descend->start))
        scene->LimitGripperForce(push.max_contact_force), compliant = true;
      const detail::ArmReference ref = detail::ReferenceAt(joints_at, t, dt, false);
      scene->CommandArm(ref.q, ref.qd, ref.qdd);
      scene->Step(dt);
      result.arm_contact = scene->ArmLinkContact();
    } else if (back_out.empty() && t < descend->start) {
      scene->MoveGripper(X_WG, true);
    } else {
      if (!compliant) scene->LimitGripperForce(push.max_contact_force), compliant = true;
      scene->MoveGripper(X_WG);
      scene->Step(dt);
    }
    const double force = scene->GripperContactForce();
    const Eigen::Vector3d lag_W = scene->GripperPose().translation() - X_WG.translation();
    const double lag = lag_W.norm();
    result.peak_force = std::max(result.peak_force, force);
    result.max_lag = std::max(result.max_lag, lag);
    // The guarded move: along the stroke, the force or the lag stops it.
    const bool stroking = back_out.empty() && t >= stroke->start && t < stroke->start + stroke->duration();
    if (stroking) {
      result.stroke_peak_force = std::max(result.stroke_peak_force, force);
      window.push_back(force);
      if (double(window.size()) * dt > kSustained + 1e-9) window.pop_front();
      if (double(window.size()) * dt >= kSustained - 1e-9)
        result.stroke_sustained_force =
            std::max(result.stroke_sustained_force, *std::min_element(window.begin(), window.end()));
    }
    // A roll presses its cylinder on purpose (the drive bounds that): it
    // is the horizontal force and lag that say it does not roll.
    const bool roll = push.kind == grasping::PushKind::kRoll;
    const double guarded_force = roll ? scene->GripperContactForceW().head<2>().norm() : force;
    const double guarded_lag = roll ? lag_W.head<2>().norm() : lag;
    const bool over =
        stroking && (guarded_force >= options.stop_force_share * push.max_contact_force || guarded_lag > options.max_lag);
    if (!over) over_since = -1;
    else if (over_since < 0) over_since = t;
    // With the simulated arm every stroke's guard is filtered so: the arm's
    // reflected inertia meets a light object in 1 ms impacts (10-12 N every
    // 7 ms on a tee, the force held over 10 ms near 1 N), which a wrist
    // sensor filtered at 100 Hz does not read as a jam.
    const bool filtered = roll || simulated_arm;
    if (over && (!filtered || t - over_since >= kGuardWindow - 1e-9)) {
      result.force_limited = true;
      result.stopped_at_s = t;
      back_out = BackOut(robot, *stroke, *descend, q, t, t + dt);
    }
    if (result.arm_contact.empty()) {
      const grasping::JointVector next = joints_at(t + dt);
      if (simulated_arm) {  // where the arm is, moved as the plan moves next
        const grasping::JointVector q_arm = scene->ArmJoints();
        result.arm_contact = arm.ContactAlong(q_arm, q_arm + (next - q));
      } else {
        result.arm_contact = arm.ContactAlong(q, next);
      }
    }
    if (!result.arm_contact.empty()) {
      result.outcome = PushOutcome::kArmTouched;
      result.message = "the arm touched the scene (" + result.arm_contact + ") at t = " + std::to_string(t) + " s";
      break;
    }
    result.simulated_s = t + dt;
  }
  scene->ParkGripper();
  scene->Settle();
  result.simulated_s += scene->last_settle().simulated_seconds;
  result.moved = Horizontal(detail::Centre(scene->objects()[t_index]), start_centre[t_index]);
  detail::TakeOutWhatLeftTheBox(scene, t_index, start_centre, options.disturbance, &result.removed, &result.disturbed);
  if (result.outcome == PushOutcome::kPushed && result.moved < options.moved_required) {
    result.outcome = PushOutcome::kNotMoved;
    result.message = "the object moved " + std::to_string(result.moved) + " m, not " +
                     std::to_string(options.moved_required) + " m" +
                     (result.force_limited ? " (stopped at the force limit)" : "");
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace graspdb::sim
