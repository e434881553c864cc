#include "graspdb/runtime/pick.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

namespace graspdb::runtime {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point since) { return std::chrono::duration<double, std::milli>(Clock::now() - since).count(); }

// X_OO' of the copies of a grasp that the artifact's symmetries allow: each
// discrete symmetry once, and quarter turns about each continuous axis.
std::vector<Eigen::Isometry3d> SymmetricVariants(const schema::ArtifactView& model) {
  std::vector<Eigen::Isometry3d> variants = {Eigen::Isometry3d::Identity()};
  for (const Symmetry& s : model.symmetries) {
    if (s.kind == SymmetryKind::kDiscreteRotation) {
      for (uint32_t k = 1; k < std::max<uint32_t>(s.order, 2); ++k) variants.push_back(s.Transform(k * s.angle));
    } else {
      for (int k = 1; k < 4; ++k) variants.push_back(s.Transform(k * M_PI / 2));
    }
  }
  return variants;
}

// The held object, seen from the gripper: the bounding box of its surface
// samples in G (grown by `margin`), and the lowest point of object and box in W.
struct HeldObject {
  double lowest_z_W = 0;
  GripperBox box_G;
};

HeldObject DescribeHeld(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                        const Eigen::Isometry3d& X_WG, double margin) {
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

// Lift, hold and carry: straight up out of the pile, then a joint-space
// move to the place, with the held object's box checked against the walls,
// the height map and the table. Fills `result`'s lift and retreat.
struct CarryOutcome {
  bool ok = false;
  std::string reason;
  TimedPath lift, retreat;
  JointVector q_lift, q_place;
};

CarryOutcome PlanCarry(const RobotModel& arm, const Gripper& gripper, const GraspCandidate& c,
                       const RecognizedObject& object, const schema::ArtifactView& model, const JointVector& q_grasp,
                       const HeightMap& map, const PickWorld& world, const PickOptions& options,
                       Clock::time_point deadline) {
  CarryOutcome out;
  const Eigen::Isometry3d X_BW = world.X_WB.inverse();
  const std::vector<OrientedBox> solids = world.box.Solids();
  const HeldObject held = DescribeHeld(model, object.X_WO, c.X_WG, options.collision_margin);
  // High enough that the object's lowest point clears the rim and the pile.
  const double top = std::max(world.box.wall_height, map.max_height());
  const double lift = std::max(options.lift_height, top + options.carry_clearance - held.lowest_z_W);
  Eigen::Isometry3d X_WLift = Eigen::Translation3d(0, 0, lift) * c.X_WG;

  // The lift: the jaws closed on the object, which is not in the map.
  // Straight up; or, when a tilted gripper would scrape a neighbour that
  // way, first back out along the approach (the way it came in) to the
  // pre-grasp, then up, by the same total rise.
  RobotModel closed = arm;
  closed.AttachGripper(gripper, c.width);
  const CollisionWorld lift_world(&closed, world.X_WB, &map, solids, options.collision_margin);
  ReachPlanner lift_planner(&lift_world, options.planning);
  SegmentOutcome lift_outcome = lift_planner.PlanLine("lift", q_grasp, X_BW * X_WLift, options.ik);
  if (lift_outcome.ok) {
    out.lift = std::move(lift_outcome.path);
  } else {
    const SegmentOutcome back = lift_planner.PlanLine("lift", q_grasp, X_BW * c.X_WPre, options.ik);
    if (!back.ok) return out.reason = "lift: " + lift_outcome.reason + "; backing out: " + back.reason, out;
    const double rest = lift - (c.X_WPre.translation().z() - c.X_WG.translation().z());
    X_WLift = Eigen::Translation3d(0, 0, std::max(0.0, rest)) * c.X_WPre;
    const SegmentOutcome up = lift_planner.PlanLine("lift", back.path.joints.back(), X_BW * X_WLift, options.ik);
    if (!up.ok) return out.reason = "lift: " + lift_outcome.reason + "; up from the pre-grasp: " + up.reason, out;
    out.lift.name = "lift";
    out.lift.joints = back.path.joints;
    out.lift.joints.insert(out.lift.joints.end(), up.path.joints.begin() + 1, up.path.joints.end());
    TimeParameterize(closed, &out.lift);
  }
  out.q_lift = out.lift.joints.back();

  // The carry: the object's box rides in the jaws.
  RobotModel carrying = arm;
  carrying.AttachGripper(gripper, c.width, {held.box_G});
  const CollisionWorld carry_world(&carrying, world.X_WB, &map, solids, options.collision_margin);
  if (carry_world.RobotCollides(out.q_lift, false)) return out.reason = "the lifted object touches something", out;
  Eigen::Isometry3d X_WPlace = X_WLift;
  // The box's lowest corner place_clearance above the table, beyond the margin.
  X_WPlace.translation() = world.place_W + Eigen::Vector3d(0, 0, c.X_WG.translation().z() - held.lowest_z_W +
                                                                      options.place_clearance +
                                                                      options.collision_margin);
  // Carried at the lift's height to above the place, then straight down:
  // a joint-space move that stays high, and a short line onto the table.
  // Any turn about the vertical puts the object down as well, so several
  // are tried when the first has no collision-free IK or plan.
  auto free = [&](const JointVector& q) { return !carry_world.RobotCollides(q, false); };
  ReachPlanner carry_planner(&carry_world, options.planning);
  SegmentOutcome carry, down;
  std::string reason = "retreat: no collision-free IK above the place";
  for (const double yaw : {0.0, M_PI / 2, -M_PI / 2, M_PI, M_PI / 4, -M_PI / 4, 3 * M_PI / 4, -3 * M_PI / 4}) {
    Eigen::Isometry3d X_WTurned = X_WPlace;
    X_WTurned.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * X_WPlace.linear();
    Eigen::Isometry3d X_WAbove = X_WTurned;
    X_WAbove.translation().z() = std::max(X_WPlace.translation().z(), X_WLift.translation().z());
    const IkResult above =
        SolveIkFromSeeds(carrying, X_BW * X_WAbove, {out.q_lift, world.q_start}, options.ik, free);
    if (!above) continue;
    carry = carry_planner.PlanJoint("retreat", out.q_lift, above.q, deadline);
    if (!carry.ok) {
      reason = "retreat: " + carry.reason;
      continue;
    }
    down = carry_planner.PlanLine("retreat", above.q, X_BW * X_WTurned, options.ik);
    if (down.ok) break;
    reason = "retreat, down onto the table: " + down.reason;
  }
  if (!carry.ok || !down.ok) return out.reason = reason, out;
  out.retreat.name = "retreat";
  out.retreat.joints = carry.path.joints;
  out.retreat.joints.insert(out.retreat.joints.end(), down.path.joints.begin() + 1, down.path.joints.end());
  TimeParameterize(carrying, &out.retreat);
  out.q_place = out.retreat.joints.back();
  out.ok = true;
  return out;
}

// Puts the segments on one clock with the gripper's commands between them:
// open on the way in, close at the grasp, wait, lift, hold, carry, let go.
void ScheduleGripper(const GraspCandidate& c, const PickOptions& options,
                     std::vector<TimedPath>* segments, std::vector<GripperEvent>* events) {
  double t = 0;
  events->push_back({0.0, "open", c.opening});
  for (TimedPath& s : *segments) {
    if (s.name == "lift") t += options.gripper_dwell;  // the jaws close and the force builds
    if (s.name == "retreat") {
      // Hold at the top until the object has been held min_hold_time by the
      // time it is let go.
      const double lift_end = t;
      t = std::max(t, lift_end + options.min_hold_time - s.duration());
    }
    s.start = t;
    t += s.duration();
    if (s.name == "approach") events->push_back({t, "close", c.width});
  }
  events->push_back({t, "open", c.opening});
}

}  // namespace

const char* PickStatusToString(PickStatus status) {
  switch (status) {
    case PickStatus::kOk:
      return "ok";
    case PickStatus::kNoObjects:
      return "no_objects";
    case PickStatus::kNoFeasibleGrasp:
      return "no_feasible_grasp";
    case PickStatus::kTimeout:
      return "timeout";
    case PickStatus::kInvalidRequest:
      return "invalid_request";
  }
  return "unknown";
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
  if (!place_W.allFinite() || outer.contains(place_W.head<2>())) {
    *error = "the place (where picked objects are put down) must lie outside the box";
    return false;
  }
  if (second_arm) {
    if (second_arm->q_start.size() != robot.dof() || !robot.WithinLimits(second_arm->q_start) ||
        !second_arm->X_WB.matrix().allFinite()) {
      *error = "the second arm needs a finite base pose and a start configuration within the robot's limits";
      return false;
    }
    if (second_arm->place_W &&
        (!second_arm->place_W->allFinite() || outer.contains(second_arm->place_W->head<2>()))) {
      *error = "the second arm's place must lie outside the box";
      return false;
    }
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
      max_planned < 1 || !(lift_height >= 0.1 && lift_height < 1.0) ||
      !(carry_clearance >= 0 && carry_clearance < 0.5) || !(place_clearance >= 0 && place_clearance < 0.2) ||
      !(gripper_dwell >= 0 && gripper_dwell < 10) || !(min_hold_time >= 0 && min_hold_time < 60)) {
    *error =
        "pick options need max_approach_angle in (0, pi], collision_margin and own_point_distance in [0, 0.1) m, "
        "max_planned >= 1, lift_height in [0.1, 1) m, gripper_dwell and min_hold_time >= 0 s";
    return false;
  }
  return true;
}

void WorldPoints(const ScanCloud& scan, std::vector<Eigen::Vector3f>* points_W) {
  points_W->resize(scan.points_C.size());
  const Eigen::Isometry3f X_WC = scan.X_WC.cast<float>();
  for (size_t i = 0; i < scan.points_C.size(); ++i) {
    const Eigen::Vector3f& p = scan.points_C[i];
    (*points_W)[i] = p.allFinite() ? Eigen::Vector3f(X_WC * p) : p;
  }
}

HeightMap TargetHeightMap(const std::vector<Eigen::Vector3f>& points_W, const RecognizedObject& object,
                          const Database& database, const PickWorld& world, const PickOptions& options,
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
  const Eigen::AlignedBox2d inner = world.box.InnerXY();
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
  return HeightMap::Build(points_W, own, object.X_WO.translation().head<2>(), inner, options.height_map);
}

namespace {

// `result` with a failure status and reason, its total time since `start`.
PickResult Failed(PickResult* result, PickStatus status, std::string reason, Clock::time_point start) {
  result->status = status;
  result->reason = std::move(reason);
  result->timings.total = Ms(start);
  return *result;
}

// One arm's pick: `world` is the request's, with that arm's base and start.
PickResult PickWithArm(const PickRequest& request, const PickWorld& world) {
  const Clock::time_point start = Clock::now();
  PickResult result;
  auto fail = [&](PickStatus status, std::string reason) { return Failed(&result, status, std::move(reason), start); };
  const RecognitionResult& recognition = *request.recognition;
  const PickOptions& options = request.options;
  SeedOmplOnce(options.seed);
  SegmentFailureModel local_failures;
  SegmentFailureModel& failures = request.failure_model ? *request.failure_model : local_failures;
  const Eigen::Isometry3d X_BW = world.X_WB.inverse();
  PickWorkspace local_workspace;
  PickWorkspace& workspace = request.workspace ? *request.workspace : local_workspace;
  WorldPoints(*request.scan, &workspace.points_W);
  const std::vector<Eigen::Vector3f>& points_W = workspace.points_W;
  const std::vector<OrientedBox> solids = world.box.Solids();

  // Stage 1: every grasp of every object, placed; those from below dropped.
  std::vector<GraspCandidate>& candidates = result.all_candidates;
  for (size_t o = 0; o < recognition.objects.size(); ++o) {
    const RecognizedObject& object = recognition.objects[o];
    const schema::ArtifactView& model = request.databases[object.database]->artifact();
    const std::vector<Eigen::Isometry3d> variants = SymmetricVariants(model);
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
        if (down < std::cos(options.max_approach_angle)) c.removed_by = "from_below";
        candidates.push_back(c);
      }
  }
  result.candidates.total = int(candidates.size());

  // Stage 2: gripper at grasp and pre-grasp against the target's height map
  // (everything but the target) and the box.
  std::map<size_t, HeightMap> maps;
  auto map_for = [&](size_t o) -> const HeightMap& {
    auto it = maps.find(o);
    if (it != maps.end()) return it->second;
    const RecognizedObject& object = recognition.objects[o];
    return maps
        .emplace(o,
                 TargetHeightMap(points_W, object, *request.databases[object.database], world, options, &workspace.own))
        .first->second;
  };
  // The arm with the object's gripper open to `opening`.
  std::map<std::pair<size_t, double>, std::unique_ptr<RobotModel>> robots;
  auto robot_at = [&](size_t object, double opening) -> const RobotModel& {
    const schema::ArtifactView& model = request.databases[recognition.objects[object].database]->artifact();
    auto& slot = robots[{object, opening}];
    if (!slot) {
      slot = std::make_unique<RobotModel>(*request.robot);
      slot->AttachGripper(model.gripper, opening);
    }
    return *slot;
  };
  auto robot_for = [&](const GraspCandidate& c) -> const RobotModel& { return robot_at(c.object, c.opening); };
  for (const GraspCandidate& c : candidates)
    if (!c.removed_by.empty()) ++result.candidates.from_below;
  // Objects are pruned lazily, in rank order: a pick that succeeds on the
  // first object never builds the others' height maps.
  std::vector<char> pruned(recognition.objects.size(), 0);
  auto prune_object = [&](size_t object) {
    if (pruned[object]) return;
    pruned[object] = 1;
    for (GraspCandidate& c : candidates) {
      if (c.object != object || !c.removed_by.empty()) continue;
      const HeightMap& map = map_for(c.object);
      const Gripper& gripper = request.databases[recognition.objects[c.object].database]->artifact().gripper;
      // The jaws open as wide as the clutter allows: a pose error of more
      // than the clearance (5 mm a side) would put a fingertip on the
      // object; wide open there is room for more. Else the grasp width
      // plus the clearance, as the compiler kept it.
      std::vector<double> openings = {gripper.ApproachOpening(c.width)};
      if (options.open_wide && gripper.max_opening > openings.front() + 1e-9)
        openings.insert(openings.begin(), gripper.max_opening);
      // The stored depth centres the pads on the object; when the fingertips
      // would touch what lies under it, a shallower grasp (backed off along
      // the approach, the contact still on the pads) is the same grasp.
      const double max_retreat =
          std::max(0.0, std::min(options.max_grasp_retreat, 0.5 * gripper.pad_length - 0.005));
      bool free = false;
      for (const double opening : openings) {
        const CollisionWorld check(&robot_at(c.object, opening), world.X_WB, &map, solids, options.collision_margin);
        for (double retreat = 0.0; retreat <= max_retreat + 1e-9 && !free; retreat += 0.004) {
          const Eigen::Isometry3d X_WG = c.X_WG * Eigen::Translation3d(0, 0, -retreat);
          const Eigen::Isometry3d X_WPre = c.X_WPre * Eigen::Translation3d(0, 0, -retreat);
          if (!check.GripperCollides(X_WG, false) && !check.GripperCollides(X_WPre, false)) {
            c.X_WG = X_WG;
            c.X_WPre = X_WPre;
            c.retreat = retreat;
            c.opening = opening;
            free = true;
          }
        }
        if (free) break;
      }
      if (!free) {
        c.removed_by = "height_map";
        ++result.candidates.height_map;
      }
    }
  };

  // Ranked: object rank, then grasp score, then the artifact's order.
  std::vector<size_t> order;
  for (size_t i = 0; i < candidates.size(); ++i)
    if (candidates[i].removed_by != "from_below") order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const GraspCandidate &x = candidates[a], &y = candidates[b];
    if (x.object_rank != y.object_rank) return x.object_rank < y.object_rank;
    if (x.score != y.score) return x.score > y.score;
    return std::make_pair(x.grasp, x.variant) < std::make_pair(y.grasp, y.variant);
  });

  // The over-the-box configuration: seeded from the start.
  Eigen::Isometry3d X_WOver = Eigen::Isometry3d::Identity();
  X_WOver.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // approach = -z of W
  X_WOver.translation() = Eigen::Vector3d(0, 0, world.over_box_height);

  int planned = 0;
  bool first_through_ik = false, first_collision_free = false;
  std::string last_reason;
  JointVector q_over;
  bool have_over = false;
  for (size_t rank = 0; rank < order.size(); ++rank) {
    if (Clock::now() > request.deadline)
      return fail(PickStatus::kTimeout, "the deadline passed during grasp selection");
    GraspCandidate& c = candidates[order[rank]];
    if (planned >= options.max_planned) break;
    prune_object(c.object);
    if (!c.removed_by.empty()) continue;
    if (!first_collision_free) {
      first_collision_free = true;
      result.timings.collision_free = Ms(start);
    }
    const RecognizedObject& object = recognition.objects[c.object];
    const schema::ArtifactView& model = request.databases[object.database]->artifact();
    const RobotModel& robot = robot_for(c);
    const HeightMap& map = map_for(c.object);
    CollisionWorld check(&robot, world.X_WB, &map, solids, options.collision_margin);
    check.SetTarget(model.distance_grid, object.X_WO);

    // Stage 3: collision-free IK for the pre-grasp, then the grasp from it.
    const Clock::time_point ik_start = Clock::now();
    if (!have_over) {
      const IkResult over = SolveIkFromSeeds(robot, X_BW * X_WOver, {world.q_start}, options.ik,
                                             [&](const JointVector& q) { return !check.RobotCollides(q, false); });
      if (!over) return fail(PickStatus::kNoFeasibleGrasp, "the arm cannot reach its waypoint over the box");
      q_over = over.q;
      have_over = true;
    }
    const IkResult pre = SolveIkFromSeeds(robot, X_BW * c.X_WPre, {q_over, world.q_start}, options.ik,
                                          [&](const JointVector& q) { return !check.RobotCollides(q, false); });
    IkResult grasp;
    if (pre) {
      grasp = SolveIk(robot, X_BW * c.X_WG, pre.q, options.ik);
      grasp.ok = grasp.ok && robot.WithinLimits(grasp.q) && !check.RobotCollides(grasp.q, true);
    }
    result.timings.ik += Ms(ik_start);
    if (!pre || !grasp) {
      c.removed_by = "ik";
      ++result.candidates.ik;
      last_reason = "no collision-free IK for the pre-grasp or grasp";
      continue;
    }
    if (!first_through_ik) {
      first_through_ik = true;
      result.timings.selection = Ms(start);
    }

    // Stage 4: the segments, the one most likely to fail first.
    const Clock::time_point plan_start = Clock::now();
    ++planned;
    ReachPlanner planner(&check, options.planning);
    const std::vector<std::string> path_order = {"over_box", "to_pregrasp", "approach"};
    result.planning_order = options.fixed_segment_order ? path_order : failures.Order(path_order);
    std::map<std::string, SegmentOutcome> outcomes;
    bool all_ok = true;
    for (const std::string& name : result.planning_order) {
      SegmentOutcome s;
      if (name == "over_box")
        s = planner.PlanJoint(name, world.q_start, q_over, request.deadline);
      else if (name == "to_pregrasp")
        s = planner.PlanJoint(name, q_over, pre.q, request.deadline);
      else
        s = planner.PlanLine(name, pre.q, X_BW * c.X_WG, options.ik);
      failures.Record(name, !s.ok);
      if (!s.ok) {
        all_ok = false;
        last_reason = name + ": " + s.reason;
        break;
      }
      outcomes[name] = std::move(s);
    }
    result.timings.planning += Ms(plan_start);
    if (!all_ok) {
      c.removed_by = "planning";
      ++result.candidates.planning;
      continue;
    }

    // Stage 5: lift, hold and carry out; a candidate that cannot is a
    // planning failure like the others.
    const Clock::time_point carry_start = Clock::now();
    const JointVector q_grasp = outcomes["approach"].path.joints.back();
    CarryOutcome carry = PlanCarry(*request.robot, model.gripper, c, object, model, q_grasp, map, world, options,
                                   request.deadline);
    failures.Record("carry", !carry.ok);
    result.timings.planning += Ms(carry_start);
    if (!carry.ok) {
      c.removed_by = "planning";
      ++result.candidates.planning;
      last_reason = carry.reason;
      continue;
    }
    c.key = model.grasps[c.grasp].Key() + (c.variant ? "/sym" + std::to_string(c.variant) : "");
    result.object = int(c.object);
    result.grasp = c;
    result.q_over = q_over;
    result.q_pregrasp = pre.q;
    result.q_grasp = q_grasp;
    result.q_lift = carry.q_lift;
    result.q_place = carry.q_place;
    for (const std::string& name : path_order) result.segments.push_back(std::move(outcomes[name].path));
    result.segments.push_back(std::move(carry.lift));
    result.segments.push_back(std::move(carry.retreat));
    ScheduleGripper(c, options, &result.segments, &result.gripper);
    for (const GraspCandidate& other : candidates)
      if (other.removed_by.empty() && !pruned[other.object]) ++result.candidates.not_evaluated;
    result.timings.total = Ms(start);
    return result;
  }
  if (!first_through_ik) result.timings.selection = Ms(start);
  for (const GraspCandidate& other : candidates)
    if (other.removed_by.empty() && !pruned[other.object]) ++result.candidates.not_evaluated;
  const CandidateCounts& n = result.candidates;
  last_reason = "of " + std::to_string(n.total) + " candidates on " + std::to_string(recognition.objects.size()) +
                " objects, " + std::to_string(n.from_below) + " approach from below, " + std::to_string(n.height_map) +
                " hit the height map or box, " + std::to_string(n.ik) + " have no collision-free IK, " +
                std::to_string(n.planning) + " no plan" + (n.planning ? " (last: " + last_reason + ")" : "") +
                (planned >= options.max_planned ? "; stopped after " + std::to_string(planned) + " planned" : "");
  return fail(PickStatus::kNoFeasibleGrasp, last_reason);
}

}  // namespace

PickResult Pick(const PickRequest& request) {
  const Clock::time_point start = Clock::now();
  PickResult invalid;
  auto fail = [&](PickStatus status, std::string reason) { return Failed(&invalid, status, std::move(reason), start); };
  std::string error;
  if (!request.scan || !request.robot) return fail(PickStatus::kInvalidRequest, "a pick needs a scan and a robot");
  if (!request.options.IsValid(&error) || !request.world.IsValid(*request.robot, &error))
    return fail(PickStatus::kInvalidRequest, error);
  if (!request.scan->has_viewpoint)
    return fail(PickStatus::kInvalidRequest, "the scan has no VIEWPOINT (camera pose): grasping needs the world frame");
  if (!request.recognition) {
    // Detect first, then pick from what was found.
    RecognitionRequest rr;
    rr.databases = request.databases;
    rr.scan = request.scan;
    rr.options = request.recognition_options;
    rr.deadline = request.deadline;
    rr.log = request.log;
    RecognitionWorkspace local;
    RecognitionResult recognition =
        Recognize(rr, request.recognition_workspace ? request.recognition_workspace : &local);
    const double recognition_ms = Ms(start);
    if (!recognition) {
      const PickStatus status = recognition.status == RecognitionStatus::kTimeout    ? PickStatus::kTimeout
                                : recognition.status == RecognitionStatus::kNoPoints ? PickStatus::kNoObjects
                                                                                     : PickStatus::kInvalidRequest;
      PickResult failed = fail(status, std::string("recognition: ") + recognition.message);
      failed.recognition_ms = recognition_ms;
      return failed;
    }
    PickRequest with = request;
    with.recognition = &recognition;
    with.deadline = request.deadline;
    PickResult result = Pick(with);
    result.recognition = std::move(recognition);
    result.recognition_ms = recognition_ms;
    result.timings.total = Ms(start);
    return result;
  }
  for (const RecognizedObject& o : request.recognition->objects)
    if (o.database >= request.databases.size() || !request.databases[o.database])
      return fail(PickStatus::kInvalidRequest, "a recognised object refers to a database the request lacks");
  if (request.recognition->objects.empty())
    return fail(PickStatus::kNoObjects, "no object was recognised in the scan");
  PickResult first = PickWithArm(request, request.world);
  if (first.status != PickStatus::kNoFeasibleGrasp || !request.world.second_arm) return first;
  // The other arm, from its own base and start.
  PickWorld other = request.world;
  other.X_WB = request.world.second_arm->X_WB;
  other.q_start = request.world.second_arm->q_start;
  other.place_W = request.world.second_arm->place_W.value_or(request.world.place_W);
  PickResult second = PickWithArm(request, other);
  second.arm = 1;
  second.timings.collision_free += first.timings.total;
  second.timings.selection += first.timings.total;
  second.timings.ik += first.timings.ik;
  second.timings.planning += first.timings.planning;
  second.timings.total = Ms(start);
  if (!second) second.reason = "first arm: " + first.reason + "; second arm: " + second.reason;
  return second;
}

}  // namespace graspdb::runtime
