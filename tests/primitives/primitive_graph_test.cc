// Edge attributes on exact hand-made configurations, and adjacency.
#include <gtest/gtest.h>

#include "graspdb/primitives/primitive_graph.h"
#include "synthetic_points.h"

namespace graspdb::primitives {
namespace {

Primitive Cylinder(const Eigen::Vector3d& c, const Eigen::Vector3d& a, double r, double h) {
  Primitive p;
  p.type = PrimitiveType::kCylinder;
  p.position = c;
  p.direction = a.normalized();
  p.reference = p.direction.unitOrthogonal();
  p.radius = r;
  p.half_length = h;
  return p;
}

Primitive Plane(const Eigen::Vector3d& c, const Eigen::Vector3d& n) {
  Primitive p;
  p.type = PrimitiveType::kPlane;
  p.position = c;
  p.direction = n.normalized();
  p.reference = p.direction.unitOrthogonal();
  return p;
}

Primitive Sphere(const Eigen::Vector3d& c, double r) {
  Primitive p;
  p.type = PrimitiveType::kSphere;
  p.position = c;
  p.radius = r;
  return p;
}

TEST(EdgeAttributesTest, TeeOfTwoCylinders) {
  // Main along x through the origin; branch along y, midpoint 37.5 mm up.
  const std::vector<Primitive> p = {Cylinder({0, 0, 0}, {1, 0, 0}, 0.02, 0.075),
                                    Cylinder({0, 0.0375, 0}, {0, 1, 0}, 0.02, 0.0375)};
  const PrimitiveEdge e = ComputeEdgeAttributes(p, 0, 1, GraphOptions{});
  EXPECT_NEAR(e.angle, M_PI / 2, 1e-12);
  EXPECT_NEAR(e.distance, 0.0, 1e-12);
  EXPECT_NEAR(e.position_a, 0.0, 1e-12);
  EXPECT_NEAR(e.position_b, -0.0375, 1e-12);
}

TEST(EdgeAttributesTest, SkewCylindersGiveTheirAxisDistance) {
  const std::vector<Primitive> p = {Cylinder({0, 0, 0}, {1, 0, 0}, 0.01, 0.05),
                                    Cylinder({0.01, 0, 0.03}, {0, 1, 1}, 0.01, 0.05)};
  const PrimitiveEdge e = ComputeEdgeAttributes(p, 0, 1, GraphOptions{});
  EXPECT_NEAR(e.angle, M_PI / 2, 1e-12);
  // Lines x-axis and (0.01, t, 0.03 + t)/√2 param: closest points at x = 0.01 and t = -0.03 ... distance 0.03/√2.
  EXPECT_NEAR(e.distance, 0.03 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.position_a, 0.01, 1e-12);
}

TEST(EdgeAttributesTest, CanCapMeetsTheAxisAtTheEnd) {
  const std::vector<Primitive> p = {Plane({0, 0, 0.1}, {0, 0, 1}), Cylinder({0, 0, 0.05}, {0, 0, 1}, 0.035, 0.05)};
  const PrimitiveEdge e = ComputeEdgeAttributes(p, 1, 0, GraphOptions{});
  EXPECT_EQ(e.a, 0u);  // ordered by type: plane first
  EXPECT_EQ(e.b, 1u);
  EXPECT_NEAR(e.angle, 0.0, 1e-12);
  EXPECT_NEAR(e.position_b, 0.05, 1e-12);
}

TEST(EdgeAttributesTest, CylinderLyingOnAPlane) {
  const std::vector<Primitive> p = {Plane({0, 0, 0}, {0, 0, 1}), Cylinder({0, 0, 0.02}, {1, 0, 0}, 0.02, 0.05)};
  const PrimitiveEdge e = ComputeEdgeAttributes(p, 0, 1, GraphOptions{});
  EXPECT_NEAR(e.angle, M_PI / 2, 1e-12);
  EXPECT_NEAR(e.distance, 0.02, 1e-12);
}

TEST(EdgeAttributesTest, DumbbellSpheresOnTheBarAxis) {
  const std::vector<Primitive> p = {Cylinder({0, 0, 0}, {1, 0, 0}, 0.015, 0.04), Sphere({0.06, 0, 0}, 0.025),
                                    Sphere({-0.06, 0, 0}, 0.025)};
  const PrimitiveEdge cs = ComputeEdgeAttributes(p, 0, 1, GraphOptions{});
  EXPECT_NEAR(cs.distance, 0.0, 1e-12);
  EXPECT_NEAR(cs.position_a, 0.06, 1e-12);
  const PrimitiveEdge ss = ComputeEdgeAttributes(p, 1, 2, GraphOptions{});
  EXPECT_NEAR(ss.distance, 0.12, 1e-12);
}

TEST(EdgeAttributesTest, OpposingPlanesGiveTheirDistance) {
  const std::vector<Primitive> p = {Plane({0.03, 0, 0}, {1, 0, 0}), Plane({-0.03, 0, 0}, {-1, 0, 0})};
  const PrimitiveEdge e = ComputeEdgeAttributes(p, 0, 1, GraphOptions{});
  EXPECT_NEAR(e.angle, M_PI, 1e-12);
  EXPECT_NEAR(e.distance, 0.06, 1e-12);
}

TEST(PrimitiveGraphTest, JoinsOnlyPrimitivesWhoseSupportsTouch) {
  std::mt19937_64 rng(5);
  OrientedPoints pts;
  std::vector<std::vector<int>> supports(3);
  auto add = [&](int which, auto fn) {
    const size_t before = pts.size();
    fn();
    for (size_t i = before; i < pts.size(); ++i) supports[size_t(which)].push_back(int(i));
  };
  add(0, [&] { testing::AddPlane(&pts, {0, 0, 0}, {0, 0, 1}, 0.05, 2000, rng); });
  add(1, [&] { testing::AddSphere(&pts, {0, 0, 0.02}, 0.02, 2000, rng); });    // touches the plane
  add(2, [&] { testing::AddSphere(&pts, {0.3, 0, 0.02}, 0.02, 2000, rng); });  // far away
  const std::vector<Primitive> prims = {Plane({0, 0, 0}, {0, 0, 1}), Sphere({0, 0, 0.02}, 0.02),
                                        Sphere({0.3, 0, 0.02}, 0.02)};
  GraphOptions o;
  o.adjacency_distance = 0.005;
  const std::vector<PrimitiveEdge> edges = BuildPrimitiveGraph(prims, supports, pts, o);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_EQ(edges[0].a, 0u);
  EXPECT_EQ(edges[0].b, 1u);
  EXPECT_NEAR(edges[0].distance, 0.02, 1e-12);
  EXPECT_LT(edges[0].gap, 0.005);
}

}  // namespace
}  // namespace graspdb::primitives
