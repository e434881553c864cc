// Signed distance grid: AABB-tree distances, row-wise crossing signs.
#include "graspdb/compiler/distance_grid.h"

#include <algorithm>
#include <cmath>

namespace graspdb::compiler {

DistanceGrid ComputeDistanceGrid(const MeshQuery& query, const DistanceGridOptions& o) {
  const Eigen::AlignedBox3d box = query.mesh().Bounds();
  const Eigen::Vector3d size = box.sizes();
  DistanceGrid grid;
  grid.voxel = std::max(o.min_voxel, size.maxCoeff() / double(o.cells_on_longest_side));
  for (int a = 0; a < 3; ++a) grid.dims[a] = int(std::ceil(size[a] / grid.voxel)) + 1 + 2 * o.padding_cells;
  // Centre the grid on the box so the padding is equal on both sides.
  const Eigen::Vector3d span = (grid.dims.cast<double>() - Eigen::Vector3d::Ones()) * grid.voxel;
  grid.origin = box.center() - span / 2;
  grid.values.resize(size_t(grid.dims.prod()));
  // Rows are offset from cell centres by an irrational fraction of a voxel,
  // so a row never runs exactly along a mesh edge of a model drawn on a grid.
  const double jitter = grid.voxel * 1e-4 * std::sqrt(2.0);
  for (int k = 0; k < grid.dims.z(); ++k) {
    for (int j = 0; j < grid.dims.y(); ++j) {
      const Eigen::Vector3d row =
          grid.origin + grid.voxel * Eigen::Vector3d(0, j, k) + Eigen::Vector3d(0, jitter, jitter * M_PI / 3);
      const auto crossings = query.LineCrossingsX(row);
      size_t next = 0;
      int winding = 0;
      for (int i = 0; i < grid.dims.x(); ++i) {
        const double s = grid.voxel * i;
        while (next < crossings.size() && crossings[next].first < s) winding += crossings[next++].second;
        const Eigen::Vector3d p = grid.origin + grid.voxel * Eigen::Vector3d(i, j, k);
        const double d = query.Distance(p);
        grid.values[(size_t(k) * size_t(grid.dims.y()) + size_t(j)) * size_t(grid.dims.x()) + size_t(i)] =
            float(winding > 0 ? -d : d);
      }
    }
  }
  return grid;
}

}  // namespace graspdb::compiler
