// Area-weighted random sampling of a mesh surface with outward normals, and
// the tolerances of primitive detection derived from the mesh itself.
#pragma once

#include <cstdint>
#include <vector>

#include "graspdb/compiler/mesh.h"
#include "graspdb/primitives/point_set.h"
#include "graspdb/schema/types.h"

namespace graspdb::compiler {

// `count` points, uniformly distributed by area, each with its facet's
// outward normal. Deterministic for a given seed (std::mt19937_64 with our
// own conversion to doubles: the standard's distributions differ between
// library implementations).
primitives::OrientedPoints SampleSurface(const TriangleMesh& mesh, size_t count, uint64_t seed);

// An even subset of about `count` of `points` (one per cell of a voxel grid
// sized for that count), in a canonical order.
std::vector<SurfaceSample> EvenSubset(const primitives::OrientedPoints& points, double surface_area, size_t count);

// How far a tessellated surface may lie from the exact primitive it
// approximates. A circle tessellated with facets whose normals differ by
// theta has sag R (1 - cos(theta / 2)) = (c / 2) tan(theta / 4) for chord c;
// both are measured on every smooth edge (dihedral angle below the crease).
struct MeshTolerances {
  double facet_sag = 0.0;      // 99th percentile over smooth edges (m)
  double normal_spread = 0.0;  // 99th percentile of smooth dihedral angles (rad)
  size_t smooth_edges = 0;
  size_t crease_edges = 0;
};
MeshTolerances EstimateTolerances(const TriangleMesh& mesh, double crease_angle);

// Local roughness of sampled surface points: the median RMS residual of a
// quadric fitted to each point's k nearest neighbours (a quadric absorbs the
// curvature, so what remains is noise: scan noise on a scanned mesh, facet
// steps on a tessellated one). Evaluated on about `probes` points.
double EstimateRoughness(const primitives::OrientedPoints& points, size_t k, size_t probes);

}  // namespace graspdb::compiler
