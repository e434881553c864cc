// The paper's box-clearing experiment: scan, recognise, pick, execute,
// rescan, until the box is empty or no pick is possible. A pick of a real
// object whose plan passes the independent check against the true geometry
// is executed in physics (pick_execution.h: only what is really carried out
// leaves the box), or, with ExecuteMode::kTeleport, the object is removed
// by fiat; the rest re-settles either way.
#pragma once

#include <functional>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "graspdb/grasping/pick.h"
#include "graspdb/grasping/pick_diagnosis.h"
#include "graspdb/grasping/push.h"
#include "graspdb/recognition/camera_correction.h"
#include "graspdb/schema/file_format.h"
#include "graspdb/sim/pick_execution.h"
#include "graspdb/sim/push_execution.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim {

enum class ExecuteMode { kPhysics, kTeleport };
inline constexpr const char* kExecuteModeNames[] = {"physics", "teleport"};
inline const char* ExecuteModeToString(ExecuteMode mode) { return EnumName(kExecuteModeNames, mode); }

// Errors injected between the truth and what the runtime is told: each
// recognised object's pose, or the camera pose X_WC of the scan, is moved
// by exactly `metres` in a random direction and turned by exactly
// `radians` about a random axis (deterministic in the run's seed).
struct PoseError {
  double metres = 0, radians = 0;
  bool any() const { return metres > 0 || radians > 0; }
};

// `X` moved by exactly e.metres in a random direction and turned by exactly
// e.radians about a random axis through its origin (the change applied in W).
Eigen::Isometry3d Perturb(const Eigen::Isometry3d& X, const PoseError& e, std::mt19937_64& rng);

// One attempt of a run, as it ended: the pick as asked for (its scan and
// recognition included), its result, and what came of it. Handed to
// ClearRequest::on_attempt; the pointers live only during the call.
struct ClearAttempt {
  int run = 0, attempt = 0;  // both from 1
  int objects = 0;           // in the box when the run began
  int present_after = 0;     // in the box after this attempt
  std::string outcome;       // "held and carried out", "grasp failed: ...", "colliding plan (...)", ...
  const grasping::PickRequest* request = nullptr;
  const grasping::PickResult* pick = nullptr;
};

struct ClearRequest {
  std::vector<std::pair<std::string, int>> objects;  // per run, e.g. {{"pipe_tee", 10}}
  int runs = 10;
  uint64_t seed = 3;
  std::string catalog;
  ModelLibrary* library = nullptr;
  std::map<std::string, const recognition::Database*> databases;  // by model name
  const grasping::RobotModel* robot = nullptr;
  grasping::PickWorld world;
  grasping::PickOptions pick;
  recognition::RecognitionOptions recognition;
  PlacedCamera camera = PlacedCamera::KinectLookingDown(1.0);
  // If set, the scan of each run's last, failed pick goes to DIR/run_N/.
  std::string failure_dir;
  double match_distance = 0.02;  // m: a detection or pick is of a true object this close (same model)
  // What is put down stays on the table; the next object goes down at a
  // free spot near the world's place within this radius (m) that the arm
  // reaches. 1.2 m takes in the table on the box's other side too: eight
  // tees filled the reachable part of 0.6 m (0.3 before issue 14: five to
  // seven tees filled it).
  double place_search_radius = 1.2;
  // Free spots handed to the pick (its place and more places, nearest
  // first, 5 cm apart): it puts the object down at the first one where the
  // arm and the object as held are free. 1: the nearest only (before issue
  // 14's place search; in [1, PickWorld::kMaxPlaces]).
  int places = 4;
  ExecuteMode execute = ExecuteMode::kPhysics;
  // Physics only: the arm is simulated (SceneRequest::arm: its links from
  // the URDF, joint servos following the plan, the gripper on its flange),
  // its links' contacts with the box, the table and the objects fail the
  // execution, and its tracking error is reported. false: the gripper body
  // follows the plan's TCP path and the arm is checked kinematically (before
  // issue 16). One arm only: a world with a second arm is refused.
  bool simulate_arm = false;
  ExecutionOptions execution;
  // When the pick finds no feasible grasp on recognised objects (physics
  // only): push one (grasping/push.h), scan again and go on; at most
  // max_pushes_in_a_row without a pick between them. A push counts as a
  // trial. false: the run stops there (before issue 14).
  bool push = true;
  grasping::PushOptions push_options;
  PushExecutionOptions push_execution;
  int max_pushes_in_a_row = 3;
  double finger_force = 40.0;  // N per finger, in physics
  PoseError object_pose_error, camera_pose_error;
  // Check the camera's pose against the box in every scan and correct it
  // (recognition/camera_correction.h) before recognising; a scan that puts
  // the camera beyond the correction's bound ends the run. false: the scan's
  // X_WC is used as given (before issue 14's camera check).
  bool correct_camera = true;
  recognition::CameraCorrectionOptions camera_correction;
  std::function<void(const std::string&)> log;
  std::function<void(const ClearAttempt&)> on_attempt;  // optional: after every attempt (reports, progress)
};

struct ClearPick {
  std::string model;
  int detections = 0, present = 0;  // correct detections in the scan that led to the pick / objects in the box
  double selection_s = 0, planning_s = 0;
  int trials = 0;     // executed attempts until this object left the box
  int arm = 0;        // which arm picked it
  int disturbed = 0;  // neighbours moved more than 2 cm by its execution
};

struct ClearRun {
  int run = 0;
  int objects = 0;
  bool cleared = false;
  std::vector<ClearPick> picks;
  double trials_per_object = 0, selection_s = 0, planning_s = 0;  // medians of the picks (trials: mean)
  int colliding_plans = 0;                                        // plans the independent check found in collision
  int wrong_objects = 0;                                          // picks of a detection that matched no true object
  int failed_trials_at_end = 0;  // executed attempts after the last object that left the box
  int executed = 0;              // grasps executed in physics
  int grasp_successes = 0;       // of those, the target carried out as required
  int disturbances = 0;          // neighbours moved more than 2 cm, over all executions
  int lost = 0;                  // objects that left the box without being carried out (dropped, knocked out)
  // Pushes executed, and of those the ones after which the next scan's
  // pick found a feasible grasp ("freed") and the ones stopped at the force
  // limit; the largest contact force on a stroke and in a whole push (N,
  // PushExecution).
  int pushes = 0, pushes_freed = 0, pushes_force_limited = 0;
  double push_stroke_peak_force = 0, push_peak_force = 0;
  // The camera's pose checked against the box (ClearRequest::correct_camera):
  // scans checked and corrected, and the largest error of the camera pose
  // the runtime used, after the check, against the simulator's true one
  // (m, rad).
  int camera_scans = 0, camera_corrected = 0;
  double camera_error = 0, camera_error_rad = 0;
  // With the simulated arm (ClearRequest::simulate_arm): executions (picks
  // and pushes) that an arm link's contact ended, and over the run's picks
  // the largest TCP (m) and joint (rad) tracking errors and the largest
  // share of a joint's effort limit its servo asked for.
  int link_contacts = 0;
  double tracking_tcp_max = 0, tracking_joint_max = 0, arm_torque_share = 0;
  std::vector<double> tracking_tcp_per_pick;  // each executed pick's largest TCP error (m), failed ones too
  std::string stop_reason;  // empty when cleared
  // How the run ended (kRunEndNames): the box empty; objects left of which
  // the last scan recognised none; objects left, recognised, none with a
  // feasible grasp; or another stop (attempts used up, a timeout).
  std::string end;
  int left_recognised = 0, left_unrecognised = 0;  // objects left, by whether the last scan found them
  // Of the last pick, when it found no feasible grasp: per object left,
  // "model: the best candidate's first blocker" (pick_diagnosis.h), and
  // the blocker rows of all its candidates.
  std::vector<std::string> left;
  std::map<std::string, int> blockers;
  // Failed executions by cause (FailureCause): what the jaws reported (no
  // hold after closing, a drop and where) or, when they reported holding,
  // what the truth says went wrong.
  std::map<std::string, int> failures;
};

// The cause of a failed execution, as ClearRun::failures counts it.
std::string FailureCause(const ExecutionResult& done);

inline constexpr const char* kRunEndBoxEmpty = "box empty";
inline constexpr const char* kRunEndNoneRecognised = "objects left, none recognised";
inline constexpr const char* kRunEndNoneGraspable = "objects left, recognised, none graspable";
inline constexpr const char* kRunEndOther = "objects left, stopped";

struct ClearReport {
  std::vector<ClearRun> runs;
  std::string objects;  // as given
  std::string execute = "physics";
  std::string arm = "kinematic";  // "simulated" with ClearRequest::simulate_arm
  std::string errors;  // the injected errors, or empty
  // Why the objects left at the runs' ends could not be grasped.
  grasping::BlockerTally blockers;
};

// Throws SimError on bad requests (no robot, unknown models, no database).
ClearReport ClearBoxes(const ClearRequest& request);

// The Table-1-style rows, one per run, and the summary sentence under them:
// what ClearTableMarkdown prints and the HTML report shows.
struct ClearTable {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::string summary;
};
ClearTable MakeClearTable(const ClearReport& report);

// 1.1: runs carry "end", "left_recognised", "left_unrecognised", "left",
// "blockers"; the summary "ends". 1.2: runs and the summary carry
// "failures" (failed executions by cause). 1.3: runs and the summary carry
// "pushes", "pushes_freed", "pushes_force_limited", "push_stroke_peak_force",
// "push_peak_force". 1.4: runs and the summary carry "camera_scans",
// "camera_corrected", "camera_error", "camera_error_rad". 1.5: the top level
// carries "arm" ("kinematic", "simulated"); runs and the summary carry
// "link_contacts", "tracking_tcp_max", "tracking_joint_max",
// "arm_torque_share", the summary also "tracking_tcp_median".
inline const schema::FileFormat kClearTableFormat{"clear_table", 1, 6};

// The Table-1-style table, and the JSON of every run with a summary
// (table.json: "format", "objects", "execute", "arm", "errors", "runs", "summary";
// times in seconds, *_s).
std::string ClearTableMarkdown(const ClearReport& report);
std::string ClearTableJson(const ClearReport& report);

}  // namespace graspdb::sim
