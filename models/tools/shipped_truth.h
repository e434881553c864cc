// The exact primitives and symmetries of the shipped models (models/README.md),
// against which tests and benchmarks judge the compiler.
#pragma once

#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace graspdb::models {

struct ShippedModel {
  std::string name;
  std::string file;  // in models/objects/
  double scale;      // metres per file unit
  size_t planes, cylinders, spheres;
  // Cylinders: a point on the axis, the axis, the radius.
  std::vector<std::tuple<Eigen::Vector3d, Eigen::Vector3d, double>> cylinders_at;
  // Spheres: centre and radius.
  std::vector<std::pair<Eigen::Vector3d, double>> spheres_at;
  std::vector<Eigen::Vector3d> plane_normals;  // outward
  size_t continuous_symmetries, discrete_symmetries;
};

inline const std::vector<ShippedModel>& ShippedModels() {
  using V = Eigen::Vector3d;
  static const std::vector<ShippedModel> models = {
      {"dumbbell",
       "dumbbell.stl",
       1.0,
       0,
       1,
       2,
       {{V(0, 0, 0), V::UnitX(), 0.015}},
       {{V(-0.06, 0, 0), 0.025}, {V(0.06, 0, 0), 0.025}},
       {},
       1,
       1},
      {"pipe_tee",
       "pipe_tee.obj",
       1.0,
       3,
       2,
       0,
       {{V(0, 0, 0), V::UnitX(), 0.02}, {V(0, 0.04, 0), V::UnitY(), 0.02}},
       {},
       {V::UnitX(), V::UnitY(), -V::UnitX()},
       0,
       1},
      {"pipe_elbow",
       "pipe_elbow.ply",
       1.0,
       2,
       2,
       1,
       {{V(0.035, 0, 0), V::UnitX(), 0.02}, {V(0, 0.035, 0), V::UnitY(), 0.02}},
       {{V(0, 0, 0), 0.02}},
       {V::UnitX(), V::UnitY()},
       0,
       1},
      {"can", "can_mm.stl", 0.001, 2, 1, 0, {{V(0, 0, 0.05), V::UnitZ(), 0.035}}, {}, {V::UnitZ(), -V::UnitZ()}, 1, 1},
      {"box",
       "box.obj",
       1.0,
       6,
       0,
       0,
       {},
       {},
       {V::UnitX(), -V::UnitX(), V::UnitY(), -V::UnitY(), V::UnitZ(), -V::UnitZ()},
       0,
       3},
  };
  return models;
}

}  // namespace graspdb::models
