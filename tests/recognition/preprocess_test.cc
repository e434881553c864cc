// Scan preprocessing on a synthetic scan of the empty box floor: normals
// towards the sensor, the crop to the workspace, the stride, and outliers
// dropped; organized and unorganized clouds alike.
#include "graspdb/recognition/preprocess.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace graspdb::recognition {
namespace {

// The plane z = 5 cm of W (a lid on the box floor: the crop keeps 4 mm off
// the floor) seen from 1 m above the floor, Kinect v1 intrinsics, C's x
// along W's x (so C's y is -y of W), with the Kinect's depth noise at 1 m
// (1.3 mm; a noise-free grid would fool the outlier statistics) and a few
// isolated points floating 20 cm above it at `outliers` pixels.
constexpr double kDepth = 0.95;  // m from the camera to the plane

ScanCloud FloorScan(const std::vector<int>& outliers) {
  const primitives::Camera K;
  ScanCloud scan;
  scan.width = K.width;
  scan.height = K.height;
  scan.has_viewpoint = true;
  scan.X_WC.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  scan.X_WC.translation() = Eigen::Vector3d(0, 0, 1.0);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, primitives::KinectAxialSigma(1.0));
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) scan.points_C.push_back(K.Unproject(u, v, kDepth + noise(rng)).cast<float>());
  for (int i : outliers) scan.points_C[size_t(i)] = K.Unproject(i % K.width, i / K.width, kDepth - 0.2).cast<float>();
  return scan;
}

std::vector<int> SomeOutliers() {
  std::vector<int> pixels;
  for (int k = 0; k < 6; ++k) pixels.push_back((200 + 10 * k) * 640 + 300 + 12 * k);  // even rows and columns
  return pixels;
}

void ExpectAFloorInTheWorkspace(const PreparedCloud& p, const PreprocessOptions& o) {
  ASSERT_FALSE(p.points_W.empty());
  ASSERT_EQ(p.source.size(), p.points_W.size());
  // Normals point towards the sensor (up), most within RANSAC's normal
  // threshold of the plane's (18 degrees) despite the noise.
  std::vector<float> up;
  for (size_t i = 0; i < p.points_W.size(); ++i) {
    const Eigen::Vector3d q = p.points_W.positions[i].cast<double>();
    EXPECT_TRUE(o.workspace_W.contains(q) || !o.crop) << q.transpose();
    EXPECT_GT(p.points_W.normals[i].z(), 0.0f) << "a normal points away from the sensor";
    EXPECT_NEAR(p.points_W.normals[i].norm(), 1.0f, 1e-4f);
    up.push_back(p.points_W.normals[i].z());
  }
  std::sort(up.begin(), up.end());
  EXPECT_GT(up[up.size() / 2], 0.99f) << "median normal";
  EXPECT_GT(up[up.size() / 20], float(std::cos(18 * M_PI / 180))) << "5th percentile";
}

TEST(PreprocessTest, AnOrganizedFloorKeepsEveryStrideThPixelInTheBoxWithUpwardNormals) {
  const std::vector<int> outliers = SomeOutliers();
  const ScanCloud scan = FloorScan(outliers);
  PreprocessOptions o;
  const PreparedCloud p = Preprocess(scan, o);
  ExpectAFloorInTheWorkspace(p, o);
  // The workspace (0.592 x 0.392 m) at 0.95 m is about 327 x 217 px, every
  // second pixel of every second row of them.
  const double expected = (0.592 * 525 / kDepth / 2) * (0.392 * 525 / kDepth / 2);
  EXPECT_NEAR(double(p.points_W.size()), expected, 0.03 * expected);
  const std::set<int> kept(p.source.begin(), p.source.end());
  for (int i : outliers) EXPECT_EQ(kept.count(i), 0u) << "outlier pixel " << i << " kept";
  for (int i : p.source) EXPECT_EQ((i % 640) % o.stride + (i / 640) % o.stride, 0) << "not on the stride grid";
}

TEST(PreprocessTest, WithoutTheCropTheWholeFloorIsKept) {
  const ScanCloud scan = FloorScan({});
  PreprocessOptions o;
  o.crop = false;
  const PreparedCloud p = Preprocess(scan, o);
  ExpectAFloorInTheWorkspace(p, o);
  EXPECT_GT(p.points_W.size(), size_t(0.9 * 320 * 240));
}

TEST(PreprocessTest, AnUnorganizedCloudTakesTheNeighbourPathToTheSameFloor) {
  ScanCloud scan = FloorScan(SomeOutliers());
  // Every third pixel as a flat list: no image structure left.
  ScanCloud flat;
  flat.X_WC = scan.X_WC;
  flat.has_viewpoint = true;
  for (size_t i = 0; i < scan.points_C.size(); i += 3) flat.points_C.push_back(scan.points_C[i]);
  flat.width = int(flat.points_C.size());
  flat.height = 1;
  PreprocessOptions o;
  const PreparedCloud p = Preprocess(flat, o);
  ExpectAFloorInTheWorkspace(p, o);
  // One point per 4 mm voxel: the noisy plane crosses at most two voxels
  // in depth over each 4 x 4 mm cell of the workspace.
  const double cells = (0.592 / 0.004) * (0.392 / 0.004);
  EXPECT_LE(double(p.points_W.size()), 2 * cells);
  EXPECT_GT(double(p.points_W.size()), 0.5 * cells);
}

TEST(PreprocessTest, BadOptionsAreNamed) {
  PreprocessOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.stride = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("stride"), std::string::npos) << error;
}

}  // namespace
}  // namespace graspdb::recognition
