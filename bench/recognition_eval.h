// Shared by the recognition benchmarks: simulated scenes with ground truth
// and how detections are scored against it (ADD-S, symmetry-aware rotation
// error, recall by visibility).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "graspdb/runtime/database.h"
#include "graspdb/runtime/scan.h"
#include "graspdb/sim/scene.h"

namespace graspdb::bench {

inline const std::vector<std::string>& ModelNames() {
  static const std::vector<std::string> names = {"dumbbell", "pipe_tee", "pipe_elbow", "can", "box"};
  return names;
}

// A benchmark scene: 5-10 objects mixed from the shipped models, dropped
// over part of the box so they pile.
struct EvalScene {
  uint64_t seed = 0;
  std::unique_ptr<sim::Scene> scene;
  sim::Scan scan;
  runtime::ScanCloud cloud;
};

inline EvalScene MakeScene(uint64_t seed, sim::ModelLibrary* library, double drop_area, bool noise = true) {
  std::mt19937_64 rng(seed * 104729 + 7);
  const int count = 5 + int(rng() % 6);
  std::vector<int> per_model(ModelNames().size(), 0);
  for (int i = 0; i < count; ++i) ++per_model[rng() % per_model.size()];
  sim::SceneRequest r;
  r.library = library;
  r.catalog = library->catalog();
  r.seed = seed;
  r.drop_area = drop_area;
  for (size_t m = 0; m < per_model.size(); ++m)
    if (per_model[m] > 0) r.objects.emplace_back(ModelNames()[m], per_model[m]);
  EvalScene e;
  e.seed = seed;
  e.scene = sim::Scene::Create(r);
  sim::KinectNoise kinect;
  kinect.enabled = noise;
  e.scan = sim::RenderScan(*e.scene, sim::Camera::KinectLookingDown(1.0), kinect, seed * 7919 + 1);
  const sim::Camera& c = e.scan.camera;
  e.cloud.width = c.width;
  e.cloud.height = c.height;
  e.cloud.X_WC = c.X_WC;
  e.cloud.has_viewpoint = true;
  e.cloud.points_C.resize(e.scan.depth.size());
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const size_t i = size_t(v) * c.width + u;
      const float z = e.scan.depth[i];
      e.cloud.points_C[i] = std::isfinite(z) ? Eigen::Vector3f(float((u - c.cx) * z / c.fx), float((v - c.cy) * z / c.fy), z)
                                             : Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    }
  return e;
}

// Mean distance from each model sample at X_est to the nearest sample at
// X_true (ADD-S): symmetric objects score 0 at any of their symmetric poses.
inline double AddS(const schema::ArtifactView& model, const Eigen::Isometry3d& X_est, const Eigen::Isometry3d& X_true) {
  std::vector<Eigen::Vector3d> truth;
  for (size_t i = 0; i < model.surface.size(); i += 2) truth.push_back(X_true * model.surface[i].position.cast<double>());
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < model.surface.size(); i += 2) {
    const Eigen::Vector3d p = X_est * model.surface[i].position.cast<double>();
    double best = INFINITY;
    for (const auto& q : truth) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
    ++n;
  }
  return n ? sum / double(n) : INFINITY;
}

// Rotation error (rad), the minimum over the model's symmetries; rotation
// about a continuous symmetry axis is no error.
inline double RotationError(const schema::ArtifactView& model, const Eigen::Isometry3d& X_est, const Eigen::Isometry3d& X_true) {
  std::vector<Eigen::Matrix3d> group = {Eigen::Matrix3d::Identity()};
  std::vector<Eigen::Vector3d> axes;
  for (const Symmetry& s : model.symmetries) {
    if (s.kind == SymmetryKind::kContinuousRotation) axes.push_back(s.axis);
    else group.push_back(s.Transform().linear());
  }
  if (axes.size() >= 2) return 0.0;
  double best = INFINITY;
  for (const Eigen::Matrix3d& S : group) {
    const Eigen::Matrix3d Q = X_true.linear().transpose() * X_est.linear() * S;
    const double e = axes.empty() ? Eigen::AngleAxisd(Q).angle()
                                  : std::acos(std::clamp((Q * axes[0]).dot(axes[0]), -1.0, 1.0));
    best = std::min(best, e);
  }
  return best;
}

inline Eigen::Vector3d Centroid(const schema::ArtifactView& model) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < model.surface.size(); ++i) c += model.surface[i].position.cast<double>();
  return model.surface.size() ? Eigen::Vector3d(c / double(model.surface.size())) : c;
}

inline double Diameter(const schema::ArtifactView& model) {
  double r = 0;
  for (size_t i = 0; i < model.surface.size(); ++i)
    for (size_t j = i + 1; j < model.surface.size(); j += 7)
      r = std::max(r, double((model.surface[i].position - model.surface[j].position).norm()));
  return r;
}

struct Detection {
  std::string model;
  Eigen::Isometry3d X_WO;
};

struct Score {
  int truth_visible = 0;    // objects >= 50 % visible
  int found_visible = 0;    // of those, found correctly
  int truth_all = 0, found_all = 0;
  int detections = 0, correct = 0;
  std::vector<double> adds, rotation;  // of correct detections
  std::vector<std::pair<double, bool>> by_visibility;  // (visible fraction, found)
};

// A detection is correct when ADD-S is within 10 % of the object's diameter
// (the BOP convention); each true object matches at most one detection.
inline void ScoreScene(const EvalScene& e, const std::vector<Detection>& detections,
                       const std::vector<const runtime::Database*>& databases, Score* score) {
  auto database_of = [&](const std::string& name) -> const runtime::Database* {
    for (const runtime::Database* d : databases)
      if (d->name() == name) return d;
    return nullptr;
  };
  std::vector<bool> matched(e.scan.truth.size(), false);
  score->detections += int(detections.size());
  for (const Detection& d : detections) {
    const runtime::Database* db = database_of(d.model);
    if (!db) continue;
    double best = INFINITY;
    size_t best_i = 0;
    for (size_t i = 0; i < e.scan.truth.size(); ++i) {
      if (matched[i] || e.scan.truth[i].model != d.model) continue;
      // Compare centres, not origins: a can's origin is at one end, and its
      // flipped pose (equally right) has it at the other.
      const Eigen::Vector3d c = Centroid(db->artifact());
      if ((e.scan.truth[i].X_WO * c - d.X_WO * c).norm() > 0.05) continue;
      const double a = AddS(db->artifact(), d.X_WO, e.scan.truth[i].X_WO);
      if (a < best) {
        best = a;
        best_i = i;
      }
    }
    if (best <= 0.1 * Diameter(db->artifact())) {
      matched[best_i] = true;
      ++score->correct;
      score->adds.push_back(best);
      score->rotation.push_back(RotationError(db->artifact(), d.X_WO, e.scan.truth[best_i].X_WO));
    }
  }
  for (size_t i = 0; i < e.scan.truth.size(); ++i) {
    const double v = e.scan.truth[i].visible_fraction;
    ++score->truth_all;
    score->found_all += matched[i];
    if (v >= 0.5) {
      ++score->truth_visible;
      score->found_visible += matched[i];
    }
    score->by_visibility.emplace_back(v, matched[i]);
  }
}

inline double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v.back();
}

}  // namespace graspdb::bench
