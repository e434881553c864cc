// A push when nothing can be grasped, as a list of steps: candidates (object,
// horizontal direction; a slide, or a roll of a lying cylinder) ranked by
// the free way ahead, each one's start,
// stroke and withdrawal checked with the closed gripper against the target's
// scene, then IK above the start and the five segments planned like a reach.
// This planner is graspdb's own (the paper has no push); OMPL plans its
// joint-space segments.
#include "graspdb/grasping/push.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "graspdb/schema/stopwatch.h"

namespace graspdb::grasping {

using recognition::RecognizedObject;

bool PushOptions::IsValid(std::string* error) const {
  if (!(directions >= 1 && directions <= 72 && distance > 0 && min_distance > 0 && min_distance <= distance &&
        start_gap >= 0 && max_start_backoff >= 0 && contact_height_share >= 0 && contact_height_share <= 1 &&
        floor_clearance >= 0 && above_clearance > 0 && speed > 0 && max_contact_force > 0 && roll_press >= 0 &&
        roll_press <= 0.01 && roll_force > 0 && roll_force <= max_contact_force && max_planned >= 1)) {
    *error =
        "push options: directions in [1, 72], 0 < min_distance <= distance, speed, above_clearance and "
        "max_contact_force > 0, contact_height_share in [0, 1], roll_press in [0, 0.01] m, "
        "0 < roll_force <= max_contact_force, max_planned >= 1";
    return false;
  }
  return true;
}

namespace {

// A recognised object that rolls: its surface within 2 mm of a cylinder
// primitive's axis, that axis near horizontal, the cylinder on the floor.
struct LyingCylinder {
  Eigen::Vector3d mid_W = Eigen::Vector3d::Zero();  // the axis segment's midpoint
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitX();
  double radius = 0;
  double half_length = 0;
};

// One way to push one object.
struct PushCandidate {
  std::size_t object = 0;
  // A roll of `cylinder`, or a slide. (Not a std::optional: GCC 12 at -O1
  // warns that a copied optional's members may be uninitialised.)
  bool roll = false;
  LyingCylinder cylinder;
  double lean = 0;  // a roll: PushPose's lean (rad)
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();  // the object's surface centre
  double distance = 0;  // m the object can slide before its surface meets a wall
  double score = 0;
  Eigen::Isometry3d X_WStart = Eigen::Isometry3d::Identity(), X_WEnd = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WAbove = Eigen::Isometry3d::Identity(), X_WUp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WPress = Eigen::Isometry3d::Identity();  // a roll: the fingertips pressing its top
};

// The object's surface samples in W.
std::vector<Eigen::Vector3d> SurfaceW(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(model.surface.size());
  for (std::size_t i = 0; i < model.surface.size(); ++i) points.push_back(X_WO * model.surface[i].position.cast<double>());
  return points;
}

// The object's cylinder that lets it roll, if it has one.
bool FindLyingCylinder(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                       const std::vector<Eigen::Vector3d>& surface, LyingCylinder* cylinder) {
  constexpr double kProud = 0.002;      // m the surface may stand out of the cylinder
  constexpr double kOnTheFloor = 0.01;  // m between its lowest line and the floor
  const double max_axis_z = std::sin(10 * M_PI / 180);
  for (const Primitive& p : model.primitives) {
    if (p.type != PrimitiveType::kCylinder) continue;
    LyingCylinder c{X_WO * p.position, (X_WO.linear() * p.direction).normalized(), p.radius, p.half_length};
    if (std::abs(c.axis_W.z()) > max_axis_z || c.mid_W.z() - c.radius > kOnTheFloor) continue;
    const bool round = std::all_of(surface.begin(), surface.end(), [&](const Eigen::Vector3d& q) {
      const Eigen::Vector3d r = q - c.mid_W;
      return (r - r.dot(c.axis_W) * c.axis_W).norm() <= c.radius + kProud;
    });
    if (round) return *cylinder = c, true;
  }
  return false;
}

// How far the surface `points` can move along horizontal `d` before one
// leaves the box's inner walls by less than `margin` (m).
double FreeWayToWalls(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& d,
                      const primitives::TransportBox& box, double margin) {
  double free = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(d[axis]) < 1e-9) continue;
    const double wall = 0.5 * box.inner_size[axis] - margin;
    for (const Eigen::Vector3d& p : points) free = std::min(free, (wall - std::copysign(1.0, d[axis]) * p[axis]) / std::abs(d[axis]));
  }
  return free;
}

// The share of the surface, slid by `distance` along d, that lands in
// something: under what the height map holds (unexplained points, the
// unseen space under neighbours) or within `margin` of a recognised
// neighbour. At distance 0, how much of the object is held down.
double ShareIntoClutter(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& d, double distance,
                        const TargetScene& scene, double margin) {
  if (points.empty()) return 0;
  int blocked = 0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d q = p + distance * d;
    bool hit = scene.map.HeightAt(q.head<2>()) > q.z() + margin;
    for (std::size_t n = 0; n < scene.neighbours.size() && !hit; ++n)
      hit = DistanceLowerBound(scene.neighbours[n], q) < margin;
    blocked += hit;
  }
  return double(blocked) / double(points.size());
}

// The TCP pointing straight down, the push along G's x (the palm's
// narrow side leads: it overhangs the fingers by less) or, `along_closing`,
// along G's y (the front finger's outer face meets the object). With a
// `lean` (rad) the approach leans back against the push, about the
// horizontal axis across it, so that the wrist and the last links stand
// further from a wall behind the start.
Eigen::Isometry3d PushPose(const Eigen::Vector3d& tcp_W, const Eigen::Vector3d& d, bool along_closing,
                           double lean = 0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z = -Eigen::Vector3d::UnitZ(), lead = d.normalized();
  const Eigen::Vector3d y = along_closing ? lead : z.cross(lead);
  X.linear().col(0) = y.cross(z);
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  if (lean != 0) X.linear() = Eigen::AngleAxisd(lean, Eigen::Vector3d::UnitZ().cross(lead)) * X.linear();
  X.translation() = tcp_W;
  return X;
}

// A roll's TCP: the closing axis across the roll.
Eigen::Isometry3d RollPose(const Eigen::Vector3d& tcp_W, const Eigen::Vector3d& d, double lean) {
  return PushPose(tcp_W, d, false, lean);
}

// Is the gripper free at every pose from a to b (1 cm apart at most)?
bool LineFree(const CollisionWorld& check, const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, bool check_target) {
  const int steps = std::max(1, int(std::ceil((b.translation() - a.translation()).norm() / 0.01)));
  for (int k = 0; k <= steps; ++k) {
    Eigen::Isometry3d X = a;
    X.translation() = a.translation() + (b.translation() - a.translation()) * (double(k) / steps);
    if (check.GripperCollides(X, check_target)) return false;
  }
  return true;
}

// Why a candidate has no stroke, or kFree.
enum class StrokeBlock { kFree, kStart, kStroke, kWithdrawal };

// Candidate c's poses checked in path order for the closed gripper of
// `check`: the descent onto the start free of everything, the target
// included; the stroke (a roll's press, then its travel) and the
// withdrawal free of everything but the target. The first that is not.
StrokeBlock CheckStroke(const CollisionWorld& check, const PushCandidate& c) {
  if (!LineFree(check, c.X_WAbove, c.X_WStart, true)) return StrokeBlock::kStart;
  if (c.roll && !LineFree(check, c.X_WStart, c.X_WPress, false)) return StrokeBlock::kStroke;
  if (!LineFree(check, c.roll ? c.X_WPress : c.X_WStart, c.X_WEnd, false)) return StrokeBlock::kStroke;
  if (!LineFree(check, c.X_WEnd, c.X_WUp, false)) return StrokeBlock::kWithdrawal;
  return StrokeBlock::kFree;
}

// The candidate's start, stroke and withdrawal for the closed gripper of
// `check` (its target set), over the fingers' lane (behind the centre, then
// up to 3 cm to either side), the gripper's two ways round and two contact
// heights (the lower first): the start free of everything and
// backed off where needed, the descent onto it free of everything, the
// stroke and the withdrawal free of everything but the target. The
// furthest any of them came, when none is free.
StrokeBlock PlaceStroke(const CollisionWorld& check, const std::vector<Eigen::Vector3d>& surface, double lowest,
                        double highest, double above_z, const Gripper& gripper, const PushOptions& options,
                        PushCandidate* c) {
  const Eigen::Vector3d& d = c->direction_W;
  const Eigen::Vector3d& centre = c->centre_W;  // RankCandidates' surface centre
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(d);
  StrokeBlock furthest = StrokeBlock::kStart;
  // Behind the centre first; then off it to either side, where the object
  // meets a wall or a neighbour behind its centre but not behind its side:
  // pushed there it turns away as it slides.
  for (const double lateral : {0.0, 0.01, -0.01, 0.02, -0.02, 0.03, -0.03})
    for (const bool along_closing : {false, true}) {
      // The closed fingers' extent ahead of the TCP and to its sides.
      const double front = along_closing ? gripper.finger_size.y() : 0.5 * gripper.finger_size.x();
      const double side = along_closing ? 0.5 * gripper.finger_size.x() : gripper.finger_size.y();
      for (const double share : {options.contact_height_share, 2 * options.contact_height_share}) {
        const double tip_z = std::max(options.floor_clearance, lowest + std::min(share, 0.9) * (highest - lowest));
        // The object's extent behind the fingers' lane, against the push:
        // behind the centre, all of it; off the centre, what the fingers
        // would meet (in the lane, from their tips up), which must be a
        // tenth of the surface at least, or the push would miss it.
        double back = -std::numeric_limits<double>::infinity();
        std::size_t met = 0;
        for (const Eigen::Vector3d& p : surface) {
          if (lateral != 0 && (std::abs((p - centre).dot(across) - lateral) > side || p.z() < tip_z ||
                               p.z() > tip_z + gripper.finger_size.z()))
            continue;
          back = std::max(back, -(p - centre).dot(d));
          ++met;
        }
        if (10 * met < surface.size()) continue;
        for (double backoff = 0; backoff <= options.max_start_backoff + 1e-9; backoff += 0.005) {
          Eigen::Vector3d start = centre + lateral * across - (back + front + options.start_gap + backoff) * d;
          start.z() = tip_z;
          c->X_WStart = PushPose(start, d, along_closing);
          c->X_WAbove = PushPose(Eigen::Vector3d(start.x(), start.y(), above_z), d, along_closing);
          c->X_WEnd = PushPose(start + (options.start_gap + backoff + c->distance) * d, d, along_closing);
          c->X_WUp = PushPose(Eigen::Vector3d(c->X_WEnd.translation().x(), c->X_WEnd.translation().y(), above_z), d,
                              along_closing);
          const StrokeBlock block = CheckStroke(check, *c);
          if (block == StrokeBlock::kStart) continue;  // backed off further
          if (block == StrokeBlock::kFree) return block;
          furthest = std::max(furthest, block);
          break;
        }
      }
    }
  return furthest;
}

// A roll's hover, press, travel and withdrawal for the closed gripper of
// `check`: the fingertips over the top line, shifted along the roll and
// along the axis where the palm would meet a wall (their width still
// covering the line, their thickness still on the cylinder), the descent to
// just above it free of everything, the press, the travel and the
// withdrawal free of everything but the target.
StrokeBlock PlaceRoll(const CollisionWorld& check, double above_z, const Gripper& gripper, double margin,
                      const PushOptions& options, PushCandidate* c) {
  const LyingCylinder& cyl = c->cylinder;
  const Eigen::Vector3d& d = c->direction_W;
  const double top_z = cyl.mid_W.z() + cyl.radius, half_width = 0.5 * gripper.finger_size.x();
  // Upright, the can rolls under the flat fingertips at half their speed
  // until their rear edge pushes it; leaning, their front edge pushes from
  // behind the top line all the way.
  const double travel = c->lean > 0 ? c->distance : 2 * c->distance;
  const double max_along = std::max(0.0, cyl.half_length - gripper.finger_size.y());
  const Eigen::Vector3d axis = Eigen::Vector3d(cyl.axis_W.x(), cyl.axis_W.y(), 0).normalized();
  // Leaning, the fingertips' front edge is their lowest line: it is the
  // one placed on the top line.
  const Eigen::Vector3d edge_W = RollPose(Eigen::Vector3d::Zero(), d, c->lean) * Eigen::Vector3d(half_width, 0, 0);
  const Eigen::Vector3d contact_offset = c->lean > 0 ? edge_W : Eigen::Vector3d::Zero();
  auto pose_at = [&](Eigen::Vector3d contact, double z) {
    contact.z() = z;
    return RollPose(contact - contact_offset, d, c->lean);
  };
  StrokeBlock furthest = StrokeBlock::kStart;
  for (const double along : {0.0, 0.01, -0.01, 0.02, -0.02, 0.03, -0.03, 0.04, -0.04}) {
    if (std::abs(along) > max_along + 1e-9) continue;
    // Upright: the fingertips' centre off the top line by a share of their
    // half width (they still cover it). Leaning: their front edge behind
    // the top line by a share of where the leaning face would touch the
    // circle, so the edge's normal force points along the roll.
    const std::vector<double> offsets =
        c->lean > 0 ? std::vector<double>{-0.5, -0.25, -0.75}
                    : std::vector<double>{0.0, 0.4, -0.4, 0.8, -0.8, 0.95, -0.95};
    const double unit = c->lean > 0 ? cyl.radius * std::sin(c->lean) : half_width;
    for (const double share : offsets) {
      const Eigen::Vector3d at = cyl.mid_W + share * unit * d + along * axis;
      // The circle's height under the contact.
      const double off = share * unit;
      const double surface_z = cyl.mid_W.z() + std::sqrt(std::max(0.0, cyl.radius * cyl.radius - off * off));
      const double contact_z = c->lean > 0 ? surface_z : top_z;
      c->X_WStart = pose_at(at, contact_z + margin + 0.003);
      c->X_WAbove = pose_at(at, above_z);
      c->X_WPress = pose_at(at, contact_z - options.roll_press);
      c->X_WEnd = pose_at(at + travel * d, contact_z - options.roll_press);
      c->X_WUp = pose_at(at + travel * d, above_z);
      const StrokeBlock block = CheckStroke(check, *c);
      if (block == StrokeBlock::kFree) return block;
      furthest = std::max(furthest, block);
    }
  }
  return furthest;
}

// Every (object, direction) with room to slide and not failed before, best first: the longer free
// way to the walls (up to 10 cm), the less the slid object lands in
// something and the less of it lies under something (what it would drag or
// jam against), and towards the box's centre.
std::vector<PushCandidate> RankCandidates(const PickRequest& request, const std::vector<std::size_t>& objects,
                                          const std::vector<TargetScene>& scenes, const PushOptions& options) {
  std::vector<PushCandidate> candidates;
  std::vector<double> held_down(objects.size(), 0.0);  // per object: its share under something
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const RecognizedObject& o = request.recognition->objects[objects[k]];
    const std::vector<Eigen::Vector3d> surface = SurfaceW(request.databases[o.database]->artifact(), o.X_WO);
    if (surface.empty()) continue;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : surface) centre += p;
    centre /= double(surface.size());
    const Eigen::Vector2d to_centre = -o.X_WO.translation().head<2>();
    held_down[k] = ShareIntoClutter(surface, Eigen::Vector3d::UnitX(), 0.0, scenes[k], request.options.collision_margin);
    auto add = [&](const Eigen::Vector3d& direction_W, const LyingCylinder* roll, double lean = 0) {
      PushCandidate c;
      c.object = objects[k];
      c.roll = roll != nullptr;
      if (roll) c.cylinder = *roll;
      c.lean = lean;
      c.direction_W = direction_W;
      c.centre_W = centre;
      const bool failed_before = std::any_of(options.failed.begin(), options.failed.end(), [&](const auto& f) {
        return (f.centre_W - centre).norm() < 0.02 && f.direction_W.dot(c.direction_W) > std::cos(M_PI / 6);
      });
      if (failed_before) return;
      const double free = FreeWayToWalls(surface, c.direction_W, request.world.box, request.options.collision_margin);
      c.distance = std::min(options.distance, free);
      if (c.distance < options.min_distance) return;
      const double clutter =
          ShareIntoClutter(surface, c.direction_W, c.distance, scenes[k], request.options.collision_margin);
      const double centreward = to_centre.norm() > 1e-6 ? c.direction_W.head<2>().dot(to_centre.normalized()) : 0.0;
      c.score = std::min(free, 0.10) - 0.2 * clutter - 0.2 * held_down[k] + 0.02 * centreward;
      candidates.push_back(c);
    };
    for (int i = 0; i < options.directions; ++i) {
      const double angle = 2 * M_PI * i / options.directions;
      add(Eigen::Vector3d(std::cos(angle), std::sin(angle), 0), nullptr);
    }
    // A lying cylinder also rolls: either way across its axis, and the
    // directions within 30 degrees of across, where the component along the
    // axis drags it off a wall its end is near (it rolls across and slides
    // along).
    LyingCylinder lying;
    if (options.roll && FindLyingCylinder(request.databases[o.database]->artifact(), o.X_WO, surface, &lying)) {
      const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(lying.axis_W).normalized();
      std::vector<Eigen::Vector3d> ways = {across, -across};
      for (int i = 0; i < options.directions; ++i) {
        const double angle = 2 * M_PI * i / options.directions;
        const Eigen::Vector3d d(std::cos(angle), std::sin(angle), 0);
        if (std::abs(d.dot(lying.axis_W)) <= 0.5) ways.push_back(d);
      }
      // Upright first; leaning back where the wrist would meet a wall.
      for (const Eigen::Vector3d& d : ways)
        for (const double lean : {0.0, 15 * M_PI / 180, 30 * M_PI / 180}) add(d, &lying, lean);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const PushCandidate& a, const PushCandidate& b) { return a.score > b.score; });
  return candidates;
}

// The stroke as one straight-line segment, or a roll's two: down onto the
// top line, then across.
//
// The stroke keeps the timing from before issue 16 (a stop at every
// waypoint): at a constant 3 cm/s the rolling can's mesh facets gave
// one-step contact peaks of 16 N under the 8 N drive cap, against at most
// 10 N stopping and going (PushTest.ACanAlongAWallIsRolledFreeAndThenHasAGrasp).
// A guarded move at a few cm/s gains little from not stopping. `planner`
// times with the previous timing, so that it checks the polyline the
// stroke follows.
SegmentOutcome PlanStroke(ReachPlanner& planner, const PushCandidate& c, const JointVector& q_from,
                          const Eigen::Isometry3d& X_BW, const RobotModel& arm, const IkOptions& ik) {
  SegmentOutcome press = planner.PlanLine(Segment::kPush, q_from, X_BW * (c.roll ? c.X_WPress : c.X_WEnd), ik);
  if (!press) return press;
  if (c.roll) {
    SegmentOutcome travel = planner.PlanLine(Segment::kPush, press.path.joints.back(), X_BW * c.X_WEnd, ik);
    if (!travel) return travel;
    press.path.joints.insert(press.path.joints.end(), travel.path.joints.begin() + 1, travel.path.joints.end());
    // The two checked lines joined, timed again as one (the planner's timing).
    TimeParameterize(arm, &press.path, planner.options().timing);
  }
  return press;
}

// The five segments of candidate c, planned for the arm of `check`; false
// with `message` naming the one that failed.
bool PlanSegments(const CollisionWorld& check, const PushCandidate& c, const JointVector& q_over,
                  const PickRequest& request, const PickWorld& world, const PushOptions& options,
                  std::vector<TimedPath>* segments, std::string* message) {
  const PickOptions& po = request.options;
  const Eigen::Isometry3d X_BW = world.X_WB.inverse();
  const RobotModel& arm = check.robot();
  // Over the start, in a configuration that reaches the start too without
  // its links meeting anything (the wrist over a wall would meet it on the
  // way down).
  auto reaches_down = [&](const JointVector& q) {
    if (check.RobotCollides(q, false)) return false;
    const IkResult down = SolveIk(arm, X_BW * c.X_WStart, q, po.ik);
    return down && arm.WithinLimits(down.q) && !check.RobotCollides(down.q, true);
  };
  const IkResult above = SolveIkFromSeeds(arm, X_BW * c.X_WAbove, {q_over, world.q_start}, po.ik, reaches_down);
  if (!above) return *message = "no collision-free IK above the push's start", false;
  ReachPlanner planner(&check, po.planning);
  ReachPlanner stroke_planner(&check, po.planning.WithPreviousTiming());
  SegmentOutcome s = planner.PlanJoint(Segment::kOverBox, world.q_start, q_over, request.deadline);
  if (s) segments->push_back(std::move(s.path)), s = planner.PlanJoint(Segment::kToPregrasp, q_over, above.q, request.deadline);
  if (s) segments->push_back(std::move(s.path)), s = planner.PlanLine(Segment::kDescend, above.q, X_BW * c.X_WStart, po.ik);
  if (s) segments->push_back(std::move(s.path)), s = PlanStroke(stroke_planner, c, segments->back().joints.back(), X_BW, arm, po.ik);
  if (s) {
    // Slow along the stroke: the guarded move reads the force it stops at.
    const double length = c.roll ? (c.X_WPress.translation() - c.X_WStart.translation()).norm() +
                                       (c.X_WEnd.translation() - c.X_WPress.translation()).norm()
                                 : (c.X_WEnd.translation() - c.X_WStart.translation()).norm();
    const double stretch = std::max(1.0, length / options.speed / std::max(s.path.duration(), 1e-9));
    StretchTime(stretch, &s.path);
    segments->push_back(std::move(s.path));
    s = planner.PlanLine(Segment::kWithdraw, segments->back().joints.back(), X_BW * c.X_WUp, po.ik);
  }
  if (!s) return *message = std::string(SegmentToString(s.path.segment)) + ": " + s.message, false;
  segments->push_back(std::move(s.path));
  double t = 0;
  for (TimedPath& segment : *segments) segment.start = t, t += segment.duration();
  return true;
}

PushResult Failed(PushResult result, PushStatus status, std::string message) {
  result.status = status;
  result.message = std::move(message);
  return result;
}

// One arm's push: `world` is the request's, with that arm's base and start.
PushResult PushWithArm(const PickRequest& request, const PickWorld& world, const PushOptions& options) {
  const Clock::time_point start = Clock::now();
  PushResult result;
  result.max_contact_force = options.max_contact_force;
  std::vector<std::size_t> objects;
  for (std::size_t i = 0; i < request.recognition->objects.size(); ++i)
    if (!request.only_object || *request.only_object == i) objects.push_back(i);
  // Step 1: each object's scene (everything but it), as a pick builds it.
  PickWorkspace local;
  PickWorkspace& workspace = request.workspace ? *request.workspace : local;
  WorldPoints(*request.scan, &workspace.points_W);
  std::optional<NeighbourShadows> shadows;
  if (request.options.exact_neighbours) shadows = ComputeNeighbourShadows(workspace.points_W, request);
  std::vector<TargetScene> scenes;
  for (const std::size_t o : objects)
    scenes.push_back(BuildTargetScene(workspace.points_W, request, o, world, &workspace, shadows ? &*shadows : nullptr));
  // Step 2: the candidates, best first.
  const std::vector<PushCandidate> ranked = RankCandidates(request, objects, scenes, options);
  std::string last = "none";
  int blocked[3] = {0, 0, 0};  // no free start (descent), stroke, withdrawal
  std::optional<JointVector> q_over;
  for (const PushCandidate& ranked_c : ranked) {
    if (Clock::now() > request.deadline) return Failed(result, PushStatus::kTimeout, "the deadline passed while planning a push");
    if (result.planned >= options.max_planned) break;
    PushCandidate c = ranked_c;
    const std::size_t k = std::size_t(std::find(objects.begin(), objects.end(), c.object) - objects.begin());
    const RecognizedObject& o = request.recognition->objects[c.object];
    const schema::ArtifactView& model = request.databases[o.database]->artifact();
    // Step 3: the closed gripper's start, stroke and withdrawal.
    RobotModel arm = *request.robot;
    arm.AttachGripper(model.gripper, 0.0);
    CollisionWorld check = scenes[k].World(&arm, world, request.options.collision_margin);
    check.SetTarget(model.distance_grid, o.X_WO);
    const std::vector<Eigen::Vector3d> surface = SurfaceW(model, o.X_WO);
    double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
    for (const Eigen::Vector3d& p : surface) lowest = std::min(lowest, p.z()), highest = std::max(highest, p.z());
    const double top = std::max({world.box.wall_height, scenes[k].map.max_height(), scenes[k].neighbours_top, highest});
    const StrokeBlock block =
        c.roll ? PlaceRoll(check, top + options.above_clearance, model.gripper, request.options.collision_margin,
                           options, &c)
               : PlaceStroke(check, surface, lowest, highest, top + options.above_clearance, model.gripper, options, &c);
    if (block != StrokeBlock::kFree) {
      ++blocked[int(block) - 1];
      continue;
    }
    ++result.candidates;
    // Step 4: IK and the five segments.
    if (!q_over) q_over = SolveOverBox(check, world, request.options);
    if (!q_over) return Failed(result, PushStatus::kNoPush, "the arm cannot reach its waypoint over the box");
    ++result.planned;
    std::vector<TimedPath> segments;
    if (!PlanSegments(check, c, *q_over, request, world, options, &segments, &last)) continue;
    result.object = int(c.object);
    result.kind = c.roll ? PushKind::kRoll : PushKind::kSlide;
    if (c.roll) result.max_contact_force = options.roll_force;
    result.direction_W = c.direction_W;
    result.centre_W = c.centre_W;
    result.distance = c.distance;
    result.X_WStart = c.X_WStart;
    result.X_WEnd = c.X_WEnd;
    result.segments = std::move(segments);
    result.planning_s = SecondsSince(start);
    return result;
  }
  result.planning_s = SecondsSince(start);
  return Failed(result, PushStatus::kNoPush,
                "of " + std::to_string(ranked.size()) + " pushes with room to slide, " + std::to_string(blocked[0]) +
                    " have no free start, " + std::to_string(blocked[1]) + " no free stroke, " +
                    std::to_string(blocked[2]) + " no free withdrawal; " + std::to_string(result.planned) +
                    " planned (last failure: " + last + ")");
}

}  // namespace

PushResult PlanPush(const PickRequest& unbounded, const PushOptions& options) {
  PickRequest request = unbounded;
  if (unbounded.deadline == Clock::time_point::max() && unbounded.options.max_seconds > 0 &&
      unbounded.options.max_seconds <= 3600)
    request.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(unbounded.options.max_seconds));
  PushResult invalid;
  std::string error;
  if (!request.scan || !request.robot || !request.recognition)
    return Failed(invalid, PushStatus::kInvalidRequest, "a push needs a scan, a robot and the scan's recognition");
  if (!options.IsValid(&error) || !request.options.IsValid(&error) || !request.world.IsValid(*request.robot, &error))
    return Failed(invalid, PushStatus::kInvalidRequest, error);
  if (!request.scan->has_viewpoint)
    return Failed(invalid, PushStatus::kInvalidRequest, "the scan has no VIEWPOINT (camera pose): pushing needs the world frame");
  for (const RecognizedObject& o : request.recognition->objects)
    if (o.database >= request.databases.size() || !request.databases[o.database])
      return Failed(invalid, PushStatus::kInvalidRequest, "a recognised object refers to a database the request lacks");
  if (request.only_object && *request.only_object >= request.recognition->objects.size())
    return Failed(invalid, PushStatus::kInvalidRequest, "only_object is not an index of a recognised object");
  if (request.recognition->objects.empty()) return Failed(invalid, PushStatus::kNoPush, "no object was recognised to push");
  PushResult first = PushWithArm(request, ArmWorld(request, 0), options);
  if (first.status != PushStatus::kNoPush || !request.world.second_arm) return first;
  PushResult second = PushWithArm(request, ArmWorld(request, 1), options);
  second.arm = 1;
  if (!second) second.message = "first arm: " + first.message + "; second arm: " + second.message;
  return second;
}

}  // namespace graspdb::grasping
