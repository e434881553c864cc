// The multi-resolution height map on exact, hand-made configurations.
#include "graspdb/grasping/height_map.h"

#include <gtest/gtest.h>

namespace graspdb::grasping {

using primitives::OrientedBox;

namespace {

const Eigen::AlignedBox2d kEverywhere(Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10));

// A grid of points at height z over [x0, x1] x [y0, y1], 1 mm apart.
std::vector<Eigen::Vector3f> Patch(double x0, double x1, double y0, double y1, double z) {
  std::vector<Eigen::Vector3f> p;
  for (double x = x0; x <= x1 + 1e-9; x += 0.001)
    for (double y = y0; y <= y1 + 1e-9; y += 0.001) p.emplace_back(float(x), float(y), float(z));
  return p;
}

HeightMapOptions Small() {
  HeightMapOptions o;
  o.cells = 16;
  o.levels = 3;
  o.finest_cell = 0.01;
  return o;
}

OrientedBox Box(const Eigen::Vector3d& c, const Eigen::Vector3d& half) {
  OrientedBox b;
  b.X_WB.translation() = c;
  b.half_extents = half;
  return b;
}

TEST(HeightMapTest, NestedGridsHaveThePapersGeometry) {
  const HeightMap map = HeightMap::Build(Patch(-1.2, 1.2, -1.2, 1.2, 0.0), std::vector<Eigen::Vector3f>{},
                                         Eigen::Vector2d(0, 0), kEverywhere, Small());
  // Grid k covers 16 cells of 0.01 * 2^k; grid k+1's inner half is grid k.
  EXPECT_DOUBLE_EQ(map.CellWidth(0), 0.01);
  EXPECT_DOUBLE_EQ(map.CellWidth(1), 0.02);
  EXPECT_EQ(map.LevelAt({0.079, 0.0}), 0);
  EXPECT_EQ(map.LevelAt({0.081, 0.0}), 1);
  EXPECT_EQ(map.LevelAt({0.159, -0.159}), 1);
  EXPECT_EQ(map.LevelAt({0.161, 0.0}), 2);
  EXPECT_EQ(map.LevelAt({0.33, 0.0}), -1);
  // Inner cell area is a quarter of the outer cell's.
  EXPECT_DOUBLE_EQ(map.CellWidth(1) * map.CellWidth(1), 4 * map.CellWidth(0) * map.CellWidth(0));
}

// With bottoms a point occupies only its band (the unseen space behind a
// surface, to a stated depth): a box under the band is free, one in it or
// reaching into it is not, in every grid; a column point beside it still
// reaches the floor.
TEST(HeightMapTest, APointWithABottomOccupiesOnlyItsBand) {
  std::vector<Eigen::Vector3f> points = Patch(-0.3, 0.3, -0.3, 0.3, 0.0);
  std::vector<char> known(points.size(), 1);  // the floor: known, no obstacle
  const std::vector<Eigen::Vector3f> shelf = Patch(-0.05, 0.05, -0.05, 0.05, 0.20);
  points.insert(points.end(), shelf.begin(), shelf.end());
  known.resize(points.size(), 0);
  points.emplace_back(0.15f, 0.0f, 0.10f);  // a post beside it, a column
  known.push_back(0);
  std::vector<float> bottoms(points.size(), HeightMap::kFree);
  for (size_t i = points.size() - 1 - shelf.size(); i + 1 < points.size(); ++i) bottoms[i] = 0.16f;
  const HeightMap band = HeightMap::Build(points, known, Eigen::Vector2d(0, 0), kEverywhere, Small(), &bottoms);
  const HeightMap column = HeightMap::Build(points, known, Eigen::Vector2d(0, 0), kEverywhere, Small());
  const OrientedBox under = Box({0.0, 0.0, 0.06}, {0.04, 0.04, 0.04});  // up to z = 0.10
  const OrientedBox into = Box({0.0, 0.0, 0.13}, {0.04, 0.04, 0.04});   // reaches z = 0.17
  EXPECT_FALSE(band.Collides(under, 0.005)) << "40 mm of known space under the band";
  EXPECT_TRUE(column.Collides(under, 0.005)) << "the paper's map: the column reaches the floor";
  EXPECT_TRUE(band.Collides(into, 0.005));
  EXPECT_FALSE(band.CollidesSphere({0.0, 0.0, 0.06}, 0.04, 0.005));
  EXPECT_TRUE(band.CollidesSphere({0.0, 0.0, 0.13}, 0.04, 0.005));
  EXPECT_TRUE(band.Collides(Box({0.15, 0.0, 0.02}, {0.01, 0.01, 0.01}), 0.005)) << "the post is a column";
  // The coarser grids keep the band: the same boxes far out, where only the
  // coarsest grid covers them, are decided the same (centred elsewhere).
  const HeightMap far = HeightMap::Build(points, known, Eigen::Vector2d(-0.25, 0), kEverywhere, Small(), &bottoms);
  EXPECT_EQ(far.LevelAt({0.0, 0.0}), 2);
  EXPECT_FALSE(far.Collides(Box({0.0, 0.0, 0.04}, {0.04, 0.04, 0.02}), 0.005));
  EXPECT_TRUE(far.Collides(into, 0.005));
  EXPECT_FLOAT_EQ(band.Bottom(0, 8, 8), 0.16f);
  EXPECT_EQ(band.Bottom(0, 8 + 15 - 8, 8), HeightMap::kFree);
}

// A point whose band ends below it (a neighbour's underside) still fills
// the unseen cells beside it up to where it was measured.
TEST(HeightMapTest, UnseenCellsAreFilledFromWhatWasMeasuredNotFromTheBands) {
  std::vector<Eigen::Vector3f> points;
  for (const Eigen::Vector3f& p : Patch(-0.3, 0.3, -0.3, 0.3, 0.0))
    if (!(p.x() > 0.055 && p.x() < 0.075 && std::abs(p.y()) < 0.01)) points.push_back(p);  // a hole: a shadow
  std::vector<char> known(points.size(), 1);
  const std::vector<Eigen::Vector3f> shelf = Patch(-0.05, 0.05, -0.05, 0.05, 0.20);
  points.insert(points.end(), shelf.begin(), shelf.end());
  known.resize(points.size(), 0);
  std::vector<float> bottoms(points.size(), HeightMap::kFree), tops(points.size(), HeightMap::kFree);
  for (size_t i = points.size() - shelf.size(); i < points.size(); ++i) tops[i] = 0.10f, bottoms[i] = 0.06f;
  const HeightMap map = HeightMap::Build(points, known, Eigen::Vector2d(0, 0), kEverywhere, Small(), &bottoms, &tops);
  EXPECT_FLOAT_EQ(map.Height(0, 8, 8), 0.10f) << "the band ends at its top";
  EXPECT_FALSE(map.Collides(Box({0.0, 0.0, 0.15}, {0.02, 0.02, 0.02}), 0.002)) << "above the band";
  EXPECT_FLOAT_EQ(map.HeightAt({0.065, 0.0}), 0.20f) << "the shadow is as high as what was seen beside it";
  EXPECT_EQ(map.Bottom(0, 8 + 6, 8), HeightMap::kFree) << "and reaches the floor";
}

TEST(HeightMapTest, EachCellHoldsTheHighestPointAtItsResolution) {
  std::vector<Eigen::Vector3f> points = Patch(-0.3, 0.3, -0.3, 0.3, 0.0);
  points.emplace_back(0.0345f, 0.0123f, 0.0504f);  // one tall point in grid 0's cell (3, 1) from the centre
  const HeightMap map =
      HeightMap::Build(points, std::vector<Eigen::Vector3f>{}, Eigen::Vector2d(0, 0), kEverywhere, Small());
  // Heights are rounded up to the 1 mm quantum.
  EXPECT_FLOAT_EQ(map.Height(0, 8 + 3, 8 + 1), 0.051f);
  EXPECT_FLOAT_EQ(map.Height(0, 8 + 2, 8 + 1), 0.0f);
  // Grid 1's cell (8 + 1, 8 + 0) of 2 cm holds the same point.
  EXPECT_FLOAT_EQ(map.Height(1, 8 + 1, 8 + 0), 0.051f);
  EXPECT_FLOAT_EQ(map.Height(2, 8 + 0, 8 + 0), 0.051f);
  EXPECT_FLOAT_EQ(map.HeightAt({0.035, 0.015}), 0.051f);
  EXPECT_FLOAT_EQ(map.HeightAt({0.045, 0.015}), 0.0f);
}

TEST(HeightMapTest, UnknownCellsAreOccupiedAndTargetCellsAreNot) {
  // Floor everywhere but a hole (a shadow) at x in [0.05, 0.07]; a 4 cm
  // post at x in [-0.03, -0.01]; the target's own points at x in [0.02, 0.04].
  std::vector<Eigen::Vector3f> floor = Patch(-0.3, 0.0499, -0.3, 0.3, 0.0);
  for (const auto& p : Patch(0.0701, 0.3, -0.3, 0.3, 0.0)) floor.push_back(p);
  for (const auto& p : Patch(-0.03, -0.01, -0.3, 0.3, 0.04)) floor.push_back(p);
  std::vector<Eigen::Vector3f> obstacles, target;
  for (const auto& p : floor) (p.x() >= 0.02f && p.x() < 0.04f ? target : obstacles).push_back(p);
  const HeightMap map = HeightMap::Build(obstacles, target, Eigen::Vector2d(0, 0), kEverywhere, Small());
  EXPECT_FLOAT_EQ(map.HeightAt({0.055, 0.0}), 0.0f) << "a shadow is as high as the obstacles around it";
  HeightMapOptions wide = Small();
  wide.unknown_neighbourhood = 8;
  const HeightMap wide_map = HeightMap::Build(obstacles, target, Eigen::Vector2d(0, 0), kEverywhere, wide);
  EXPECT_FLOAT_EQ(wide_map.HeightAt({0.055, 0.0}), 0.04f) << "the post is within 8 cells";
  EXPECT_EQ(map.HeightAt({0.025, 0.0}), HeightMap::kFree) << "the target hides only itself";
  // A shadow inside the target, with only the target around it, is the target's.
  std::vector<Eigen::Vector3f> ring = Patch(-0.3, -0.1001, -0.3, 0.3, 0.0), inner_target;
  for (const auto& p : Patch(-0.1, 0.1, -0.3, 0.3, 0.02))
    if (p.x() < 0.0295f || p.x() >= 0.0405f) inner_target.push_back(p);
  const HeightMap holed = HeightMap::Build(ring, inner_target, Eigen::Vector2d(0, 0), kEverywhere, Small());
  EXPECT_EQ(holed.HeightAt({0.035, 0.0}), HeightMap::kFree);
  // Nothing known anywhere near: as high as the highest thing seen.
  std::vector<Eigen::Vector3f> far = Patch(-0.3, -0.2, -0.3, 0.3, 0.04);
  const HeightMap far_map =
      HeightMap::Build(far, std::vector<Eigen::Vector3f>{}, Eigen::Vector2d(0, 0), kEverywhere, Small());
  EXPECT_FLOAT_EQ(far_map.HeightAt({0.0, 0.0}), 0.04f);
  EXPECT_FLOAT_EQ(map.HeightAt({0.0, 0.0}), 0.0f);
}

TEST(HeightMapTest, OnlyTheIncludedRegionIsMapped) {
  const Eigen::AlignedBox2d inside(Eigen::Vector2d(-0.05, -0.05), Eigen::Vector2d(0.05, 0.05));
  const HeightMap map = HeightMap::Build(Patch(-0.3, 0.3, -0.3, 0.3, 0.1), std::vector<Eigen::Vector3f>{},
                                         Eigen::Vector2d(0, 0), inside, Small());
  EXPECT_FLOAT_EQ(map.HeightAt({0.0, 0.0}), 0.1f);
  EXPECT_EQ(map.HeightAt({0.2, 0.0}), HeightMap::kFree);
  // A cell on the border (its centre outside) still holds the points inside.
  const Eigen::AlignedBox2d odd(Eigen::Vector2d(-0.043, -0.043), Eigen::Vector2d(0.043, 0.043));
  std::vector<Eigen::Vector3f> edge = Patch(-0.3, 0.3, -0.3, 0.3, 0.0);
  edge.emplace_back(0.042f, 0.0f, 0.08f);
  const HeightMap border = HeightMap::Build(edge, std::vector<Eigen::Vector3f>{}, Eigen::Vector2d(0, 0), odd, Small());
  EXPECT_FLOAT_EQ(border.HeightAt({0.042, 0.0}), 0.08f);
}

TEST(HeightMapTest, BoxQueriesSeeObstaclesWithALevelDependentMargin) {
  std::vector<Eigen::Vector3f> points = Patch(-0.3, 0.3, -0.3, 0.3, 0.0);
  for (const auto& p : Patch(0.03, 0.05, -0.01, 0.01, 0.05)) points.push_back(p);  // a post in grid 0
  for (const auto& p : Patch(0.22, 0.24, -0.01, 0.01, 0.05)) points.push_back(p);  // a post in grid 2
  const HeightMap map =
      HeightMap::Build(points, std::vector<Eigen::Vector3f>{}, Eigen::Vector2d(0, 0), kEverywhere, Small());
  const Eigen::Vector3d half(0.01, 0.01, 0.01);
  EXPECT_FALSE(map.Collides(Box({0.0, 0.0, 0.03}, half), 0.0)) << "above the floor, beside the post";
  EXPECT_TRUE(map.Collides(Box({0.04, 0.0, 0.05}, half), 0.0)) << "in the post";
  EXPECT_FALSE(map.Collides(Box({0.04, 0.0, 0.075}, half), 0.0)) << "above the post";
  EXPECT_TRUE(map.Collides(Box({0.04, 0.0, 0.075}, half), 0.02)) << "above the post, within the margin";
  EXPECT_TRUE(map.Collides(Box({0.0, 0.0, 0.005}, half), 0.0)) << "into the floor";
  // 2.5 cm beside the far post: clear at 1 cm cells, but grid 2's 4 cm cells
  // (which hold the post) reach under it.
  EXPECT_FALSE(map.Collides(Box({0.04 - 0.035, 0.0, 0.04}, half), 0.0));
  EXPECT_TRUE(map.Collides(Box({0.23 - 0.035, 0.0, 0.04}, half), 0.0));
  // A tilted box: its lowest corner decides.
  OrientedBox tilted = Box({-0.02, 0.0, 0.02}, Eigen::Vector3d(0.03, 0.005, 0.005));
  tilted.X_WB.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(map.Collides(tilted, 0.0));
  tilted.X_WB.translation().z() = 0.04;
  EXPECT_FALSE(map.Collides(tilted, 0.0));
}

TEST(HeightMapTest, SphereQueriesAreExactOnCells) {
  std::vector<Eigen::Vector3f> points = Patch(-0.3, 0.3, -0.3, 0.3, 0.0);
  const HeightMap map =
      HeightMap::Build(points, std::vector<Eigen::Vector3f>{}, Eigen::Vector2d(0, 0), kEverywhere, Small());
  EXPECT_FALSE(map.CollidesSphere({0.0, 0.0, 0.0201}, 0.02, 0.0));
  EXPECT_TRUE(map.CollidesSphere({0.0, 0.0, 0.0199}, 0.02, 0.0));
  EXPECT_TRUE(map.CollidesSphere({0.0, 0.0, 0.0249}, 0.02, 0.005));
  EXPECT_FALSE(map.CollidesSphere({0.5, 0.0, 0.0}, 0.02, 0.0)) << "outside the coarsest grid";
}

TEST(HeightMapTest, NonFinitePointsAreIgnoredAndOptionsChecked) {
  std::vector<Eigen::Vector3f> points = Patch(-0.01, 0.01, -0.01, 0.01, 0.0);
  points.emplace_back(std::nanf(""), 0.0f, 1.0f);
  points.emplace_back(0.0f, 0.0f, std::numeric_limits<float>::infinity());
  const HeightMap map =
      HeightMap::Build(points, std::vector<Eigen::Vector3f>{}, Eigen::Vector2d(0, 0), kEverywhere, Small());
  EXPECT_FLOAT_EQ(map.HeightAt({0.0, 0.0}), 0.0f);
  std::string error;
  HeightMapOptions bad = Small();
  bad.cells = 10;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("multiple of 4"), std::string::npos);
}

}  // namespace
}  // namespace graspdb::grasping
