// One pick (DESIGN.md §1 Grasping): the recognised objects' grasps placed in
// the world, pruned in stages of increasing cost (approach from below, the
// height map and the box, collision-free IK, reach planning), and the first
// survivor's segmented, time-parameterised plan.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "graspdb/runtime/collision_world.h"
#include "graspdb/runtime/database.h"
#include "graspdb/runtime/inverse_kinematics.h"
#include "graspdb/runtime/reach_planning.h"
#include "graspdb/runtime/recognition.h"
#include "graspdb/runtime/scan.h"

namespace graspdb::runtime {

// Where the robot stands and where it starts.
struct PickWorld {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // robot base in W
  BoxGeometry box;
  JointVector q_start;
  // The "over the box" waypoint: the TCP this high above the box floor's
  // centre (m), pointing down.
  double over_box_height = 0.45;
  [[nodiscard]] bool IsValid(const RobotModel& robot, std::string* error) const;
};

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
  // Scan points closer than this to the recognised target's surface are its
  // own, not obstacles (m).
  double own_point_distance = 0.01;
  // Scan points this close to the box (floor, walls, rim) are the box's (m):
  // about 3 sigma of the Kinect's depth noise at 1 m. The box itself is
  // checked as exact geometry.
  double box_point_distance = 0.007;
  // A grasp may be backed off along its approach by up to this (m, and at
  // most half the pad length less 5 mm) when its fingertips would touch
  // what lies under the object.
  double max_grasp_retreat = 0.012;
  int max_planned = 12;              // candidates tried by the planner before giving up
  bool fixed_segment_order = false;  // ablation: plan in path order, not by failure probability
  uint32_t seed = 1;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

// Reusable buffers of one caller (one per thread): picks on scans of the
// same size then allocate almost nothing.
struct PickWorkspace {
  std::vector<Eigen::Vector3f> points_W;  // the scan in W
  std::vector<char> own;                  // per point: the target's own?
};

struct PickRequest {
  std::vector<const Database*> databases;  // as given to recognition (indices match)
  const ScanCloud* scan = nullptr;
  const RecognitionResult* recognition = nullptr;
  const RobotModel* robot = nullptr;  // the arm; Pick mounts the artifact's gripper
  PickWorld world;
  PickOptions options;
  SegmentFailureModel* failure_model = nullptr;  // optional, kept by the caller across picks
  PickWorkspace* workspace = nullptr;            // optional
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  std::function<void(const std::string&)> log;
};

struct GraspCandidate {
  std::size_t object = 0;  // index into RecognitionResult::objects
  std::size_t grasp = 0;   // index into the artifact's grasps
  int variant = 0;         // which symmetric copy (0 = as stored)
  std::string key;         // the artifact grasp's stable key (filled for the chosen grasp)
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();    // grasp pose of the TCP, in W
  Eigen::Isometry3d X_WPre = Eigen::Isometry3d::Identity();  // pre-grasp pose, in W
  double width = 0, score = 0;
  double retreat = 0;  // m backed off along the approach from the stored grasp
  int object_rank = 0;
  // "", or the stage that removed it: from_below, height_map, ik, planning.
  std::string removed_by;
};

// What each stage removed. Objects are evaluated lazily in rank order, so
// candidates of objects after the picked one are `not_evaluated`.
struct CandidateCounts {
  int total = 0, from_below = 0, height_map = 0, ik = 0, planning = 0, not_evaluated = 0;
};

enum class PickStatus { kOk, kNoObjects, kNoFeasibleGrasp, kTimeout, kInvalidRequest };
const char* PickStatusToString(PickStatus status);

struct PickTimings {
  double selection = 0, ik = 0, planning = 0, total = 0;  // ms; selection: to the first candidate through IK
};

struct PickResult {
  PickStatus status = PickStatus::kOk;
  std::string reason;
  int object = -1;  // index into RecognitionResult::objects
  GraspCandidate grasp;
  JointVector q_over, q_pregrasp, q_grasp;  // the over-the-box waypoint, pre-grasp and grasp configurations
  std::vector<TimedPath> segments;          // over_box, to_pregrasp, approach (in path order)
  std::vector<std::string> planning_order;
  CandidateCounts candidates;
  std::vector<GraspCandidate> all_candidates;  // every candidate with its fate
  PickTimings timings;
  explicit operator bool() const { return status == PickStatus::kOk; }
};

PickResult Pick(const PickRequest& request);

// The height map a pick of `object` uses: centred on it, over the box's
// inside, from every scan point (W) but the object's own (its support and
// every point within options.own_point_distance of its placed surface) and
// the box's (within options.box_point_distance of its solids).
HeightMap TargetHeightMap(const std::vector<Eigen::Vector3f>& points_W, const RecognizedObject& object,
                          const Database& database, const PickWorld& world, const PickOptions& options,
                          std::vector<char>* own_scratch);

// The scan's points in W (NaN stays NaN), into `points_W`.
void WorldPoints(const ScanCloud& scan, std::vector<Eigen::Vector3f>* points_W);

}  // namespace graspdb::runtime

namespace graspdb::runtime {

// Reads a world file (JSON, "graspdb-world/1"): {"robot_base": {"xyz", "rpy"},
// "box": {"inner_size", "wall_height", "wall_thickness", "floor_thickness"},
// "q_start": [...], "over_box_height"}; absent keys keep the defaults of
// DefaultPickWorld(dof). Unknown keys and wrong types are errors.
[[nodiscard]] bool ParsePickWorld(const std::string& json_text, int dof, PickWorld* world, std::string* error);

}  // namespace graspdb::runtime
