// The recognition benchmark's peer for the decision between hypotheses:
// PCL's GlobalHypothesesVerification (Aldoma et al. 2012, "A Global
// Hypotheses Verification Method for 3D Object Recognition"), simulated
// annealing over which hypotheses to keep, with its own cues: scene points
// explained, model points without a scene point (outliers), points
// explained twice, and clutter (unexplained points beside a hypothesis).
// recognition_bench gives it every pose that passes our verification
// alone, which our greedy acceptance decides between, so the two decisions
// are compared on the same candidates (issue 17, item 2).
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "graspdb/recognition/database.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/recognition/scan_cloud.h"
#include "recognition_eval.h"

namespace graspdb::bench {

struct GhvParams {
  float resolution = 0.005f;          // m: voxel of the scene and the models (PCL's default)
  float inlier_threshold = 0.005f;    // m: a model point with a scene point this near is an inlier
  float occlusion_threshold = 0.01f;  // m: a model point this far behind the scan is hidden
  float regularizer = 3.0f;           // weight of the outliers
  float clutter_radius = 0.03f;       // m
  float clutter_regularizer = 5.0f;   // weight of the clutter
  float normal_radius = 0.01f;        // m: PCL estimates the normals of scene and models in this radius
  bool detect_clutter = true;
};

// The hypotheses (`candidates`: every pose that passed verification alone)
// that GHV keeps. The scan's points inside `workspace_W` are the scene; a
// model's visible points are those facing the camera and not hidden behind
// the organized scan. `ms`: GHV's time.
std::vector<Detection> DecideWithPclGhv(const recognition::ScanCloud& scan, const Eigen::AlignedBox3d& workspace_W,
                                        const std::vector<const recognition::Database*>& databases,
                                        const std::vector<recognition::RecognizedObject>& candidates,
                                        const GhvParams& params, double* ms);

}  // namespace graspdb::bench
