// One pick (DESIGN.md §1 Grasping): the recognised objects' grasps placed in
// the world, pruned in stages of increasing cost (approach from below, the
// height map and the box, collision-free IK, reach planning), and the first
// survivor's segmented, time-parameterised plan.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "graspdb/grasping/collision_world.h"
#include "graspdb/grasping/inverse_kinematics.h"
#include "graspdb/grasping/reach_planning.h"
#include "graspdb/recognition/database.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/recognition/scan_cloud.h"

namespace graspdb::grasping {

// Where the robot stands and where it starts.
struct PickWorld {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // robot base in W
  primitives::TransportBox box;
  JointVector q_start;
  // The "over the box" waypoint: the TCP this high above the box floor's
  // centre (m), pointing down.
  double over_box_height = 0.45;
  // Where a picked object is put down: a point on the table outside the box
  // (W); the object's centre (of its box as held) goes down over it, its
  // lowest point just above it.
  Eigen::Vector3d place_W = Eigen::Vector3d(0.5, -0.35, -0.01);
  // Further places on the table (W), tried in this order when the held
  // object cannot be put down at place_W in any of PickOptions::place_turns
  // (what lies beside it, or a wall under a link, blocks every turn): e.g.
  // the free spots beside what was put down before. At most kMaxPlaces in all.
  std::vector<Eigen::Vector3d> more_places_W;
  static constexpr int kMaxPlaces = 8;
  // An optional second arm (the same model at another base): planned for
  // when the first finds no feasible reach (the paper's run 5).
  struct Arm {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // its base in W
    JointVector q_start;
    std::optional<Eigen::Vector3d> place_W;  // its own place (W); absent: the world's
    std::vector<Eigen::Vector3d> more_places_W;  // with its own place: its further places
  };
  std::optional<Arm> second_arm;
  // Further solids in W the arm must not touch (m): objects already put down
  // on the table, fixtures. Pick adds the other arm, at its current joints,
  // itself.
  std::vector<primitives::OrientedBox> obstacles_W;
  [[nodiscard]] bool IsValid(const RobotModel& robot, std::string* error) const;
  // The planning scene's solids: the box's, then obstacles_W.
  std::vector<primitives::OrientedBox> Solids() const;
};

// Boxes in W enclosing the collision shapes of `robot` (its links, not a
// gripper) at joints q with its base at X_WB: the other arm as an obstacle.
std::vector<primitives::OrientedBox> ArmObstacles(const RobotModel& robot, const Eigen::Isometry3d& X_WB,
                                                  const JointVector& q);

// The default world: the shipped arm beside the box's long side (-y),
// folded over the box.
PickWorld DefaultPickWorld(int dof);

struct PickOptions {
  HeightMapOptions height_map;
  IkOptions ik;
  PlanningOptions planning;
  // Grasps whose approach direction is more than this from straight down are
  // dropped as "from below" (the gripper cannot come up or sideways into a pile).
  double max_approach_angle = 70.0 * M_PI / 180.0;
  double collision_margin = 0.005;  // m, on every test against the scene
  // The recognised neighbours of the target are exact obstacles (their
  // artifacts' distance grids at their poses) instead of height-map columns
  // raised by their noisy points: a scan point within collision_margin of a
  // neighbour's surface is the neighbour's, and occupies in the height map
  // only the unseen space behind the neighbour's body (from its underside
  // down), as deep as the thinnest loaded model's smallest bounding-box
  // extent (what hides under a body touches it, and is at least that
  // thick); what lies deeper under a neighbour is free.
  // false: every point but the target's raises its column (before issue 14).
  bool exact_neighbours = true;
  // With exact_neighbours, the scan points no recognised object explains
  // (an object not recognised, clutter, a sensor's stray pixels) occupy the
  // unseen space behind them the same way: from the point down, as deep as
  // a neighbour's shadow. What hides behind a measured surface touches it
  // and is at least the thinnest loaded model thick. The camera looks
  // down, so "behind" is taken as straight down (a ray at the box's corner
  // leans 20 degrees from it). true: their columns reach the floor (the
  // paper's map, and this project's before issue 14's ninth session).
  bool unexplained_to_floor = false;
  // Scan points closer than this to the recognised target's surface are its
  // own, not obstacles (m).
  double own_point_distance = 0.01;
  // Scan points this close to the box (floor, walls, rim) are the box's (m):
  // about 3 sigma of the Kinect's depth noise at 1 m. The box itself is
  // checked as exact geometry.
  double box_point_distance = 0.007;
  // A grasp may be backed off along its approach by up to this (m), in steps
  // of grasp_retreat_step (m), when its fingertips would touch what lies
  // under the object: the same grasp as long as the contact stays on the
  // pads, at least pad_contact_margin (m) from their end, so by at most half
  // the pad length less that margin; on a cylinder's side or a sphere, by at
  // most how far the fingertips reach past the widest line less that margin
  // (backed off further, they press on the far side of it and squeeze the
  // object out of the jaws).
  double max_grasp_retreat = 0.012;
  double grasp_retreat_step = 0.004;
  double pad_contact_margin = 0.005;
  // Each grasp is also tried turned about every continuous symmetry axis of
  // its object, at this many even turns (the object's pose about such an
  // axis is arbitrary, so its grasps are too); discrete symmetries give one
  // copy per symmetric pose.
  int continuous_symmetry_copies = 4;  // in [1, 36]
  // A pick whose objects' grasps in their symmetric poses would make more
  // candidates than this is refused before any is built (kInvalidRequest):
  // about 300 bytes each. The demo's 8 objects make 5342; artifacts carry at
  // most 100 000 grasp copies each (kMaxGraspCopies in schema/types.h).
  uint64_t max_candidates = 250000;
  int max_planned = 12;  // candidates tried by the planner before giving up
  // Approach with the jaws wide open where the height map allows it (else
  // grasp width + the gripper's clearance).
  bool open_wide = true;
  // After the grasp: the object is lifted straight up by at least this (m),
  // and further until its lowest point clears the walls and everything the
  // height map holds by carry_clearance; then carried to the place and put
  // down from place_clearance above the table.
  double lift_height = 0.10;
  double carry_clearance = 0.03;
  double place_clearance = 0.01;
  // Turns about the vertical tried in order for putting the object down,
  // when the first has no collision-free IK or plan (rad): any turn puts it
  // down as well.
  std::vector<double> place_turns = {0.0, M_PI / 2, -M_PI / 2, M_PI, M_PI / 4, -M_PI / 4, 3 * M_PI / 4, -3 * M_PI / 4};
  // The plan waits this long after each gripper command (s), and holds the
  // lifted object at least min_hold_time (s) before it lets go.
  double gripper_dwell = 0.5;
  double min_hold_time = 2.5;        // the simulator judges 2 s: half a second to spare
  bool fixed_segment_order = false;  // ablation: plan in path order, not by failure probability
  // A finite time budget (s) for a request without a deadline: Pick returns
  // kTimeout, with what it counted so far, at its start + max_seconds
  // (recognition inside Pick shares it). A deadline replaces it. A benchmarked pick's p99 is under
  // 1 s; the README's demo pick takes 0.27 s.
  double max_seconds = 10.0;
  // Threads for the grasp candidates' gripper tests (stage 2; 0: the
  // machine's, std::thread::hardware_concurrency). The plan is the same
  // whatever the count. Recognition inside Pick has its own
  // (recognition_options.threads).
  int threads = 0;
  // A pick's random numbers come from ik.seed (IK restarts) and
  // planning.seed (every planned segment) only.
  [[nodiscard]] bool IsValid(std::string* error) const;
};

// Reusable buffers of one caller (one per thread): picks on scans of the
// same size then allocate almost nothing.
struct PickWorkspace {
  std::vector<Eigen::Vector3f> points_W;  // the scan in W
  std::vector<char> own;                  // per point: the target's own?
  std::vector<char> neighbour;            // per point: a recognised neighbour's (exact neighbours)?
  std::vector<float> tops_W;              // per point, where its occupied band ends (exact neighbours)
  std::vector<float> bottoms_W;           // per point, where its occupied band begins (exact neighbours)
};

// The whole pick in one call: the scan (in C, with X_WC), the databases,
// the robot and its world (base, box, q_start, place, optional second arm),
// a deadline. Without a recognition result Pick recognises the objects
// first (with recognition_options) and returns them in
// PickResult::recognition.
struct PickRequest {
  std::vector<const recognition::Database*> databases;                 // as given to recognition (indices match)
  const recognition::ScanCloud* scan = nullptr;                        // the cloud in C and its VIEWPOINT X_WC
  const recognition::RecognitionResult* recognition = nullptr;         // optional: objects already recognised in `scan`
  recognition::RecognitionOptions recognition_options;                 // when Pick recognises them itself
  recognition::RecognitionWorkspace* recognition_workspace = nullptr;  // optional
  const RobotModel* robot = nullptr;                                   // the arm; Pick mounts the artifact's gripper
  PickWorld world;
  PickOptions options;
  SegmentFailureModel* failure_model = nullptr;  // optional, kept by the caller across picks
  PickWorkspace* workspace = nullptr;            // optional
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  // When set (s): the scan must carry ScanCloud::captured_at, no older than
  // this and not in the future (beyond 1 s of clock skew), or the pick is
  // refused (kInvalidRequest): the pile may have changed since.
  std::optional<double> max_scan_age;
  // When set: pick only this recognised object (an index into the
  // recognition's objects); the others stay in the scene as neighbours.
  std::optional<std::size_t> only_object;
  std::function<void(const std::string&)> log;
};

// The stages that prune grasp candidates, in the order they run (tests of
// increasing cost).
enum class PickStage { kFromBelow, kHeightMap, kIk, kPlanning };
inline constexpr const char* kPickStageNames[] = {"from_below", "height_map", "ik", "planning"};
inline const char* PickStageToString(PickStage stage) { return EnumName(kPickStageNames, stage); }

struct GraspCandidate {
  std::size_t object = 0;  // index into RecognitionResult::objects
  std::size_t grasp = 0;   // index into the artifact's grasps
  int variant = 0;         // which symmetric copy (0 = as stored)
  std::string key;         // the artifact grasp's stable key (filled for the chosen grasp)
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();    // grasp pose of the TCP, in W
  Eigen::Isometry3d X_WPre = Eigen::Isometry3d::Identity();  // pre-grasp pose, in W
  double width = 0, score = 0;
  double opening = 0;  // m between the jaws on the approach (set by the height-map stage)
  double retreat = 0;  // m backed off along the approach from the stored grasp
  int object_rank = 0;
  std::optional<PickStage> removed_by;  // the stage that removed it; empty while it survives
  std::string failure;                  // why planning removed it (kPlanning only)
};

// What each stage removed. Objects are evaluated lazily in rank order, so
// candidates of objects after the picked one are `not_evaluated`.
struct CandidateCounts {
  int total = 0, from_below = 0, height_map = 0, ik = 0, planning = 0, not_evaluated = 0;
};

enum class GripperCommand { kOpen, kClose };
inline constexpr const char* kGripperCommandNames[] = {"open", "close"};
inline const char* GripperCommandToString(GripperCommand command) { return EnumName(kGripperCommandNames, command); }

// A gripper command on the plan's clock: open to `width` (m between the
// jaws), or close on an object `width` wide (the jaws press on until the
// gripper's force limit).
struct GripperEvent {
  double t = 0;  // s from the plan's start
  GripperCommand command = GripperCommand::kOpen;
  double width = 0;  // m
};

enum class PickStatus { kOk, kNoObjects, kNoFeasibleGrasp, kTimeout, kInvalidRequest };
inline constexpr const char* kPickStatusNames[] = {"ok", "no_objects", "no_feasible_grasp", "timeout",
                                                   "invalid_request"};
inline const char* PickStatusToString(PickStatus status) { return EnumName(kPickStatusNames, status); }

// Seconds. collision_free: to the first candidate (in rank order) clear of
// the height map and the box; selection: to the first through IK as well.
struct PickTimings {
  double collision_free_s = 0, selection_s = 0, ik_s = 0, planning_s = 0, total_s = 0;
};

struct PickResult {
  PickStatus status = PickStatus::kOk;
  std::string message;  // why, unless kOk
  int object = -1;      // index into RecognitionResult::objects
  int arm = 0;          // 0: the world's arm; 1: its second_arm
  GraspCandidate grasp;
  // The over-the-box waypoint, pre-grasp, grasp, lifted and put-down configurations.
  JointVector q_over, q_pregrasp, q_grasp, q_lift, q_place;
  // over_box, to_pregrasp, approach, lift, retreat (in path order), each
  // with its start on the plan's clock; the gripper commands between them.
  std::vector<TimedPath> segments;
  std::vector<GripperEvent> gripper;
  std::vector<Segment> planning_order;  // the order the approach's segments were planned in
  CandidateCounts candidates;
  std::vector<GraspCandidate> all_candidates;  // every candidate with its fate
  PickTimings timings;
  // The recognition Pick ran itself (when the request brought none):
  // `object` indexes its objects.
  recognition::RecognitionResult recognition;
  double recognition_s = 0;
  explicit operator bool() const { return status == PickStatus::kOk; }
};

PickResult Pick(const PickRequest& request);

// The height map a pick of `object` uses: centred on it, over the box's
// inside, from every scan point (W) but the object's own (its support and
// every point within options.own_point_distance of its placed surface) and
// the box's (within options.box_point_distance of its solids).
HeightMap TargetHeightMap(const std::vector<Eigen::Vector3f>& points_W, const recognition::RecognizedObject& object,
                          const recognition::Database& database, const PickWorld& world, const PickOptions& options,
                          std::vector<char>* own_scratch);

// Marks in `own` (one per point) the points that are `object`'s (its
// support and every point within options.own_point_distance of its placed
// surface) and the box's (within options.box_point_distance of its solids):
// what TargetHeightMap leaves out.
void MarkOwnPoints(const std::vector<Eigen::Vector3f>& points_W, const recognition::RecognizedObject& object,
                   const recognition::Database& database, const PickWorld& world, const PickOptions& options,
                   std::vector<char>* own);

// The world one arm of the request plans in (0: the world's arm, 1: its
// second arm): that arm's base, start and place, the other arm at its
// start as an obstacle.
PickWorld ArmWorld(const PickRequest& request, int arm);

// The waypoint over the box (TCP pointing straight down at over_box_height
// above the floor's centre), collision-free, solved from the start.
std::optional<JointVector> SolveOverBox(const CollisionWorld& check, const PickWorld& world,
                                        const PickOptions& options);

// Stage 2's test of the lift, with `closed` holding the gripper at the
// grasp's width: X_WG itself if the closed gripper meets something there;
// else the first pose, straight up from X_WG over lift_height in 1 cm steps,
// at which it does, when backing out along the approach (to X_WPre, 1 cm
// steps) is blocked too; nullopt when either way is free of the gripper. The planner's lift (PlanLift) takes one of
// these two straight lines with this gripper on them, so a candidate blocked
// both ways has no lift (issue 14: tilted grasps under a neighbour's
// overhang used up max_planned at the lift).
std::optional<Eigen::Isometry3d> BlockedLift(const CollisionWorld& closed, const GraspCandidate& c,
                                             const PickOptions& options);

// What the arm must avoid while it picks one target, besides the solids:
// the height map of the scan's other points and the recognised neighbours
// as exact obstacles (PickOptions::exact_neighbours).
struct TargetScene {
  HeightMap map;
  std::vector<PlacedGrid> neighbours;
  double shadow_depth = 0;                   // m: how deep the unseen space behind a neighbour's body is occupied
  double neighbours_top = HeightMap::kFree;  // m: the neighbours' highest point (the map holds their shadows)
  // A collision world over this scene (the map and neighbours must outlive it).
  CollisionWorld World(const RobotModel* robot, const PickWorld& world, double margin) const;
};
// Per scan point, the recognised object whose surface (within
// collision_margin) explains it (-1: none) and where the point's column
// leaves that object's body below it (m, W).
struct NeighbourShadows {
  std::vector<int> owner;
  std::vector<float> under_z;
};
NeighbourShadows ComputeNeighbourShadows(const std::vector<Eigen::Vector3f>& points_W, const PickRequest& request);
// The scene of one target (`shadows`: computed once per scan and reused for
// every target of a pick; computed here when null).
TargetScene BuildTargetScene(const std::vector<Eigen::Vector3f>& points_W, const PickRequest& request,
                             std::size_t target, const PickWorld& world, PickWorkspace* workspace,
                             const NeighbourShadows* shadows = nullptr);

// The scan's points in W (NaN stays NaN), into `points_W`.
void WorldPoints(const recognition::ScanCloud& scan, std::vector<Eigen::Vector3f>* points_W);

}  // namespace graspdb::grasping
