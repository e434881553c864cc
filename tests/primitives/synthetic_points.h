// Oriented points sampled exactly (plus optional noise) from primitives, for
// detection and fit tests.
#pragma once

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "graspdb/primitives/point_set.h"

namespace graspdb::testing {

inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53;
}

// Cylinder side around the axis through `c` along unit `a`, t in [-h, h].
inline void AddCylinder(primitives::OrientedPoints* out, const Eigen::Vector3d& c, const Eigen::Vector3d& a, double r,
                        double h, size_t n, std::mt19937_64& rng, double noise = 0.0) {
  const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (size_t i = 0; i < n; ++i) {
    const double phi = Uniform(rng, 0, 2 * M_PI), t = Uniform(rng, -h, h);
    const Eigen::Vector3d radial = std::cos(phi) * u + std::sin(phi) * v;
    out->positions.push_back((c + t * a + (r + noise * gauss(rng)) * radial).cast<float>());
    out->normals.push_back(radial.cast<float>());
  }
}

inline void AddSphere(primitives::OrientedPoints* out, const Eigen::Vector3d& c, double r, size_t n,
                      std::mt19937_64& rng, double noise = 0.0) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector3d d(gauss(rng), gauss(rng), gauss(rng));
    d.normalize();
    out->positions.push_back((c + (r + noise * gauss(rng)) * d).cast<float>());
    out->normals.push_back(d.cast<float>());
  }
}

// A square patch of side 2 s in the plane through `c` with unit normal `n`.
inline void AddPlane(primitives::OrientedPoints* out, const Eigen::Vector3d& c, const Eigen::Vector3d& n, double s,
                     size_t count, std::mt19937_64& rng, double noise = 0.0) {
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d p = c + Uniform(rng, -s, s) * u + Uniform(rng, -s, s) * v + noise * gauss(rng) * n;
    out->positions.push_back(p.cast<float>());
    out->normals.push_back(n.cast<float>());
  }
}

}  // namespace graspdb::testing
