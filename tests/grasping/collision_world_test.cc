// The box-against-object test every gripper check runs (BoxMeetsGrid), on
// the shipped can, whose surface is known in closed form: a capped cylinder
// of radius 35 mm from z = 0 to 0.1 m in O.
#include "graspdb/grasping/collision_world.h"

#include <gtest/gtest.h>

#include <random>

#include "graspdb/recognition/database.h"

namespace graspdb::grasping {
namespace {

using primitives::OrientedBox;

constexpr double kRadius = 0.035, kHeight = 0.1, kMargin = 0.005;

// The can's signed distance (m, negative inside) in O.
double CanDistance(const Eigen::Vector3d& p) {
  const double radial = std::hypot(p.x(), p.y()) - kRadius;
  const double axial = std::max(-p.z(), p.z() - kHeight);
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) + std::min(std::max(radial, axial), 0.0);
}

// The smallest distance of the box's faces to the can, sampled 1 mm apart
// (within 0.71 mm of the true smallest distance of the faces).
double SampledFaceDistance(const OrientedBox& b) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d& h = b.half_extents;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = std::max(1, int(std::ceil(2 * h[u] / 0.001))), nv = std::max(1, int(std::ceil(2 * h[v] / 0.001)));
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j) {
          Eigen::Vector3d p;
          p[axis] = side * h[axis];
          p[u] = -h[u] + 2 * h[u] * i / nu;
          p[v] = -h[v] + 2 * h[v] * j / nv;
          best = std::min(best, CanDistance(b.X_WB * p));
        }
  }
  return best;
}

class BoxMeetsGridTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(recognition::Database::Load(std::string(GRASPDB_SOURCE_DIR) + "/databases/can.graspdb", &db_));
    can_ = PlacedGrid::At(db_.artifact().distance_grid, Eigen::Isometry3d::Identity());
  }
  // Every corner of the box inside the grid's box (there the grid's
  // distance is known, not bounded from outside).
  bool InsideGrid(const OrientedBox& b) const {
    const DistanceGridView& g = can_.grid;
    const Eigen::Vector3d hi = g.origin + g.voxel * (g.dims - Eigen::Vector3i::Ones()).cast<double>();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d s((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
      const Eigen::Vector3d p = b.X_WB * s.cwiseProduct(b.half_extents);
      if ((p.array() < g.origin.array()).any() || (p.array() > hi.array()).any()) return false;
    }
    return true;
  }
  recognition::Database db_;
  PlacedGrid can_;
};

OrientedBox Palm(const Eigen::Vector3d& centre) {
  OrientedBox b;
  b.X_WB.translation() = centre;
  b.half_extents = Eigen::Vector3d(0.035, 0.0625, 0.04);
  return b;
}

// Beside the side, where the grid reaches well past the surface, a palm
// 5.6 mm away is clear at a 5 mm margin and one 4.6 mm away is not: the
// test is exact to a fraction of a millimetre there (a fixed 5 mm sampling
// of the faces rejected both, as it added 3.5 mm of slack). Above the lid
// the grid ends 5 mm out (its padding), and beyond it only a weaker bound
// is known: a palm at the 8 mm the compiler keeps (GraspSamplingOptions::
// palm_margin) is clear, one at 4.6 mm is not.
TEST_F(BoxMeetsGridTest, APalmJustBeyondTheMarginIsClearAndOneJustInsideIsNot) {
  const Eigen::Vector3d diagonal = Eigen::Vector3d(1, 1, 0).normalized();
  auto beside = [&](double gap) {
    OrientedBox b = Palm(Eigen::Vector3d(0, 0, 0.05) + (kRadius + gap + 0.035) * diagonal);
    b.X_WB.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return b;
  };
  EXPECT_FALSE(BoxMeetsGrid(can_, beside(0.0056), kMargin));
  EXPECT_TRUE(BoxMeetsGrid(can_, beside(0.0046), kMargin));
  EXPECT_FALSE(BoxMeetsGrid(can_, Palm({0.01, -0.02, kHeight + 0.008 + 0.04}), kMargin));
  EXPECT_TRUE(BoxMeetsGrid(can_, Palm({0.01, -0.02, kHeight + 0.0046 + 0.04}), kMargin));
}

// Over random boxes around the can: every box whose faces come within the
// margin (less 0.3 mm for the grid's interpolation) is reported, and every
// box inside the grid whose faces stay 1.2 mm beyond it (the sampling's
// 0.71 mm, the test's 0.35 mm finest slack, the grid) is not.
TEST_F(BoxMeetsGridTest, ReportsEveryBoxWithinTheMarginAndNoneClearlyBeyondIt) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), size(0.001, 0.006), gap(-0.004, 0.012);
  std::uniform_real_distribution<double> off_diagonal(-0.3, 0.3), height(0.0, kHeight);
  std::uniform_int_distribution<int> quadrant(0, 3);
  int near = 0, far = 0, touching = 0;
  for (int k = 0; k < 2000; ++k) {
    // Around the side where the grid's corners reach far past it.
    OrientedBox b;
    b.half_extents = Eigen::Vector3d(size(rng), size(rng), size(rng));
    b.X_WB.linear() = Eigen::Quaterniond(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng)).normalized())
                          .toRotationMatrix();
    const double theta = M_PI / 4 + quadrant(rng) * M_PI / 2 + off_diagonal(rng), out = kRadius + gap(rng) + b.half_extents.norm();
    b.X_WB.translation() = Eigen::Vector3d(out * std::cos(theta), out * std::sin(theta), height(rng));
    const Eigen::Vector3d centre_B = b.X_WB.inverse() * Eigen::Vector3d(0, 0, 0.05);
    if ((centre_B.cwiseAbs() - b.half_extents).maxCoeff() <= 0) continue;  // swallows the can's centre
    const double d = SampledFaceDistance(b);
    const bool meets = BoxMeetsGrid(can_, b, kMargin);
    if (d < kMargin - 0.0003) {
      ++touching;
      EXPECT_TRUE(meets) << "box " << k << " comes within " << d << " m";
    } else if (d > kMargin + 0.0012 && InsideGrid(b)) {
      ++far;
      EXPECT_FALSE(meets) << "box " << k << " stays " << d << " m away";
    } else {
      ++near;
    }
  }
  // Enough of each kind for the property to mean something.
  EXPECT_GE(touching, 50);
  EXPECT_GE(far, 50);
  EXPECT_GE(near, 3);
}

}  // namespace
}  // namespace graspdb::grasping
