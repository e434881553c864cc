// The compiler on the shipped models against their true dimensions, its
// determinism, and models it must refuse or give no grasps.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>

#include "graspdb/compiler/compile.h"
#include "graspdb/compiler/error.h"
#include "graspdb/compiler/gripper_file.h"
#include "graspdb/schema/reader.h"
#include "graspdb/schema/writer.h"
#include "test_meshes.h"
#include "tools/shipped_truth.h"

namespace graspdb::compiler {
namespace {

using testing::SourcePath;

const std::string kGripper = "models/grippers/parallel_jaw.json";

using models::ShippedModel;

Artifact CompileShipped(const ShippedModel& m) {
  CompileOptions o;
  o.name = m.name;
  o.mesh.scale = m.scale;
  CompileReport report;
  return CompileModel(SourcePath("models/objects/" + m.file), SourcePath(kGripper), o, &report);
}

std::string ShippedPath(const std::string& name) { return SourcePath("databases/" + name + ".graspdb"); }

// A shipped model's artifact as committed in databases/, which is what users
// load. CompilesDeterministically shows that compiling the model in this
// build gives exactly these bytes, so the other tests read them instead of
// compiling the model in every test process (4-13 s each under ASan).
const Artifact& Shipped(const std::string& name) {
  static std::map<std::string, Artifact> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  std::shared_ptr<const schema::LoadedArtifact> loaded;
  const schema::LoadResult r = schema::LoadedArtifact::Open(ShippedPath(name), {}, &loaded);
  if (!r) throw std::runtime_error(r.AsString());
  return cache[name] = loaded->view().ToArtifact();
}

double AxisErrorDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / M_PI;
}

// Finds the primitive of `type` best matching an expected position.
const Primitive* Nearest(const Artifact& a, PrimitiveType type, const Eigen::Vector3d& near) {
  const Primitive* best = nullptr;
  for (const Primitive& p : a.primitives)
    if (p.type == type && (!best || (p.position - near).norm() < (best->position - near).norm())) best = &p;
  return best;
}

size_t Count(const Artifact& a, PrimitiveType type) {
  return size_t(
      std::count_if(a.primitives.begin(), a.primitives.end(), [&](const Primitive& p) { return p.type == type; }));
}

}  // namespace
}  // namespace graspdb::compiler

namespace graspdb::models {
void PrintTo(const ShippedModel& m, std::ostream* os) { *os << m.name; }
}  // namespace graspdb::models

namespace graspdb::compiler {
namespace {

class ShippedModelTest : public ::testing::TestWithParam<ShippedModel> {};

TEST_P(ShippedModelTest, FindsEveryPrimitiveAndNoSpuriousOne) {
  const ShippedModel& e = GetParam();
  const Artifact& a = Shipped(e.name);
  EXPECT_EQ(Count(a, PrimitiveType::kPlane), e.planes);
  EXPECT_EQ(Count(a, PrimitiveType::kCylinder), e.cylinders);
  EXPECT_EQ(Count(a, PrimitiveType::kSphere), e.spheres);
}

TEST_P(ShippedModelTest, ParametersMatchTheTrueDimensions) {
  const ShippedModel& e = GetParam();
  const Artifact& a = Shipped(e.name);
  for (const auto& [point, axis, radius] : e.cylinders_at) {
    const Primitive* p = Nearest(a, PrimitiveType::kCylinder, point);
    ASSERT_NE(p, nullptr);
    EXPECT_LE(std::abs(p->radius - radius), 0.0002) << e.name << " cylinder radius " << p->radius;
    EXPECT_LE(AxisErrorDeg(p->direction, axis), 0.1) << e.name;
    EXPECT_LE((p->position - point).cross(axis).norm(), 0.0002) << e.name << " axis offset";
  }
  for (const auto& [centre, radius] : e.spheres_at) {
    const Primitive* p = Nearest(a, PrimitiveType::kSphere, centre);
    ASSERT_NE(p, nullptr);
    EXPECT_LE(std::abs(p->radius - radius), 0.0002) << e.name << " sphere radius " << p->radius;
    EXPECT_LE((p->position - centre).norm(), 0.0002) << e.name;
  }
  for (const Eigen::Vector3d& n : e.plane_normals) {
    double best = 180;
    for (const Primitive& p : a.primitives)
      if (p.type == PrimitiveType::kPlane)
        best = std::min(best, std::acos(std::clamp(p.direction.dot(n), -1.0, 1.0)) * 180 / M_PI);
    EXPECT_LE(best, 0.1) << e.name << ": no outward plane normal along " << n.transpose();
  }
}

TEST_P(ShippedModelTest, SymmetriesAreFoundAndMapTheSurfaceOntoItself) {
  const ShippedModel& e = GetParam();
  const Artifact& a = Shipped(e.name);
  size_t continuous = 0, discrete = 0;
  const DistanceGridView sdf = a.distance_grid.View();
  for (const Symmetry& s : a.symmetries) {
    (s.kind == SymmetryKind::kContinuousRotation ? continuous : discrete)++;
    const Eigen::Isometry3d X = s.kind == SymmetryKind::kContinuousRotation ? s.Transform(1.234) : s.Transform();
    // Independent check through the artifact's own distance grid.
    double worst = 0;
    for (const SurfaceSample& x : a.surface)
      worst = std::max(worst, std::abs(sdf.SignedDistance(X * x.position.cast<double>())));
    EXPECT_LT(worst, 0.5 * a.distance_grid.voxel) << e.name << " symmetry moves the surface";
  }
  EXPECT_EQ(continuous, e.continuous_symmetries) << e.name;
  EXPECT_EQ(discrete, e.discrete_symmetries) << e.name;
}

TEST_P(ShippedModelTest, GraspsFitTheGripperAndApproachFreely) {
  const ShippedModel& e = GetParam();
  const Artifact& a = Shipped(e.name);
  ASSERT_FALSE(a.grasps.empty()) << e.name;
  const DistanceGridView sdf = a.distance_grid.View();
  // Trilinear interpolation of the grid is exact at nodes and a fraction of
  // a voxel off between them near edges; real penetration would be deeper.
  const double tolerance = 0.25 * a.distance_grid.voxel;
  for (const Grasp& g : a.grasps) {
    EXPECT_LE(g.width + a.gripper.clearance, a.gripper.max_opening + 1e-12);
    const Eigen::Isometry3d expected_pre = g.X_OG * Eigen::Translation3d(0, 0, -a.gripper.pre_grasp_standoff);
    // The format stores X_OPre within 1e-6 of X_OG moved back (schema/FORMAT.md).
    EXPECT_TRUE(g.X_OPre.isApprox(expected_pre, 1e-6));
    // Every gripper box, sampled on its surface at five poses from pre-grasp
    // to grasp, stays out of the object (checked against the artifact's
    // distance grid, independently of the FCL pruning).
    for (double s = 0; s <= 1.0 + 1e-9; s += 0.25) {
      const Eigen::Isometry3d X_OG_s = g.X_OG * Eigen::Translation3d(0, 0, -s * a.gripper.pre_grasp_standoff);
      for (const GripperBox& box : a.gripper.CollisionBoxes(g.width + a.gripper.clearance)) {
        for (int i = -2; i <= 2; ++i)
          for (int j = -2; j <= 2; ++j)
            for (int face = 0; face < 6; ++face) {
              Eigen::Vector3d u = Eigen::Vector3d::Zero();
              const int axis = face / 2;
              u[axis] = face % 2 ? 1 : -1;
              u[(axis + 1) % 3] = i / 2.0;
              u[(axis + 2) % 3] = j / 2.0;
              const Eigen::Vector3d p_G = box.center_G + box.half_extents.cwiseProduct(u);
              ASSERT_GT(sdf.SignedDistance(X_OG_s * p_G), -tolerance) << e.name << " " << g.Key() << " at " << s;
            }
      }
    }
  }
}

TEST_P(ShippedModelTest, CompilesDeterministically) {
  const ShippedModel& e = GetParam();
  std::vector<unsigned char> compiled;
  std::string error;
  ASSERT_TRUE(schema::SerializeArtifact(CompileShipped(e), &compiled, &error)) << error;
  std::ifstream in(ShippedPath(e.name), std::ios::binary);
  const std::vector<unsigned char> shipped{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(compiled, shipped) << e.name << " compiled in this build differs from databases/" << e.name
                               << ".graspdb (not deterministic, or not refreshed: target refresh_databases)";
}

INSTANTIATE_TEST_SUITE_P(Models, ShippedModelTest, ::testing::ValuesIn(models::ShippedModels()),
                         [](const auto& info) { return info.param.name; });

TEST(CompileTest, CylindersScoreAboveSpheresAndTheCentreAboveTheEnds) {
  const Artifact& a = Shipped("dumbbell");
  double best_sphere = 0, centre = 0, end = 1;
  for (const Grasp& g : a.grasps) {
    if (g.kind == GraspKind::kSphere) best_sphere = std::max(best_sphere, g.score);
    if (g.kind == GraspKind::kCylinderSide) {
      if (std::abs(g.parameters.x()) < 1e-9)
        centre = std::max(centre, g.score);
      else
        end = std::min(end, g.score);
    }
  }
  EXPECT_GT(centre, end);
  EXPECT_GT(end, best_sphere);
}

TEST(CompileTest, ChangingTheSeedChangesSamplesButNotTheModel) {
  CompileOptions o;
  o.name = "box";
  o.seed = 99;
  CompileReport report;
  const Artifact a = CompileModel(SourcePath("models/objects/box.obj"), SourcePath(kGripper), o, &report);
  EXPECT_EQ(a.primitives.size(), 6u);
  EXPECT_EQ(a.symmetries.size(), 3u);
  EXPECT_EQ(a.Meta("param.seed"), "99");
  const Artifact& seed1 = Shipped("box");
  ASSERT_FALSE(a.surface.empty());
  EXPECT_NE(a.surface[0].position, seed1.surface[0].position) << "the seed did not reach the sampler";
  EXPECT_NE(a.Meta("inputs.sha256"), Shipped("box").Meta("inputs.sha256"));
}

TEST(CompileTest, MetaRecordsInputsNotTimes) {
  const Artifact& a = Shipped("pipe_tee");
  EXPECT_EQ(a.Meta("name"), "pipe_tee");
  EXPECT_EQ(a.Meta("algorithm_version"), std::to_string(kAlgorithmVersion));
  EXPECT_EQ(a.Meta("input.model.sha256"), Sha256OfFile(SourcePath("models/objects/pipe_tee.obj")));
  EXPECT_EQ(a.Meta("input.gripper.sha256"), Sha256OfFile(SourcePath(kGripper)));
  EXPECT_EQ(a.Meta("input.model.file"), "pipe_tee.obj");
  EXPECT_EQ(a.Meta("inputs.sha256").size(), 64u);
  for (const auto& [k, v] : a.meta) {
    EXPECT_EQ(k.find("time"), std::string::npos) << k;
    EXPECT_EQ(v.find(GRASPDB_SOURCE_DIR), std::string::npos) << k << " records a path of this machine";
  }
}

TEST(CompileTest, ObjectWiderThanTheGripperGetsNoGraspAndSaysSo) {
  const TriangleMesh ball = CheckMesh(testing::SphereMesh(0.06, 48, 96), "ball", {});
  CompileOptions o;
  o.name = "ball";
  CompileReport report;
  const Artifact a = CompileMesh(ball, LoadGripper(SourcePath(kGripper)), o, {}, &report);
  EXPECT_EQ(Count(a, PrimitiveType::kSphere), 1u);
  EXPECT_TRUE(a.grasps.empty());
  EXPECT_EQ(report.grasps.too_wide, report.grasps.sampled);
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_NE(report.warnings[0].find("wider than the gripper opening"), std::string::npos) << report.warnings[0];
  // A lone sphere is symmetric about every axis through its centre.
  EXPECT_EQ(a.symmetries.size(), 3u);
}

TEST(CompileTest, MeshWithoutPrimitivesIsRefused) {
  const TriangleMesh torus = CheckMesh(testing::TorusMesh(0.05, 0.02, 96, 48), "torus", {});
  CompileOptions o;
  o.name = "torus";
  CompileReport report;
  try {
    CompileMesh(torus, LoadGripper(SourcePath(kGripper)), o, {}, &report);
    FAIL() << "a torus compiled";
  } catch (const CompileError& e) {
    EXPECT_NE(std::string(e.what()).find("torus: no primitive found"), std::string::npos) << e.what();
  }
}

TEST(CompileTest, InvalidOptionsAreRefused) {
  CompileOptions o;
  o.samples = 10;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("samples"), std::string::npos);
}

// A grasp's key names its tilt to 0.1 degree, so two tilts that round alike
// would give two grasps one key; a tilt of almost 0 repeats the untilted one.
TEST(CompileTest, EndTiltsMustBeDistinctAndAwayFromZero) {
  std::string error;
  CompileOptions o;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  o.grasps.end_tilts = {M_PI / 6, M_PI / 6 + 1e-4};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("end grasp tilts must be distinct"), std::string::npos) << error;
  o.grasps.end_tilts = {1e-4};
  EXPECT_FALSE(o.IsValid(&error));
  o.grasps.end_tilts = {-M_PI / 6, M_PI / 6};
  EXPECT_TRUE(o.IsValid(&error)) << error;
}

#ifdef GRASPDB_HAVE_SHARED_DATA
TEST(CompileTest, RealScannedCanBodyIsOneCylinder) {
  // YCB 002 master chef can (../shared/data, metres): body radius about 51 mm.
  CompileOptions o;
  o.name = "ycb_master_chef_can";
  o.mesh_kind = MeshKind::kScan;
  CompileReport report;
  const Artifact a =
      CompileModel(std::string(GRASPDB_SHARED_DATA) + "/models/ycb/002_master_chef_can/textured_simple_reoriented.obj",
                   SourcePath(kGripper), o, &report);
  size_t bodies = 0;
  for (const Primitive& p : a.primitives)
    if (p.type == PrimitiveType::kCylinder && p.half_length > 0.04) {
      ++bodies;
      EXPECT_NEAR(p.radius, 0.051, 0.002);
      EXPECT_LE(AxisErrorDeg(p.direction, Eigen::Vector3d::UnitZ()), 1.0);
    }
  EXPECT_EQ(bodies, 1u);
  // As an exact CAD model the same scan explains too little of its surface.
  o.mesh_kind = MeshKind::kCad;
  EXPECT_THROW(
      CompileModel(std::string(GRASPDB_SHARED_DATA) + "/models/ycb/002_master_chef_can/textured_simple_reoriented.obj",
                   SourcePath(kGripper), o, &report),
      CompileError);
  // 102 mm across: wider than the 85 mm gripper, so no grasp, said plainly.
  EXPECT_TRUE(a.grasps.empty());
}
#endif

}  // namespace
}  // namespace graspdb::compiler
