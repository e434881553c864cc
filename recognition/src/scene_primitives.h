// Primitive detection on a prepared scan (DESIGN.md §1 step 2): RANSAC's
// options from the sensor noise, the models' radii, round shapes before
// planes. Internal to graspdb::recognition.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "graspdb/primitives/primitive_detection.h"
#include "graspdb/recognition/database.h"
#include "graspdb/recognition/preprocess.h"
#include "graspdb/recognition/recognition.h"

namespace graspdb::recognition::detail {

// Two artifacts' radii this close (RecognitionOptions::same_radius) are one
// radius to detect.
bool SameRadius(double a, double b, const RecognitionOptions& options);

// Efficient RANSAC's options for the scan's points (in W, camera at X_WC).
primitives::DetectionOptions SceneDetectionOptions(const RecognitionOptions& options,
                                                   const primitives::OrientedPoints& points,
                                                   const Eigen::Isometry3d& X_WC);

// Detect cylinders and spheres with the radii the models have, and only the
// kinds some model has.
void UseModelRadii(const std::vector<const Database*>& databases, const RecognitionOptions& options,
                   primitives::DetectionOptions* detection);

// Cylinders and spheres first, then planes: within a scan's noise the top
// of a lying cylinder is flat enough to pass for a plane, and RANSAC takes
// the largest shape first. The plane pass runs on what the round pass left,
// or with `planes_see_round_points` on every point, since a faceted part
// passes for a cylinder too (RecognitionOptions::planes_see_round_points).
primitives::DetectionResult DetectRoundFirst(const primitives::OrientedPoints& points,
                                             const primitives::DetectionOptions& options, bool planes_see_round_points);

// A detected primitive with its support as indices into the scan, not into
// the prepared points.
primitives::DetectedPrimitive InScanIndices(primitives::DetectedPrimitive detected, const PreparedCloud& prepared);

}  // namespace graspdb::recognition::detail
