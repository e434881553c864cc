// What an execution left behind, judged on the truth. Internal to graspdb::sim.
#pragma once

#include <vector>

#include "graspdb/grasping/reach_planning.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim::detail {

// The plan's first segment of this kind, or null.
inline const grasping::TimedPath* FindSegment(const std::vector<grasping::TimedPath>& segments,
                                              grasping::Segment segment) {
  for (const grasping::TimedPath& s : segments)
    if (s.segment == segment) return &s;
  return nullptr;
}

inline Eigen::Vector3d Centre(const SceneObject& o) { return o.X_WO * o.model->center_O; }

// Every object's centre now (W), to compare with afterwards.
inline std::vector<Eigen::Vector3d> Centres(const Scene& scene) {
  std::vector<Eigen::Vector3d> centres;
  for (const SceneObject& o : scene.objects()) centres.push_back(Centre(o));
  return centres;
}

// Takes the objects whose centre left the box's inner volume out of the
// scene (into `removed`); the others but `target` that moved more than
// `disturbance` (m) from `before` go into `disturbed`.
inline void TakeOutWhatLeftTheBox(Scene* scene, size_t target, const std::vector<Eigen::Vector3d>& before,
                                  double disturbance, std::vector<size_t>* removed, std::vector<size_t>* disturbed) {
  const primitives::TransportBox& box = scene->box();
  for (size_t i = 0; i < scene->objects().size(); ++i) {
    const SceneObject& o = scene->objects()[i];
    if (!o.present) continue;
    const Eigen::Vector3d c = Centre(o);
    if (std::abs(c.x()) > box.inner_size.x() / 2 || std::abs(c.y()) > box.inner_size.y() / 2 || c.z() < 0)
      removed->push_back(i);
    else if (i != target && (c - before[i]).norm() > disturbance)
      disturbed->push_back(i);
  }
  for (size_t i : *removed) scene->Remove(i);
}

}  // namespace graspdb::sim::detail
