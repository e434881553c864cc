// The report of one compiled model (`graspc report X.graspdb -o X.html`):
// its primitives with their parameters, the graph edges, the symmetry axes
// and the grasp library coloured by score, all in the object frame O.
#pragma once

#include <string>

#include "graspdb/report/html_report.h"
#include "graspdb/schema/reader.h"

namespace graspdb::report {

// `source` names the artifact in the subtitle (a path, say).
Document ModelReport(const schema::ArtifactView& artifact, const std::string& source);

}  // namespace graspdb::report
