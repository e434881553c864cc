// Hand-made artifacts for the format tests.
#include "test_artifacts.h"

#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

#include "graspdb/schema/checksum.h"
#include "graspdb/schema/writer.h"

namespace graspdb::testing {

Artifact MakeMinimalArtifact() {
  Artifact a;
  a.meta = {{"algorithm_version", "1"}, {"gripper.name", "test_gripper"}, {"name", "test_object"}};
  Gripper& g = a.gripper;
  g.name = "test_gripper";
  g.max_opening = 0.085;
  g.clearance = 0.01;
  g.pre_grasp_standoff = 0.1;
  g.finger_size = Eigen::Vector3d(0.02, 0.01, 0.05);
  g.pad_length = 0.03;
  g.palm_size = Eigen::Vector3d(0.07, 0.12, 0.08);
  g.X_FG.translation() = Eigen::Vector3d(0, 0, 0.13);

  // Both along z of O, with x as the reference direction.
  auto along_z = [](PrimitiveType type, double z) {
    Primitive p;
    p.type = type;
    p.position = Eigen::Vector3d(0, 0, z);
    p.direction = Eigen::Vector3d::UnitZ();
    p.reference = Eigen::Vector3d::UnitX();
    return p;
  };
  Primitive plane = along_z(PrimitiveType::kPlane, 0.05);
  plane.area = 0.0016;
  plane.polygon = {{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}};
  Primitive cylinder = along_z(PrimitiveType::kCylinder, 0.025);
  cylinder.radius = 0.02;
  cylinder.half_length = 0.025;
  cylinder.area = 2 * M_PI * 0.02 * 0.05;
  cylinder.fit_rms = 1e-6;
  a.primitives = {plane, cylinder};

  PrimitiveEdge e;
  e.a = 0;
  e.b = 1;
  e.position_b = 0.025;
  e.gap = 0.0002;
  a.edges = {e};

  Symmetry s;
  s.kind = SymmetryKind::kContinuousRotation;
  s.axis = Eigen::Vector3d::UnitZ();
  s.residual = 2e-6;
  a.symmetries = {s};

  for (int k = 0; k < 2; ++k) {
    Grasp gr;
    gr.kind = GraspKind::kCylinderSide;
    gr.primitive = 1;
    gr.parameters = Eigen::Vector3d(0.0, k * M_PI / 2, 0);
    gr.X_OG.linear() = Eigen::AngleAxisd(k * M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                       Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    gr.X_OG.translation() = Eigen::Vector3d(0, 0, 0.025);
    gr.X_OPre = gr.X_OG * Eigen::Translation3d(0, 0, -0.1);
    gr.width = 0.04;
    gr.score = 0.9 - 0.1 * k;
    a.grasps.push_back(gr);
  }
  for (int k = 0; k < 4; ++k) {
    SurfaceSample x;
    const double phi = k * M_PI / 2;
    x.position = Eigen::Vector3f(float(0.02 * std::cos(phi)), float(0.02 * std::sin(phi)), 0.025f);
    x.normal = Eigen::Vector3f(float(std::cos(phi)), float(std::sin(phi)), 0.0f);
    a.surface.push_back(x);
  }
  a.distance_grid.origin = Eigen::Vector3d(-0.03, -0.03, -0.01);
  a.distance_grid.voxel = 0.03;
  a.distance_grid.dims = Eigen::Vector3i(3, 2, 2);
  a.distance_grid.values = {0.02f, -0.01f, 0.02f, 0.03f, 0.0f, 0.03f, 0.02f, -0.015f, 0.02f, 0.03f, 0.01f, 0.03f};
  return a;
}

std::vector<unsigned char> Serialize(const Artifact& artifact) {
  std::vector<unsigned char> bytes;
  std::string error;
  if (!schema::SerializeArtifact(artifact, &bytes, &error)) throw std::runtime_error(error);
  return bytes;
}

std::vector<SectionEntry> Directory(const std::vector<unsigned char>& bytes) {
  std::vector<SectionEntry> dir;
  const uint32_t count = Get<uint32_t>(bytes, kOffSectionCount);
  for (uint32_t i = 0; i < count; ++i) {
    const size_t e = kHeaderSize + i * kEntrySize;
    SectionEntry s;
    s.tag.assign(reinterpret_cast<const char*>(bytes.data() + e), 4);
    s.offset = Get<uint64_t>(bytes, e + 8);
    s.size = Get<uint64_t>(bytes, e + 16);
    s.record_size = Get<uint32_t>(bytes, e + 24);
    s.record_count = Get<uint32_t>(bytes, e + 28);
    dir.push_back(s);
  }
  return dir;
}

const SectionEntry* Find(const std::vector<SectionEntry>& dir, const std::string& tag) {
  for (const SectionEntry& s : dir)
    if (s.tag == tag) return &s;
  return nullptr;
}

void Reseal(std::vector<unsigned char>* bytes) {
  const auto dir = Directory(*bytes);
  for (size_t i = 0; i < dir.size(); ++i)
    Put<uint32_t>(bytes, kHeaderSize + i * kEntrySize + 4, schema::Crc32c(bytes->data() + dir[i].offset, dir[i].size));
  Put<uint32_t>(bytes, 36, schema::Crc32c(bytes->data() + kHeaderSize, dir.size() * kEntrySize));
  Put<uint32_t>(bytes, 40, schema::Crc32c(bytes->data(), 40));
}

std::string TempDir() {
  std::string pattern =
      (std::getenv("TMPDIR") ? std::string(std::getenv("TMPDIR")) : std::string("/tmp")) + "/graspdb_test.XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

}  // namespace graspdb::testing
