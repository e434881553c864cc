// The recognition pipeline: preprocess, primitives with the models' radii,
// scene graph, matching, poses, depth-image verification, ICP, ranking.
#include "graspdb/runtime/recognition.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "graspdb/runtime/primitive_graph.h"
#include "icp_refinement.h"
#include "model_matching.h"

namespace graspdb::runtime {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point since) { return std::chrono::duration<double, std::milli>(Clock::now() - since).count(); }

// Kinect axial noise, the scale of every depth tolerance below.
double Sigma(double z) { return KinectAxialSigma(z); }

// The scan as a depth image in C, and for each pixel the scan point there.
struct DepthView {
  CameraIntrinsics K;
  std::vector<float>* depth = nullptr;
  std::vector<int> pixel_to_point;  // -1 where none (unorganized clouds only)
  bool organized = false;
  float At(int u, int v) const { return (*depth)[size_t(v) * size_t(K.width) + size_t(u)]; }
};

void BuildDepthView(const ScanCloud& scan, DepthView* view) {
  std::vector<float>& depth = *view->depth;
  depth.assign(size_t(view->K.width) * size_t(view->K.height), std::numeric_limits<float>::quiet_NaN());
  if (scan.organized() && scan.width == view->K.width && scan.height == view->K.height) {
    view->organized = true;
    for (size_t i = 0; i < scan.points_C.size(); ++i)
      if (scan.points_C[i].allFinite()) depth[i] = scan.points_C[i].z();
    return;
  }
  // An unorganized cloud: a z-buffer of its points.
  view->pixel_to_point.assign(depth.size(), -1);
  for (size_t i = 0; i < scan.points_C.size(); ++i) {
    const Eigen::Vector3f& p = scan.points_C[i];
    int u, v;
    if (!p.allFinite() || !view->K.Project(p.cast<double>(), &u, &v)) continue;
    const size_t k = size_t(v) * size_t(view->K.width) + size_t(u);
    if (!(depth[k] <= p.z())) {
      depth[k] = p.z();
      view->pixel_to_point[k] = int(i);
    }
  }
}

struct Verification {
  int supported = 0, violated = 0, occluded = 0, unknown = 0;
  double overlap = 0.0, free_space = 0.0, inside = 0.0;
  std::vector<int> pixels;  // pixels of the supported samples
  double Score() const { return overlap * (1.0 - free_space); }
};

// True when every valid pixel within 1 px of (u, v) measures beyond `depth`.
bool SeenThroughAround(const DepthView& view, int u, int v, double depth) {
  constexpr int kRadius = 1;
  for (int dv = -kRadius; dv <= kRadius; ++dv)
    for (int du = -kRadius; du <= kRadius; ++du) {
      const int x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= view.K.width || y >= view.K.height) continue;
      const float m = view.At(x, y);
      if (std::isfinite(m) && m <= depth) return false;
    }
  return true;
}

// Calls visit(p_C, u, v, measured) for each of the placed model's surface
// samples that faces the sensor (not grazing) and projects into the image;
// `measured` is the scan's depth at that pixel (NaN: no return).
template <class Visit>
void ForEachFacingSample(const schema::ArtifactView& model, const Eigen::Isometry3d& X_CO, const DepthView& view,
                         Visit&& visit) {
  for (size_t i = 0; i < model.surface.size(); ++i) {
    const SurfaceSample s = model.surface[i];
    const Eigen::Vector3d p = X_CO * s.position.cast<double>();
    const Eigen::Vector3d n = X_CO.linear() * s.normal.cast<double>();
    if (n.dot(-p) <= 0.1 * p.norm()) continue;  // faces away (or grazing): no evidence either way
    int u, v;
    if (!view.K.Project(p, &u, &v)) continue;
    visit(p, u, v, double(view.At(u, v)));
  }
}

// Places the model's surface samples with X_WO and compares each sample
// that faces the sensor with the depth measured along its ray.
Verification Verify(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_CW,
                    const DepthView& view, double tau_extra) {
  Verification r;
  ForEachFacingSample(model, X_CW * X_WO, view, [&](const Eigen::Vector3d& p, int u, int v, double measured) {
    if (!std::isfinite(measured)) {
      ++r.unknown;
      return;
    }
    const double tau = 3 * Sigma(p.z()) + tau_extra;
    if (measured > p.z() + tau) {
      // The sensor saw through where the model is solid, unless a pixel
      // nearby did not: Kinect's lateral noise moves silhouettes by a pixel
      // or so, and a model's rim samples then land on the background.
      if (SeenThroughAround(view, u, v, p.z() + tau))
        ++r.violated;
      else
        ++r.unknown;
    } else if (measured < p.z() - tau) {
      ++r.occluded;  // something in front: no evidence against the pose
    } else {
      ++r.supported;
      r.pixels.push_back(v * view.K.width + u);
    }
  });
  const int seen = r.supported + r.violated;
  r.overlap = seen ? double(r.supported) / double(seen) : 0.0;
  r.free_space = seen ? double(r.violated) / double(seen) : 1.0;
  return r;
}

// How well the placed model's sensor-facing samples agree with the
// measured depth: the mean of min(r^2, 9) over samples, r the depth
// difference in units of the sensor noise, samples behind something else
// left out. Finer than Verify's in-or-out count: it tells two nearly right
// poses apart (one slid by 2 mm along a can, one turned by 2 degrees).
double DepthResidual(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_CW,
                     const DepthView& view) {
  double cost = 0;
  size_t n = 0;
  ForEachFacingSample(model, X_CW * X_WO, view, [&](const Eigen::Vector3d& p, int, int, double measured) {
    const double r = std::isfinite(measured) ? (measured - p.z()) / Sigma(p.z()) : 3.0;
    if (r < -3) return;  // occluded
    cost += std::min(r * r, 9.0);
    ++n;
  });
  return n ? cost / double(n) : 9.0;
}

double InsideShare(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const OrientedPoints& points,
                   const std::vector<int>& indices, double tau) {
  if (indices.empty()) return 0.0;
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  size_t inside = 0;
  for (int i : indices)
    inside += model.distance_grid.SignedDistance(X_OW * points.positions[size_t(i)].cast<double>()) < -tau;
  return double(inside) / double(indices.size());
}

// Outward surface normal of the model at p_O: the distance grid's gradient.
Eigen::Vector3d GridNormal(const DistanceGridView& grid, const Eigen::Vector3d& p_O) {
  const double h = grid.voxel;
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * h;
    g[a] = grid.SignedDistance(p_O + e) - grid.SignedDistance(p_O - e);
  }
  return g.normalized();
}

// ICP (icp_refinement.h) of the scan points on the placed model's surface
// onto its samples. Only scan points near the surface and facing as it
// does take part: a neighbour in contact would drag the model towards it.
Eigen::Isometry3d RefineIcp(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                            const OrientedPoints& scene, double radius, const RecognitionOptions& o) {
  OrientedPoints samples, target;
  for (size_t i = 0; i < model.surface.size(); ++i) {
    const SurfaceSample s = model.surface[i];
    samples.positions.push_back((X_WO * s.position.cast<double>()).cast<float>());
    samples.normals.push_back((X_WO.linear() * s.normal.cast<double>()).cast<float>());
  }
  const Eigen::Vector3d centre = X_WO.translation();
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  for (size_t i = 0; i < scene.size(); ++i) {
    const Eigen::Vector3d p = scene.positions[i].cast<double>();
    if ((p - centre).norm() > radius) continue;
    const Eigen::Vector3d p_O = X_OW * p;
    if (std::abs(model.distance_grid.SignedDistance(p_O)) > 1.5 * o.icp_max_distance) continue;
    // Facing the other way: the back of a thin wall, or a neighbour's side.
    if ((X_WO.linear() * GridNormal(model.distance_grid, p_O)).dot(scene.normals[i].cast<double>()) < 0) continue;
    target.positions.push_back(scene.positions[i]);
    target.normals.push_back(scene.normals[i]);
  }
  detail::IcpOptions icp;
  icp.iterations = o.icp_iterations;
  icp.max_distance = o.icp_max_distance;
  return detail::RefineWithIcp(samples, target, X_WO, icp);
}

// The share of the placed model's surface samples that lie more than 3 mm
// inside an accepted object (its distance grid).
double PenetratesAccepted(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, double radius,
                          const std::vector<RecognizedObject>& accepted, const std::vector<const Database*>& databases,
                          const std::vector<double>& bounding_radii) {
  if (model.surface.size() == 0) return 0.0;
  size_t inside = 0;
  for (size_t k = 0; k < accepted.size(); ++k) {
    const RecognizedObject& other = accepted[k];
    if ((other.X_WO.translation() - X_WO.translation()).norm() > radius + bounding_radii[other.database]) continue;
    const schema::ArtifactView& a = databases[other.database]->artifact();
    const Eigen::Isometry3d X_AO = other.X_WO.inverse() * X_WO;
    for (size_t i = 0; i < model.surface.size(); ++i)
      inside += a.distance_grid.SignedDistance(X_AO * model.surface[i].position.cast<double>()) < -0.003;
  }
  return double(inside) / double(model.surface.size());
}

// Two artifacts' radii within half a millimetre are one radius to detect.
bool SameRadius(double a, double b) { return std::abs(a - b) < 5e-4; }

std::vector<double> UniqueRadii(const std::vector<const Database*>& databases, PrimitiveType type) {
  std::vector<double> radii;
  for (const Database* db : databases)
    for (const Primitive& p : db->artifact().primitives)
      if (p.type == type) {
        bool seen = false;
        for (double r : radii) seen = seen || SameRadius(r, p.radius);
        if (!seen) radii.push_back(p.radius);
      }
  std::sort(radii.begin(), radii.end());
  return radii;
}

// Detect cylinders and spheres with the radii the models have, and only
// the kinds some model has.
void UseModelRadii(const std::vector<const Database*>& databases, DetectionOptions* det) {
  det->cylinder_radii = UniqueRadii(databases, PrimitiveType::kCylinder);
  det->sphere_radii = UniqueRadii(databases, PrimitiveType::kSphere);
  det->cylinders = !det->cylinder_radii.empty();
  det->spheres = !det->sphere_radii.empty();
}

// A detected primitive with its support as indices into the scan, not into
// the prepared points.
DetectedPrimitive InScanIndices(DetectedPrimitive d, const PreparedCloud& prepared) {
  for (int& i : d.support) i = prepared.source[size_t(i)];
  return d;
}

double BoundingRadius(const schema::ArtifactView& a) {
  double r = 0;
  for (size_t i = 0; i < a.surface.size(); ++i) r = std::max(r, double(a.surface[i].position.norm()));
  return r;
}

DetectionOptions SceneDetectionOptions(const RecognitionOptions& o, const OrientedPoints& points,
                                       const Eigen::Isometry3d& X_WC) {
  DetectionOptions d;
  double eps = o.epsilon;
  if (eps <= 0) {
    // The noise at the scene's median depth sets the inlier band.
    std::vector<double> z;
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    for (size_t i = 0; i < points.size(); i += 7) z.push_back((X_CW * points.positions[i].cast<double>()).z());
    std::nth_element(z.begin(), z.begin() + long(z.size() / 2), z.end());
    eps = 2.0 * Sigma(z.empty() ? 1.0 : z[z.size() / 2]) + 0.001;
  }
  d.epsilon = eps;
  d.normal_angle = o.normal_angle;
  d.cluster_epsilon = o.cluster_epsilon;
  d.min_points = o.min_points;
  d.probability = 0.05;
  d.seed = o.seed;
  d.radius_tolerance = o.radius_tolerance;
  d.merge_distance = 2 * eps;
  d.merge_angle = 5.0 * M_PI / 180.0;
  return d;
}

// Cylinders and spheres first, then planes on what is left: within a
// scan's noise the top of a lying cylinder is flat enough to pass for a
// plane, and RANSAC takes the largest shape first.
DetectionResult DetectRoundFirst(const OrientedPoints& points, const DetectionOptions& options) {
  DetectionOptions round = options;
  round.planes = false;
  DetectionResult result;
  std::vector<bool> taken(points.size(), false);
  if (round.cylinders || round.spheres) {
    result = DetectPrimitives(points, round);
    for (const DetectedPrimitive& d : result.primitives)
      for (int i : d.support) taken[size_t(i)] = true;
  }
  if (!options.planes) return result;
  OrientedPoints rest;
  std::vector<int> index;
  for (size_t i = 0; i < points.size(); ++i)
    if (!taken[i]) {
      rest.positions.push_back(points.positions[i]);
      rest.normals.push_back(points.normals[i]);
      index.push_back(int(i));
    }
  DetectionOptions flat = options;
  flat.cylinders = flat.spheres = false;
  DetectionResult planes = DetectPrimitives(rest, flat);
  for (DetectedPrimitive& d : planes.primitives) {
    for (int& i : d.support) i = index[size_t(i)];
    result.primitives.push_back(std::move(d));
  }
  result.unassigned_points = planes.unassigned_points;
  result.merged_fragments += planes.merged_fragments;
  return result;
}

// Share of the model's surface samples that a pose puts through the box's
// floor or walls (more than `slack` outside the workspace's sides and floor).
double OutsideWorkspace(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                        const Eigen::AlignedBox3d& box, double slack) {
  if (model.surface.size() == 0) return 0.0;
  size_t outside = 0;
  for (size_t i = 0; i < model.surface.size(); ++i) {
    const Eigen::Vector3d p = X_WO * model.surface[i].position.cast<double>();
    outside += p.x() < box.min().x() - slack || p.x() > box.max().x() + slack || p.y() < box.min().y() - slack ||
               p.y() > box.max().y() + slack || p.z() < box.min().z() - slack;
  }
  return double(outside) / double(model.surface.size());
}

}  // namespace

const char* RecognitionStatusToString(RecognitionStatus s) {
  switch (s) {
    case RecognitionStatus::kOk:
      return "ok";
    case RecognitionStatus::kTimeout:
      return "timeout";
    case RecognitionStatus::kInvalidRequest:
      return "invalid request";
    case RecognitionStatus::kNoPoints:
      return "no points";
  }
  return "unknown";
}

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
    result.timings.total = Ms(start);
    return result;
  };
  std::string error;
  if (req.scan == nullptr) return fail(RecognitionStatus::kInvalidRequest, "no scan");
  if (req.databases.empty()) return fail(RecognitionStatus::kInvalidRequest, "no model databases");
  for (const Database* db : req.databases)
    if (db == nullptr || !db->loaded()) return fail(RecognitionStatus::kInvalidRequest, "a database is not loaded");
  if (!req.options.IsValid(&error)) return fail(RecognitionStatus::kInvalidRequest, error);
  const ScanCloud& scan = *req.scan;
  if (scan.points_C.empty() || scan.CountValid() == 0)
    return fail(RecognitionStatus::kNoPoints, "the scan has no valid points");
  const RecognitionOptions& o = req.options;
  auto late = [&] { return Clock::now() > req.deadline; };

  DepthView view;
  view.depth = &ws->depth;
  if (req.intrinsics)
    view.K = *req.intrinsics;
  else if (!EstimateIntrinsics(scan, &view.K) && scan.organized() && req.log)
    req.log("intrinsics could not be estimated from the cloud; assuming Kinect v1");
  BuildDepthView(scan, &view);
  const Eigen::Isometry3d X_CW = scan.X_WC.inverse();

  auto t0 = Clock::now();
  const PreparedCloud prepared = Preprocess(scan, o.preprocess, &ws->preprocess);
  result.timings.preprocess = Ms(t0);
  if (prepared.points_W.empty()) {
    if (req.log) req.log("no scan point lies in the workspace");
    for (size_t i = 0; i < scan.size(); ++i)
      if (scan.points_C[i].allFinite()) result.background.push_back(int(i));
    result.timings.total = Ms(start);
    return result;
  }
  if (late()) return fail(RecognitionStatus::kTimeout, "deadline passed after preprocessing");

  t0 = Clock::now();
  DetectionOptions det = SceneDetectionOptions(o, prepared.points_W, scan.X_WC);
  UseModelRadii(req.databases, &det);
  const DetectionResult detected = DetectRoundFirst(prepared.points_W, det);
  result.timings.primitives = Ms(t0);
  if (late()) return fail(RecognitionStatus::kTimeout, "deadline passed after primitive detection");

  t0 = Clock::now();
  std::vector<Primitive> scene;
  std::vector<std::vector<int>> supports;
  for (const DetectedPrimitive& d : detected.primitives) {
    scene.push_back(d.primitive);
    supports.push_back(d.support);
  }
  GraphOptions graph;
  graph.adjacency_distance = 0.015;
  graph.parallel_angle = 5.0 * M_PI / 180.0;
  result.scene_edges = BuildPrimitiveGraph(scene, supports, prepared.points_W, graph);
  result.timings.graph = Ms(t0);

  // Matching and the poses of every hypothesis, each verified.
  struct Candidate {
    size_t database;
    Eigen::Isometry3d X_WO;
    Verification check;
    std::vector<uint32_t> scene_primitives;
    double area_per_sample;  // m^2 of model surface each sample stands for
    // Confirmed surface area, discounted by disagreement: where two models
    // fit the same points (an elbow inside a tee, a tee laid over a
    // dumbbell and an elbow), the one explaining more of the scan wins.
    // Each visible sample the scan does not confirm costs four confirmed
    // ones.
    double Value() const {
      const double unexplained = check.overlap > 0 ? check.supported * (1.0 / check.overlap - 1.0) : 0.0;
      return (check.supported - 4.0 * unexplained) * area_per_sample * (1.0 - check.free_space);
    }
  };
  // Per model: the bounding radius about its origin and the surface area
  // each of its samples stands for.
  std::vector<double> bounding_radius, area_per_sample;
  for (const Database* db : req.databases) {
    const schema::ArtifactView& a = db->artifact();
    double area = 0;
    for (const Primitive& p : a.primitives) area += p.area;
    bounding_radius.push_back(BoundingRadius(a));
    area_per_sample.push_back(area / double(std::max<size_t>(1, a.surface.size())));
  }
  std::vector<Candidate> candidates;
  double verify_ms = 0.0, rescue_ms = 0.0;  // rescue: ICP on poses that sank into the floor (counted as icp)
  t0 = Clock::now();
  detail::MatchOptions mo;
  mo.angle_sigma = o.angle_sigma;
  mo.distance_sigma = o.distance_sigma;
  for (size_t d = 0; d < req.databases.size(); ++d) {
    const schema::ArtifactView& model = req.databases[d]->artifact();
    // The scene as this model sees it: a primitive whose radius none of the
    // model's fits, but one of its alternatives does, takes that
    // alternative (and the edges are rebuilt).
    std::vector<Primitive> scene_for_model = scene;
    bool substituted = false;
    for (size_t k = 0; k < scene.size(); ++k) {
      auto fits = [&](const Primitive& s) {
        for (const Primitive& m : model.primitives)
          if (m.type == s.type && SameRadius(m.radius, s.radius)) return true;
        return false;
      };
      if (scene[k].type == PrimitiveType::kPlane || fits(scene[k])) continue;
      for (const Primitive& alt : detected.primitives[k].alternatives)
        if (fits(alt)) {
          scene_for_model[k] = alt;
          substituted = true;
          break;
        }
    }
    const std::vector<PrimitiveEdge> edges_for_model =
        substituted ? BuildPrimitiveGraph(scene_for_model, supports, prepared.points_W, graph) : result.scene_edges;
    const std::vector<detail::MatchHypothesis> hyps =
        detail::MatchModel(model.primitives, model.edges, scene_for_model, edges_for_model, mo);
    for (const detail::MatchHypothesis& h : hyps) {
      if (late()) return fail(RecognitionStatus::kTimeout, "deadline passed while matching");
      const auto v0 = Clock::now();
      const std::vector<Eigen::Isometry3d> poses =
          detail::PosesFromCorrespondences(model.primitives, scene_for_model, h.pairs, model.symmetries);
      Candidate best{d, Eigen::Isometry3d::Identity(), {}, {}, area_per_sample[d]};
      bool any = false;
      for (Eigen::Isometry3d X : poses) {
        // With a world frame, nothing rests in the floor or the walls. A
        // pose of several matched primitives that does may only carry a
        // poorly fitted axis (a short cylinder strip tilts by degrees and
        // sinks the far end of the object): ICP gets one chance to fix it.
        const double outside = o.preprocess.crop ? OutsideWorkspace(model, X, o.preprocess.workspace_W, 0.008) : 0.0;
        if (outside > 0.01) {
          if (h.pairs.size() < 2 || outside > 0.1) continue;  // far off: not a tilt
          const auto i0 = Clock::now();
          X = RefineIcp(model, X, prepared.points_W, bounding_radius[d] + 0.01, o);
          rescue_ms += Ms(i0);
          if (OutsideWorkspace(model, X, o.preprocess.workspace_W, 0.008) > 0.01) continue;
        }
        Verification v = Verify(model, X, X_CW, view, o.tau_extra);
        ++result.hypotheses;
        if (v.supported < o.min_supported_samples) continue;
        if (!any || v.Score() * v.supported > best.check.Score() * best.check.supported) {
          best.X_WO = X;
          best.check = std::move(v);
          any = true;
        }
      }
      verify_ms += Ms(v0);
      if (!any) continue;
      for (const auto& c : h.pairs) best.scene_primitives.push_back(c.scene);
      candidates.push_back(std::move(best));
    }
  }
  result.timings.verification = verify_ms - rescue_ms;
  result.timings.matching = Ms(t0) - verify_ms;

  // Refine the promising ones, then accept greedily: best first, not
  // claiming what an accepted object already explains.
  t0 = Clock::now();
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.Value() > b.Value(); });
  // A scan point belongs to the first accepted object whose placed surface
  // it lies on; a candidate whose confirmed samples fall on points already
  // owned is a duplicate (or a rival) of an accepted object.
  // A point near the contact of two objects lies within tau of both
  // surfaces: it counts as taken unless the candidate's surface is clearly
  // (2 mm) nearer to it than the accepted owner's. A duplicate of an
  // accepted object is as near as the owner, so its points stay taken.
  std::vector<int>& owner = ws->owner;
  std::vector<float>& owner_distance = ws->owner_distance;
  owner.assign(scan.size(), -1);
  owner_distance.assign(scan.size(), INFINITY);
  auto taken_share = [&](const std::vector<int>& pixels, const schema::ArtifactView& model,
                         const Eigen::Isometry3d& X_WO) {
    const Eigen::Isometry3d X_OC = X_WO.inverse() * scan.X_WC;
    size_t taken = 0;
    for (int pixel : pixels) {
      const int point = view.organized ? pixel : view.pixel_to_point[size_t(pixel)];
      if (point < 0 || owner[size_t(point)] < 0) continue;
      const double own =
          std::abs(model.distance_grid.SignedDistance(X_OC * scan.points_C[size_t(point)].cast<double>()));
      taken += own + 0.002 >= owner_distance[size_t(point)];  // clearly nearer, or a duplicate
    }
    return pixels.empty() ? 0.0 : double(taken) / double(pixels.size());
  };
  double icp_ms = 0.0;
  for (Candidate& c : candidates) {
    if (late()) return fail(RecognitionStatus::kTimeout, "deadline passed while verifying");
    CandidateReport report;
    report.database = c.database;
    report.X_WO_matched = report.X_WO = c.X_WO;
    report.overlap = c.check.overlap;
    report.free_space = c.check.free_space;
    report.supported = c.check.supported;
    report.primitives = c.scene_primitives.size();
    auto done = [&](const char* outcome) {
      if (!o.report_candidates) return;
      report.outcome = outcome;
      result.candidates.push_back(report);
    };
    // Only candidates close to acceptance are worth an ICP run.
    if (c.check.overlap < 0.8 * o.min_overlap || c.check.free_space > 1.5 * o.max_free_space) {
      done("too far from acceptance to refine");
      continue;
    }
    const schema::ArtifactView& model = req.databases[c.database]->artifact();
    if (taken_share(c.check.pixels, model, c.X_WO) > 0.3) {
      done("its points belong to an accepted object");
      continue;
    }
    const auto i0 = Clock::now();
    const double radius = bounding_radius[c.database];
    Eigen::Isometry3d X = RefineIcp(model, c.X_WO, prepared.points_W, radius + 0.01, o);
    icp_ms += Ms(i0);
    Verification v = Verify(model, X, X_CW, view, o.tau_extra);
    // ICP fits the scan points but knows nothing of the free space around
    // them; the matched pose comes from primitives fitted to hundreds of
    // points. Keep whichever agrees better with the measured depth.
    if (v.Score() < c.check.Score() - 0.02 ||
        DepthResidual(model, X, X_CW, view) > DepthResidual(model, c.X_WO, X_CW, view)) {
      X = c.X_WO;
      v = c.check;
    }
    std::vector<int> claimed_support;
    for (uint32_t sp : c.scene_primitives)
      claimed_support.insert(claimed_support.end(), supports[sp].begin(), supports[sp].end());
    const double inside = InsideShare(model, X, prepared.points_W, claimed_support, 3 * Sigma(1.0) + o.tau_extra);
    report.X_WO = X;
    report.overlap = v.overlap;
    report.free_space = v.free_space;
    report.supported = v.supported;
    report.inside = inside;
    if (v.overlap < o.min_overlap) {
      done("overlap too low after ICP");
      continue;
    }
    if (v.free_space > o.max_free_space) {
      done("the sensor sees through it");
      continue;
    }
    if (inside > o.max_inside) {
      done("scan points inside it");
      continue;
    }
    if (v.supported < o.min_supported_samples) {
      done("too few confirmed samples");
      continue;
    }
    if (taken_share(v.pixels, model, X) > 0.3) {
      done("after ICP, its points belong to an accepted object");
      continue;
    }
    // Solid objects do not interpenetrate. A pose from one primitive can
    // hide its unseen part behind a neighbour in front, where the depth
    // image cannot object to it, but not inside an accepted neighbour.
    if (PenetratesAccepted(model, X, radius, result.objects, req.databases, bounding_radius) > o.max_penetration) {
      done("it passes through an accepted object");
      continue;
    }
    done("accepted");
    // Its support at full resolution: scan points on the placed surface.
    RecognizedObject obj;
    obj.model = model.Meta("name");
    obj.database = c.database;
    obj.X_WO = X;
    obj.score = v.overlap;
    const Eigen::Isometry3d X_OC = X.inverse() * scan.X_WC;
    const Eigen::Vector3d c_C = X_CW * X.translation();
    const int id = int(result.objects.size());
    for (size_t i = 0; i < scan.size(); ++i) {
      const Eigen::Vector3f& p = scan.points_C[i];
      if (!p.allFinite() || owner[i] >= 0 || (p.cast<double>() - c_C).norm() > radius + 0.01) continue;
      const double tau = 3 * Sigma(p.z()) + o.tau_extra;
      const double d = std::abs(model.distance_grid.SignedDistance(X_OC * p.cast<double>()));
      if (d <= tau) {
        owner[i] = id;
        owner_distance[i] = float(d);
        obj.support.push_back(int(i));
      }
    }
    obj.visible_points = int(obj.support.size());
    result.objects.push_back(std::move(obj));
  }
  result.timings.icp = icp_ms + rescue_ms;
  result.timings.verification += Ms(t0) - icp_ms;

  std::stable_sort(
      result.objects.begin(), result.objects.end(),
      [](const RecognizedObject& a, const RecognizedObject& b) { return a.visible_points > b.visible_points; });
  for (size_t k = 0; k < result.objects.size(); ++k) result.objects[k].rank = int(k + 1);
  for (size_t i = 0; i < scan.size(); ++i)
    if (owner[i] < 0 && scan.points_C[i].allFinite()) result.background.push_back(int(i));
  for (const DetectedPrimitive& d : detected.primitives) result.scene_primitives.push_back(InScanIndices(d, prepared));
  result.timings.total = Ms(start);
  return result;
}

PrimitivesResult DetectScanPrimitives(const PrimitivesRequest& req) {
  const auto start = Clock::now();
  PrimitivesResult result;
  std::string error;
  if (req.scan == nullptr || req.scan->CountValid() == 0) {
    result.ok = false;
    result.message = "the scan has no valid points";
    return result;
  }
  if (!req.options.IsValid(&error)) {
    result.ok = false;
    result.message = error;
    return result;
  }
  const PreparedCloud prepared = Preprocess(*req.scan, req.options.preprocess);
  if (prepared.points_W.empty()) {
    result.message = "no scan point lies in the workspace";
    return result;
  }
  DetectionOptions det = SceneDetectionOptions(req.options, prepared.points_W, req.scan->X_WC);
  if (!req.databases.empty()) {
    UseModelRadii(req.databases, &det);
  } else {
    det.min_radius = req.min_radius;
    det.max_radius = req.max_radius;
  }
  const auto detection_start = Clock::now();
  DetectionResult detected = DetectRoundFirst(prepared.points_W, det);
  result.detection_milliseconds = Ms(detection_start);
  for (const DetectedPrimitive& d : detected.primitives) result.primitives.push_back(InScanIndices(d, prepared));
  result.milliseconds = Ms(start);
  return result;
}

}  // namespace graspdb::runtime
