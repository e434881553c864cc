// Finding and localizing compiled objects in a depth scan (DESIGN.md §1,
// recognition steps 1-7): preprocess, detect primitives with the models'
// radii, build the scene graph, match each model graph, solve poses,
// verify them against the depth image, refine with ICP, rank.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "graspdb/runtime/database.h"
#include "graspdb/runtime/preprocess.h"
#include "graspdb/runtime/primitive_detection.h"
#include "graspdb/runtime/scan.h"

namespace graspdb::runtime {

struct RecognitionOptions {
  PreprocessOptions preprocess;
  // Efficient RANSAC on the scan. epsilon <= 0 derives it from the Kinect
  // noise model at the scene's median depth: 2 sigma(z) + 1 mm.
  double epsilon = -1.0;
  double normal_angle = 18.0 * M_PI / 180.0;
  double cluster_epsilon = 0.012;  // m
  std::size_t min_points = 40;
  double radius_tolerance = 0.004;  // a sample pair may miss a model radius by this (m)
  // Matching: attribute tolerances of graph edges (1 sigma of the score).
  double angle_sigma = 8.0 * M_PI / 180.0;
  double distance_sigma = 0.006;  // m
  // Verification: depth agreement of a model surface sample with the scan
  // (tau = 3 sigma(z) + tau_extra), and what a confirmed pose needs.
  double tau_extra = 0.004;        // m
  double min_overlap = 0.55;       // share of visible model samples the scan confirms
  double max_free_space = 0.12;    // share where the scan sees through the model
  double max_inside = 0.05;        // share of supporting scan points inside the model
  int min_supported_samples = 25;  // confirmed samples, absolute
  double max_penetration = 0.03;   // share of model samples inside an accepted object
  // ICP (PCL point-to-plane) on the supporting points.
  int icp_iterations = 10;
  double icp_max_distance = 0.008;  // m
  uint32_t seed = 1;
  bool report_candidates = false;  // fill RecognitionResult::candidates (for diagnosis)

  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct RecognitionRequest {
  std::vector<const Database*> databases;  // the models to look for
  const ScanCloud* scan = nullptr;
  // Optional: the camera's intrinsics, when the cloud comes with its depth
  // image. Otherwise they are estimated from an organized cloud, or
  // assumed Kinect v1 for an unorganized one.
  const CameraIntrinsics* intrinsics = nullptr;
  RecognitionOptions options;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  std::function<void(const std::string&)> log;  // progress and warnings; may be empty
};

struct RecognizedObject {
  std::string model;                                       // the artifact's meta.name
  std::size_t database = 0;                                // index into RecognitionRequest::databases
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // object frame in the world
  double score = 0.0;                                      // share of the visible model surface the scan confirms, 0..1
  int visible_points = 0;                                  // scan points on the placed model's surface
  int rank = 0;                                            // 1 = most visible points
  std::vector<int> support;                                // indices into the scan
};

// What became of one verified hypothesis (RecognitionOptions::report_candidates).
struct CandidateReport {
  std::size_t database = 0;
  Eigen::Isometry3d X_WO_matched = Eigen::Isometry3d::Identity();  // from the primitive correspondences, in W
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();          // after ICP (if it got that far), in W
  double overlap = 0, free_space = 0, inside = 0;
  int supported = 0;
  std::size_t primitives = 0;  // matched scene primitives
  std::string outcome;         // "accepted", or why not
};

enum class RecognitionStatus { kOk, kTimeout, kInvalidRequest, kNoPoints };
const char* RecognitionStatusToString(RecognitionStatus status);

struct RecognitionTimings {
  double preprocess = 0, primitives = 0, graph = 0, matching = 0, verification = 0, icp = 0, total = 0;  // ms
};

struct RecognitionResult {
  RecognitionStatus status = RecognitionStatus::kOk;
  std::string message;                              // why, unless kOk
  std::vector<RecognizedObject> objects;            // by rank
  std::vector<int> background;                      // scan points (valid) that support no object
  std::vector<DetectedPrimitive> scene_primitives;  // in W; supports index the scan
  std::vector<PrimitiveEdge> scene_edges;
  std::size_t hypotheses = 0;               // poses verified
  std::vector<CandidateReport> candidates;  // best pose of each hypothesis, if asked for
  RecognitionTimings timings;
  explicit operator bool() const { return status == RecognitionStatus::kOk; }
};

// Reusable buffers of one caller: one per thread; Recognize() allocates less
// when given the same workspace again.
struct RecognitionWorkspace {
  PreprocessWorkspace preprocess;
  std::vector<float> depth;           // the scan's depth image for verification
  std::vector<int> owner;             // per scan point: the object it supports, or -1
  std::vector<float> owner_distance;  // per scan point: its distance to that object's surface (m)
};

RecognitionResult Recognize(const RecognitionRequest& request, RecognitionWorkspace* workspace);

// Primitive detection alone (grasprt primitives): with the radii of the
// given databases, or free radii in [min_radius, max_radius] without any.
struct PrimitivesRequest {
  std::vector<const Database*> databases;
  const ScanCloud* scan = nullptr;
  RecognitionOptions options;
  double min_radius = 0.01, max_radius = 0.10;
};
struct PrimitivesResult {
  std::vector<DetectedPrimitive> primitives;  // in W; supports index the scan
  std::string message;
  bool ok = true;
  double milliseconds = 0;            // in all
  double detection_milliseconds = 0;  // the detection alone, without preprocessing
};
PrimitivesResult DetectScanPrimitives(const PrimitivesRequest& request);

}  // namespace graspdb::runtime
