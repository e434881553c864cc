// The simulator: exact rendering, the noise model against Nguyen et al.,
// settled piles, determinism, the scene API and bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/files.h"
#include "compiler/test_meshes.h"
#include "graspdb/sim/scan_io.h"
#include "graspdb/sim/scene.h"

namespace graspdb::sim {
namespace {

const std::string kCatalog = std::string(GRASPDB_SOURCE_DIR) + "/models/objects/catalog.json";

// The world point a pixel's ray meets the plane z = 0.
Eigen::Vector3d FloorHit(const PlacedCamera& placed, int u, int v) {
  const primitives::Camera& c = placed.camera;
  const Eigen::Vector3d ray_W = placed.X_WC.linear() * Eigen::Vector3d((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
  const Eigen::Vector3d o = placed.X_WC.translation();
  return o + ray_W * (-o.z() / ray_W.z());
}

TEST(RenderTest, BoxFloorRendersAtItsExactDepth) {
  const primitives::TransportBox box;
  const compiler::TriangleMesh mesh = BoxMesh(box);
  for (double h : {0.8, 1.0, 1.2}) {
    const PlacedCamera camera = PlacedCamera::KinectLookingDown(h);
    DepthImage image;
    RenderDepth(camera, {RenderInstance{&mesh, Eigen::Isometry3d::Identity(), 0}}, &image);
    size_t floor_pixels = 0;
    double worst = 0;
    for (int v = 0; v < camera.camera.height; ++v)
      for (int u = 0; u < camera.camera.width; ++u) {
        const Eigen::Vector3d p = FloorHit(camera, u, v);
        if (std::abs(p.x()) > 0.299 || std::abs(p.y()) > 0.199) continue;  // floor inside the walls
        ASSERT_TRUE(std::isfinite(image.Depth(u, v)));
        worst = std::max(worst, std::abs(image.Depth(u, v) - h));
        ++floor_pixels;
      }
    EXPECT_LT(worst, 1e-4) << "at " << h << " m";
    EXPECT_GT(floor_pixels, 30000u);
  }
}

TEST(RenderTest, SphereRendersAtItsExactDepths) {
  const double r = 0.05;
  const Eigen::Vector3d centre(0.04, -0.03, r);
  // 192 facets around: the tessellation lies within 0.007 mm of the sphere.
  const compiler::TriangleMesh sphere = compiler::CheckMesh(testing::SphereMesh(r, 96, 192), "sphere", {});
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = centre;
  const PlacedCamera camera = PlacedCamera::KinectLookingDown(1.0);
  DepthImage image;
  RenderDepth(camera, {RenderInstance{&sphere, X_WO, 1}}, &image);
  const Eigen::Vector3d c_C = camera.X_WC.inverse() * centre;
  size_t hits = 0;
  double worst = 0;
  for (int v = 0; v < camera.camera.height; ++v)
    for (int u = 0; u < camera.camera.width; ++u) {
      const Eigen::Vector3d d((u - camera.camera.cx) / camera.camera.fx, (v - camera.camera.cy) / camera.camera.fy,
                              1.0);
      // Ray {s d} against the exact sphere: s^2 |d|^2 - 2 s d.c + |c|^2 - r^2 = 0.
      const double a = d.squaredNorm(), b = d.dot(c_C), disc = b * b - a * (c_C.squaredNorm() - r * r);
      if (disc <= 0) continue;
      const double z = (b - std::sqrt(disc)) / a;  // d.z() == 1, so s is the depth
      // Away from the silhouette: there a facet's sag shows as a large depth
      // error at grazing incidence, whatever the tessellation.
      const Eigen::Vector3d n = (z * d - c_C).normalized();
      if (-n.dot(d.normalized()) < 0.5) continue;
      ASSERT_EQ(image.label[size_t(v) * camera.camera.width + u], 1) << u << "," << v;
      worst = std::max(worst, std::abs(image.Depth(u, v) - z));
      ++hits;
    }
  EXPECT_GT(hits, 1500u);
  // "Exact" up to the tessellation: no facet centroid lies further from the
  // sphere than `sag`, and at incidence up to 60 degrees depth errs by at
  // most sag / cos(60).
  double sag = 0;
  for (const auto& f : sphere.faces) {
    const Eigen::Vector3d g =
        (sphere.vertices[size_t(f[0])] + sphere.vertices[size_t(f[1])] + sphere.vertices[size_t(f[2])]) / 3;
    sag = std::max(sag, r - g.norm());
  }
  EXPECT_LT(sag, 2e-5);
  EXPECT_LT(worst, 2 * sag + 1e-6) << "largest depth error " << worst << " m, facet sag " << sag << " m";
}

// Residual statistics of the noisy floor in the middle of the box.
std::pair<double, double> FloorNoise(double h, const KinectNoise& noise) {
  const primitives::TransportBox box;
  const compiler::TriangleMesh mesh = BoxMesh(box);
  const PlacedCamera camera = PlacedCamera::KinectLookingDown(h);
  DepthImage clean;
  RenderDepth(camera, {RenderInstance{&mesh, Eigen::Isometry3d::Identity(), 0}}, &clean);
  const std::vector<float> depth = ApplyKinectNoise(clean, camera.camera, noise, 42);
  double sum = 0, sum2 = 0;
  size_t n = 0;
  for (int v = 0; v < camera.camera.height; ++v)
    for (int u = 0; u < camera.camera.width; ++u) {
      const Eigen::Vector3d p = FloorHit(camera, u, v);
      if (std::abs(p.x()) > 0.25 || std::abs(p.y()) > 0.15) continue;
      const float z = depth[size_t(v) * camera.camera.width + u];
      if (!std::isfinite(z)) continue;
      sum += z - h;
      sum2 += (z - h) * (z - h);
      ++n;
    }
  const double mean = sum / double(n);
  return {mean, std::sqrt(sum2 / double(n) - mean * mean)};
}

TEST(NoiseTest, AxialSigmaMatchesNguyenAtTwoDistances) {
  for (bool quantized : {false, true}) {
    KinectNoise noise;
    noise.quantization = quantized;
    for (double h : {0.8, 1.2}) {
      const auto [mean, sigma] = FloorNoise(h, noise);
      const double expected = KinectNoise::AxialSigma(h);
      EXPECT_NEAR(sigma, expected, 0.10 * expected) << "at " << h << " m, quantisation " << quantized;
      EXPECT_NEAR(mean, 0.0, 0.2 * expected) << "biased at " << h << " m";
    }
  }
}

TEST(NoiseTest, QuantisationGivesDisparitySteps) {
  KinectNoise noise;
  noise.axial = false;
  noise.lateral = false;
  const primitives::TransportBox box;
  const compiler::TriangleMesh mesh = BoxMesh(box);
  const PlacedCamera camera = PlacedCamera::KinectLookingDown(1.0);
  DepthImage clean;
  RenderDepth(camera, {RenderInstance{&mesh, Eigen::Isometry3d::Identity(), 0}}, &clean);
  const std::vector<float> depth = ApplyKinectNoise(clean, camera.camera, noise, 1);
  const double bf = noise.baseline * camera.camera.fx;
  for (size_t i = 0; i < depth.size(); i += 97) {
    if (!std::isfinite(depth[i])) continue;
    const double steps = bf / depth[i] / noise.subpixel;  // disparity in subpixel units: a whole number
    EXPECT_NEAR(steps, std::round(steps), 1e-3);
  }
}

// A synthetic reading: depth `z` everywhere, one incidence for all pixels.
DepthImage Uniform(double z, double incidence_deg) {
  const primitives::Camera c;
  DepthImage img;
  img.width = c.width;
  img.height = c.height;
  img.depth.assign(size_t(c.width) * c.height, float(z));
  img.label.assign(img.depth.size(), 0);
  img.incidence.assign(img.depth.size(), float(std::cos(incidence_deg * M_PI / 180)));
  return img;
}

double MissingShare(const std::vector<float>& depth, size_t from, size_t to) {
  size_t missing = 0;
  for (size_t i = from; i < to; ++i) missing += !std::isfinite(depth[i]);
  return double(missing) / double(to - from);
}

TEST(NoiseTest, MissingReturnsRiseWithTheGrazingAngle) {
  const primitives::Camera c;
  const size_t n = size_t(c.width) * c.height;
  EXPECT_EQ(MissingShare(ApplyKinectNoise(Uniform(1.0, 0), c, KinectNoise{}, 1), 0, n), 0.0);
  EXPECT_NEAR(MissingShare(ApplyKinectNoise(Uniform(1.0, 77.5), c, KinectNoise{}, 1), 0, n), 0.5, 0.02);
  EXPECT_EQ(MissingShare(ApplyKinectNoise(Uniform(1.0, 86), c, KinectNoise{}, 1), 0, n), 1.0);
}

TEST(NoiseTest, MissingReturnsOnTheFarSideOfADepthJump) {
  const primitives::Camera c;
  DepthImage img = Uniform(1.0, 0);
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width / 2; ++u) img.depth[size_t(v) * c.width + u] = 0.9f;  // a near left half
  KinectNoise noise;
  noise.lateral = false;  // keep the edge where it is
  const std::vector<float> out = ApplyKinectNoise(img, c, noise, 5);
  size_t far_missing = 0, far = 0, near_missing = 0, near = 0;
  for (int v = 0; v < c.height; ++v)
    for (int du = 1; du <= 2; ++du) {
      far_missing += !std::isfinite(out[size_t(v) * c.width + c.width / 2 - 1 + du]);
      ++far;
      near_missing += !std::isfinite(out[size_t(v) * c.width + c.width / 2 - du]);
      ++near;
    }
  EXPECT_NEAR(double(far_missing) / double(far), noise.edge_dropout, 0.05);
  EXPECT_EQ(near_missing, 0u);
}

// With the noise off the sensor reads the clean depth, exactly, except
// where the Kinect reports nothing (nearer than 0.4 m, further than 4 m, no
// hit); with it on, the same image reads otherwise.
TEST(NoiseTest, OffSwitchGivesTheCleanDepthWithinTheSensorsRange) {
  const primitives::Camera c;
  DepthImage clean = Uniform(1.0, 0);
  const size_t n = clean.depth.size();
  for (size_t i = 0; i < n; ++i) {
    if (i % 7 == 1) clean.depth[i] = 0.3f;  // too near
    if (i % 7 == 2) clean.depth[i] = 4.5f;  // too far
    if (i % 7 == 3) clean.depth[i] = NAN;   // nothing hit
    if (i % 7 == 4) clean.depth[i] = float(0.5 + 3.0 * double(i % 1000) / 1000.0);  // across the range
  }
  KinectNoise off;
  off.enabled = false;
  const std::vector<float> exact = ApplyKinectNoise(clean, c, off, 3);
  ASSERT_EQ(exact.size(), n);
  size_t in_range = 0;
  for (size_t i = 0; i < n; ++i) {
    const float z = clean.depth[i];
    if (std::isfinite(z) && z >= off.min_range && z <= off.max_range) {
      ASSERT_EQ(exact[i], z) << i;
      ++in_range;
    } else {
      ASSERT_TRUE(std::isnan(exact[i])) << i << ": " << z << " read as " << exact[i];
    }
  }
  EXPECT_GT(in_range, n / 3);
  const std::vector<float> noisy = ApplyKinectNoise(clean, c, KinectNoise{}, 3);
  size_t differ = 0;
  for (size_t i = 0; i < n; ++i) differ += std::isfinite(clean.depth[i]) && !(noisy[i] == clean.depth[i]);
  EXPECT_GT(differ, in_range / 2) << "the noise on changes nothing";
}

ModelLibrary& Library() {
  static ModelLibrary library(kCatalog);  // tests share loaded models
  return library;
}

SceneRequest Mixed(uint64_t seed, int per_model) {
  SceneRequest r;
  r.catalog = kCatalog;
  r.library = &Library();
  r.seed = seed;
  r.objects = {{"dumbbell", per_model}, {"pipe_tee", per_model}, {"pipe_elbow", per_model}, {"can", 1}, {"box", 1}};
  return r;
}

TEST(SceneTest, SettledPilesRestInsideTheBoxWithoutInterpenetration) {
  for (uint64_t seed : {1, 2, 3}) {
    const auto scene = Scene::Create(Mixed(seed, 3));  // 11 objects
    EXPECT_TRUE(scene->last_settle().at_rest)
        << "seed " << seed << " still moving after " << scene->last_settle().simulated_seconds << " s";
    const double depth = scene->MaxInterpenetration();
    EXPECT_LE(depth, 0.001) << "seed " << seed << ": meshes overlap by " << depth * 1000 << " mm";
    for (const SceneObject& o : scene->objects())
      for (const auto& v : o.model->mesh.vertices) ASSERT_TRUE(scene->box().Contains(o.X_WO * v, 0.001));
  }
}

TEST(SceneTest, SameSeedGivesByteIdenticalFiles) {
  const PlacedCamera camera = PlacedCamera::KinectLookingDown(1.0);
  std::vector<std::string> dirs;
  for (int run = 0; run < 2; ++run) {
    const auto scene = Scene::Create(Mixed(5, 2));
    const Scan scan = RenderScan(*scene, camera, KinectNoise{}, 11);
    dirs.push_back(testing::WriteTempText("", "marker") + ".d");
    WriteScanFiles(dirs.back(), scan);
  }
  for (const char* f : {"/scan.pcd", "/truth.json", "/depth.png", "/labels.png"}) {
    const std::string a = testing::ReadFile(dirs[0] + f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, testing::ReadFile(dirs[1] + f)) << f << " differs between two runs";
  }
  // And another seed gives another scene.
  const auto other = Scene::Create(Mixed(6, 2));
  const Scan scan = RenderScan(*other, camera, KinectNoise{}, 11);
  EXPECT_NE(TruthJson(scan), testing::ReadFile(dirs[0] + "/truth.json"));
}

TEST(SceneTest, TruthDescribesWhatTheSensorSees) {
  const auto scene = Scene::Create(Mixed(7, 2));
  KinectNoise off;
  off.enabled = false;
  const Scan scan = RenderScan(*scene, PlacedCamera::KinectLookingDown(1.0), off, 1);
  ASSERT_EQ(scan.truth.size(), scene->objects().size());
  for (const Scan::Truth& t : scan.truth) {
    EXPECT_GE(t.visible_fraction, 0.0);
    EXPECT_LE(t.visible_fraction, 1.0);
    EXPECT_TRUE(t.X_WO.isApprox(scene->objects()[t.index].X_WO));
    // Without noise, every visible pixel is a point: the pixels of the label.
    const size_t pixels = size_t(std::count(scan.clean.label.begin(), scan.clean.label.end(), uint16_t(t.index + 1)));
    EXPECT_EQ(size_t(t.visible_points), pixels);
  }
  // Points of the organized scan back-project along their pixel's ray.
  const primitives::Camera& c = scan.camera.camera;
  for (size_t i = 0; i < scan.depth.size(); i += 1013) {
    if (!std::isfinite(scan.depth[i])) continue;
    const int u = int(i % size_t(c.width)), v = int(i / size_t(c.width));
    const Eigen::Vector3d p_W = scan.camera.X_WC * Eigen::Vector3d((u - c.cx) * scan.depth[i] / c.fx,
                                                                   (v - c.cy) * scan.depth[i] / c.fy, scan.depth[i]);
    if (scan.clean.label[i] == 0 && std::abs(p_W.x()) < 0.29 && std::abs(p_W.y()) < 0.19 && p_W.z() < 0.001) {
      EXPECT_NEAR(p_W.z(), 0.0, 1e-4);  // the floor
    }
  }
}

TEST(SceneTest, RemovedObjectLeavesAndTheRestResettle) {
  auto scene = Scene::Create(Mixed(8, 2));
  const size_t n = scene->objects().size();
  scene->Remove(0);
  scene->Settle();
  EXPECT_TRUE(scene->last_settle().at_rest);
  const Scan scan = RenderScan(*scene, PlacedCamera::KinectLookingDown(1.0), KinectNoise{}, 2);
  EXPECT_EQ(scan.truth.size(), n - 1);
  EXPECT_EQ(std::count(scan.clean.label.begin(), scan.clean.label.end(), uint16_t(1)), 0);
  for (size_t i = 1; i < n; ++i)
    for (const auto& v : scene->objects()[i].model->mesh.vertices)
      ASSERT_TRUE(scene->box().Contains(scene->objects()[i].X_WO * v, 0.001));
  EXPECT_LE(scene->MaxInterpenetration(), 0.001);
  EXPECT_THROW(scene->Remove(0), SimError);
}

std::string CreateError(const SceneRequest& r) {
  try {
    Scene::Create(r);
  } catch (const SimError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneTest, BadInputsAreOneLineErrors) {
  EXPECT_THROW(ParseObjectList("dumbbell"), SimError);
  EXPECT_THROW(ParseObjectList("dumbbell:six"), SimError);
  EXPECT_THROW(ParseObjectList("dumbbell:-1"), SimError);
  EXPECT_THROW(ParseObjectList(""), SimError);
  EXPECT_EQ(ParseObjectList("dumbbell:6,pipe_tee:4").size(), 2u);

  SceneRequest r;
  r.catalog = kCatalog;
  r.objects = {{"dumbbell", 0}};
  EXPECT_NE(CreateError(r).find("must be in [1, 60]"), std::string::npos);
  r.objects = {{"dumbbell", 61}};
  EXPECT_NE(CreateError(r).find("must be in [1, 60]"), std::string::npos);
  r.objects = {{"dumbbell", 40}, {"can", 40}};
  EXPECT_NE(CreateError(r).find("at most 60"), std::string::npos);
  r.objects = {{"teapot", 1}};
  EXPECT_NE(CreateError(r).find("unknown model 'teapot'"), std::string::npos);
  r.objects = {{testing::WriteTempText("not a mesh\n", "junk.obj"), 1}};
  EXPECT_NE(CreateError(r).find("junk.obj"), std::string::npos);
  // Wider than the box's opening.
  r.objects = {{testing::WriteTempStl(testing::BoxMesh({0.25, 0.1, 0.05}), "plank.stl"), 1}};
  EXPECT_NE(CreateError(r).find("does not fit between the walls"), std::string::npos);
  // More than a pile can hold.
  r.objects = {{testing::WriteTempStl(testing::BoxMesh({0.07, 0.07, 0.07}), "cube.stl"), 30}};
  EXPECT_NE(CreateError(r).find("request fewer objects"), std::string::npos);
  // An output directory that cannot be made.
  const auto scene = Scene::Create(Mixed(9, 1));
  const Scan scan = RenderScan(*scene, PlacedCamera::KinectLookingDown(1.0), KinectNoise{}, 1);
  EXPECT_THROW(WriteScanFiles("/proc/graspdb_cannot_write_here", scan), SimError);
}

}  // namespace
}  // namespace graspdb::sim
