// The box-clearing report (`graspsim clear ... --report clear.html`): the
// Table-1-style run table and a 3D view of every attempt (scan, recognised
// objects, candidate grasps, the chosen one, the planned motion). Views are
// built as attempts end, so no scan is kept for the whole experiment.
#pragma once

#include <string>

#include "graspdb/report/html_report.h"
#include "graspdb/sim/box_clearing.h"

namespace graspdb::sim {

class ClearReportBuilder {
 public:
  explicit ClearReportBuilder(std::size_t max_points_per_view = 12000);

  void Add(const ClearAttempt& attempt);  // the attempt's view, named "run R · attempt A · model · outcome"
  std::size_t views() const { return views_.size(); }
  report::Document Finish(const ClearReport& report);

 private:
  std::size_t max_points_;
  std::vector<report::View> views_;
  std::vector<std::vector<std::string>> attempt_rows_;
};

}  // namespace graspdb::sim
