// The report of one pick (`grasprt pick ... --report pick.html`): the scan,
// the recognised objects, every candidate grasp coloured by the stage that
// removed it, the chosen grasp and pre-grasp, the target's height map, the
// box, and the arm's planned motion, animated; with tables of stage timings
// and candidate counts. All in the world frame W.
#pragma once

#include <string>
#include <vector>

#include "graspdb/report/html_report.h"
#include "graspdb/runtime/pick.h"

namespace graspdb::report {

struct PickReportInput {
  const runtime::ScanCloud* scan = nullptr;                 // the cloud in C with its X_WC
  const runtime::RecognitionResult* recognition = nullptr;  // the objects picked from; null: pick->recognition
  std::vector<const runtime::Database*> databases;          // as given to the pick
  const runtime::RobotModel* robot = nullptr;               // the arm as given to the pick (no gripper)
  runtime::PickWorld world;
  runtime::PickOptions options;
  const runtime::PickResult* pick = nullptr;
  double recognition_ms = 0;  // when recognition ran outside Pick; 0: Pick's own time, if it recognised
  std::size_t max_points = 60000;  // scan points drawn, thinned evenly beyond this
  double frame_rate = 25;          // animation frames per second of the plan
  bool draw_from_below = true;     // the candidates removed first (most of them; their layer starts hidden)
};

// Checks the input is complete (scan, pick, robot, databases); one line in `error` if not.
[[nodiscard]] bool IsValid(const PickReportInput& input, std::string* error);

// The 3D view of the pick, named `name`, with its own tables (timings, candidates, segments).
View PickView(const PickReportInput& input, const std::string& name);

// A document with one view: the pick. `source` says where the scan came from.
Document PickReport(const PickReportInput& input, const std::string& source);

// Stage names and colours of the candidate layers, in pruning order.
struct CandidateStage {
  const char* removed_by;  // GraspCandidate::removed_by
  const char* label;
  const char* colour;
};
const std::vector<CandidateStage>& CandidateStages();

}  // namespace graspdb::report
