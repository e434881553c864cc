#include "graspdb/sim/clear_report.h"

#include "graspdb/report/pick_report.h"

namespace graspdb::sim {

ClearReportBuilder::ClearReportBuilder(std::size_t max_points_per_view) : max_points_(max_points_per_view) {}

void ClearReportBuilder::Add(const ClearAttempt& attempt) {
  if (!attempt.pick || !attempt.request || !attempt.request->recognition) return;
  const grasping::PickResult& pick = *attempt.pick;
  const recognition::RecognitionResult& recognition = *attempt.request->recognition;
  report::PickReportInput input;
  input.request = attempt.request;
  input.pick = &pick;
  input.max_points = max_points_;
  input.frame_rate = 10;          // a hundred views: keep each small
  input.draw_from_below = false;  // most candidates, and off by default anyway
  std::string error;
  if (!report::IsValid(input, &error)) return;
  const std::string model = pick ? recognition.objects[std::size_t(pick.object)].model : "-";
  const std::string name = "run " + std::to_string(attempt.run) + " · attempt " + std::to_string(attempt.attempt) +
                           " · " + model + " · " + attempt.outcome;
  report::View view = report::PickView(input, name);
  view.description = name + ". " + view.description;
  views_.push_back(std::move(view));
  attempt_rows_.push_back({std::to_string(attempt.run), std::to_string(attempt.attempt), model,
                           pick ? std::to_string(pick.grasp.object_rank) : "-", attempt.outcome,
                           std::to_string(attempt.present_after) + " / " + std::to_string(attempt.objects),
                           report::Fixed(1000 * pick.timings.selection_s, 1),
                           report::Fixed(1000 * pick.timings.planning_s, 1)});
}

report::Document ClearReportBuilder::Finish(const ClearReport& clear) {
  report::Document doc;
  const ClearTable table = MakeClearTable(clear);
  doc.title = "graspdb " + table.title;
  doc.subtitle = table.summary;
  report::Table& runs = doc.tables.emplace_back();
  runs.title = "Runs (Table 1 of the paper)";
  runs.columns = table.columns;
  runs.rows = table.rows;
  report::Table& blockers = doc.tables.emplace_back();
  blockers.title = "Why the objects left could not be grasped (each candidate's stage and first contacts)";
  blockers.columns = clear.blockers.Columns();
  blockers.rows = clear.blockers.Rows();
  report::Table& attempts = doc.tables.emplace_back();
  attempts.title = "Attempts (pick one in the view selector)";
  attempts.columns = {"run", "attempt", "model", "rank", "outcome", "left in the box", "selection ms", "planning ms"};
  attempts.rows = attempt_rows_;
  doc.views = std::move(views_);
  if (doc.views.empty()) {
    report::View& empty = doc.views.emplace_back();
    empty.name = "no attempts";
    empty.description = "No attempt had a scan to show.";
    empty.AddLayer("world frame W").AddAxes(Eigen::Isometry3d::Identity(), 0.2);
  }
  return doc;
}

}  // namespace graspdb::sim
