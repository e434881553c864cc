// Files of a simulated scan: the organized PCD, ground truth as JSON and
// images for people. Every write is atomic (temporary file + rename).
#pragma once

#include <string>

#include "graspdb/schema/file_format.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim {

inline const schema::FileFormat kTruthFormat{"truth", 1, 0};

// truth.json: {"format", "frames", "camera": {width, height, fx, fy, cx, cy,
// X_WC}, "objects": [{model, X_WO (4x4 row-major), visible_fraction,
// visible_points}]}.
std::string TruthJson(const Scan& scan);

// depth.png: depth false-coloured (near red, far blue; no return black).
// labels.png: each object its own colour, the box grey, no return black.
std::string DepthPng(const Scan& scan);
std::string LabelPng(const Scan& scan);

// All four files into `directory` (created if missing), as one atomic group:
// scan.pcd (organized binary PCD of x y z in the camera frame C, NaN for no
// return, VIEWPOINT = X_WC), truth.json, depth.png and labels.png.
void WriteScanFiles(const std::string& directory, const Scan& scan);

// Creates `directory` if missing and checks it takes files, so a tool can
// refuse an unusable output before it spends time on a scene.
void PrepareOutputDirectory(const std::string& directory);

}  // namespace graspdb::sim
