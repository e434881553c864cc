// The report of one pick (`grasprt pick ... --report pick.html`): the scan,
// the recognised objects, every candidate grasp coloured by the stage that
// removed it, the chosen grasp and pre-grasp, the target's height map, the
// box, and the arm's planned motion, animated; with tables of stage timings
// and candidate counts. All in the world frame W.
#pragma once

#include <string>
#include <vector>

#include "graspdb/grasping/pick.h"
#include "graspdb/report/html_report.h"

namespace graspdb::report {

// The pick as it was asked for and what came of it: the report draws the
// request's scan, databases, robot, world and options (its recognition, or
// the pick's own when the pick recognised), and the result.
struct PickReportInput {
  const grasping::PickRequest* request = nullptr;
  const grasping::PickResult* pick = nullptr;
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
