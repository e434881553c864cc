// Mesh import and the solid-model checks, including every kind of bad mesh.
#include <gtest/gtest.h>

#include "graspdb/compiler/error.h"
#include "graspdb/compiler/mesh.h"
#include "test_meshes.h"

namespace graspdb::compiler {
namespace {

using testing::SourcePath;

// The one-line error of loading `path`, or "" if it loaded.
std::string LoadError(const std::string& path, MeshLoadOptions o = {}) {
  try {
    LoadMesh(path, o);
  } catch (const CompileError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshTest, ReadsStlObjAndPly) {
  for (const char* f :
       {"models/objects/dumbbell.stl", "models/objects/pipe_tee.obj", "models/objects/pipe_elbow.ply"}) {
    const TriangleMesh m = LoadMesh(SourcePath(f), {});
    EXPECT_GT(m.faces.size(), 1000u) << f;
    EXPECT_GT(m.SurfaceArea(), 0.01) << f;
  }
}

// The solid's centroid, against closed forms: a shifted box's centre, and
// the pipe tee's (main pipe r = 20 mm along x, 150 mm; the branch along +y
// to 75 mm from the axis). The branch beyond the main pipe has volume
// pi r^2 (0.075 - 8r/(3 pi)) and its centroid at y = 0.0459 m, so the tee's
// lies at y = 0.0128 m.
TEST(MeshTest, TheCentroidIsTheSolidsCentreOfMass) {
  TriangleMesh box = testing::BoxMesh(Eigen::Vector3d(0.03, 0.02, 0.06));
  for (Eigen::Vector3d& v : box.vertices) v += Eigen::Vector3d(0.1, -0.2, 0.3);
  EXPECT_LT((box.Centroid() - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 1e-9);
  const Eigen::Vector3d tee = LoadMesh(SourcePath("models/objects/pipe_tee.obj"), {}).Centroid();
  EXPECT_NEAR(tee.x(), 0.0, 1e-4);
  EXPECT_NEAR(tee.y(), 0.0128, 3e-4);
  EXPECT_NEAR(tee.z(), 0.0, 1e-4);
}

TEST(MeshTest, MillimetreMeshNeedsItsUnits) {
  const std::string can = SourcePath("models/objects/can_mm.stl");
  const std::string error = LoadError(can);
  EXPECT_NE(error.find("wrong units?"), std::string::npos) << error;
  EXPECT_NE(error.find("--units mm"), std::string::npos) << error;
  MeshLoadOptions mm;
  ASSERT_TRUE(UnitScale("mm", &mm.scale));
  const TriangleMesh m = LoadMesh(can, mm);
  const Eigen::Vector3d size = m.Bounds().sizes();
  EXPECT_NEAR(size.z(), 0.1, 1e-6);
  EXPECT_NEAR(size.x(), 0.07, 1e-6);
}

TEST(MeshTest, OrientsInsideOutMeshesOutward) {
  TriangleMesh box = testing::BoxMesh({0.02, 0.03, 0.04});
  for (auto& f : box.faces) std::swap(f[1], f[2]);
  const TriangleMesh m = CheckMesh(box, "box", {});
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const Eigen::Vector3i& t = m.faces[f];
    const Eigen::Vector3d centre = (m.vertices[size_t(t[0])] + m.vertices[size_t(t[1])] + m.vertices[size_t(t[2])]) / 3;
    EXPECT_GT(m.FaceNormal(f).dot(centre), 0) << "face " << f << " points inward";
  }
}

TEST(MeshTest, MissingFile) {
  const std::string e = LoadError("/nonexistent/model.stl");
  EXPECT_NE(e.find("/nonexistent/model.stl: cannot open"), std::string::npos) << e;
}

TEST(MeshTest, EmptyFile) {
  const std::string path = testing::WriteTempText("", "empty.stl");
  EXPECT_NE(LoadError(path).find("empty file"), std::string::npos);
}

TEST(MeshTest, GarbageFile) {
  const std::string path = testing::WriteTempText("this is not a mesh at all\n", "garbage.obj");
  const std::string e = LoadError(path);
  EXPECT_FALSE(e.empty());
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_EQ(e.rfind(path, 0), 0u) << "the message must start with the file: " << e;
}

TEST(MeshTest, OpenMeshIsRefused) {
  TriangleMesh box = testing::BoxMesh({0.02, 0.02, 0.02});
  box.faces.pop_back();
  const std::string e = LoadError(testing::WriteTempStl(box, "open.stl"));
  EXPECT_NE(e.find("not closed"), std::string::npos) << e;
}

TEST(MeshTest, NonManifoldMeshIsRefused) {
  // Two boxes sharing one edge: that edge has four faces.
  TriangleMesh a = testing::BoxMesh({0.02, 0.02, 0.02});
  TriangleMesh b = a;
  const int base = int(a.vertices.size());
  for (auto& v : b.vertices) a.vertices.push_back(v + Eigen::Vector3d(0.04, 0.04, 0));
  for (auto f : b.faces) a.faces.emplace_back(f[0] + base, f[1] + base, f[2] + base);
  const std::string e = LoadError(testing::WriteTempStl(a, "bowtie.stl"));
  EXPECT_NE(e.find("non-manifold"), std::string::npos) << e;
}

TEST(MeshTest, FlatMeshIsDegenerate) {
  // A closed, manifold tetrahedron whose four corners lie in one plane.
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {0.05, 0, 0}, {0, 0.05, 0}, {0.02, 0.02, 0}};
  flat.faces = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}};
  try {
    CheckMesh(flat, "flat", {});
    FAIL() << "a flat mesh was accepted";
  } catch (const CompileError& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate mesh: it encloses no volume"), std::string::npos) << e.what();
  }
}

TEST(MeshTest, MeshWithNoTrianglesIsRefused) {
  const std::string path = testing::WriteTempText("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "points.obj");
  EXPECT_FALSE(LoadError(path).empty());
}

TEST(MeshTest, HundredMetreModelHintsAtUnits) {
  const std::string e = LoadError(testing::WriteTempStl(testing::BoxMesh({50, 50, 50}), "huge.stl"));
  EXPECT_NE(e.find("173.2 m across"), std::string::npos) << e;
  EXPECT_NE(e.find("wrong units?"), std::string::npos) << e;
}

TEST(MeshTest, ScaleMustBePositive) {
  MeshLoadOptions o;
  o.scale = -1;
  EXPECT_NE(LoadError(SourcePath("models/objects/box.obj"), o).find("scale"), std::string::npos);
}

#ifdef GRASPDB_HAVE_SHARED_DATA
TEST(MeshTest, RealScanWithNonManifoldEdgesIsRefused) {
  // YCB mustard bottle (../shared/data): edges shared by four faces.
  const std::string path =
      std::string(GRASPDB_SHARED_DATA) + "/models/ycb/006_mustard_bottle/006_mustard_bottle_textured.obj";
  const std::string e = LoadError(path);
  EXPECT_NE(e.find("non-manifold mesh: 1 edge(s) shared by more than two faces"), std::string::npos) << e;
}
#endif

}  // namespace
}  // namespace graspdb::compiler
