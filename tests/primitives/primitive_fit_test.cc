// Least-squares fits recover exact parameters from clean and noisy points.
#include <gtest/gtest.h>

#include "graspdb/primitives/primitive_fit.h"
#include "synthetic_points.h"

namespace graspdb::primitives {
namespace {

std::vector<Eigen::Vector3d> Positions(const OrientedPoints& p) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& x : p.positions) out.push_back(x.cast<double>());
  return out;
}

TEST(PrimitiveFitTest, PlaneFromNoisyPoints) {
  std::mt19937_64 rng(1);
  OrientedPoints pts;
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 3).normalized();
  testing::AddPlane(&pts, Eigen::Vector3d(0.1, 0, 0.2), n, 0.05, 2000, rng, 0.0005);
  const PlaneFit fit = FitPlane(Positions(pts));
  EXPECT_GT(std::abs(fit.normal.dot(n)), std::cos(0.2 * M_PI / 180));
  EXPECT_NEAR(fit.rms, 0.0005, 0.00005);
}

TEST(PrimitiveFitTest, CylinderFromAPoorInitialGuess) {
  std::mt19937_64 rng(2);
  OrientedPoints pts;
  const Eigen::Vector3d a = Eigen::Vector3d(0.2, 1, 0.1).normalized();
  testing::AddCylinder(&pts, Eigen::Vector3d(0.01, 0.02, 0.03), a, 0.02, 0.05, 3000, rng, 0.0001);
  CylinderFit init;
  init.point = Eigen::Vector3d(0.013, 0.02, 0.027);
  init.axis = (a + Eigen::Vector3d(0.05, 0, 0.03)).normalized();
  init.radius = 0.018;
  const CylinderFit fit = FitCylinder(Positions(pts), init);
  ASSERT_TRUE(fit.converged);
  EXPECT_NEAR(fit.radius, 0.02, 2e-5);
  EXPECT_GT(std::abs(fit.axis.dot(a)), std::cos(0.05 * M_PI / 180));
  EXPECT_LT((fit.point - Eigen::Vector3d(0.01, 0.02, 0.03)).cross(a).norm(), 2e-5);
}

TEST(PrimitiveFitTest, CylinderWithPredeterminedRadiusKeepsIt) {
  std::mt19937_64 rng(3);
  OrientedPoints pts;
  testing::AddCylinder(&pts, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.03, 0.05, 2000, rng);
  CylinderFit init;
  init.point = Eigen::Vector3d(0.002, 0, 0);
  init.axis = Eigen::Vector3d(0.02, 0, 1).normalized();
  init.radius = 0.031;
  const CylinderFit fit = FitCylinder(Positions(pts), init, 0.03);
  EXPECT_EQ(fit.radius, 0.03);
  EXPECT_LT(fit.point.head<2>().norm(), 1e-5);
}

TEST(PrimitiveFitTest, SphereFromAPartialCap) {
  std::mt19937_64 rng(4);
  OrientedPoints all, cap;
  testing::AddSphere(&all, Eigen::Vector3d(0, 0, 0.1), 0.025, 5000, rng, 0.0002);
  for (size_t i = 0; i < all.size(); ++i)
    if (all.positions[i].z() > 0.11f) {  // the top cap, as a sensor above sees it
      cap.positions.push_back(all.positions[i]);
      cap.normals.push_back(all.normals[i]);
    }
  SphereFit init;
  init.center = Eigen::Vector3d(0.002, -0.001, 0.098);
  init.radius = 0.02;
  const SphereFit fit = FitSphere(Positions(cap), init);
  ASSERT_TRUE(fit.converged);
  EXPECT_NEAR(fit.radius, 0.025, 3e-4);
  EXPECT_LT((fit.center - Eigen::Vector3d(0, 0, 0.1)).norm(), 4e-4);
}

TEST(PrimitiveFitTest, TooFewPointsReturnTheGuessUnconverged) {
  CylinderFit init;
  init.radius = 0.01;
  const CylinderFit fit = FitCylinder({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()}, init);
  EXPECT_FALSE(fit.converged);
  EXPECT_EQ(fit.radius, 0.01);
}

}  // namespace
}  // namespace graspdb::primitives
