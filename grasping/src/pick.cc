// One pick (DESIGN.md §1 Grasping), as a list of stages of increasing cost:
// every grasp placed on every recognised object, from below dropped, the
// gripper against the height map and the box, collision-free IK, the
// approach's segments (the one most likely to fail first), the lift and the
// carry; then the gripper's commands on the plan's clock.
#include "graspdb/grasping/pick.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include "graspdb/primitives/parallel.h"
#include "graspdb/schema/enum_names.h"
#include "graspdb/schema/stopwatch.h"

namespace graspdb::grasping {

using primitives::OrientedBox;
using recognition::RecognizedObject;

namespace {

// X_OO' of the copies of a grasp that the artifact's symmetries allow: each
// discrete symmetry once, and even turns about each continuous axis.
// The object's symmetric poses, the identity first: each listed discrete
// symmetry once (the artifact lists every non-identity element of the
// group, FORMAT.md "SYMM"), and `continuous_copies` even turns about each
// continuous axis.
std::vector<Eigen::Isometry3d> SymmetricVariants(const schema::ArtifactView& model, int continuous_copies) {
  std::vector<Eigen::Isometry3d> variants = {Eigen::Isometry3d::Identity()};
  for (const Symmetry& s : model.symmetries) {
    if (s.kind == SymmetryKind::kDiscreteRotation) {
      variants.push_back(s.Transform());
    } else {
      for (int k = 1; k < continuous_copies; ++k) variants.push_back(s.Transform(k * (2 * M_PI / continuous_copies)));
    }
  }
  return variants;
}

// How many candidates PlaceCandidates would build, counted before it does.
uint64_t CountCandidates(const PickRequest& request) {
  uint64_t count = 0;
  for (size_t o = 0; o < request.recognition->objects.size(); ++o) {
    if (request.only_object && *request.only_object != o) continue;
    const RecognizedObject& object = request.recognition->objects[o];
    const schema::ArtifactView& model = request.databases[object.database]->artifact();
    // The same poses PlaceCandidates uses: at most a few hundred transforms.
    const size_t poses = SymmetricVariants(model, request.options.continuous_symmetry_copies).size();
    count += uint64_t(model.grasps.size()) * poses;
  }
  return count;
}

// The held object, seen from the gripper: the bounding box of its surface
// samples in G (grown by `margin`), and the lowest point of object and box in W.
struct HeldObject {
  double lowest_z_W = 0;
  GripperBox box_G;
};

HeldObject DescribeHeld(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_WG,
                        double margin) {
  HeldObject held;
  held.lowest_z_W = std::numeric_limits<double>::infinity();
  const Eigen::Isometry3d X_GO = X_WG.inverse() * X_WO;
  Eigen::AlignedBox3d bounds_G;
  for (std::size_t i = 0; i < model.surface.size(); ++i) {
    const Eigen::Vector3d p_O = model.surface[i].position.cast<double>();
    held.lowest_z_W = std::min(held.lowest_z_W, (X_WO * p_O).z());
    bounds_G.extend(X_GO * p_O);
  }
  held.box_G.center_G = bounds_G.center();
  held.box_G.half_extents = bounds_G.sizes() / 2 + Eigen::Vector3d::Constant(margin);
  // The planner checks the box, not the samples: its lowest corner is what
  // must clear the rim and the table (lower than the object when the grasp
  // is tilted).
  for (int corner = 0; corner < 8; ++corner) {
    Eigen::Vector3d p_G = held.box_G.center_G;
    for (int k = 0; k < 3; ++k) p_G[k] += (corner >> k & 1 ? 1 : -1) * held.box_G.half_extents[k];
    held.lowest_z_W = std::min(held.lowest_z_W, (X_WG * p_G).z());
  }
  return held;
}

// The lift and the carry that follow a grasp, or the segment that failed.
struct CarryOutcome {
  bool ok = false;
  Segment failed = Segment::kLift;
  std::string message;
  TimedPath lift, retreat;
  JointVector q_lift, q_place;
};

// Concatenates `b` after `a` (b's first waypoint is a's last).
std::vector<JointVector> Joined(std::vector<JointVector> a, const std::vector<JointVector>& b) {
  a.insert(a.end(), b.begin() + 1, b.end());
  return a;
}

// The planning of the segments that carry the object (the lift, the
// retreat): their motion under TimingOptions::holding_acceleration_share of
// the acceleration limits.
PlanningOptions HoldingPlanning(PlanningOptions planning) {
  planning.timing.trajectory.acceleration_share *= planning.timing.holding_acceleration_share;
  return planning;
}

// The lift: the jaws closed on the object, which is not in the map and
// rides in them (CollisionWorld::LetHeldObjectLeaveItsRest: it may brush the
// pile it leaves, not a wall, the table or an obstacle it did not rest on).
// Straight up; or, when a tilted gripper would scrape a neighbour that way,
// first back out along the approach (the way it came in) to the pre-grasp,
// then up, by the same total rise. Sets X_WLift to where the TCP ends.
bool PlanLift(const RobotModel& lifting, const GraspCandidate& c, const JointVector& q_grasp, double rise,
              const TargetScene& scene, const PickWorld& world, const PickOptions& options, CarryOutcome* out,
              Eigen::Isometry3d* X_WLift) {
  const Eigen::Isometry3d X_BW = world.X_WB.inverse();
  CollisionWorld lift_world = scene.World(&lifting, world, options.collision_margin);
  lift_world.LetHeldObjectLeaveItsRest(q_grasp);
  const PlanningOptions holding = HoldingPlanning(options.planning);
  ReachPlanner planner(&lift_world, holding);
  *X_WLift = Eigen::Translation3d(0, 0, rise) * c.X_WG;
  SegmentOutcome straight = planner.PlanLine(Segment::kLift, q_grasp, X_BW * *X_WLift, options.ik);
  if (straight) {
    out->lift = std::move(straight.path);
    return true;
  }
  const SegmentOutcome back = planner.PlanLine(Segment::kLift, q_grasp, X_BW * c.X_WPre, options.ik);
  if (!back) return out->message = "lift: " + straight.message + "; backing out: " + back.message, false;
  const double rest = rise - (c.X_WPre.translation().z() - c.X_WG.translation().z());
  *X_WLift = Eigen::Translation3d(0, 0, std::max(0.0, rest)) * c.X_WPre;
  const SegmentOutcome up = planner.PlanLine(Segment::kLift, back.path.joints.back(), X_BW * *X_WLift, options.ik);
  if (!up) return out->message = "lift: " + straight.message + "; up from the pre-grasp: " + up.message, false;
  out->lift.segment = Segment::kLift;
  out->lift.joints = Joined(back.path.joints, up.path.joints);
  // Each line's motion was checked, not its polyline: the joined motion is
  // checked where it goes.
  if (!TimeParameterize(lifting, &out->lift, holding.timing, holding.timing.line_max_deviation,
                        [&](const std::vector<JointVector>& q) { return planner.PathValid(q, true); },
                        PolylineCheck::kLeftToTiming))
    return out->message = "lift: " + straight.message + "; backing out and up: in collision", false;
  return true;
}

// The places to try, in order: the world's, then its further ones.
std::vector<Eigen::Vector3d> Places(const PickWorld& world) {
  std::vector<Eigen::Vector3d> places = {world.place_W};
  places.insert(places.end(), world.more_places_W.begin(), world.more_places_W.end());
  return places;
}

// The TCP pose that puts the held object down at place_W turned by yaw about
// the vertical: its box's lowest corner place_clearance above the table,
// beyond the margin, and its centre over the place, not the TCP (a grasp on
// one end of a tee holds its centre 5 cm off, which put it onto what lay
// beside the place: issue 14, 3 of 7 tee boxes ended there).
Eigen::Isometry3d PutDownPose(const HeldObject& held, const GraspCandidate& c, const Eigen::Isometry3d& X_WLift,
                              const Eigen::Vector3d& place_W, double yaw, const PickOptions& options) {
  Eigen::Isometry3d X_WDown = X_WLift;
  X_WDown.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * X_WLift.linear();
  X_WDown.translation() = place_W + Eigen::Vector3d(0, 0,
                                                    c.X_WG.translation().z() - held.lowest_z_W +
                                                        options.place_clearance + options.collision_margin);
  X_WDown.translation().head<2>() += place_W.head<2>() - (X_WDown * held.box_G.center_G).head<2>();
  return X_WDown;
}

// The carry: at the lift's height to above a place, then straight down onto
// the table, the object's box riding in the jaws. Every turn
// (PickOptions::place_turns) at the world's place is tried, then at each
// further place. Per try the cheap tests come first: IK above, then
// collision-free IK at the bottom from there (where a neighbour put down
// before, or a wall under a link, blocks most places), and only then the
// OMPL carry and the straight line down.
bool PlanRetreat(const RobotModel& carrying, const HeldObject& held, const GraspCandidate& c,
                 const Eigen::Isometry3d& X_WLift, const TargetScene& scene, const PickWorld& world,
                 const PickOptions& options, Clock::time_point deadline, CarryOutcome* out) {
  const Eigen::Isometry3d X_BW = world.X_WB.inverse();
  const CollisionWorld carry_world = scene.World(&carrying, world, options.collision_margin);
  if (carry_world.RobotCollides(out->q_lift, false)) return out->message = "the lifted object touches something", false;
  auto free = [&](const JointVector& q) { return !carry_world.RobotCollides(q, false); };
  const PlanningOptions holding = HoldingPlanning(options.planning);
  // The carry and the line down are timed once, joined (below): planned
  // with the previous timing, so that neither is integrated and checked
  // again on its own first.
  ReachPlanner planner(&carry_world, holding.WithPreviousTiming());
  SegmentOutcome carry, down;
  bool found = false;
  std::string message = "retreat: no collision-free IK above the place";
  const std::vector<Eigen::Vector3d> places = Places(world);
  for (size_t i = 0; i < places.size() && !found; ++i)
    for (const double yaw : options.place_turns) {
      if (Clock::now() > deadline) return out->message = "retreat: the deadline passed", false;
      const Eigen::Isometry3d X_WDown = PutDownPose(held, c, X_WLift, places[i], yaw, options);
      Eigen::Isometry3d X_WAbove = X_WDown;
      X_WAbove.translation().z() = std::max(X_WDown.translation().z(), X_WLift.translation().z());
      const IkResult above = SolveIkFromSeeds(carrying, X_BW * X_WAbove, {out->q_lift, world.q_start}, options.ik, free);
      if (!above) continue;
      if (!SolveIkFromSeeds(carrying, X_BW * X_WDown, {above.q}, options.ik, free)) {
        message = "retreat: no collision-free IK down on the table";
        continue;
      }
      carry = planner.PlanJoint(Segment::kRetreat, out->q_lift, above.q, deadline);
      if (!carry) {
        message = "retreat: " + carry.message;
        continue;
      }
      down = planner.PlanLine(Segment::kRetreat, above.q, X_BW * X_WDown, options.ik);
      if (down) {
        found = true;
        break;
      }
      message = "retreat, down onto the table: " + down.message;
    }
  // (A default SegmentOutcome says ok: without this flag a place where no
  // turn had IK went on with two empty paths.)
  if (!found) {
    if (places.size() > 1) message += " (at every one of " + std::to_string(places.size()) + " places)";
    return out->message = message, false;
  }
  out->retreat.segment = Segment::kRetreat;
  out->retreat.joints = Joined(carry.path.joints, down.path.joints);
  // Checked as the carry was (the held object may touch nothing), which is
  // stricter than the line down; where that refuses the blends, the motion
  // stops at every waypoint of the two checked paths.
  TimeParameterize(carrying, &out->retreat, holding.timing, holding.timing.max_deviation,
                   [&](const std::vector<JointVector>& q) { return planner.PathValid(q, false); });
  out->q_place = out->retreat.joints.back();
  return true;
}

// Stage 5: lift, hold and carry. The object is lifted straight up until its
// lowest point clears the rim and the pile, then carried to the place.
CarryOutcome PlanCarry(const RobotModel& arm, const Gripper& gripper, const GraspCandidate& c,
                       const RecognizedObject& object, const schema::ArtifactView& model, const JointVector& q_grasp,
                       const TargetScene& scene, const PickWorld& world, const PickOptions& options,
                       Clock::time_point deadline) {
  CarryOutcome out;
  const HeldObject held = DescribeHeld(model, object.X_WO, c.X_WG, options.collision_margin);
  // The pile's top: the map, and the neighbours' tops (their points went
  // into the map lowered).
  const double top = std::max({world.box.wall_height, scene.map.max_height(), scene.neighbours_top});
  const double rise = std::max(options.lift_height, top + options.carry_clearance - held.lowest_z_W);
  // From the grasp on the object rides in the jaws: its box is a body of
  // the robot in the lift (leaving its rest) and in the carry.
  RobotModel carrying = arm;
  carrying.AttachGripper(gripper, c.width, {held.box_G});
  Eigen::Isometry3d X_WLift;
  if (!PlanLift(carrying, c, q_grasp, rise, scene, world, options, &out, &X_WLift)) return out;
  out.q_lift = out.lift.joints.back();
  out.failed = Segment::kRetreat;
  if (!PlanRetreat(carrying, held, c, X_WLift, scene, world, options, deadline, &out)) return out;
  out.ok = true;
  return out;
}

// Puts the segments on one clock with the gripper's commands between them:
// open on the way in, close at the grasp, wait, lift, hold, carry, let go.
void ScheduleGripper(const GraspCandidate& c, const PickOptions& options, std::vector<TimedPath>* segments,
                     std::vector<GripperEvent>* events) {
  double t = 0;
  events->push_back({0.0, GripperCommand::kOpen, c.opening});
  for (TimedPath& s : *segments) {
    if (s.segment == Segment::kLift) t += options.gripper_dwell;  // the jaws close and the force builds
    if (s.segment == Segment::kRetreat) {
      // Hold at the top until the object has been held min_hold_time by the
      // time it is let go.
      const double lift_end = t;
      t = std::max(t, lift_end + options.min_hold_time - s.duration());
    }
    s.start = t;
    t += s.duration();
    if (s.segment == Segment::kApproach) events->push_back({t, GripperCommand::kClose, c.width});
  }
  events->push_back({t, GripperCommand::kOpen, c.opening});
}

}  // namespace

std::optional<Eigen::Isometry3d> BlockedLift(const CollisionWorld& closed, const GraspCandidate& c,
                                             const PickOptions& options) {
  constexpr double kStep = 0.01;  // m between tested poses
  // From the grasp itself: the jaws closed there stand where the open ones
  // did not (between them and the object), and both ways start there.
  if (closed.GripperCollides(c.X_WG, false)) return c.X_WG;
  std::optional<Eigen::Isometry3d> up_blocked;
  for (double h = kStep; h <= options.lift_height + 1e-9 && !up_blocked; h += kStep) {
    const Eigen::Isometry3d X_WUp = Eigen::Translation3d(0, 0, h) * c.X_WG;
    if (closed.GripperCollides(X_WUp, false)) up_blocked = X_WUp;
  }
  if (!up_blocked) return std::nullopt;
  const Eigen::Vector3d back = c.X_WPre.translation() - c.X_WG.translation();
  const int steps = std::max(1, int(std::ceil(back.norm() / kStep)));
  for (int k = 1; k <= steps; ++k) {
    Eigen::Isometry3d X_WBack = c.X_WG;
    X_WBack.translation() += back * (double(k) / steps);
    if (closed.GripperCollides(X_WBack, false)) return up_blocked;
  }
  return std::nullopt;
}

std::vector<OrientedBox> PickWorld::Solids() const {
  std::vector<OrientedBox> solids = box.Solids();
  solids.insert(solids.end(), obstacles_W.begin(), obstacles_W.end());
  return solids;
}

std::vector<OrientedBox> ArmObstacles(const RobotModel& robot, const Eigen::Isometry3d& X_WB, const JointVector& q) {
  std::vector<Eigen::Isometry3d> X_BL;
  robot.BodyPoses(q, &X_BL);
  std::vector<OrientedBox> boxes;
  for (size_t i = 0; i < robot.bodies().size(); ++i)
    for (const CollisionShape& shape : robot.bodies()[i].shapes) {
      OrientedBox b;
      b.X_WB = X_WB * X_BL[i] * shape.X_LS;
      switch (shape.type) {  // the box enclosing the shape (a cylinder along its z)
        case CollisionShape::Type::kSphere:
          b.half_extents = Eigen::Vector3d::Constant(shape.size.x());
          break;
        case CollisionShape::Type::kCylinder:
          b.half_extents = Eigen::Vector3d(shape.size.x(), shape.size.x(), shape.size.y() / 2);
          break;
        case CollisionShape::Type::kBox:
          b.half_extents = shape.size / 2;
          break;
        case CollisionShape::Type::kConvex:
          b.X_WB = b.X_WB * Eigen::Translation3d(shape.hull_center_S);
          b.half_extents = shape.size / 2;
          break;
      }
      boxes.push_back(b);
    }
  return boxes;
}

bool PickWorld::IsValid(const RobotModel& robot, std::string* error) const {
  if (!box.IsValid(error)) return false;
  if (q_start.size() != robot.dof()) {
    *error = "start configuration has " + std::to_string(q_start.size()) + " joints, the robot " +
             std::to_string(robot.dof());
    return false;
  }
  if (!robot.WithinLimits(q_start)) {
    *error = "start configuration is outside the robot's joint limits";
    return false;
  }
  if (!X_WB.matrix().allFinite() || !(over_box_height > box.wall_height)) {
    *error = "world needs a finite robot base pose and over_box_height above the walls";
    return false;
  }
  const Eigen::AlignedBox2d outer(box.InnerXY().min() - Eigen::Vector2d::Constant(box.wall_thickness),
                                  box.InnerXY().max() + Eigen::Vector2d::Constant(box.wall_thickness));
  auto outside = [&](const Eigen::Vector3d& p) { return p.allFinite() && !outer.contains(p.head<2>()); };
  // An arm's further places: at most kMaxPlaces with its place, each outside the box.
  auto further_places_valid = [&](const std::vector<Eigen::Vector3d>& places, const std::string& whose) {
    if (places.size() + 1 > size_t(kMaxPlaces)) {
      *error = "at most " + std::to_string(kMaxPlaces) + " places (place and more places) per arm";
      return false;
    }
    if (std::all_of(places.begin(), places.end(), outside)) return true;
    *error = "every further place" + whose + " must lie outside the box";
    return false;
  };
  if (!outside(place_W)) {
    *error = "the place (where picked objects are put down) must lie outside the box";
    return false;
  }
  if (!further_places_valid(more_places_W, "")) return false;
  if (second_arm) {
    if (second_arm->q_start.size() != robot.dof() || !robot.WithinLimits(second_arm->q_start) ||
        !second_arm->X_WB.matrix().allFinite()) {
      *error = "the second arm needs a finite base pose and a start configuration within the robot's limits";
      return false;
    }
    if (second_arm->place_W && !outside(*second_arm->place_W)) {
      *error = "the second arm's place must lie outside the box";
      return false;
    }
    if (!further_places_valid(second_arm->more_places_W, " of the second arm")) return false;
  }
  return true;
}

PickWorld DefaultPickWorld(int dof) {
  PickWorld w;
  // Beside the middle of the box's long side, the base's +x facing the box.
  w.X_WB.translation() = Eigen::Vector3d(0.0, -0.62, 0.0);
  w.X_WB.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  w.q_start = JointVector::Zero(dof);
  if (dof == 7) w.q_start << 0.0, -0.2, 0.0, -1.6, 0.0, 1.3, 0.0;
  // On the table beside the box's +x end, within the arm's reach.
  w.place_W = Eigen::Vector3d(0.5, -0.35, -w.box.floor_thickness);
  return w;
}

bool PickOptions::IsValid(std::string* error) const {
  if (!height_map.IsValid(error) || !ik.IsValid(error) || !planning.IsValid(error)) return false;
  if (!(max_approach_angle > 0 && max_approach_angle <= M_PI) || !(collision_margin >= 0 && collision_margin < 0.1) ||
      !(own_point_distance >= 0 && own_point_distance < 0.1) ||
      !(box_point_distance >= 0 && box_point_distance < 0.05) || !(max_grasp_retreat >= 0 && max_grasp_retreat < 0.1) ||
      !(grasp_retreat_step > 0) || !(pad_contact_margin >= 0) || continuous_symmetry_copies < 1 ||
      continuous_symmetry_copies > 36 || max_candidates < 1 || max_planned < 1 ||
      !(lift_height >= 0.1 && lift_height < 1.0) || !(carry_clearance >= 0 && carry_clearance < 0.5) ||
      !(place_clearance >= 0 && place_clearance < 0.2) || place_turns.empty() ||
      !(gripper_dwell >= 0 && gripper_dwell < 10) || !(min_hold_time >= 0 && min_hold_time < 60) ||
      !(max_seconds > 0 && max_seconds <= 3600) || threads < 0 || threads > 256) {
    *error =
        "pick options need max_approach_angle in (0, pi], collision_margin and own_point_distance in [0, 0.1) m, "
        "a positive grasp_retreat_step, continuous_symmetry_copies in [1, 36], max_candidates and max_planned >= 1, "
        "lift_height in [0.1, 1) m, "
        "at least one place turn, gripper_dwell and min_hold_time >= 0 s, max_seconds in (0, 3600] s, "
        "threads in [0, 256]";
    return false;
  }
  return true;
}

void WorldPoints(const recognition::ScanCloud& scan, std::vector<Eigen::Vector3f>* points_W) {
  points_W->resize(scan.points_C.size());
  const Eigen::Isometry3f X_WC = scan.X_WC.cast<float>();
  for (size_t i = 0; i < scan.points_C.size(); ++i) {
    const Eigen::Vector3f& p = scan.points_C[i];
    (*points_W)[i] = p.allFinite() ? Eigen::Vector3f(X_WC * p) : p;
  }
}

void MarkOwnPoints(const std::vector<Eigen::Vector3f>& points_W, const RecognizedObject& object,
                   const recognition::Database& database, const PickWorld& world, const PickOptions& options,
                   std::vector<char>* own_scratch) {
  const DistanceGridView& grid = database.artifact().distance_grid;
  const Eigen::Isometry3d X_OW = object.X_WO.inverse();
  std::vector<char>& own = *own_scratch;
  own.assign(points_W.size(), 0);
  for (int i : object.support)
    if (i >= 0 && size_t(i) < own.size()) own[i] = 1;
  // Edge pixels and noise that recognition did not assign to the object are
  // still its own; only points near its grid need the distance test.
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(options.own_point_distance);
  const Eigen::AlignedBox3d near_grid(
      grid.origin - pad, grid.origin + grid.voxel * (grid.dims - Eigen::Vector3i::Ones()).cast<double>() + pad);
  for (size_t i = 0; i < points_W.size(); ++i) {
    if (own[i] || !points_W[i].allFinite()) continue;
    const Eigen::Vector3d p_O = X_OW * points_W[i].cast<double>();
    if (near_grid.contains(p_O) && grid.SignedDistance(p_O) < options.own_point_distance) own[i] = 1;
  }
  // Points on the box (its floor, walls and rim, seen with sensor noise) are
  // the box's: it is checked as exact geometry. Without this the Kinect's
  // shadows along the rim would be filled to the walls' height.
  const double band = options.box_point_distance;
  std::vector<Eigen::AlignedBox3d> box_zones;  // the box's solids (axis-aligned) grown by the band
  for (const OrientedBox& s : world.box.Solids()) {
    const Eigen::Vector3d reach = s.X_WB.linear().cwiseAbs() * s.half_extents + Eigen::Vector3d::Constant(band);
    box_zones.emplace_back(s.X_WB.translation() - reach, s.X_WB.translation() + reach);
  }
  for (size_t i = 0; i < points_W.size(); ++i) {
    if (own[i] || !points_W[i].allFinite()) continue;
    const Eigen::Vector3d p = points_W[i].cast<double>();
    for (const Eigen::AlignedBox3d& zone : box_zones)
      if (zone.contains(p)) {
        own[i] = 1;
        break;
      }
  }
}

HeightMap TargetHeightMap(const std::vector<Eigen::Vector3f>& points_W, const RecognizedObject& object,
                          const recognition::Database& database, const PickWorld& world, const PickOptions& options,
                          std::vector<char>* own_scratch) {
  MarkOwnPoints(points_W, object, database, world, options, own_scratch);
  return HeightMap::Build(points_W, *own_scratch, object.X_WO.translation().head<2>(), world.box.InnerXY(),
                          options.height_map);
}

CollisionWorld TargetScene::World(const RobotModel* robot, const PickWorld& world, double margin) const {
  CollisionWorld check(robot, world.X_WB, &map, world.Solids(), margin);
  check.AddNeighbours(neighbours);
  return check;
}

namespace {

// The smallest bounding-box extent of the thinnest loaded model (m): no
// object of the catalogue hides in a gap thinner than this.
double ThinnestModel(const std::vector<const recognition::Database*>& databases) {
  double thinnest = std::numeric_limits<double>::infinity();
  for (const recognition::Database* db : databases) {
    if (!db) continue;
    Eigen::AlignedBox3d bounds;
    const auto& surface = db->artifact().surface;
    for (size_t i = 0; i < surface.size(); ++i) bounds.extend(surface[i].position.cast<double>());
    if (!bounds.isEmpty()) thinnest = std::min(thinnest, bounds.sizes().minCoeff());
  }
  return std::isfinite(thinnest) ? thinnest : 0.0;
}

}  // namespace

NeighbourShadows ComputeNeighbourShadows(const std::vector<Eigen::Vector3f>& points_W, const PickRequest& request) {
  const PickOptions& options = request.options;
  const std::vector<RecognizedObject>& objects = request.recognition->objects;
  NeighbourShadows shadows;
  shadows.owner.assign(points_W.size(), -1);
  shadows.under_z.assign(points_W.size(), 0.0f);
  for (size_t n = 0; n < objects.size(); ++n) {
    const DistanceGridView& grid = request.databases[objects[n].database]->artifact().distance_grid;
    if (!grid.values || grid.dims.minCoeff() <= 0) continue;
    const PlacedGrid placed = PlacedGrid::At(grid, objects[n].X_WO);
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(options.collision_margin);
    const Eigen::AlignedBox3d near_grid(
        grid.origin - pad, grid.origin + grid.voxel * (grid.dims - Eigen::Vector3i::Ones()).cast<double>() + pad);
    const double depth_limit = grid.voxel * grid.dims.cast<double>().norm();  // no body is thicker than its grid
    // The grid box's bounds in W: most points fail this before a transform.
    const Eigen::Vector3d reach = placed.bounds_W.X_WB.linear().cwiseAbs() * placed.bounds_W.half_extents + pad;
    const Eigen::AlignedBox3f near_W((placed.bounds_W.X_WB.translation() - reach).cast<float>(),
                                     (placed.bounds_W.X_WB.translation() + reach).cast<float>());
    for (size_t i = 0; i < points_W.size(); ++i) {
      if (shadows.owner[i] >= 0 || !near_W.contains(points_W[i])) continue;  // NaN is never contained
      const Eigen::Vector3d p_W = points_W[i].cast<double>();
      if (!near_grid.contains(placed.X_OW * p_W)) continue;
      // Only points near the surface: one deep inside a neighbour is not
      // explained by it (a mis-posed neighbour, or something else there).
      const double d0 = DistanceLowerBound(placed, p_W);
      if (!(std::abs(d0) < options.collision_margin)) continue;
      // Down to the surface (a point up to the margin above it), then
      // through the body to its underside: each step by the distance to the
      // surface (no closer crossing is skipped), at least half a voxel.
      Eigen::Vector3d under = p_W;
      const double step = 0.5 * grid.voxel;
      for (double d = d0; d > 0 && p_W.z() - under.z() < options.collision_margin + grid.voxel;
           d = DistanceLowerBound(placed, under))
        under.z() -= std::max(d, step);
      under.z() -= step;
      for (double d = DistanceLowerBound(placed, under); d <= 0 && p_W.z() - under.z() < depth_limit;
           d = DistanceLowerBound(placed, under))
        under.z() -= std::max(-d, step);
      shadows.owner[i] = int(n);
      shadows.under_z[i] = float(under.z());
    }
  }
  return shadows;
}

TargetScene BuildTargetScene(const std::vector<Eigen::Vector3f>& points_W, const PickRequest& request, size_t target,
                             const PickWorld& world, PickWorkspace* workspace, const NeighbourShadows* shadows) {
  const PickOptions& options = request.options;
  const std::vector<RecognizedObject>& objects = request.recognition->objects;
  const RecognizedObject& object = objects[target];
  TargetScene scene;
  std::vector<char>& own = workspace->own;
  MarkOwnPoints(points_W, object, *request.databases[object.database], world, options, &own);
  if (!options.exact_neighbours) {
    scene.map =
        HeightMap::Build(points_W, own, object.X_WO.translation().head<2>(), world.box.InnerXY(), options.height_map);
    return scene;
  }
  for (size_t n = 0; n < objects.size(); ++n) {
    const DistanceGridView& grid = request.databases[objects[n].database]->artifact().distance_grid;
    if (n != target && grid.values && grid.dims.minCoeff() > 0)
      scene.neighbours.push_back(PlacedGrid::At(grid, objects[n].X_WO));
  }
  // Each neighbour's points (within the margin of its surface: the gripper
  // never comes closer to it than that) are the neighbour, which is exact;
  // in the map each occupies only the unseen space behind the neighbour's
  // body: from where its column leaves the body downwards, shadow_depth
  // deep. Every other point (not the target's) occupies the unseen space
  // behind it as deep, or its column to the floor
  // (PickOptions::unexplained_to_floor).
  NeighbourShadows computed;
  if (!shadows) computed = ComputeNeighbourShadows(points_W, request), shadows = &computed;
  scene.shadow_depth = ThinnestModel(request.databases);
  std::vector<float>& tops = workspace->tops_W;
  std::vector<float>& bottoms = workspace->bottoms_W;
  std::vector<char>& neighbour = workspace->neighbour;
  tops.assign(points_W.size(), HeightMap::kFree);
  bottoms.assign(points_W.size(), HeightMap::kFree);
  neighbour.assign(points_W.size(), 0);
  for (size_t i = 0; i < points_W.size(); ++i) {
    const int owner = shadows->owner[i];
    if (own[i] || (owner >= 0 && size_t(owner) == target)) continue;
    if (owner < 0) {  // unexplained
      if (!options.unexplained_to_floor) bottoms[i] = float(double(points_W[i].z()) - scene.shadow_depth);
      continue;
    }
    neighbour[i] = 1;
    scene.neighbours_top = std::max(scene.neighbours_top, double(points_W[i].z()));
    tops[i] = shadows->under_z[i];
    bottoms[i] = float(double(shadows->under_z[i]) - scene.shadow_depth);
  }
  scene.map = HeightMap::Build(points_W, own, object.X_WO.translation().head<2>(), world.box.InnerXY(),
                               options.height_map, &bottoms, &tops);
  return scene;
}

namespace {

// `result` with a failure status and message, its total time since `start`.
PickResult Failed(PickResult* result, PickStatus status, std::string message, Clock::time_point start) {
  result->status = status;
  result->message = std::move(message);
  result->timings.total_s = SecondsSince(start);
  return *result;
}

// Stage 1: every grasp of every object, placed in W (with its symmetric
// copies); those from below marked.
std::vector<GraspCandidate> PlaceCandidates(const PickRequest& request) {
  const recognition::RecognitionResult& recognition = *request.recognition;
  const PickOptions& options = request.options;
  std::vector<GraspCandidate> candidates;
  for (size_t o = 0; o < recognition.objects.size(); ++o) {
    if (Clock::now() > request.deadline) break;  // the caller's loop sees it and says so
    if (request.only_object && *request.only_object != o) continue;
    const RecognizedObject& object = recognition.objects[o];
    const schema::ArtifactView& model = request.databases[object.database]->artifact();
    const std::vector<Eigen::Isometry3d> variants = SymmetricVariants(model, options.continuous_symmetry_copies);
    for (size_t g = 0; g < model.grasps.size(); ++g)
      for (size_t v = 0; v < variants.size(); ++v) {
        GraspCandidate c;
        c.object = o;
        c.grasp = g;
        c.variant = int(v);
        c.X_WG = object.X_WO * variants[v] * model.grasps[g].X_OG;
        c.X_WPre = object.X_WO * variants[v] * model.grasps[g].X_OPre;
        c.width = model.grasps[g].width;
        c.score = model.grasps[g].score;
        c.object_rank = object.rank;
        const double down = -c.X_WG.linear().col(2).z();  // cosine between approach and -z
        if (down < std::cos(options.max_approach_angle)) c.removed_by = PickStage::kFromBelow;
        candidates.push_back(c);
      }
  }
  return candidates;
}

// How far past the line where the pads meet a round primitive (a
// cylinder's side, a sphere) the fingertips reach in the stored grasp,
// along its approach (m). A grasp backed off by more no longer closes
// across the widest line: the fingertips press on the far side of it and
// squeeze the object out of the jaws (a lying can in physics, issue 14).
// Empty for the kinds whose contact runs along the approach (cylinder
// ends, plane pairs), where backing off only shortens the contact.
std::optional<double> RoundContactDepth(const schema::ArtifactView& model, const Grasp& g) {
  if (g.primitive >= model.primitives.size()) return std::nullopt;
  const Primitive& p = model.primitives[g.primitive];
  const Eigen::Vector3d tcp = g.X_OG.translation();
  const Eigen::Vector3d x = g.X_OG.linear().col(0), z = g.X_OG.linear().col(2);
  if (g.kind == GraspKind::kSphere) return (tcp - p.position).dot(z);
  if (g.kind != GraspKind::kCylinderSide) return std::nullopt;
  // The pads lie in G's x-z plane and meet the side along a line parallel
  // to the axis (tilted across the pads for a tilted grasp): its point
  // level with the TCP across the pad's width.
  const double across = p.direction.dot(x);
  if (std::abs(across) < 1e-6) return std::nullopt;
  const Eigen::Vector3d on_line = p.position + ((tcp - p.position).dot(x) / across) * p.direction;
  return (tcp - on_line).dot(z);
}

// Candidates not from below, by object rank, then grasp score, then the
// artifact's order.
std::vector<size_t> RankCandidates(const std::vector<GraspCandidate>& candidates) {
  std::vector<size_t> order;
  for (size_t i = 0; i < candidates.size(); ++i)
    if (candidates[i].removed_by != PickStage::kFromBelow) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const GraspCandidate &x = candidates[a], &y = candidates[b];
    if (x.object_rank != y.object_rank) return x.object_rank < y.object_rank;
    if (x.score != y.score) return x.score > y.score;
    return std::make_pair(x.grasp, x.variant) < std::make_pair(y.grasp, y.variant);
  });
  return order;
}

// The scene one arm picks in: the scan in W, the box's solids, and what is
// built once and kept for the whole pick: each object's height map, the arm
// with each gripper opening, and which objects' candidates are pruned.
class ArmScene {
 public:
  ArmScene(const PickRequest& request, const PickWorld& world, PickWorkspace* workspace)
      : request_(request), world_(world), workspace_(*workspace), solids_(world.Solids()) {
    WorldPoints(*request.scan, &workspace_.points_W);
    pruned_.assign(request.recognition->objects.size(), 0);
  }

  const std::vector<OrientedBox>& solids() const { return solids_; }
  const RecognizedObject& object(size_t o) const { return request_.recognition->objects[o]; }
  const schema::ArtifactView& model(size_t o) const { return request_.databases[object(o).database]->artifact(); }
  bool pruned(size_t o) const { return pruned_[o]; }

  // The scene of everything but object o (built on first use).
  const TargetScene& SceneFor(size_t o) {
    auto it = scenes_.find(o);
    if (it != scenes_.end()) return it->second;
    // Which points the recognised objects explain: once per pick, for every target.
    if (request_.options.exact_neighbours && !shadows_)
      shadows_ = ComputeNeighbourShadows(workspace_.points_W, request_);
    const NeighbourShadows* shadows = shadows_ ? &*shadows_ : nullptr;
    return scenes_.emplace(o, BuildTargetScene(workspace_.points_W, request_, o, world_, &workspace_, shadows))
        .first->second;
  }

  // The arm with object o's gripper open to `opening` (built on first use).
  const RobotModel& ArmAt(size_t o, double opening) {
    auto& slot = robots_[{o, opening}];
    if (!slot) {
      slot = std::make_unique<RobotModel>(*request_.robot);
      slot->AttachGripper(model(o).gripper, opening);
    }
    return *slot;
  }

  // Stage 2 for object o's candidates (once): the gripper at grasp and
  // pre-grasp against the object's height map (everything but it) and the
  // box. Objects are pruned lazily, in rank order: a pick that succeeds on
  // the first object never builds the others' height maps.
  //
  // The candidates are tested on PickOptions::threads threads: each on its
  // own (what they share, the object's scene and the arm at each opening,
  // is built first), the counts made after in the candidates' order.
  void PruneObject(size_t o, std::vector<GraspCandidate>* candidates, CandidateCounts* counts) {
    if (pruned_[o]) return;
    pruned_[o] = 1;
    std::vector<GraspCandidate*> open;
    for (GraspCandidate& c : *candidates)
      if (c.object == o && !c.removed_by) open.push_back(&c);
    if (open.empty()) return;
    SceneFor(o);
    for (const GraspCandidate* c : open)
      for (const double opening : CandidateOpenings(*c)) ArmAt(o, opening);
    std::vector<char> fits(open.size(), 0);
    primitives::ParallelFor(request_.options.threads, open.size(), [&](size_t i) { fits[i] = FitGripper(open[i]); });
    for (size_t i = 0; i < open.size(); ++i)
      if (!fits[i]) {
        open[i]->removed_by = PickStage::kHeightMap;
        ++counts->height_map;
      }
  }

 private:
  // The jaws open as wide as the clutter allows: a pose error of more than
  // the clearance (5 mm a side) would put a fingertip on the object; wide
  // open there is room for more. Else the grasp width plus the clearance,
  // as the compiler kept it.
  std::vector<double> ApproachOpenings(const GraspCandidate& c) const {
    const Gripper& gripper = model(c.object).gripper;
    std::vector<double> openings = {gripper.ApproachOpening(c.width)};
    if (request_.options.open_wide && gripper.max_opening > openings.front() + 1e-9)
      openings.insert(openings.begin(), gripper.max_opening);
    return openings;
  }
  // Every opening FitGripper may mount: the approach's, and closed on the object.
  std::vector<double> CandidateOpenings(const GraspCandidate& c) const {
    std::vector<double> openings = ApproachOpenings(c);
    openings.push_back(c.width);
    return openings;
  }
  // What PruneObject built already (FitGripper runs on several threads
  // and must not insert into the caches).
  const TargetScene& BuiltScene(size_t o) const { return scenes_.at(o); }
  const RobotModel& BuiltArm(size_t o, double opening) const { return *robots_.at({o, opening}); }

  // The widest opening and the shallowest retreat at which the gripper is
  // free at grasp and pre-grasp; false if none is. Writes only *c.
  bool FitGripper(GraspCandidate* c) const {
    const PickOptions& options = request_.options;
    const TargetScene& scene = BuiltScene(c->object);
    const Gripper& gripper = model(c->object).gripper;
    const std::vector<double> openings = ApproachOpenings(*c);
    // The stored depth centres the pads on the object; when the fingertips
    // would touch what lies under it, a shallower grasp (backed off along
    // the approach, the contact still on the pads) is the same grasp.
    double max_retreat = std::min(options.max_grasp_retreat, 0.5 * gripper.pad_length - options.pad_contact_margin);
    if (const auto depth = RoundContactDepth(model(c->object), model(c->object).grasps[c->grasp]))
      max_retreat = std::min(max_retreat, *depth - options.pad_contact_margin);
    max_retreat = std::max(0.0, max_retreat);
    for (const double opening : openings) {
      const CollisionWorld check = scene.World(&BuiltArm(c->object, opening), world_, options.collision_margin);
      for (double retreat = 0.0; retreat <= max_retreat + 1e-9; retreat += options.grasp_retreat_step) {
        const Eigen::Isometry3d X_WG = c->X_WG * Eigen::Translation3d(0, 0, -retreat);
        const Eigen::Isometry3d X_WPre = c->X_WPre * Eigen::Translation3d(0, 0, -retreat);
        if (!check.GripperCollides(X_WG, false) && !check.GripperCollides(X_WPre, false)) {
          c->X_WG = X_WG;
          c->X_WPre = X_WPre;
          c->retreat = retreat;
          c->opening = opening;
          // The jaws closed on it, the gripper must leave one of the lift's two ways.
          const CollisionWorld closed =
              scene.World(&BuiltArm(c->object, c->width), world_, options.collision_margin);
          return !BlockedLift(closed, *c, options);
        }
      }
    }
    return false;
  }

  const PickRequest& request_;
  const PickWorld& world_;
  PickWorkspace& workspace_;
  std::vector<OrientedBox> solids_;
  std::map<size_t, TargetScene> scenes_;
  std::optional<NeighbourShadows> shadows_;
  std::map<std::pair<size_t, double>, std::unique_ptr<RobotModel>> robots_;
  std::vector<char> pruned_;
};

// The configurations stage 3 found for a candidate.
struct CandidateIk {
  JointVector q_pregrasp, q_grasp;
};

// Stage 3: collision-free IK for the pre-grasp (seeded from the waypoint
// over the box and the start), then the grasp from it.
bool SolveCandidateIk(const CollisionWorld& check, const GraspCandidate& c, const JointVector& q_over,
                      const PickWorld& world, const PickOptions& options, CandidateIk* ik) {
  const RobotModel& robot = check.robot();
  const Eigen::Isometry3d X_BW = world.X_WB.inverse();
  const IkResult pre = SolveIkFromSeeds(robot, X_BW * c.X_WPre, {q_over, world.q_start}, options.ik,
                                        [&](const JointVector& q) { return !check.RobotCollides(q, false); });
  if (!pre) return false;
  const IkResult grasp = SolveIk(robot, X_BW * c.X_WG, pre.q, options.ik);
  if (!grasp || !robot.WithinLimits(grasp.q) || check.RobotCollides(grasp.q, true)) return false;
  ik->q_pregrasp = pre.q;
  ik->q_grasp = grasp.q;
  return true;
}

// Stage 4: the approach's segments, the one most likely to fail first (or
// in path order with PickOptions::fixed_segment_order). Fills `segments` in
// path order; false with `message` naming the segment that failed.
bool PlanApproach(const CollisionWorld& check, const GraspCandidate& c, const JointVector& q_over,
                  const CandidateIk& ik, const PickRequest& request, const PickWorld& world,
                  SegmentFailureModel* failures, std::vector<Segment>* planning_order, std::vector<TimedPath>* segments,
                  std::string* message) {
  const PickOptions& options = request.options;
  const Eigen::Isometry3d X_BW = world.X_WB.inverse();
  ReachPlanner planner(&check, options.planning);
  const std::vector<Segment> path_order = {Segment::kOverBox, Segment::kToPregrasp, Segment::kApproach};
  *planning_order = options.fixed_segment_order ? path_order : failures->Order(path_order);
  std::map<Segment, SegmentOutcome> outcomes;
  for (const Segment segment : *planning_order) {
    SegmentOutcome s;
    if (segment == Segment::kOverBox)
      s = planner.PlanJoint(segment, world.q_start, q_over, request.deadline);
    else if (segment == Segment::kToPregrasp)
      s = planner.PlanJoint(segment, q_over, ik.q_pregrasp, request.deadline);
    else
      s = planner.PlanLine(segment, ik.q_pregrasp, X_BW * c.X_WG, options.ik);
    failures->Record(segment, !s);
    if (!s) {
      *message = std::string(SegmentToString(segment)) + ": " + s.message;
      return false;
    }
    outcomes[segment] = std::move(s);
  }
  for (const Segment segment : path_order) segments->push_back(std::move(outcomes[segment].path));
  return true;
}

// Candidates still standing on objects whose pruning never ran.
int CountNotEvaluated(const std::vector<GraspCandidate>& candidates, const ArmScene& scene) {
  int n = 0;
  for (const GraspCandidate& c : candidates)
    if (!c.removed_by && !scene.pruned(c.object)) ++n;
  return n;
}

// Why no candidate led to a plan, counted by stage.
std::string NoPlanMessage(const CandidateCounts& n, size_t objects, const std::string& last, int planned,
                          int max_planned) {
  return "of " + std::to_string(n.total) + " candidates on " + std::to_string(objects) + " objects, " +
         std::to_string(n.from_below) + " approach from below, " + std::to_string(n.height_map) +
         " hit the height map or box, " + std::to_string(n.ik) + " have no collision-free IK, " +
         std::to_string(n.planning) + " no plan" + (n.planning ? " (last: " + last + ")" : "") +
         (planned >= max_planned ? "; stopped after " + std::to_string(planned) + " planned" : "");
}

}  // namespace

std::optional<JointVector> SolveOverBox(const CollisionWorld& check, const PickWorld& world,
                                        const PickOptions& options) {
  Eigen::Isometry3d X_WOver = Eigen::Isometry3d::Identity();
  X_WOver.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_WOver.translation() = Eigen::Vector3d(0, 0, world.over_box_height);
  const IkResult over = SolveIkFromSeeds(check.robot(), world.X_WB.inverse() * X_WOver, {world.q_start}, options.ik,
                                         [&](const JointVector& q) { return !check.RobotCollides(q, false); });
  if (!over) return std::nullopt;
  return over.q;
}

namespace {

// The plan of the first candidate through every stage: its waypoints, the
// five segments in path order and the gripper's commands on their clock.
void AcceptPlan(const GraspCandidate& c, const JointVector& q_over, const CandidateIk& ik,
                std::vector<TimedPath> approach, CarryOutcome carry, const PickOptions& options, PickResult* result) {
  result->object = int(c.object);
  result->grasp = c;
  result->q_over = q_over;
  result->q_pregrasp = ik.q_pregrasp;
  result->q_grasp = approach.back().joints.back();
  result->q_lift = carry.q_lift;
  result->q_place = carry.q_place;
  result->segments = std::move(approach);
  result->segments.push_back(std::move(carry.lift));
  result->segments.push_back(std::move(carry.retreat));
  ScheduleGripper(c, options, &result->segments, &result->gripper);
}

// One arm's pick: `world` is the request's, with that arm's base and start.
PickResult PickWithArm(const PickRequest& request, const PickWorld& world) {
  const Clock::time_point start = Clock::now();
  PickResult result;
  auto fail = [&](PickStatus status, std::string message) {
    return Failed(&result, status, std::move(message), start);
  };
  const PickOptions& options = request.options;
  SegmentFailureModel local_failures;
  SegmentFailureModel& failures = request.failure_model ? *request.failure_model : local_failures;
  PickWorkspace local_workspace;
  ArmScene scene(request, world, request.workspace ? request.workspace : &local_workspace);

  std::vector<GraspCandidate>& candidates = result.all_candidates;
  if (const uint64_t count = CountCandidates(request); count > options.max_candidates)
    return fail(PickStatus::kInvalidRequest, "the objects' grasps in their symmetric poses make " +
                                                 std::to_string(count) + " candidates, over max_candidates (" +
                                                 std::to_string(options.max_candidates) + ")");
  candidates = PlaceCandidates(request);  // stage 1
  if (Clock::now() > request.deadline)
    return fail(PickStatus::kTimeout, "the deadline passed while placing candidates");
  result.candidates.total = int(candidates.size());
  for (const GraspCandidate& c : candidates)
    if (c.removed_by) ++result.candidates.from_below;
  const std::vector<size_t> order = RankCandidates(candidates);

  int planned = 0;
  bool first_through_ik = false, first_collision_free = false;
  std::string last_message;
  std::optional<JointVector> q_over;
  for (const size_t index : order) {
    if (Clock::now() > request.deadline)
      return fail(PickStatus::kTimeout, "the deadline passed during grasp selection");
    GraspCandidate& c = candidates[index];
    if (planned >= options.max_planned) break;
    scene.PruneObject(c.object, &candidates, &result.candidates);  // stage 2
    if (c.removed_by) continue;
    if (!first_collision_free) {
      first_collision_free = true;
      result.timings.collision_free_s = SecondsSince(start);
    }
    const RecognizedObject& object = scene.object(c.object);
    const schema::ArtifactView& model = scene.model(c.object);
    const TargetScene& target_scene = scene.SceneFor(c.object);
    CollisionWorld check = target_scene.World(&scene.ArmAt(c.object, c.opening), world, options.collision_margin);
    check.SetTarget(model.distance_grid, object.X_WO);

    const Clock::time_point ik_start = Clock::now();  // stage 3
    if (!q_over) q_over = SolveOverBox(check, world, options);
    if (!q_over) return fail(PickStatus::kNoFeasibleGrasp, "the arm cannot reach its waypoint over the box");
    CandidateIk ik;
    const bool reachable = SolveCandidateIk(check, c, *q_over, world, options, &ik);
    result.timings.ik_s += SecondsSince(ik_start);
    if (!reachable) {
      c.removed_by = PickStage::kIk;
      ++result.candidates.ik;
      last_message = "no collision-free IK for the pre-grasp or grasp";
      continue;
    }
    if (!first_through_ik) {
      first_through_ik = true;
      result.timings.selection_s = SecondsSince(start);
    }

    const Clock::time_point plan_start = Clock::now();  // stage 4
    ++planned;
    std::vector<TimedPath> segments;
    const bool approached = PlanApproach(check, c, *q_over, ik, request, world, &failures, &result.planning_order,
                                         &segments, &last_message);
    result.timings.planning_s += SecondsSince(plan_start);
    if (!approached) {
      c.removed_by = PickStage::kPlanning;
      c.failure = last_message;
      ++result.candidates.planning;
      continue;
    }

    // Stage 5: lift, hold and carry out; a candidate that cannot is a
    // planning failure like the others.
    const Clock::time_point carry_start = Clock::now();
    const JointVector q_grasp = segments.back().joints.back();
    CarryOutcome carry = PlanCarry(*request.robot, model.gripper, c, object, model, q_grasp, target_scene, world,
                                   options, request.deadline);
    failures.Record(Segment::kLift, !carry.ok && carry.failed == Segment::kLift);
    if (carry.ok || carry.failed == Segment::kRetreat) failures.Record(Segment::kRetreat, !carry.ok);
    result.timings.planning_s += SecondsSince(carry_start);
    if (!carry.ok) {
      c.removed_by = PickStage::kPlanning;
      ++result.candidates.planning;
      last_message = c.failure = carry.message;
      continue;
    }
    c.key = model.grasps[c.grasp].Key() + (c.variant ? "/sym" + std::to_string(c.variant) : "");
    AcceptPlan(c, *q_over, ik, std::move(segments), std::move(carry), options, &result);
    result.candidates.not_evaluated = CountNotEvaluated(candidates, scene);
    result.timings.total_s = SecondsSince(start);
    return result;
  }
  if (!first_through_ik) result.timings.selection_s = SecondsSince(start);
  result.candidates.not_evaluated = CountNotEvaluated(candidates, scene);
  const size_t objects = request.only_object ? 1 : request.recognition->objects.size();
  return fail(PickStatus::kNoFeasibleGrasp,
              NoPlanMessage(result.candidates, objects, last_message, planned, options.max_planned));
}

// PickRequest::max_scan_age against the stamp the caller gave the scan.
bool ScanFreshEnough(const PickRequest& request, std::string* error) {
  if (!request.max_scan_age) return true;
  if (!(*request.max_scan_age > 0)) return *error = "max_scan_age must be > 0 s", false;
  if (!request.scan->captured_at)
    return *error = "max_scan_age is set but the scan has no capture stamp (ScanCloud::captured_at)", false;
  const double age =
      std::chrono::duration<double>(std::chrono::system_clock::now() - *request.scan->captured_at).count();
  char buffer[160];
  if (age < -1.0) {
    std::snprintf(buffer, sizeof buffer, "the scan's capture stamp is %.1f s in the future: check the clocks", -age);
    return *error = buffer, false;
  }
  if (age > *request.max_scan_age) {
    std::snprintf(buffer, sizeof buffer, "the scan is %.2f s old, over max_scan_age (%.2f s): scan again", age,
                  *request.max_scan_age);
    return *error = buffer, false;
  }
  return true;
}

// Recognises the objects first (the request brought no recognition), then
// picks from what was found.
PickResult RecogniseThenPick(const PickRequest& request, Clock::time_point start) {
  recognition::RecognitionRequest rr;
  rr.databases = request.databases;
  rr.scan = request.scan;
  rr.options = request.recognition_options;
  rr.deadline = request.deadline;
  rr.log = request.log;
  recognition::RecognitionWorkspace local;
  recognition::RecognitionResult recognition =
      Recognize(rr, request.recognition_workspace ? request.recognition_workspace : &local);
  const double recognition_s = SecondsSince(start);
  if (!recognition) {
    using recognition::RecognitionStatus;
    const PickStatus status = recognition.status == RecognitionStatus::kTimeout    ? PickStatus::kTimeout
                              : recognition.status == RecognitionStatus::kNoPoints ? PickStatus::kNoObjects
                                                                                   : PickStatus::kInvalidRequest;
    PickResult failed;
    Failed(&failed, status, std::string("recognition: ") + recognition.message, start);
    failed.recognition_s = recognition_s;
    return failed;
  }
  PickRequest with = request;
  with.recognition = &recognition;
  PickResult result = Pick(with);
  result.recognition = std::move(recognition);
  result.recognition_s = recognition_s;
  result.timings.total_s = SecondsSince(start);
  return result;
}

// The second arm, from its own base, start and place, after the first found
// no feasible pick; its times count the first's.
// The other arm as it stands: the same model, with the first artifact's
// gripper mounted wide open (what a second arm of the cell carries).
RobotModel OtherArm(const PickRequest& request) {
  RobotModel arm = *request.robot;
  if (!request.databases.empty() && request.databases[0]) {
    const Gripper& gripper = request.databases[0]->artifact().gripper;
    arm.AttachGripper(gripper, gripper.max_opening);
  }
  return arm;
}

PickResult PickWithSecondArm(const PickRequest& request, const PickResult& first, Clock::time_point start) {
  PickResult second = PickWithArm(request, ArmWorld(request, 1));
  second.arm = 1;
  second.timings.collision_free_s += first.timings.total_s;
  second.timings.selection_s += first.timings.total_s;
  second.timings.ik_s += first.timings.ik_s;
  second.timings.planning_s += first.timings.planning_s;
  second.timings.total_s = SecondsSince(start);
  if (!second) second.message = "first arm: " + first.message + "; second arm: " + second.message;
  return second;
}

}  // namespace

PickWorld ArmWorld(const PickRequest& request, int arm) {
  PickWorld world = request.world;
  const Eigen::Isometry3d* X_WOther = nullptr;
  const JointVector* q_other = nullptr;
  if (arm == 1 && request.world.second_arm) {
    const PickWorld::Arm& second = *request.world.second_arm;
    world.X_WB = second.X_WB;
    world.q_start = second.q_start;
    world.place_W = second.place_W.value_or(request.world.place_W);
    if (second.place_W) world.more_places_W = second.more_places_W;
    X_WOther = &request.world.X_WB, q_other = &request.world.q_start;
  } else if (request.world.second_arm) {
    X_WOther = &request.world.second_arm->X_WB, q_other = &request.world.second_arm->q_start;
  }
  if (X_WOther) {  // the other arm, at its start, is an obstacle
    const std::vector<OrientedBox> other = ArmObstacles(OtherArm(request), *X_WOther, *q_other);
    world.obstacles_W.insert(world.obstacles_W.end(), other.begin(), other.end());
  }
  return world;
}

PickResult Pick(const PickRequest& unbounded) {
  const Clock::time_point start = Clock::now();
  // The request's deadline, or without one the options' finite budget.
  PickRequest request = unbounded;
  if (unbounded.deadline == Clock::time_point::max() && unbounded.options.max_seconds > 0 &&
      unbounded.options.max_seconds <= 3600)
    request.deadline = start + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(unbounded.options.max_seconds));
  PickResult invalid;
  auto fail = [&](PickStatus status, std::string message) {
    return Failed(&invalid, status, std::move(message), start);
  };
  std::string error;
  if (!request.scan || !request.robot) return fail(PickStatus::kInvalidRequest, "a pick needs a scan and a robot");
  if (!request.options.IsValid(&error) || !request.world.IsValid(*request.robot, &error))
    return fail(PickStatus::kInvalidRequest, error);
  if (!request.scan->has_viewpoint)
    return fail(PickStatus::kInvalidRequest, "the scan has no VIEWPOINT (camera pose): grasping needs the world frame");
  if (!ScanFreshEnough(request, &error)) return fail(PickStatus::kInvalidRequest, error);
  if (!request.recognition) return RecogniseThenPick(request, start);
  for (const RecognizedObject& o : request.recognition->objects)
    if (o.database >= request.databases.size() || !request.databases[o.database])
      return fail(PickStatus::kInvalidRequest, "a recognised object refers to a database the request lacks");
  if (request.recognition->objects.empty()) return fail(PickStatus::kNoObjects, "no object was recognised in the scan");
  if (request.only_object && *request.only_object >= request.recognition->objects.size())
    return fail(PickStatus::kInvalidRequest, "only_object is not an index of a recognised object");
  const PickResult first = PickWithArm(request, ArmWorld(request, 0));
  if (first.status != PickStatus::kNoFeasibleGrasp || !request.world.second_arm) return first;
  return PickWithSecondArm(request, first, start);
}

}  // namespace graspdb::grasping
