// The camera's pose corrected from the box in simulated scans of piles:
// a calibration off by 5 mm / 0.5 degrees is found, one off by more than the
// bound is refused, a scan that cannot fix every direction keeps its pose.
#include <gtest/gtest.h>

#include <random>

#include "graspdb/recognition/camera_correction.h"
#include "graspdb/sim/box_clearing.h"
#include "graspdb/sim/scene.h"

namespace graspdb::recognition {
namespace {

class CameraCorrectionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = new sim::ModelLibrary(std::string(GRASPDB_SOURCE_DIR) + "/models/objects/catalog.json");
  }
  static void TearDownTestSuite() { delete library_; }
  static sim::ModelLibrary* library_;
};
sim::ModelLibrary* CameraCorrectionTest::library_ = nullptr;

// A scan of four objects settled in the shipped box, with Kinect v1 noise:
// the floor partly hidden, walls and rim in view (fewer objects than the
// benchmark's piles, which take 7 s each to settle under ASan).
ScanCloud SmallPile(uint64_t seed, sim::ModelLibrary* library) {
  sim::SceneRequest r;
  r.library = library;
  r.catalog = library->catalog();
  r.seed = seed;
  r.objects = {{"box", 1}, {"can", 1}, {"pipe_tee", 1}, {"dumbbell", 1}};
  const auto scene = sim::Scene::Create(r);
  return sim::ToScanCloud(sim::RenderScan(*scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), seed));
}

double AngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// The error injected in the clearing experiments, in four directions on
// two piles: every corrected pose is within 1 mm and 0.05 degrees of the
// camera's true pose, ten times closer than the given one (0.2-0.3 mm and
// 0.006-0.03 degrees when this was written).
TEST_F(CameraCorrectionTest, ACameraOffByFiveMillimetresAndHalfADegreeIsCorrected) {
  std::mt19937_64 rng(7);
  for (uint64_t seed : {3, 21}) {
    const ScanCloud scan = SmallPile(seed, library_);
    const Eigen::Isometry3d X_WC_true = scan.X_WC;
    for (int k = 0; k < 4; ++k) {
      ScanCloud cloud = scan;
      cloud.X_WC = sim::Perturb(X_WC_true, {0.005, 0.5 * M_PI / 180}, rng);
      const CameraCorrectionResult r = CorrectCameraPose(cloud, primitives::TransportBox());
      ASSERT_EQ(r.status, CameraCorrectionStatus::kCorrected) << "seed " << seed << ": " << r.message;
      EXPECT_LT((r.X_WC.translation() - X_WC_true.translation()).norm(), 0.001) << "seed " << seed << ": " << r.message;
      EXPECT_LT(AngleBetween(r.X_WC, X_WC_true), 0.05 * M_PI / 180) << "seed " << seed << ": " << r.message;
      EXPECT_LT(r.rms_after, r.rms_before) << r.message;
      EXPECT_GT(r.box_points, 2000) << r.message;
      EXPECT_GT(r.weakest_information, 100) << "every direction fixed by the walls and floor: " << r.message;
    }
  }
}

// Calibrated right: the fit finds less than the tolerance and keeps X_WC as
// given, bit for bit (an error-free cell plans as it did before).
TEST_F(CameraCorrectionTest, ACalibratedCameraIsKeptAsGiven) {
  const ScanCloud scan = SmallPile(5, library_);
  const CameraCorrectionResult r = CorrectCameraPose(scan, primitives::TransportBox());
  ASSERT_EQ(r.status, CameraCorrectionStatus::kWithinTolerance) << r.message;
  EXPECT_TRUE(r.X_WC.matrix() == scan.X_WC.matrix());
  EXPECT_TRUE(r);
  // Every wall where the pose puts it: the scan sees through almost none.
  EXPECT_GE(r.worst_surface_samples, 20) << r.message;
  EXPECT_GE(r.worst_see_through, 0.0) << r.message;
  EXPECT_LT(r.worst_see_through, 0.05) << r.message;
}

// Grossly off (a knocked camera, a wrong cell file): 10 cm along either
// side, 4 cm low or 5 degrees about the vertical, where the walls' own
// points fall outside the fit's gate or the floor's inside the table's
// solid. Never used: refused, most by the see-through check (10 cm along x
// was "corrected" by 13 mm and used without it).
TEST_F(CameraCorrectionTest, AGrosslyWrongCameraPoseIsRefusedNotCorrectedALittle) {
  const ScanCloud scan = SmallPile(3, library_);
  struct Gross {
    Eigen::Vector3d shift;
    double yaw;
  };
  for (const Gross& g : {Gross{{0.1, 0, 0}, 0}, Gross{{0, -0.1, 0}, 0}, Gross{{-0.07, 0.07, 0}, 0},
                         Gross{{0, 0, -0.04}, 0}, Gross{{0, 0, 0}, 5 * M_PI / 180}}) {
    ScanCloud cloud = scan;
    cloud.X_WC = Eigen::Translation3d(g.shift) * Eigen::AngleAxisd(g.yaw, Eigen::Vector3d::UnitZ()) * scan.X_WC;
    const CameraCorrectionResult r = CorrectCameraPose(cloud, primitives::TransportBox());
    EXPECT_FALSE(r) << g.shift.transpose() << ", " << g.yaw << ": " << CameraCorrectionStatusToString(r.status)
                    << ": " << r.message;
    if (r.status == CameraCorrectionStatus::kBoxNotFound) {
      EXPECT_NE(r.message.find("box is not where"), std::string::npos) << r.message;
    }
    // The case the fit alone "corrected" by 13 mm and used.
    if (g.shift.x() == 0.1) {
      EXPECT_EQ(r.status, CameraCorrectionStatus::kBoxNotFound) << r.message;
    }
  }
}

// 25 mm off, beyond the 15 mm bound: refused, with the size in the message.
TEST_F(CameraCorrectionTest, ACameraBeyondTheBoundIsRefused) {
  ScanCloud cloud = SmallPile(3, library_);
  cloud.X_WC.translation() += Eigen::Vector3d(0.025, 0, 0);
  const CameraCorrectionResult r = CorrectCameraPose(cloud, primitives::TransportBox());
  EXPECT_EQ(r.status, CameraCorrectionStatus::kBeyondBound) << r.message;
  EXPECT_FALSE(r);
  EXPECT_NE(r.message.find("recalibrate"), std::string::npos) << r.message;
  EXPECT_NEAR(r.translation, 0.025, 0.002) << r.message;
}

// Only the middle of the floor in view: height and tilt are fixed, the
// position across the floor and the yaw are not, so nothing is corrected.
TEST_F(CameraCorrectionTest, AScanOfTheFloorAloneLeavesThePoseAsGiven) {
  ScanCloud cloud = SmallPile(3, library_);
  for (Eigen::Vector3f& p : cloud.points_C) {
    const Eigen::Vector3d p_W = cloud.X_WC * p.cast<double>();
    if (std::abs(p_W.x()) > 0.2 || std::abs(p_W.y()) > 0.12) p.setConstant(NAN);
  }
  std::mt19937_64 rng(3);
  cloud.X_WC = sim::Perturb(cloud.X_WC, {0.005, 0.5 * M_PI / 180}, rng);
  const CameraCorrectionResult r = CorrectCameraPose(cloud, primitives::TransportBox());
  EXPECT_EQ(r.status, CameraCorrectionStatus::kUnobservable) << r.message;
  EXPECT_TRUE(r.X_WC.matrix() == cloud.X_WC.matrix());
}

TEST_F(CameraCorrectionTest, ScansWithoutTheBoxOrAPoseAndBadOptionsAreSaidSo) {
  ScanCloud empty;
  empty.width = 4;
  empty.height = 1;
  empty.points_C.assign(4, Eigen::Vector3f::Constant(NAN));
  empty.has_viewpoint = true;
  EXPECT_EQ(CorrectCameraPose(empty, primitives::TransportBox()).status, CameraCorrectionStatus::kTooFewBoxPoints);
  empty.has_viewpoint = false;
  EXPECT_EQ(CorrectCameraPose(empty, primitives::TransportBox()).status, CameraCorrectionStatus::kBadRequest);
  CameraCorrectionOptions bad;
  bad.final_gate = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  empty.has_viewpoint = true;
  const CameraCorrectionResult r = CorrectCameraPose(empty, primitives::TransportBox(), bad);
  EXPECT_EQ(r.status, CameraCorrectionStatus::kBadRequest);
  EXPECT_NE(r.message.find("final_gate"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace graspdb::recognition
