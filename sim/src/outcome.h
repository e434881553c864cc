// What an execution left behind, judged on the truth. Internal to graspdb::sim.
#pragma once

#include <algorithm>
#include <cmath>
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

// The simulated arm's servo reference at plan time t (issue 16, item 6):
// the joints `at(t)` gives, their velocities and accelerations by central
// differences over h. A plan is a quintic through its samples (JointsAt),
// smooth within h = 1 ms but where a segment ends at rest. `still`: the
// plan's clock stands (the arm waits), so the reference is at rest.
struct ArmReference {
  grasping::JointVector q, qd, qdd;
};
template <typename At>
ArmReference ReferenceAt(At&& at, double t, double h, bool still) {
  ArmReference r;
  r.q = at(t);
  if (still) {
    r.qd = r.qdd = grasping::JointVector::Zero(r.q.size());
    return r;
  }
  const grasping::JointVector before = at(t - h), after = at(t + h);
  r.qd = (after - before) / (2 * h);
  r.qdd = (after - 2 * r.q + before) / (h * h);
  return r;
}

// How closely the simulated arm followed its reference over an execution.
struct TrackingStats {
  static constexpr double kLag = 0.002;  // m: more than a pad's contact tolerates
  double joint_max = 0;  // rad: the largest joint error
  double tcp_max = 0;    // m: the largest TCP position error
  double tcp_sum_sq = 0;
  long samples = 0;
  double torque_share = 0;  // the largest |torque| / effort of any joint
  double worst_t = -1;       // s on the plan's clock: where the TCP error was largest
  double first_over_t = -1;  // s: where it first exceeded kLag
  // Adds one step's error; true when it is the largest so far.
  bool Add(const grasping::RobotModel& robot, const grasping::JointVector& q_ref, const grasping::JointVector& q,
           double t) {
    joint_max = std::max(joint_max, (q - q_ref).cwiseAbs().maxCoeff());
    const double e = (robot.TcpPose(q).translation() - robot.TcpPose(q_ref).translation()).norm();
    const bool worst = e > tcp_max;
    if (e > kLag && first_over_t < 0) first_over_t = t;
    if (worst) tcp_max = e, worst_t = t;
    tcp_sum_sq += e * e;
    ++samples;
    return worst;
  }
  double tcp_rms() const { return samples ? std::sqrt(tcp_sum_sq / double(samples)) : 0.0; }
};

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
