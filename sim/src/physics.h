// MuJoCo world of the transport box and rigid objects. Internal to graspdb::sim.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspdb/sim/object_model.h"
#include "graspdb/sim/world.h"

struct mjModel_;
struct mjData_;

namespace graspdb::sim::detail {

struct PhysicsOptions {
  double timestep = 0.001;  // s
  // Contact stiffness and impedance: a stiff contact (time constant 4 ms)
  // with a narrow impedance transition keeps resting penetration well under
  // a millimetre (measured on the meshes by the tests).
  double solref_timeconst = 0.004;
  double friction = 0.7;
  double density = 700.0;  // kg/m^3, a plastic part
  // At rest when, over `rest_time`, no body moved or turned faster than
  // these on average (m/s, rad/s, s).
  double rest_speed = 0.005;
  double rest_spin = 0.05;
  double rest_time = 0.2;
  double time_limit = 8.0;  // simulated seconds per settle
};

class Physics {
 public:
  // One free body per object, at its initial pose X_WO.
  Physics(const TransportBox& box, const std::vector<const ObjectModel*>& objects,
          const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& options);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  // Steps until every body rests or the time limit passes; returns the
  // simulated time and whether it came to rest.
  double Settle(bool* at_rest);
  Eigen::Isometry3d Pose(size_t i) const;
  // Takes an object out of the world (far away, no contacts, no gravity).
  void Remove(size_t i);
  size_t size() const { return count_; }

 private:
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  size_t count_ = 0;
  PhysicsOptions options_;
};

}  // namespace graspdb::sim::detail
