// Shared by the recognition benchmarks: simulated scenes with ground truth
// and how detections are scored against it (ADD minimised over the symmetries, symmetry-aware rotation
// error, recall by visibility).
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "graspdb/recognition/database.h"
#include "graspdb/recognition/scan_cloud.h"
#include "graspdb/sim/scene.h"

namespace graspdb::bench {

inline const std::vector<std::string>& ModelNames() {
  static const std::vector<std::string> names = {"dumbbell", "pipe_tee", "pipe_elbow", "can", "box"};
  return names;
}

// A benchmark scene: 5-10 objects (or a stated number) mixed from the shipped models, dropped
// over part of the box so they pile.
struct EvalScene {
  uint64_t seed = 0;
  std::unique_ptr<sim::Scene> scene;
  sim::Scan scan;
  recognition::ScanCloud cloud;
};

// `names`: the models to mix (the library's catalogue must hold them);
// `objects`: how many (0: 5-10, drawn from the seed).
inline EvalScene MakeScene(uint64_t seed, sim::ModelLibrary* library, double drop_area, bool noise = true,
                           Eigen::Vector2d box_inner = primitives::TransportBox().inner_size,
                           const std::vector<std::string>& names = ModelNames(), int objects = 0) {
  std::mt19937_64 rng(seed * 104729 + 7);
  const int drawn = 5 + int(rng() % 6);  // drawn either way: the models' draws stay the same
  const int count = objects > 0 ? objects : drawn;
  std::vector<int> per_model(names.size(), 0);
  for (int i = 0; i < count; ++i) ++per_model[rng() % per_model.size()];
  sim::SceneRequest r;
  r.library = library;
  r.catalog = library->catalog();
  r.seed = seed;
  r.drop_area = drop_area;
  r.box.inner_size = box_inner;
  for (size_t m = 0; m < per_model.size(); ++m)
    if (per_model[m] > 0) r.objects.emplace_back(names[m], per_model[m]);
  EvalScene e;
  e.seed = seed;
  e.scene = sim::Scene::Create(r);
  sim::KinectNoise kinect;
  kinect.enabled = noise;
  e.scan = sim::RenderScan(*e.scene, sim::PlacedCamera::KinectLookingDown(1.0), kinect, seed * 7919 + 1);
  e.cloud = sim::ToScanCloud(e.scan);
  return e;
}

// The model's symmetry group as object-frame transforms X_OO': the closure
// of its discrete symmetries (identity included). Continuous axes are
// returned apart, as (point, axis) pairs.
inline std::vector<Eigen::Isometry3d> DiscreteGroup(const schema::ArtifactView& model,
                                                    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>* axes) {
  std::vector<Eigen::Isometry3d> group = {Eigen::Isometry3d::Identity()};
  auto known = [&](const Eigen::Isometry3d& X) {
    for (const auto& g : group)
      if ((g.matrix() - X.matrix()).cwiseAbs().maxCoeff() < 1e-6) return true;
    return false;
  };
  std::vector<Eigen::Isometry3d> generators;
  for (const Symmetry& s : model.symmetries) {
    if (s.kind == SymmetryKind::kContinuousRotation)
      axes->emplace_back(s.point, s.axis.normalized());
    else
      generators.push_back(s.Transform());
  }
  // Close under composition; the groups of rigid objects are small, the cap
  // only guards against a malformed artifact.
  for (size_t i = 0; i < group.size() && group.size() < 64; ++i)
    for (const auto& g : generators) {
      const Eigen::Isometry3d X = group[i] * g;
      if (!known(X)) group.push_back(X);
    }
  return group;
}

// Pose error as the mean distance between corresponding model samples at
// X_est and X_true (ADD), minimised over the model's symmetries: over every
// element of its discrete group and, for a continuous axis, over the angle
// about it (in closed form: the squared distance is a + b cos(t) + c sin(t)).
// Unlike ADD-S with nearest-sample matching, this has no floor from the
// sample spacing: a pose that differs only by a symmetry scores 0.
inline double SymmetricAdd(const schema::ArtifactView& model, const Eigen::Isometry3d& X_est,
                           const Eigen::Isometry3d& X_true) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> axes;
  const std::vector<Eigen::Isometry3d> group = DiscreteGroup(model, &axes);
  if (axes.size() >= 2)  // a sphere: only its centre is defined
    return (X_est * axes[0].first - X_true * axes[0].first).norm();
  double best = INFINITY;
  for (const Eigen::Isometry3d& S : group) {
    Eigen::Isometry3d X = X_est * S;
    if (axes.size() == 1) {
      const auto& [c, a] = axes[0];
      double alpha = 0, beta = 0;
      for (size_t i = 0; i < model.surface.size(); ++i) {
        const Eigen::Vector3d y = model.surface[i].position.cast<double>() - c;
        const Eigen::Vector3d perp = y - a * a.dot(y);
        const Eigen::Vector3d d = X * (c + a * a.dot(y)) - X_true * model.surface[i].position.cast<double>();
        alpha += d.dot(X.linear() * perp);
        beta += d.dot(X.linear() * a.cross(perp));
      }
      Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
      R.linear() = Eigen::AngleAxisd(std::atan2(-beta, -alpha), a).toRotationMatrix();
      R.translation() = c - R.linear() * c;
      X = X * R;
    }
    double sum = 0;
    for (size_t i = 0; i < model.surface.size(); ++i) {
      const Eigen::Vector3d p = model.surface[i].position.cast<double>();
      sum += (X * p - X_true * p).norm();
    }
    best = std::min(best, sum / double(std::max<size_t>(1, model.surface.size())));
  }
  return best;
}

// Rotation error (rad), the minimum over the model's symmetries; rotation
// about a continuous symmetry axis is no error.
inline double RotationError(const schema::ArtifactView& model, const Eigen::Isometry3d& X_est,
                            const Eigen::Isometry3d& X_true) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> axes;
  const std::vector<Eigen::Isometry3d> group = DiscreteGroup(model, &axes);
  if (axes.size() >= 2) return 0.0;
  double best = INFINITY;
  for (const Eigen::Isometry3d& S : group) {
    const Eigen::Matrix3d Q = X_true.linear().transpose() * X_est.linear() * S.linear();
    const double e = axes.empty() ? Eigen::AngleAxisd(Q).angle()
                                  : std::acos(std::clamp((Q * axes[0].second).dot(axes[0].second), -1.0, 1.0));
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
  int truth_visible = 0;  // objects >= 50 % visible
  int found_visible = 0;  // of those, found correctly
  int truth_all = 0, found_all = 0;
  int detections = 0, correct = 0;
  std::vector<double> add, rotation;                   // of correct detections
  std::vector<std::pair<double, bool>> by_visibility;  // (visible fraction, found)
  // Per model: objects >= 50 % visible and those found correctly.
  std::map<std::string, std::pair<int, int>> visible_by_model;
};

// A detection is correct when its symmetric ADD is within 10 % of the object's diameter
// (the BOP convention); each true object matches at most one detection.
// Optionally, which true objects were found and which detections correct.
inline void ScoreScene(const EvalScene& e, const std::vector<Detection>& detections,
                       const std::vector<const recognition::Database*>& databases, Score* score,
                       std::vector<bool>* found = nullptr, std::vector<bool>* correct = nullptr) {
  auto database_of = [&](const std::string& name) -> const recognition::Database* {
    for (const recognition::Database* d : databases)
      if (d->name() == name) return d;
    return nullptr;
  };
  std::vector<bool> matched(e.scan.truth.size(), false);
  score->detections += int(detections.size());
  if (correct) correct->assign(detections.size(), false);
  for (const Detection& d : detections) {
    const recognition::Database* db = database_of(d.model);
    if (!db) continue;
    double best = INFINITY;
    size_t best_i = 0;
    for (size_t i = 0; i < e.scan.truth.size(); ++i) {
      if (matched[i] || e.scan.truth[i].model != d.model) continue;
      // Compare centres, not origins: a can's origin is at one end, and its
      // flipped pose (equally right) has it at the other.
      const Eigen::Vector3d c = Centroid(db->artifact());
      if ((e.scan.truth[i].X_WO * c - d.X_WO * c).norm() > 0.05) continue;
      const double a = SymmetricAdd(db->artifact(), d.X_WO, e.scan.truth[i].X_WO);
      if (a < best) {
        best = a;
        best_i = i;
      }
    }
    if (best <= 0.1 * Diameter(db->artifact())) {
      matched[best_i] = true;
      ++score->correct;
      if (correct) (*correct)[size_t(&d - detections.data())] = true;
      score->add.push_back(best);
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
      auto& [truth, found] = score->visible_by_model[e.scan.truth[i].model];
      ++truth;
      found += matched[i];
    }
    score->by_visibility.emplace_back(v, matched[i]);
  }
  if (found) *found = matched;
}

// Adds to *truth the scene's objects >= 50 % visible whose model is in the
// catalogue, and to *found those of them `s` (ScoreScene of this scene)
// found: recall over the models a catalogue holds.
inline void AddCatalogueRecall(const EvalScene& e, const Score& s,
                               const std::vector<const recognition::Database*>& catalogue, int* truth, int* found) {
  for (size_t t = 0; t < e.scan.truth.size(); ++t) {
    bool in_catalogue = false;
    for (const recognition::Database* d : catalogue) in_catalogue = in_catalogue || d->name() == e.scan.truth[t].model;
    if (!in_catalogue || e.scan.truth[t].visible_fraction < 0.5) continue;
    ++*truth;
    *found += s.by_visibility[t].second;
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
