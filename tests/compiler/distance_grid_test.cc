// The signed distance grid on an exact box.
#include <gtest/gtest.h>

#include "graspdb/compiler/distance_grid.h"
#include "graspdb/compiler/mesh_query.h"
#include "test_meshes.h"

namespace graspdb::compiler {
namespace {

// Exact signed distance to an axis-aligned box centred on the origin.
double BoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

TEST(DistanceGridTest, MatchesTheExactBoxDistance) {
  const Eigen::Vector3d h(0.03, 0.02, 0.06);
  const TriangleMesh box = CheckMesh(testing::BoxMesh(h), "box", {});
  const MeshQuery query(box);
  const DistanceGrid grid = ComputeDistanceGrid(query, DistanceGridOptions{});
  ASSERT_EQ(grid.values.size(), size_t(grid.dims.prod()));
  const DistanceGridView view = grid.View();
  // At grid nodes the value is exact.
  for (int k = 0; k < grid.dims.z(); k += 3)
    for (int j = 0; j < grid.dims.y(); j += 3)
      for (int i = 0; i < grid.dims.x(); i += 3) {
        const Eigen::Vector3d p = grid.origin + grid.voxel * Eigen::Vector3d(i, j, k);
        EXPECT_NEAR(view.Value(i, j, k), BoxDistance(p, h), 1e-6) << p.transpose();
      }
  EXPECT_LT(view.SignedDistance(Eigen::Vector3d::Zero()), -0.019);
  EXPECT_GT(view.SignedDistance(Eigen::Vector3d(0.05, 0, 0)), 0.015);
  // Far outside the grid the value stays positive and grows.
  EXPECT_GT(view.SignedDistance(Eigen::Vector3d(1, 0, 0)), 0.5);
}

TEST(MeshQueryTest, InsideOutsideOfASphere) {
  const TriangleMesh ball = CheckMesh(testing::SphereMesh(0.03, 24, 48), "ball", {});
  const MeshQuery query(ball);
  EXPECT_TRUE(query.Inside(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(query.Inside(Eigen::Vector3d(0.01, -0.01, 0.02)));
  EXPECT_FALSE(query.Inside(Eigen::Vector3d(0.04, 0, 0)));
  // A line through a vertex (the pole) and along a ring's plane still counts right.
  EXPECT_TRUE(query.Inside(Eigen::Vector3d(0, 0, 0.029)));
  EXPECT_NEAR(query.Distance(Eigen::Vector3d(0.05, 0, 0)), 0.02, 2e-4);
}

}  // namespace
}  // namespace graspdb::compiler
