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

#include "graspdb/primitives/primitive_detection.h"
#include "graspdb/recognition/database.h"
#include "graspdb/recognition/preprocess.h"
#include "graspdb/recognition/scan_cloud.h"
#include "graspdb/schema/enum_names.h"

namespace graspdb::recognition {

struct RecognitionOptions {
  PreprocessOptions preprocess;

  // Primitive detection (Efficient RANSAC with the models' radii). The
  // inlier band `epsilon` (m); <= 0 derives it from the Kinect noise model
  // at the scene's median depth: epsilon_sigmas sigma(z) + epsilon_extra.
  double epsilon = -1.0;
  double epsilon_sigmas = 2.0;                // sigma(z) in the derived band: two hold 95 % of the noise
  double epsilon_extra = 0.001;               // m added to it: quantisation and fit error on top of the noise
  double normal_angle = 18.0 * M_PI / 180.0;  // rad between a point's normal and the surface's
  double cluster_epsilon = 0.012;             // m: points closer are connected (3 px at 1 m, stride 2)
  // Smallest support of a scene primitive. 40 before issue 17 lost thin
  // cylinders: a 10 mm rod at 1 m has ~50 points whose normals are within
  // normal_angle (recognition_bench --diagnose); on the shipped models' piles
  // 20 gives the same precision.
  std::size_t min_points = 20;
  double radius_tolerance = 0.004;  // m a sample pair may miss a model radius by
  // RANSAC's chance of missing the largest remaining shape: 5 %, not the
  // compiler's 1 %, as a scan has many candidates and a deadline.
  double ransac_probability = 0.05;
  double merge_distance_epsilons = 2.0;     // fragments within this many epsilon are one primitive
  double merge_angle = 5.0 * M_PI / 180.0;  // rad: ... and within this angle
  double same_radius = 5e-4;                // m: two models' radii this close are one radius to detect
  // The plane pass also sees the points the round pass took. Within the
  // noise a faceted part (a hex bar) passes for a cylinder, and its faces
  // would otherwise never be found; both stay, and verification decides
  // which explains the scan. false: planes only on what the round pass
  // left (before issue 17).
  bool planes_see_round_points = true;

  // The scene graph: primitives whose supports come this close are
  // neighbours (m; a scan's edges are ragged, so wider than the compiler's
  // 5 mm), and directions this close to parallel count as parallel (rad).
  double adjacency_distance = 0.015;
  double parallel_angle = 5.0 * M_PI / 180.0;

  // Matching: attribute tolerances of graph edges (1 sigma of the score).
  double angle_sigma = 8.0 * M_PI / 180.0;  // rad
  double distance_sigma = 0.006;            // m
  // An object seen as one face may show a face up to this many times the
  // model face's size (+ 15 mm): objects lying side by side at one height
  // (two plates, two boxes) give one scene plane, and the pose puts the
  // model's face at either end of it. 1: no larger than the model's face
  // (before issue 17's third session).
  double face_oversize = 2.0;
  // Verification of a hypothesis with many poses (a lone cylinder's 24
  // turns and shifts, a lone sphere's 128 turns): every pose is first
  // verified with every coarse_sample_stride-th model sample, and only the
  // coarse_poses_kept best of them with all samples. 0: every pose with all
  // samples (before issue 16's catalogue work).
  int coarse_poses_kept = 4;
  int coarse_sample_stride = 4;
  // The catalogue index: hypotheses of different models on the same scene
  // primitives compete on the coarse look, and only those of this many
  // models per set of scene primitives, the ones confirming the most
  // surface there, are verified in full. A large catalogue holds models of
  // one family in neighbouring sizes, whose hypotheses on one object are
  // near-duplicates. 0: no index (before issue 16's catalogue work).
  int models_per_primitive_set = 3;
  // A model seen as one sphere, when it is more than that sphere (a knob's
  // head, a dumbbell's end) and symmetric about an axis through it: that
  // axis' direction is sampled (128 directions) and verification picks one.
  // Without such an axis, and when false, the identity rotation only (as
  // before issue 17).
  bool sample_lone_sphere_rotations = true;

  // Verification against the depth image: a model surface sample agrees
  // with the scan when their depths differ by at most tau = tau_sigmas
  // sigma(z) + tau_extra.
  double tau_sigmas = 3.0;
  double tau_extra = 0.004;  // m: pose error a hypothesis may still have before ICP
  // Samples whose normal is within this cosine of perpendicular to the ray
  // are grazing: no evidence either way (0.1: 84 degrees).
  double facing_cosine = 0.1;
  // px: a sample is seen through only if every pixel this close sees past
  // it; Kinect's lateral noise moves silhouettes by a pixel or so.
  int silhouette_slack_px = 1;
  // The finer depth residual that picks the better of two nearly right
  // poses counts a sample's misfit up to this many sigma(z).
  double residual_cap_sigmas = 3.0;

  // What a confirmed pose needs.
  double min_overlap = 0.55;         // share of visible model samples the scan confirms
  double max_free_space = 0.12;      // share where the scan sees through the model
  double max_inside = 0.05;          // share of supporting scan points inside the model
  int min_supported_samples = 25;    // confirmed samples, absolute
  double max_penetration = 0.03;     // share of model samples inside an accepted object ...
  double penetration_depth = 0.003;  // m: ... by more than this
  // With a world frame, a pose whose samples reach more than
  // workspace_slack (m) through the box's floor or walls is refused when
  // more than max_outside of them do; up to rescue_max_outside, a pose of
  // several primitives gets one ICP run to fix a tilted axis first.
  double workspace_slack = 0.008;
  double max_outside = 0.01;
  double rescue_max_outside = 0.1;
  // Only hypotheses close to acceptance get an ICP run: overlap at least
  // refine_overlap_factor min_overlap, free space at most
  // refine_free_space_factor max_free_space.
  double refine_overlap_factor = 0.8;
  double refine_free_space_factor = 1.5;
  // Where two models fit the same points, the one explaining more of the
  // scan wins: each visible sample the scan does not confirm costs this many
  // confirmed ones in a hypothesis' value.
  double unexplained_cost = 4.0;
  // A hypothesis whose confirmed points are more than max_taken_share
  // owned by accepted objects is a duplicate or a rival of one; a point near
  // a contact stays the owner's unless the hypothesis' surface is nearer by
  // owner_margin (m).
  double max_taken_share = 0.3;
  double owner_margin = 0.002;

  // ICP (PCL point-to-plane) of the scan points on the placed surface.
  int icp_iterations = 10;
  double icp_max_distance = 0.008;  // m: correspondences further apart are dropped
  double icp_gate_factor = 1.5;     // scan points further than this many icp_max_distance from the surface take no part
  double search_margin = 0.01;      // m beyond a model's bounding radius that ICP and the support look at
  // ICP's pose is kept unless its verification score falls by more than
  // this (or its depth residual grows): ICP fits points, not free space.
  double icp_score_slack = 0.02;

  // A finite time budget (s) for a request without a deadline: Recognize
  // returns kTimeout at its start + max_seconds. A deadline replaces it. The slowest
  // benchmarked recognition, 50 artifacts on a simulated pile, takes 1.1 s
  // (median; p95 1.4 s); the real mOSD scans 0.6-0.72 s.
  double max_seconds = 5.0;
  uint32_t seed = 1;               // of RANSAC (reseeded every call)
  // Threads for the hypotheses' verification (0: the machine's,
  // std::thread::hardware_concurrency). The result is the same whatever
  // the count, unless the deadline cuts the work short.
  int threads = 0;
  bool report_candidates = false;  // fill RecognitionResult::candidates (for diagnosis)

  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct RecognitionRequest {
  std::vector<const Database*> databases;  // the models to look for
  const ScanCloud* scan = nullptr;
  // Optional: the camera's intrinsics (its pose is the scan's X_WC), when
  // the cloud comes with its depth image. Otherwise they are estimated from
  // an organized cloud, or assumed Kinect v1 for an unorganized one.
  const primitives::Camera* camera = nullptr;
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

// What became of a verified hypothesis: accepted, or the test that refused it.
enum class HypothesisOutcome {
  kAccepted,
  kTooFarToRefine,       // far from acceptance already: not worth an ICP run
  kPointsTaken,          // its confirmed points belong to an accepted object
  kLowOverlap,           // too little of its visible surface confirmed, after ICP
  kSeenThrough,          // the sensor sees through where it would be solid
  kPointsInside,         // scan points lie inside it
  kTooFewSamples,        // too few confirmed surface samples
  kPointsTakenAfterIcp,  // after ICP, its points belong to an accepted object
  kPenetrates,           // it passes through an accepted object
};
inline constexpr const char* kHypothesisOutcomeNames[] = {"accepted",
                                                          "too far from acceptance to refine",
                                                          "its points belong to an accepted object",
                                                          "overlap too low after ICP",
                                                          "the sensor sees through it",
                                                          "scan points inside it",
                                                          "too few confirmed samples",
                                                          "after ICP, its points belong to an accepted object",
                                                          "it passes through an accepted object"};
inline const char* HypothesisOutcomeToString(HypothesisOutcome outcome) {
  return EnumName(kHypothesisOutcomeNames, outcome);
}

// What became of one verified hypothesis (RecognitionOptions::report_candidates).
struct CandidateReport {
  std::size_t database = 0;
  Eigen::Isometry3d X_WO_matched = Eigen::Isometry3d::Identity();  // from the primitive correspondences, in W
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();          // after ICP (if it got that far), in W
  double overlap = 0, free_space = 0, inside = 0;
  int supported = 0;
  std::size_t primitives = 0;  // matched scene primitives
  HypothesisOutcome outcome = HypothesisOutcome::kAccepted;
};

enum class RecognitionStatus { kOk, kTimeout, kInvalidRequest, kNoPoints };
inline constexpr const char* kRecognitionStatusNames[] = {"ok", "timeout", "invalid_request", "no_points"};
inline const char* RecognitionStatusToString(RecognitionStatus status) {
  return EnumName(kRecognitionStatusNames, status);
}

// Seconds spent in each step of Recognize.
struct RecognitionTimings {
  double preprocess_s = 0, primitives_s = 0, graph_s = 0, matching_s = 0, verification_s = 0, icp_s = 0, total_s = 0;
};

struct RecognitionResult {
  RecognitionStatus status = RecognitionStatus::kOk;
  std::string message;                                          // why, unless kOk
  std::vector<RecognizedObject> objects;                        // by rank
  std::vector<int> background;                                  // scan points (valid) that support no object
  std::vector<primitives::DetectedPrimitive> scene_primitives;  // in W; supports index the scan
  std::vector<PrimitiveEdge> scene_edges;
  std::size_t hypotheses = 0;               // poses verified (in full)
  // Coarse verifications (RecognitionOptions::coarse_sample_stride); a
  // rescued pose counts again at its refined pose.
  std::size_t poses_looked_at = 0;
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
  RecognitionStatus status = RecognitionStatus::kOk;  // kInvalidRequest, kNoPoints, or kOk
  std::string message;  // why, unless kOk; else a warning (e.g. nothing in the workspace) or empty
  std::vector<primitives::DetectedPrimitive> primitives;  // in W; supports index the scan
  double total_s = 0;                                     // in all
  double detection_s = 0;                                 // the detection alone, without preprocessing
  explicit operator bool() const { return status == RecognitionStatus::kOk; }
};
PrimitivesResult DetectScanPrimitives(const PrimitivesRequest& request);

}  // namespace graspdb::recognition
