// The recognition benchmark's peer: OpenCV's surface_matching, the point
// pair feature detector of Drost et al. (2010) with its ICP, run on the
// same preprocessed scan points as ours.
//
// Debian's OpenCV 4.6 trains slowly on primitive shapes (few distinct
// point-pair features, long hash chains) and may not finish at all, so it
// runs in a child process under a wall-clock limit; what finished in time
// is reported, and the rest as "did not finish".
#pragma once

#include <map>
#include <string>
#include <vector>

#include "graspdb/primitives/point_set.h"
#include "graspdb/recognition/database.h"
#include "recognition_eval.h"

namespace graspdb::bench {

struct PpfParams {
  double model_sampling = 0.07;    // model sampling step, relative to its diameter
  double scene_sample_step = 0.2;  // share of scene points used as references (OpenCV: 1/5)
  double scene_distance = 0.04;    // scene sampling step, relative to the model's diameter
  // Pose clustering (setSearchParams): OpenCV's defaults average flipped
  // poses into one ~40 mm off, so both are set tight.
  double cluster_position = 0.05;                 // relative to the model's diameter
  double cluster_rotation = 10.0 * M_PI / 180.0;  // rad
  int icp_iterations = 100;
  int candidates = 12;        // top-voted poses per model refined by ICP
  double time_limit_s = 600;  // for training and all scenes together
};

struct PpfScene {
  primitives::OrientedPoints points_W;   // the preprocessed scan
  std::map<std::string, int> instances;  // how many of each model it holds
};

struct PpfRun {
  bool trained = false;  // training finished within the limit
  double training_ms = 0;
  int finished_scenes = 0;                         // scenes[0 .. finished_scenes) have results
  std::vector<std::vector<Detection>> detections;  // per finished scene
  std::vector<double> milliseconds;                // per finished scene
  std::string error;                               // set when the child failed
};

// PPF has no verification of its own: it is told how many instances of
// each model a scene holds (as BOP's "ViVo" task does) and returns that
// many distinct, best-voted poses per model, in the world frame.
PpfRun RunPpf(const std::vector<const recognition::Database*>& models, const std::vector<PpfScene>& scenes,
              const PpfParams& params);

}  // namespace graspdb::bench
