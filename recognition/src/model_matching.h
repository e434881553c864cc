// Sub-graph matching of a model's primitive graph into the scene's (the
// paper's step 4), and poses from the matched primitives (step 5).
// Internal to graspdb::runtime.
#pragma once

#include <chrono>

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "graspdb/primitives/primitive_detection.h"
#include "graspdb/schema/types.h"

namespace graspdb::recognition::detail {

struct MatchOptions {
  double angle_sigma = 0.14;      // rad
  double distance_sigma = 0.006;  // m
  double radius_tolerance = 0.002;
  double length_slack = 0.015;  // a scene cylinder may look this much longer than the model's (m)
  double face_oversize = 1.0;  // RecognitionOptions::face_oversize; see Compatible
  // RecognitionOptions::sample_lone_sphere_rotations: then no lone-sphere
  // hypothesis for a sphere already matched with its neighbours (its ~128
  // sampled poses would add nothing).
  bool sample_lone_sphere_rotations = true;
  // Seeds are expanded until this passes; the hypotheses found so far are
  // returned (the caller sees the deadline itself).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct Correspondence {
  uint32_t model = 0;
  uint32_t scene = 0;
};

// A partial match: corresponding primitives and the sum of edge scores.
struct MatchHypothesis {
  std::vector<Correspondence> pairs;
  double score = 0.0;
};

// All partial matches of one model: from every model edge as start edge,
// every similar scene edge, best first, expanded along adjacent edges of
// both graphs simultaneously (also from pairs of scene spheres at the
// distance of two model spheres no edge links); plus single-primitive
// hypotheses for objects seen as one primitive. Duplicates (equal correspondence sets) are merged.
std::vector<MatchHypothesis> MatchModel(const std::vector<Primitive>& model,
                                        const std::vector<PrimitiveEdge>& model_edges,
                                        const std::vector<Primitive>& scene,
                                        const std::vector<PrimitiveEdge>& scene_edges, const MatchOptions& options);

// Candidate poses X_WO (scene frame W, model frame O) that map the matched
// model primitives onto the scene primitives. Where the correspondences
// leave degrees of freedom open (a single cylinder: rotation about and
// shift along its axis; with `sample_lone_sphere`, a lone sphere of a model
// that is more than it: its rotation), they are sampled, except about axes
// of continuous symmetry.
std::vector<Eigen::Isometry3d> PosesFromCorrespondences(const std::vector<Primitive>& model,
                                                        const std::vector<Primitive>& scene,
                                                        const std::vector<Correspondence>& pairs,
                                                        const std::vector<Symmetry>& symmetries,
                                                        bool sample_lone_sphere = true);

// Node compatibility: same type, radius, and not larger in the scene. A
// face that is the whole match (`alone`) may be up to face_oversize times
// the model's: in a match of several primitives a larger face only added
// seeds (measured: no object more found).
bool Compatible(const Primitive& model, const Primitive& scene, const MatchOptions& options, bool alone = false);

}  // namespace graspdb::recognition::detail
