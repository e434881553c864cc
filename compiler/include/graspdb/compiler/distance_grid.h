// The signed distance grid the runtime uses for inside/outside tests when it
// verifies a pose, without the mesh.
#pragma once

#include "graspdb/compiler/mesh_query.h"
#include "graspdb/schema/types.h"

namespace graspdb::compiler {

struct DistanceGridOptions {
  int cells_on_longest_side = 40;  // grid resolution
  double min_voxel = 0.0005;       // m
  int padding_cells = 2;           // cells of free space around the bounding box
};

// Distances from CGAL's AABB tree; signs from the crossings of one line per
// grid row with the surface (exact for a closed mesh, and a few thousand
// line queries instead of one per cell).
DistanceGrid ComputeDistanceGrid(const MeshQuery& query, const DistanceGridOptions& options);

}  // namespace graspdb::compiler
