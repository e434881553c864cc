// Pick execution in MuJoCo: the plan's TCP path drives the gripper body, the
// arm is checked kinematically, the truth judges the result.
#include "graspdb/sim/pick_execution.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "graspdb/schema/enum_names.h"
#include "graspdb/sim/motion_check.h"
#include "outcome.h"

namespace graspdb::sim {
namespace {

using detail::Centre;

// The part of the plan at time t after the grasp: a segment's name, or
// "hold" between the lift and the carry.
std::string PartAt(const std::vector<grasping::TimedPath>& segments, double t) {
  for (const grasping::TimedPath& s : segments)
    if (t >= s.start && t < s.start + s.duration()) return grasping::SegmentToString(s.segment);
  return "hold";
}

// Is a sphere of `radius` about p_W 2 cm clear of every present object's bounding sphere?
bool Clear(const Scene& scene, const Eigen::Vector3d& p_W, double radius) {
  for (const SceneObject& o : scene.objects())
    if (o.present && (Centre(o) - p_W).norm() < radius + o.model->bounding_radius + 0.02) return false;
  return true;
}

}  // namespace

bool ExecutionOptions::IsValid(std::string* error) const {
  if (!(lift_required > 0 && hold_required >= 0 && disturbance > 0 && squeeze >= 0 && squeeze < 0.05 &&
        release_settle >= 0 && arm_check_step > 0 && contact_gap >= 0 && hold_detect_margin >= 0 &&
        (!confirm_hold || hold_detect_margin < 2 * squeeze) && max_close_wait >= 0 && max_close_wait <= 10)) {
    *error =
        "execution options: lift, disturbance and arm check step must be positive, squeeze in [0, 0.05) m, "
        "hold_detect_margin in [0, 2 squeeze) to confirm holds, max_close_wait in [0, 10] s";
    return false;
  }
  return true;
}

ExecutionResult ExecutePick(Scene* scene, int target, const grasping::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                            const grasping::PickResult& pick, const ExecutionOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw SimError(error);
  if (!scene->has_gripper()) throw SimError("pick execution needs a scene with a gripper");
  if (target < 0 || size_t(target) >= scene->objects().size() || !scene->objects()[size_t(target)].present)
    throw SimError("pick execution: no object " + std::to_string(target) + " in the box");
  const grasping::TimedPath* lift = detail::FindSegment(pick.segments, grasping::Segment::kLift);
  const grasping::TimedPath* retreat = detail::FindSegment(pick.segments, grasping::Segment::kRetreat);
  if (!lift || !retreat || pick.gripper.size() < 3 || pick.gripper.back().command != grasping::GripperCommand::kOpen)
    throw SimError("pick execution needs a plan with lift and retreat segments and open/close/open commands");
  for (const grasping::TimedPath& s : pick.segments)
    if (s.joints.empty() || s.times.size() != s.joints.size()) throw SimError("a plan segment has no waypoints");

  ExecutionResult result;
  const double dt = scene->timestep();
  const grasping::TimedPath* approach = detail::FindSegment(pick.segments, grasping::Segment::kApproach);
  if (!approach) throw SimError("pick execution needs a plan with an approach segment");
  const double lift_end = lift->start + lift->duration();
  const double release = pick.gripper.back().t;
  double end = release + options.release_settle;
  double close = release, close_command = 0;
  for (const grasping::GripperEvent& e : pick.gripper)
    if (e.command == grasping::GripperCommand::kClose && e.t < close) {
      close = e.t;
      close_command = std::max(0.0, e.width - 2 * options.squeeze);
    }
  // The path the gripper follows: the plan, or after an unconfirmed hold
  // the approach backwards.
  std::vector<grasping::TimedPath> back_out;
  auto path_end = [&] { return back_out.empty() ? release : back_out.front().start + back_out.front().duration(); };
  auto joints_at = [&](double t) {
    return back_out.empty() ? grasping::JointsAt(pick.segments, std::min(t, release))
                            : grasping::JointsAt(back_out, std::clamp(t, back_out.front().start, path_end()));
  };
  // A sphere about the TCP that holds the whole gripper, jaws wide open.
  double gripper_radius = 0;
  for (const GripperBox& b : robot.gripper().CollisionBoxes(robot.gripper().max_opening))
    gripper_radius = std::max(gripper_radius, (b.center_G.cwiseAbs() + b.half_extents).norm());
  const std::vector<Eigen::Vector3d> start_centre = detail::Centres(*scene);
  const size_t t_index = size_t(target);
  const double start_z = Centre(scene->objects()[t_index]).z();

  ArmContactCheck arm(*scene, robot, X_WB, options.arm_check_step / 2);
  const grasping::JointVector q0 = pick.segments.front().joints.front();
  const bool simulated_arm = scene->has_arm();
  result.arm_simulated = simulated_arm;
  detail::TrackingStats tracking;
  if (simulated_arm) {
    scene->PutArm(q0);
    scene->TakeArmTorqueShare();
  } else {
    scene->MoveGripper(X_WB * robot.TcpPose(q0), true);
  }
  scene->CommandGripper(pick.gripper.front().width, true);
  size_t next_event = 1;
  double held_since = -1, last_held = -1;
  bool lift_measured = false;
  bool hold_checked = false;
  double opening_at_check = 0;
  // Simulated time t runs on; the plan's clock tau = t - waited stands
  // still while the arm waits at the grasp for the jaws to finish closing.
  double waited = 0;
  for (double t = 0; t - waited < end; t += dt) {
    const double tau = t - waited;
    const grasping::JointVector q = joints_at(tau);
    const Eigen::Isometry3d X_WG = X_WB * robot.TcpPose(q);
    for (; back_out.empty() && next_event < pick.gripper.size() && pick.gripper[next_event].t <= tau; ++next_event) {
      const grasping::GripperEvent& e = pick.gripper[next_event];
      scene->CommandGripper(e.command == grasping::GripperCommand::kClose ? close_command : e.width);
    }
    // A real cell lifts when the gripper reports its close done, and reads
    // its position then: stopped outside the command, the jaws hold something.
    bool wait_for_jaws = false;
    const bool jaws_hold = scene->GripperOpening() > close_command + options.hold_detect_margin;
    if (!hold_checked && back_out.empty() && tau >= lift->start) {
      wait_for_jaws = !scene->GripperAtRest() && waited < options.max_close_wait;
      if (!wait_for_jaws) {
        hold_checked = true;
        result.hold_confirmed = jaws_hold;
        opening_at_check = scene->GripperOpening();
        if (!jaws_hold && options.confirm_hold) {
          // Open, give the jaws time to, and leave the way the gripper came
          // (a path the plan and the check already cleared); the arm stands
          // at the approach's end meanwhile.
          scene->CommandGripper(pick.gripper.front().width);
          back_out.push_back(grasping::Reversed(*approach, tau + options.release_settle));
          end = path_end() + options.release_settle;
        }
      }
    }
    if (hold_checked && result.hold_confirmed && back_out.empty() && tau < release && !jaws_hold &&
        result.drop_reported_s < 0) {
      result.drop_reported_s = tau;
      result.drop_reported_in = PartAt(pick.segments, tau);
    }
    grasping::JointVector q_arm = q;  // where the arm is after this step
    if (simulated_arm) {
      // The joints' servos follow the motion; the whole world steps.
      const detail::ArmReference ref = detail::ReferenceAt(joints_at, tau, dt, wait_for_jaws);
      scene->CommandArm(ref.q, ref.qd, ref.qdd);
      scene->Step(dt);
      q_arm = scene->ArmJoints();
      const bool lagging = tracking.first_over_t >= 0;
      const bool worst = tracking.Add(robot, joints_at(wait_for_jaws ? tau : tau + dt), q_arm, tau);
      const std::string part = back_out.empty() ? PartAt(pick.segments, tau) : "back-out";
      if (worst) result.tracking_worst_in = part, result.tracking_worst_contact = scene->GripperContact(target);
      if (!lagging && tracking.first_over_t >= 0)
        result.tracking_lag_in = part, result.tracking_lag_contact = scene->GripperContact(target),
        result.tracking_lag_s = tau;
      result.arm_contact = scene->ArmLinkContact();
    } else if (tau < close && Clear(*scene, X_WG.translation(), gripper_radius)) {
      // On the way in, while the gripper is clear of every object, nothing
      // but the gripper moves: the settled pile is not stepped (a third of
      // the simulated time, about).
      scene->MoveGripper(X_WG, true);
    } else {
      scene->MoveGripper(X_WG);
      scene->Step(dt);
    }
    if (wait_for_jaws) waited += dt;
    const grasping::JointVector next = joints_at(t + dt - waited);
    const grasping::JointVector q_arm_next = simulated_arm ? grasping::JointVector(q_arm + (next - q)) : next;
    // The arm, where it is, against the true geometry, grown by half of
    // arm_check_step, whenever the next step could take some arm point more
    // than arm_check_step from where it was last checked: the simulated
    // arm's contacts cover the box, the table and the objects; this also
    // covers what is not physical (objects put down, the cell's obstacles).
    if (result.arm_contact.empty()) result.arm_contact = arm.ContactAlong(q_arm, q_arm_next);
    if (!result.arm_contact.empty()) {
      result.status = ExecutionStatus::kArmTouched;
      result.message = "the arm touched the scene (" + result.arm_contact + ") at t = " + std::to_string(t) + " s";
      break;
    }
    if (tau >= lift_end - dt / 2 && !lift_measured && back_out.empty()) {
      lift_measured = true;
      result.lifted = Centre(scene->objects()[t_index]).z() - start_z;
    }
    if (tau >= lift_end && tau < release && back_out.empty()) {
      // Held while both fingers touch it; MuJoCo's contact set flickers for
      // single steps on curved surfaces, so a gap shorter than
      // options.contact_gap does not count as letting go.
      const auto [left, right] = scene->FingerContacts(t_index);
      if (left && right) {
        if (held_since < 0) held_since = tau;
        last_held = tau;
        result.held_s = std::max(result.held_s, tau + dt - held_since);
      } else if (tau - last_held > options.contact_gap) {
        held_since = -1;
      }
    }
    result.simulated_s = t + dt;
  }
  if (simulated_arm) {
    result.tracking_joint_max = tracking.joint_max;
    result.tracking_tcp_max = tracking.tcp_max;
    result.tracking_tcp_rms = tracking.tcp_rms();
    result.tracking_worst_s = tracking.worst_t;
    result.arm_torque_share = scene->TakeArmTorqueShare();
  }
  scene->CommandGripper(pick.gripper.back().width);
  scene->ParkGripper();
  scene->Settle();
  result.simulated_s += scene->last_settle().simulated_seconds;

  // What the truth says: what is outside the box leaves the scene.
  detail::TakeOutWhatLeftTheBox(scene, t_index, start_centre, options.disturbance, &result.removed, &result.disturbed);
  result.carried_out = std::find(result.removed.begin(), result.removed.end(), t_index) != result.removed.end();
  if (result.status == ExecutionStatus::kHeld) {
    if (!back_out.empty()) {
      result.status = ExecutionStatus::kNotConfirmed;
      result.message = "the jaws reported no hold after closing (at " + std::to_string(opening_at_check) +
                       " m, commanded " + std::to_string(close_command) + " m): opened and backed out";
    } else if (result.lifted < options.lift_required - 1e-3) {
      result.status = ExecutionStatus::kNotLifted;
      result.message = "the object rose " + std::to_string(result.lifted) + " m, not " +
                       std::to_string(options.lift_required) + " m";
    } else if (result.held_s < options.hold_required - 2 * dt) {
      result.status = ExecutionStatus::kNotHeld;
      result.message = "the object was held " + std::to_string(result.held_s) + " s, not " +
                       std::to_string(options.hold_required) + " s";
    } else if (!result.carried_out) {
      result.status = ExecutionStatus::kNotCarriedOut;
      result.message = "the object did not end outside the box";
    }
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace graspdb::sim
