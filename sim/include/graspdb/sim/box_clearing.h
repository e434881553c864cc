// The paper's box-clearing experiment: scan, recognise, pick, execute,
// rescan, until the box is empty or no pick is possible. Execution here
// removes the picked object from the box (when the pick was of a real object
// and its plan passes the independent check against the true geometry) and
// lets physics re-settle the rest.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "graspdb/runtime/pick.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim {

struct ClearRequest {
  std::vector<std::pair<std::string, int>> objects;  // per run, e.g. {{"pipe_tee", 10}}
  int runs = 10;
  uint64_t seed = 3;
  std::string catalog;
  ModelLibrary* library = nullptr;
  std::map<std::string, const runtime::Database*> databases;  // by model name
  const runtime::RobotModel* robot = nullptr;
  runtime::PickWorld world;
  runtime::PickOptions pick;
  runtime::RecognitionOptions recognition;
  Camera camera = Camera::KinectLookingDown(1.0);
  // If set, the scan of each run's last, failed pick goes to DIR/run_N/.
  std::string failure_dir;
  double match_distance = 0.02;  // m: a detection or pick is of a true object this close (same model)
  std::function<void(const std::string&)> log;
};

struct ClearPick {
  std::string model;
  int detections = 0, present = 0;  // correct detections in the scan that led to the pick / objects in the box
  double selection_s = 0, planning_s = 0;
  int trials = 0;  // executed attempts until this object left the box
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
  std::string stop_reason;       // empty when cleared
};

struct ClearReport {
  std::vector<ClearRun> runs;
  std::string objects;  // as given
  std::string execute = "teleport";
};

// Throws SimError on bad requests (no robot, unknown models, no database).
ClearReport ClearBoxes(const ClearRequest& request);

// The Table-1-style table, and the JSON of every run with a summary.
std::string ClearTableMarkdown(const ClearReport& report);
std::string ClearTableJson(const ClearReport& report);

}  // namespace graspdb::sim
