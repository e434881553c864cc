// Efficient RANSAC detection with refit, merging and extents.
#include <gtest/gtest.h>

#include "graspdb/primitives/primitive_detection.h"
#include "synthetic_points.h"

namespace graspdb::primitives {
namespace {

// A plane, a cylinder lying on it, and a sphere beside it.
OrientedPoints Scene(uint64_t seed, double noise) {
  std::mt19937_64 rng(seed);
  OrientedPoints pts;
  testing::AddPlane(&pts, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.15, 8000, rng, noise);
  testing::AddCylinder(&pts, Eigen::Vector3d(0, 0.05, 0.03), Eigen::Vector3d::UnitX(), 0.02, 0.06, 4000, rng, noise);
  testing::AddSphere(&pts, Eigen::Vector3d(0.0, -0.07, 0.04), 0.025, 3000, rng, noise);
  return pts;
}

DetectionOptions Options() {
  DetectionOptions o;
  o.epsilon = 0.001;
  o.cluster_epsilon = 0.01;
  o.normal_angle = 0.3;
  o.min_points = 200;
  return o;
}

TEST(PrimitiveDetectionTest, FindsEachPrimitiveWithItsParameters) {
  const DetectionResult r = DetectPrimitives(Scene(1, 0.0002), Options());
  ASSERT_EQ(r.primitives.size(), 3u);
  // Canonical order: plane, cylinder, sphere.
  const Primitive& plane = r.primitives[0].primitive;
  const Primitive& cyl = r.primitives[1].primitive;
  const Primitive& sph = r.primitives[2].primitive;
  ASSERT_EQ(plane.type, PrimitiveType::kPlane);
  ASSERT_EQ(cyl.type, PrimitiveType::kCylinder);
  ASSERT_EQ(sph.type, PrimitiveType::kSphere);
  EXPECT_GT(plane.direction.z(), 0.9999);  // outward, from the input normals
  EXPECT_NEAR(cyl.radius, 0.02, 1e-4);
  EXPECT_GT(cyl.direction.x(), 0.9999);  // canonical sign: largest component positive
  EXPECT_NEAR(cyl.half_length, 0.06, 0.002);
  EXPECT_LT((cyl.position - Eigen::Vector3d(0, 0.05, 0.03)).norm(), 0.002);
  EXPECT_NEAR(sph.radius, 0.025, 1e-4);
  EXPECT_LT((sph.position - Eigen::Vector3d(0, -0.07, 0.04)).norm(), 2e-4);
  EXPECT_GE(plane.polygon.size(), 4u);
}

TEST(PrimitiveDetectionTest, SupportsIndexTheCallersPoints) {
  const OrientedPoints pts = Scene(2, 0.0);
  const DetectionOptions o = Options();
  const DetectionResult r = DetectPrimitives(pts, o);
  ASSERT_FALSE(r.primitives.empty());
  size_t total = 0;
  for (const auto& d : r.primitives) {
    EXPECT_TRUE(std::is_sorted(d.support.begin(), d.support.end()));
    for (int i : d.support) {
      ASSERT_GE(i, 0);
      ASSERT_LT(size_t(i), pts.size());
      EXPECT_LE(SurfaceDistance(d.primitive, pts.positions[size_t(i)].cast<double>()), 3 * o.epsilon);
    }
    total += d.support.size();
  }
  EXPECT_EQ(total + r.unassigned_points, pts.size());
}

TEST(PrimitiveDetectionTest, SameInputAndSeedGiveTheSameResult) {
  const OrientedPoints pts = Scene(3, 0.0003);
  const DetectionResult a = DetectPrimitives(pts, Options());
  const DetectionResult b = DetectPrimitives(pts, Options());
  ASSERT_EQ(a.primitives.size(), b.primitives.size());
  for (size_t i = 0; i < a.primitives.size(); ++i) {
    EXPECT_EQ(a.primitives[i].support, b.primitives[i].support);
    EXPECT_EQ(a.primitives[i].primitive.position, b.primitives[i].primitive.position);
    EXPECT_EQ(a.primitives[i].primitive.radius, b.primitives[i].primitive.radius);
  }
}

TEST(PrimitiveDetectionTest, RadiusRangeDropsOthers) {
  DetectionOptions o = Options();
  o.min_radius = 0.022;
  o.max_radius = 0.03;
  const DetectionResult r = DetectPrimitives(Scene(4, 0.0), o);
  size_t spheres = 0;
  for (const auto& d : r.primitives) {
    EXPECT_NE(d.primitive.type, PrimitiveType::kCylinder) << "the 20 mm cylinder is outside the range";
    if (d.primitive.type == PrimitiveType::kSphere) {
      ++spheres;
      EXPECT_GE(d.primitive.radius, o.min_radius);
      EXPECT_LE(d.primitive.radius, o.max_radius);
    }
  }
  EXPECT_EQ(spheres, 1u) << "the 25 mm sphere is inside the range";
}

TEST(PrimitiveDetectionTest, TooFewPointsFindNothing) {
  OrientedPoints pts;
  pts.positions.assign(10, Eigen::Vector3f::Zero());
  pts.normals.assign(10, Eigen::Vector3f::UnitZ());
  const DetectionResult r = DetectPrimitives(pts, Options());
  EXPECT_TRUE(r.primitives.empty());
  EXPECT_EQ(r.unassigned_points, 10u);
}

TEST(PrimitiveDetectionTest, OptionsSayWhatIsWrong) {
  std::string error;
  DetectionOptions o;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("epsilon"), std::string::npos);
  EXPECT_TRUE(Options().IsValid(&error)) << error;
}

}  // namespace
}  // namespace graspdb::primitives
