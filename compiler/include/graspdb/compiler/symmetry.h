// Self-symmetries of a model: rotations that map the surface onto itself.
// Candidate transforms come from the primitives (axes, normals, centres) and
// the surface's principal axes; each is confirmed by mapping surface samples
// and checking they land on the surface with matching normals.
#pragma once

#include <vector>

#include "graspdb/compiler/mesh_query.h"
#include "graspdb/primitives/point_set.h"
#include "graspdb/schema/types.h"

namespace graspdb::compiler {

struct SymmetryOptions {
  double distance_tolerance = 1e-4;   // a mapped sample must lie this close to the surface (m)
  double normal_tolerance = 0.05;     // ... with its normal this close to the surface's (rad)
  double min_inlier_fraction = 0.98;  // share of check samples that must pass
  size_t check_samples = 600;
};

// Continuous axes first, then discrete rotations (those about a continuous
// axis are implied by it and left out; of several flips that differ only by
// a rotation about a continuous axis, one is kept). All in the object frame.
std::vector<Symmetry> FindSymmetries(const MeshQuery& surface, const primitives::OrientedPoints& samples,
                                     const std::vector<Primitive>& primitives, const SymmetryOptions& options);

// RMS surface distance of the samples mapped by X_OO' if at least the
// required share passes the checks; negative otherwise.
double ConfirmSymmetry(const MeshQuery& surface, const primitives::OrientedPoints& samples, const Eigen::Isometry3d& X,
                       const SymmetryOptions& options);

}  // namespace graspdb::compiler
