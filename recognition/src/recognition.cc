// The recognition pipeline (DESIGN.md §1 steps 1-7): preprocess, primitives
// with the models' radii, scene graph, matching and poses, verification
// against the depth image, ICP and greedy acceptance, ranking. Each step is
// a function below; Recognize calls them in order.
#include "graspdb/recognition/recognition.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "graspdb/primitives/parallel.h"
#include "graspdb/primitives/primitive_graph.h"
#include "graspdb/schema/enum_names.h"
#include "graspdb/schema/stopwatch.h"
#include "icp_refinement.h"
#include "model_matching.h"
#include "scene_primitives.h"
#include "verification.h"

namespace graspdb::recognition {

using primitives::DetectedPrimitive;
using primitives::DetectionOptions;
using primitives::DetectionResult;
using primitives::GraphOptions;
using primitives::OrientedPoints;

namespace {

// Kinect axial noise, the scale of every depth tolerance below.
double Sigma(double z) { return primitives::KinectAxialSigma(z); }

// Per model: its bounding radius about its origin and the surface area each
// of its samples stands for.
struct ModelGeometry {
  std::vector<double> bounding_radius, area_per_sample;
};

ModelGeometry DescribeModels(const std::vector<const Database*>& databases) {
  ModelGeometry g;
  for (const Database* db : databases) {
    const schema::ArtifactView& a = db->artifact();
    double area = 0, radius = 0;
    for (const Primitive& p : a.primitives) area += p.area;
    for (size_t i = 0; i < a.surface.size(); ++i) radius = std::max(radius, double(a.surface[i].position.norm()));
    g.bounding_radius.push_back(radius);
    g.area_per_sample.push_back(area / double(std::max<size_t>(1, a.surface.size())));
  }
  return g;
}

// A verified hypothesis: its best pose of all its correspondences allow.
struct Candidate {
  size_t database;
  Eigen::Isometry3d X_WO;
  detail::Verification check;
  std::vector<uint32_t> scene_primitives;
  double area_per_sample;  // m^2 of model surface each sample stands for
  // Confirmed surface area, discounted by disagreement: where two models
  // fit the same points (an elbow inside a tee, a tee laid over a dumbbell
  // and an elbow), the one explaining more of the scan wins.
  double Value(double unexplained_cost) const {
    const double unexplained = check.overlap > 0 ? check.supported * (1.0 / check.overlap - 1.0) : 0.0;
    return (check.supported - unexplained_cost * unexplained) * area_per_sample * (1.0 - check.free_space);
  }
};

// The scene's primitives and the graph of neighbouring ones.
struct SceneGraph {
  std::vector<Primitive> primitives;
  std::vector<std::vector<int>> supports;  // into the prepared points
  std::vector<PrimitiveEdge> edges;
  GraphOptions options;
};

// What every step reads: the request, the prepared scan and its depth image.
struct Pipeline {
  const RecognitionRequest& request;
  const RecognitionOptions& options;
  const ScanCloud& scan;
  const PreparedCloud& prepared;
  const detail::DepthView& view;
  Eigen::Isometry3d X_CW;
  ModelGeometry models;
  // The request's deadline, or without one the options' finite budget.
  Clock::time_point deadline;
  bool Late() const { return Clock::now() > deadline; }
};

// Why a request cannot be served, or kOk.
RecognitionStatus CheckRequest(const RecognitionRequest& req, std::string* error) {
  if (req.scan == nullptr) return *error = "no scan", RecognitionStatus::kInvalidRequest;
  if (req.databases.empty()) return *error = "no model databases", RecognitionStatus::kInvalidRequest;
  for (const Database* db : req.databases)
    if (db == nullptr || !db->loaded()) return *error = "a database is not loaded", RecognitionStatus::kInvalidRequest;
  if (!req.options.IsValid(error)) return RecognitionStatus::kInvalidRequest;
  if (req.scan->points_C.empty() || req.scan->CountValid() == 0)
    return *error = "the scan has no valid points", RecognitionStatus::kNoPoints;
  return RecognitionStatus::kOk;
}

// The scan as a depth image for verification, with the camera's intrinsics
// as given, estimated from an organized cloud, or Kinect v1's.
detail::DepthView MakeDepthView(const RecognitionRequest& req, RecognitionWorkspace* ws) {
  detail::DepthView view;
  view.depth = &ws->depth;
  if (req.camera)
    view.K = *req.camera;
  else if (!EstimateIntrinsics(*req.scan, &view.K) && req.scan->organized() && req.log)
    req.log("intrinsics could not be estimated from the cloud; assuming Kinect v1");
  detail::BuildDepthView(*req.scan, &view);
  return view;
}

// Step 2: Efficient RANSAC with the models' radii, round shapes first.
DetectionResult DetectScenePrimitives(const RecognitionRequest& req, const PreparedCloud& prepared) {
  DetectionOptions det = detail::SceneDetectionOptions(req.options, prepared.points_W, req.scan->X_WC);
  detail::UseModelRadii(req.databases, req.options, &det);
  return detail::DetectRoundFirst(prepared.points_W, det, req.options.planes_see_round_points);
}

// Step 3: the graph of spatially close scene primitives.
SceneGraph BuildSceneGraph(const DetectionResult& detected, const PreparedCloud& prepared,
                           const RecognitionOptions& o) {
  SceneGraph scene;
  for (const DetectedPrimitive& d : detected.primitives) {
    scene.primitives.push_back(d.primitive);
    scene.supports.push_back(d.support);
  }
  scene.options.adjacency_distance = o.adjacency_distance;
  scene.options.parallel_angle = o.parallel_angle;
  scene.edges = primitives::BuildPrimitiveGraph(scene.primitives, scene.supports, prepared.points_W, scene.options);
  return scene;
}

// The scene as one model sees it: a primitive whose radius none of the
// model's fits, but one of its alternatives does, takes that alternative,
// and the edges' attributes are recomputed.
void SceneForModel(const schema::ArtifactView& model, const DetectionResult& detected, const SceneGraph& scene,
                   const Pipeline& p, std::vector<Primitive>* primitives, std::vector<PrimitiveEdge>* edges) {
  *primitives = scene.primitives;
  bool substituted = false;
  auto fits = [&](const Primitive& s) {
    for (const Primitive& m : model.primitives)
      if (m.type == s.type && detail::SameRadius(m.radius, s.radius, p.options)) return true;
    return false;
  };
  for (size_t k = 0; k < scene.primitives.size(); ++k) {
    if (scene.primitives[k].type == PrimitiveType::kPlane || fits(scene.primitives[k])) continue;
    for (const Primitive& alt : detected.primitives[k].alternatives)
      if (fits(alt)) {
        (*primitives)[k] = alt;
        substituted = true;
        break;
      }
  }
  *edges = scene.edges;
  if (!substituted) return;
  // Which primitives are neighbours depends on their supports alone, which
  // a substitution keeps: only the edges' attributes change.
  for (PrimitiveEdge& e : *edges) {
    const double gap = e.gap;
    e = primitives::ComputeEdgeAttributes(*primitives, e.a, e.b, scene.options);
    e.gap = gap;
  }
}

// Time spent verifying, and in the ICP that rescues poses sunk into the
// floor (counted as ICP).
struct MatchTimes {
  double verify_s = 0, rescue_s = 0;
};

// One hypothesis through the steps below: the poses its correspondences
// allow, the coarse look, the full verification.
struct VerifiedHypothesis {
  size_t database = 0;
  const detail::MatchHypothesis* hypothesis = nullptr;
  const std::vector<Primitive>* scene = nullptr;  // as its model sees it (SceneForModel)
  std::vector<Eigen::Isometry3d> poses;           // placed in the workspace; after KeepBestLooks, those kept
  std::vector<double> looks;                      // each pose's value in the coarse look, once looked at
  std::vector<Eigen::Isometry3d> sunk;            // poses through the floor or a wall, for the rescue
  double coarse_value = 0;                        // the best pose's confirmed area in the coarse look (m^2)
  bool confirmed = false;
  bool cut_short = false;  // the deadline passed before or while it was verified
  // Coarse looks and full verifications done. A sunk pose is looked at as
  // it is (for the index) and, once rescued, again at its refined pose.
  std::size_t looked = 0, verified = 0;
  MatchTimes times;
  Candidate best{};
};

// The share of model d's samples that pose X puts through the box's floor
// or walls.
double OutsideShare(const Pipeline& p, size_t d, const Eigen::Isometry3d& X) {
  const Database& db = *p.request.databases[d];
  return detail::OutsideWorkspace(db.artifact(), X, p.options.preprocess.workspace_W, p.options.workspace_slack,
                                  db.sample_cells());
}

// The sunk poses refined by ICP; those it brings into the workspace join
// the poses.
void Rescue(const Pipeline& p, VerifiedHypothesis* out) {
  const RecognitionOptions& o = p.options;
  const size_t d = out->database;
  const schema::ArtifactView& model = p.request.databases[d]->artifact();
  for (const Eigen::Isometry3d& sunk : out->sunk) {
    if (p.Late()) return void(out->cut_short = true);
    const auto i0 = Clock::now();
    const Eigen::Isometry3d X =
        detail::RefineIcp(model, sunk, p.prepared.points_W, p.models.bounding_radius[d] + o.search_margin, o);
    out->times.rescue_s += SecondsSince(i0);
    if (OutsideShare(p, d, X) <= o.max_outside) out->poses.push_back(X);
  }
  out->sunk.clear();
}

// Step 5 for one hypothesis: every pose its correspondences allow that
// lies in the workspace. With a world frame nothing rests in the floor or
// the walls: a pose of several primitives that does may only carry a
// poorly fitted axis (a short cylinder strip tilts by degrees and sinks the
// far end of the object), so ICP gets one chance to fix it (Rescue), at
// once or, with `defer_rescue`, once the catalogue index has kept the
// hypothesis (the poses wait in `sunk`).
void PlaceHypothesis(const Pipeline& p, bool defer_rescue, VerifiedHypothesis* out) {
  const RecognitionOptions& o = p.options;
  const size_t d = out->database;
  const schema::ArtifactView& model = p.request.databases[d]->artifact();
  const detail::MatchHypothesis& h = *out->hypothesis;
  for (const Eigen::Isometry3d& X : detail::PosesFromCorrespondences(
           model.primitives, *out->scene, h.pairs, model.symmetries, o.sample_lone_sphere_rotations)) {
    if (p.Late()) return void(out->cut_short = true);
    const double outside = o.preprocess.crop ? OutsideShare(p, d, X) : 0.0;
    if (outside <= o.max_outside) {
      out->poses.push_back(X);
    } else if (h.pairs.size() >= 2 && outside <= o.rescue_max_outside) {  // a little out: perhaps a tilted axis
      out->sunk.push_back(X);
      if (!defer_rescue) Rescue(p, out);
    }
  }
}

// Step 6a's coarse look: a pose verified with every coarse_sample_stride-th
// model sample, valued as the full verification ranks poses (Score x
// supported).
double LookAt(const Pipeline& p, const VerifiedHypothesis& h, const Eigen::Isometry3d& X) {
  const RecognitionOptions& o = p.options;
  const schema::ArtifactView& model = p.request.databases[h.database]->artifact();
  const detail::Verification v = detail::Verify(model, X, p.X_CW, p.view, o, o.coarse_sample_stride);
  return v.Score() * v.supported;
}

// The coarse look at every pose not yet looked at, and at the sunk ones
// as they are (an object a rescue would fit still shows as confirmed
// surface). The best one's confirmed area is the hypothesis' coarse value,
// by which the catalogue index compares models.
void LookCoarsely(const Pipeline& p, VerifiedHypothesis* out) {
  const double area = p.options.coarse_sample_stride * p.models.area_per_sample[out->database];
  for (size_t i = out->looks.size(); i < out->poses.size(); ++i) {
    if (p.Late()) return void(out->cut_short = true);
    out->looks.push_back(LookAt(p, *out, out->poses[i]));
    ++out->looked;
    out->coarse_value = std::max(out->coarse_value, out->looks.back() * area);
  }
  for (const Eigen::Isometry3d& X : out->sunk) {
    if (p.Late()) return void(out->cut_short = true);
    ++out->looked;
    out->coarse_value = std::max(out->coarse_value, LookAt(p, *out, X) * area);
  }
}

// Of the poses looked at, the coarse_poses_kept best, in their order (ties
// in their order too). A hypothesis of one cylinder or one sphere samples
// 24-128 poses about and along it, nearly all far off.
void KeepBestLooks(const Pipeline& p, VerifiedHypothesis* out) {
  if (p.options.coarse_poses_kept <= 0 || out->looks.size() != out->poses.size()) return;
  std::vector<std::pair<double, size_t>> ranked;
  for (size_t i = 0; i < out->looks.size(); ++i) ranked.emplace_back(-out->looks[i], i);
  std::stable_sort(ranked.begin(), ranked.end());
  std::vector<size_t> kept;
  for (size_t k = 0; k < ranked.size() && k < size_t(p.options.coarse_poses_kept); ++k)
    kept.push_back(ranked[k].second);
  std::sort(kept.begin(), kept.end());
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> looks;
  for (size_t i : kept) poses.push_back(out->poses[i]), looks.push_back(out->looks[i]);
  out->poses = std::move(poses);
  out->looks = std::move(looks);
}

// Step 6a: the poses verified with every sample; the best, if any pose is
// confirmed enough.
void VerifyHypothesis(const Pipeline& p, VerifiedHypothesis* out) {
  const RecognitionOptions& o = p.options;
  const size_t d = out->database;
  const schema::ArtifactView& model = p.request.databases[d]->artifact();
  Candidate& best = out->best;
  best = Candidate{d, Eigen::Isometry3d::Identity(), {}, {}, p.models.area_per_sample[d]};
  for (const Eigen::Isometry3d& X : out->poses) {
    if (p.Late()) return void(out->cut_short = true);
    detail::Verification v = detail::Verify(model, X, p.X_CW, p.view, o);
    ++out->verified;
    if (v.supported < o.min_supported_samples) continue;
    if (!out->confirmed || v.Score() * v.supported > best.check.Score() * best.check.supported) {
      best.X_WO = X;
      best.check = std::move(v);
      out->confirmed = true;
    }
  }
  if (out->confirmed)
    for (const auto& c : out->hypothesis->pairs) best.scene_primitives.push_back(c.scene);
}

// The scene primitives a hypothesis uses, ascending.
std::vector<uint32_t> SceneSet(const detail::MatchHypothesis& h) {
  std::vector<uint32_t> set;
  for (const detail::Correspondence& c : h.pairs) set.push_back(c.scene);
  std::sort(set.begin(), set.end());
  return set;
}

// Step 6a's catalogue index: hypotheses of different models on the same
// scene primitives compete on their coarse look, and only those of the
// RecognitionOptions::models_per_primitive_set models with the most
// confirmed area on that set go on to the full verification (their poses
// are cleared otherwise). Ties go to the earlier model.
void IndexHypotheses(const Pipeline& p, std::vector<VerifiedHypothesis>* hypotheses) {
  const int limit = p.options.models_per_primitive_set;
  if (limit <= 0) return;
  std::vector<std::vector<uint32_t>> sets;                                // per hypothesis
  std::map<std::vector<uint32_t>, std::map<size_t, double>> best_by_set;  // set -> model -> coarse value
  for (const VerifiedHypothesis& v : *hypotheses) {
    sets.push_back(SceneSet(*v.hypothesis));
    double& best = best_by_set[sets.back()][v.database];
    best = std::max(best, v.coarse_value);
  }
  std::map<std::vector<uint32_t>, std::set<size_t>> chosen;  // every set has its entry
  for (const auto& [set, by_model] : best_by_set) {
    std::vector<std::pair<double, size_t>> ranked;
    for (const auto& [d, value] : by_model) ranked.emplace_back(-value, d);
    std::sort(ranked.begin(), ranked.end());
    std::set<size_t>& kept = chosen[set];
    for (size_t k = 0; k < ranked.size() && int(k) < limit; ++k) kept.insert(ranked[k].second);
  }
  for (size_t i = 0; i < hypotheses->size(); ++i) {
    VerifiedHypothesis& v = (*hypotheses)[i];
    if (!chosen.at(sets[i]).count(v.database)) v.poses.clear(), v.looks.clear(), v.sunk.clear();
  }
}

// Steps 4 to 6a: each model's graph matched into the scene's, every
// hypothesis' poses placed and looked at coarsely, the catalogue index,
// the full verification of what it kept. The hypotheses are split over
// RecognitionOptions::threads, each worked on its own and the results kept
// in the models' and hypotheses' order: the same whatever the thread
// count. False when the deadline passed.
bool MatchAndVerifyModels(const Pipeline& p, const DetectionResult& detected, const SceneGraph& scene,
                          std::vector<Candidate>* candidates, RecognitionResult* result) {
  const RecognitionOptions& o = p.options;
  const auto t0 = Clock::now();
  detail::MatchOptions mo;
  mo.angle_sigma = o.angle_sigma;
  mo.distance_sigma = o.distance_sigma;
  mo.sample_lone_sphere_rotations = o.sample_lone_sphere_rotations;
  mo.face_oversize = o.face_oversize;
  mo.deadline = p.deadline;
  const size_t models = p.request.databases.size();
  std::vector<std::vector<Primitive>> scene_for_model(models);
  std::vector<std::vector<detail::MatchHypothesis>> matches(models);
  for (size_t d = 0; d < models && !p.Late(); ++d) {
    const schema::ArtifactView& model = p.request.databases[d]->artifact();
    std::vector<PrimitiveEdge> edges_for_model;
    SceneForModel(model, detected, scene, p, &scene_for_model[d], &edges_for_model);
    matches[d] = detail::MatchModel(model.primitives, model.edges, scene_for_model[d], edges_for_model, mo);
  }
  std::vector<VerifiedHypothesis> work;
  for (size_t d = 0; d < models; ++d)
    for (const detail::MatchHypothesis& h : matches[d]) {
      work.emplace_back();
      work.back().database = d, work.back().hypothesis = &h, work.back().scene = &scene_for_model[d];
    }
  const bool look = (o.coarse_poses_kept > 0 || o.models_per_primitive_set > 0) && o.coarse_sample_stride > 1;
  const auto v0 = Clock::now();
  primitives::ParallelFor(o.threads, work.size(), [&](size_t i) {
    const auto start = Clock::now();
    PlaceHypothesis(p, look, &work[i]);
    if (look) LookCoarsely(p, &work[i]);
    work[i].times.verify_s = SecondsSince(start);
  });
  if (look) IndexHypotheses(p, &work);
  primitives::ParallelFor(o.threads, work.size(), [&](size_t i) {
    const auto start = Clock::now();
    if (look && !work[i].sunk.empty()) {
      Rescue(p, &work[i]);
      LookCoarsely(p, &work[i]);
    }
    if (look) KeepBestLooks(p, &work[i]);
    VerifyHypothesis(p, &work[i]);
    work[i].times.verify_s += SecondsSince(start);
  });
  const double verify_wall_s = SecondsSince(v0);
  bool in_time = !(work.empty() && p.Late());
  double verify_cpu_s = 0, rescue_cpu_s = 0;
  for (VerifiedHypothesis& v : work) {
    in_time = in_time && !v.cut_short;
    result->hypotheses += v.verified;
    result->poses_looked_at += v.looked;
    verify_cpu_s += v.times.verify_s;
    rescue_cpu_s += v.times.rescue_s;
    if (v.confirmed) candidates->push_back(std::move(v.best));
  }
  // Wall time, split between verification and the rescue ICP inside it in
  // the proportion of their thread time.
  const double rescue_s = verify_cpu_s > 0 ? verify_wall_s * rescue_cpu_s / verify_cpu_s : 0.0;
  result->timings.verification_s = verify_wall_s - rescue_s;
  result->timings.matching_s = SecondsSince(t0) - verify_wall_s;
  result->timings.icp_s = rescue_s;
  return in_time;
}

// Which accepted object each scan point belongs to: the first accepted
// object whose placed surface it lies on. A point near the contact of two
// objects lies within tau of both surfaces: it counts as taken unless the
// candidate's surface is clearly (owner_margin) nearer to it than the
// accepted owner's. A duplicate of an accepted object is as near as the
// owner, so its points stay taken.
class PointOwners {
 public:
  PointOwners(const Pipeline& p, RecognitionWorkspace* ws) : p_(p), owner_(ws->owner), distance_(ws->owner_distance) {
    owner_.assign(p.scan.size(), -1);
    distance_.assign(p.scan.size(), INFINITY);
  }

  // The share of `pixels` (confirmed samples) whose scan points an accepted
  // object owns, for the model placed at X_WO.
  double TakenShare(const std::vector<int>& pixels, const schema::ArtifactView& model,
                    const Eigen::Isometry3d& X_WO) const {
    const Eigen::Isometry3d X_OC = X_WO.inverse() * p_.scan.X_WC;
    size_t taken = 0;
    for (int pixel : pixels) {
      const int point = p_.view.organized ? pixel : p_.view.pixel_to_point[size_t(pixel)];
      if (point < 0 || owner_[size_t(point)] < 0) continue;
      const double own =
          std::abs(model.distance_grid.SignedDistance(X_OC * p_.scan.points_C[size_t(point)].cast<double>()));
      taken += own + p_.options.owner_margin >= distance_[size_t(point)];  // clearly nearer, or a duplicate
    }
    return pixels.empty() ? 0.0 : double(taken) / double(pixels.size());
  }

  // Claims the unowned scan points on the surface of `object` (model at
  // its X_WO, within radius of its origin) as object `id`'s support.
  void Claim(int id, const schema::ArtifactView& model, double radius, RecognizedObject* object) {
    const RecognitionOptions& o = p_.options;
    const Eigen::Isometry3d X_OC = object->X_WO.inverse() * p_.scan.X_WC;
    const Eigen::Vector3d c_C = p_.X_CW * object->X_WO.translation();
    for (size_t i = 0; i < p_.scan.size(); ++i) {
      const Eigen::Vector3f& q = p_.scan.points_C[i];
      if (!q.allFinite() || owner_[i] >= 0 || (q.cast<double>() - c_C).norm() > radius + o.search_margin) continue;
      const double tau = o.tau_sigmas * Sigma(q.z()) + o.tau_extra;
      const double d = std::abs(model.distance_grid.SignedDistance(X_OC * q.cast<double>()));
      if (d <= tau) {
        owner_[i] = id;
        distance_[i] = float(d);
        object->support.push_back(int(i));
      }
    }
  }

  const std::vector<int>& owners() const { return owner_; }

 private:
  const Pipeline& p_;
  std::vector<int>& owner_;
  std::vector<float>& distance_;
};

// Step 6b, alone: ICP for a candidate close to acceptance, then every test
// a confirmed pose must pass against the scan. Fills `report`. kAccepted
// here means it passed them all, and `refined` holds the pose kept and its
// verification; the tests against the accepted objects come next.
HypothesisOutcome RefineAlone(const Pipeline& p, const SceneGraph& scene, const Candidate& c, double* icp_s,
                              CandidateReport* report, Candidate* refined) {
  const RecognitionOptions& o = p.options;
  const schema::ArtifactView& model = p.request.databases[c.database]->artifact();
  const auto i0 = Clock::now();
  const double radius = p.models.bounding_radius[c.database];
  Eigen::Isometry3d X = detail::RefineIcp(model, c.X_WO, p.prepared.points_W, radius + o.search_margin, o);
  *icp_s += SecondsSince(i0);
  detail::Verification v = detail::Verify(model, X, p.X_CW, p.view, o);
  // ICP fits the scan points but knows nothing of the free space around
  // them; the matched pose comes from primitives fitted to hundreds of
  // points. Keep whichever agrees better with the measured depth.
  if (v.Score() < c.check.Score() - o.icp_score_slack ||
      detail::DepthResidual(model, X, p.X_CW, p.view, o) > detail::DepthResidual(model, c.X_WO, p.X_CW, p.view, o)) {
    X = c.X_WO;
    v = c.check;
  }
  std::vector<int> claimed_support;
  for (uint32_t sp : c.scene_primitives)
    claimed_support.insert(claimed_support.end(), scene.supports[sp].begin(), scene.supports[sp].end());
  const double inside =
      detail::InsideShare(model, X, p.prepared.points_W, claimed_support, o.tau_sigmas * Sigma(1.0) + o.tau_extra);
  report->X_WO = X;
  report->overlap = v.overlap;
  report->free_space = v.free_space;
  report->supported = v.supported;
  report->inside = inside;
  if (v.overlap < o.min_overlap) return HypothesisOutcome::kLowOverlap;
  if (v.free_space > o.max_free_space) return HypothesisOutcome::kSeenThrough;
  if (inside > o.max_inside) return HypothesisOutcome::kPointsInside;
  if (v.supported < o.min_supported_samples) return HypothesisOutcome::kTooFewSamples;
  *refined = Candidate{c.database, X, std::move(v), c.scene_primitives, c.area_per_sample};  // not c's samples again
  return HypothesisOutcome::kAccepted;
}

// Are too many of the candidate's confirmed points an accepted object's?
bool PointsTaken(const Pipeline& p, const Candidate& c, const PointOwners& owners) {
  const schema::ArtifactView& model = p.request.databases[c.database]->artifact();
  return owners.TakenShare(c.check.pixels, model, c.X_WO) > p.options.max_taken_share;
}

// Step 6b, against the objects accepted so far: a refined candidate may
// neither claim what they explain nor pass through them. kAccepted: it is
// the next object.
HypothesisOutcome TestAgainstAccepted(const Pipeline& p, const Candidate& c, const PointOwners& owners,
                                      const std::vector<RecognizedObject>& accepted) {
  const RecognitionOptions& o = p.options;
  const schema::ArtifactView& model = p.request.databases[c.database]->artifact();
  if (PointsTaken(p, c, owners)) return HypothesisOutcome::kPointsTakenAfterIcp;
  // Solid objects do not interpenetrate. A pose from one primitive can
  // hide its unseen part behind a neighbour in front, where the depth image
  // cannot object to it, but not inside an accepted neighbour.
  if (detail::PenetratesAccepted(model, c.X_WO, p.models.bounding_radius[c.database], accepted, p.request.databases,
                                 p.models.bounding_radius, o.penetration_depth) > o.max_penetration)
    return HypothesisOutcome::kPenetrates;
  return HypothesisOutcome::kAccepted;
}

// Only candidates close to acceptance are worth an ICP run.
bool CloseToAcceptance(const RecognitionOptions& o, const Candidate& c) {
  return c.check.overlap >= o.refine_overlap_factor * o.min_overlap &&
         c.check.free_space <= o.refine_free_space_factor * o.max_free_space;
}

CandidateReport ReportOf(const Candidate& c) {
  CandidateReport report;
  report.database = c.database;
  report.X_WO_matched = report.X_WO = c.X_WO;
  report.overlap = c.check.overlap;
  report.free_space = c.check.free_space;
  report.supported = c.check.supported;
  report.primitives = c.scene_primitives.size();
  return report;
}

// Accepts a refined candidate as the next object: its support at full
// resolution, the scan points on its placed surface.
void Accept(const Pipeline& p, const Candidate& c, PointOwners* owners, RecognitionResult* result) {
  const schema::ArtifactView& model = p.request.databases[c.database]->artifact();
  RecognizedObject object;
  object.model = model.Meta("name");
  object.database = c.database;
  object.X_WO = c.X_WO;
  object.score = c.check.overlap;
  owners->Claim(int(result->objects.size()), model, p.models.bounding_radius[c.database], &object);
  object.visible_points = int(object.support.size());
  result->objects.push_back(std::move(object));
}

// Step 6b: ranked by value, each candidate close to acceptance refined
// and tested in turn, against the scan and the objects accepted so far,
// none claiming what an accepted object already explains. False when the
// deadline passed.
bool AcceptBestFirst(const Pipeline& p, const SceneGraph& scene, std::vector<Candidate>* candidates,
                     RecognitionWorkspace* ws, RecognitionResult* result) {
  const RecognitionOptions& o = p.options;
  const auto t0 = Clock::now();
  PointOwners owners(p, ws);
  double icp_s = 0.0;
  bool in_time = true;
  std::stable_sort(candidates->begin(), candidates->end(), [&](const Candidate& a, const Candidate& b) {
    return a.Value(o.unexplained_cost) > b.Value(o.unexplained_cost);
  });
  for (const Candidate& c : *candidates) {
    if (p.Late()) {
      in_time = false;
      break;
    }
    CandidateReport report = ReportOf(c);
    Candidate refined;
    if (!CloseToAcceptance(o, c)) {
      report.outcome = HypothesisOutcome::kTooFarToRefine;
    } else if (PointsTaken(p, c, owners)) {
      report.outcome = HypothesisOutcome::kPointsTaken;  // not worth an ICP run either
    } else {
      report.outcome = RefineAlone(p, scene, c, &icp_s, &report, &refined);
      if (report.outcome == HypothesisOutcome::kAccepted)
        report.outcome = TestAgainstAccepted(p, refined, owners, result->objects);
    }
    if (o.report_candidates) result->candidates.push_back(report);
    if (report.outcome == HypothesisOutcome::kAccepted) Accept(p, refined, &owners, result);
  }
  result->timings.icp_s += icp_s;
  result->timings.verification_s += SecondsSince(t0) - icp_s;
  return in_time;
}

// Step 7: rank by visible points; every valid scan point no object owns is
// background.
void RankAndCollectBackground(const ScanCloud& scan, const std::vector<int>& owner, RecognitionResult* result) {
  std::stable_sort(
      result->objects.begin(), result->objects.end(),
      [](const RecognizedObject& a, const RecognizedObject& b) { return a.visible_points > b.visible_points; });
  for (size_t k = 0; k < result->objects.size(); ++k) result->objects[k].rank = int(k + 1);
  for (size_t i = 0; i < scan.size(); ++i)
    if (owner[i] < 0 && scan.points_C[i].allFinite()) result->background.push_back(int(i));
}

}  // namespace

bool RecognitionOptions::IsValid(std::string* error) const {
  if (!preprocess.IsValid(error)) return false;
  // The first rule broken is named, with the range it must be in.
  const std::pair<bool, const char*> rules[] = {
      {normal_angle > 0 && normal_angle < M_PI / 2, "normal_angle must be in (0, pi/2) rad"},
      {std::isfinite(epsilon), "epsilon must be finite (<= 0 for the noise model's)"},
      {cluster_epsilon > 0, "cluster_epsilon must be > 0 m"},
      {min_points >= 10, "min_points must be >= 10"},
      {radius_tolerance > 0, "radius_tolerance must be > 0 m"},
      {angle_sigma > 0, "angle_sigma must be > 0 rad"},
      {distance_sigma > 0, "distance_sigma must be > 0 m"},
      {tau_extra >= 0, "tau_extra must be >= 0 m"},
      {min_overlap > 0 && min_overlap <= 1, "min_overlap must be in (0, 1]"},
      {max_free_space >= 0 && max_free_space < 1, "max_free_space must be in [0, 1)"},
      {max_inside >= 0 && max_inside < 1, "max_inside must be in [0, 1)"},
      {min_supported_samples >= 0, "min_supported_samples must be >= 0"},
      {max_penetration >= 0 && max_penetration <= 1, "max_penetration must be in [0, 1]"},
      {icp_iterations >= 0, "icp_iterations must be >= 0"},
      {icp_max_distance > 0, "icp_max_distance must be > 0 m"},
      {epsilon_sigmas > 0 && epsilon_extra >= 0, "epsilon_sigmas must be > 0 and epsilon_extra >= 0 m"},
      {ransac_probability > 0 && ransac_probability < 1, "ransac_probability must be in (0, 1)"},
      {merge_distance_epsilons > 0 && merge_angle > 0, "merge_distance_epsilons and merge_angle must be > 0"},
      {same_radius > 0, "same_radius must be > 0 m"},
      {face_oversize >= 1, "face_oversize must be >= 1"},
      {coarse_poses_kept >= 0 && coarse_sample_stride >= 1,
       "coarse_poses_kept must be >= 0 (0: no coarse look) and coarse_sample_stride >= 1"},
      {models_per_primitive_set >= 0, "models_per_primitive_set must be >= 0 (0: no catalogue index)"},
      {adjacency_distance > 0 && parallel_angle > 0, "adjacency_distance and parallel_angle must be > 0"},
      {tau_sigmas > 0, "tau_sigmas must be > 0"},
      {facing_cosine >= 0 && facing_cosine < 1, "facing_cosine must be in [0, 1)"},
      {silhouette_slack_px >= 0 && silhouette_slack_px <= 8, "silhouette_slack_px must be in [0, 8]"},
      {residual_cap_sigmas > 0, "residual_cap_sigmas must be > 0"},
      {penetration_depth >= 0, "penetration_depth must be >= 0 m"},
      {workspace_slack >= 0 && max_outside >= 0 && rescue_max_outside >= max_outside,
       "workspace_slack and max_outside must be >= 0, rescue_max_outside >= max_outside"},
      {refine_overlap_factor >= 0 && refine_free_space_factor >= 0, "the refine factors must be >= 0"},
      {unexplained_cost >= 0, "unexplained_cost must be >= 0"},
      {max_taken_share >= 0 && max_taken_share <= 1 && owner_margin >= 0,
       "max_taken_share must be in [0, 1] and owner_margin >= 0 m"},
      {icp_gate_factor > 0 && search_margin >= 0 && icp_score_slack >= 0,
       "icp_gate_factor must be > 0, search_margin and icp_score_slack >= 0"},
      {max_seconds > 0 && max_seconds <= 3600, "max_seconds must be in (0, 3600] s"},
      {threads >= 0 && threads <= 256, "threads must be in [0, 256] (0: the machine's)"},
  };
  for (const auto& [ok, rule] : rules)
    if (!ok) {
      *error = std::string("recognition options: ") + rule;
      return false;
    }
  return true;
}

RecognitionResult Recognize(const RecognitionRequest& req, RecognitionWorkspace* ws) {
  const auto start = Clock::now();
  RecognitionResult result;
  auto fail = [&](RecognitionStatus s, const std::string& m) {
    result.status = s;
    result.message = m;
    result.timings.total_s = SecondsSince(start);
    return result;
  };
  std::string error;
  const RecognitionStatus valid = CheckRequest(req, &error);
  if (valid != RecognitionStatus::kOk) return fail(valid, error);
  const ScanCloud& scan = *req.scan;
  const detail::DepthView view = MakeDepthView(req, ws);

  auto t0 = Clock::now();
  const PreparedCloud prepared = Preprocess(scan, req.options.preprocess, &ws->preprocess);  // step 1
  result.timings.preprocess_s = SecondsSince(t0);
  const Clock::time_point deadline =  // the request's, or the finite default budget without one
      req.deadline != Clock::time_point::max()
          ? req.deadline
          : start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(req.options.max_seconds));
  const Pipeline p{req,     req.options, scan, prepared, view, scan.X_WC.inverse(), DescribeModels(req.databases),
                   deadline};
  if (prepared.points_W.empty()) {
    if (req.log) req.log("no scan point lies in the workspace");
    for (size_t i = 0; i < scan.size(); ++i)
      if (scan.points_C[i].allFinite()) result.background.push_back(int(i));
    result.timings.total_s = SecondsSince(start);
    return result;
  }
  if (p.Late()) return fail(RecognitionStatus::kTimeout, "deadline passed after preprocessing");

  t0 = Clock::now();
  const DetectionResult detected = DetectScenePrimitives(req, prepared);  // step 2
  result.timings.primitives_s = SecondsSince(t0);
  if (p.Late()) return fail(RecognitionStatus::kTimeout, "deadline passed after primitive detection");

  t0 = Clock::now();
  const SceneGraph scene = BuildSceneGraph(detected, prepared, req.options);  // step 3
  result.scene_edges = scene.edges;
  result.timings.graph_s = SecondsSince(t0);

  std::vector<Candidate> candidates;
  if (!MatchAndVerifyModels(p, detected, scene, &candidates, &result))  // steps 4, 5, 6a
    return fail(RecognitionStatus::kTimeout, "deadline passed while matching");
  if (!AcceptBestFirst(p, scene, &candidates, ws, &result))  // step 6b
    return fail(RecognitionStatus::kTimeout, "deadline passed while verifying");
  RankAndCollectBackground(scan, ws->owner, &result);  // step 7
  for (const DetectedPrimitive& d : detected.primitives)
    result.scene_primitives.push_back(detail::InScanIndices(d, prepared));
  result.timings.total_s = SecondsSince(start);
  return result;
}

PrimitivesResult DetectScanPrimitives(const PrimitivesRequest& req) {
  const auto start = Clock::now();
  PrimitivesResult result;
  if (req.scan == nullptr || req.scan->CountValid() == 0) {
    result.status = RecognitionStatus::kNoPoints;
    result.message = "the scan has no valid points";
    return result;
  }
  if (!req.options.IsValid(&result.message)) {
    result.status = RecognitionStatus::kInvalidRequest;
    return result;
  }
  const PreparedCloud prepared = Preprocess(*req.scan, req.options.preprocess);
  if (prepared.points_W.empty()) {
    result.message = "no scan point lies in the workspace";
    return result;
  }
  DetectionOptions det = detail::SceneDetectionOptions(req.options, prepared.points_W, req.scan->X_WC);
  if (!req.databases.empty()) {
    detail::UseModelRadii(req.databases, req.options, &det);
  } else {
    det.min_radius = req.min_radius;
    det.max_radius = req.max_radius;
  }
  const auto detection_start = Clock::now();
  DetectionResult detected = detail::DetectRoundFirst(prepared.points_W, det, req.options.planes_see_round_points);
  result.detection_s = SecondsSince(detection_start);
  for (const DetectedPrimitive& d : detected.primitives)
    result.primitives.push_back(detail::InScanIndices(d, prepared));
  result.total_s = SecondsSince(start);
  return result;
}

}  // namespace graspdb::recognition
