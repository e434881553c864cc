// Procedural meshes for compiler tests.
#include "test_meshes.h"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace graspdb::testing {

compiler::TriangleMesh BoxMesh(const Eigen::Vector3d& h) {
  compiler::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.faces.emplace_back(t[0], t[1], t[2]);
  return m;
}

compiler::TriangleMesh TorusMesh(double R, double r, int nu, int nv) {
  compiler::TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      m.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                              r * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((i % nu) * nv) + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.faces.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.faces.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return m;
}

compiler::TriangleMesh SphereMesh(double radius, int rings, int segments) {
  compiler::TriangleMesh m;
  m.vertices.emplace_back(0, 0, radius);
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double t = M_PI * i / rings, p = 2 * M_PI * j / segments;
      m.vertices.emplace_back(radius * std::sin(t) * std::cos(p), radius * std::sin(t) * std::sin(p),
                              radius * std::cos(t));
    }
  m.vertices.emplace_back(0, 0, -radius);
  const int south = int(m.vertices.size()) - 1;
  auto id = [&](int ring, int seg) { return 1 + (ring - 1) * segments + (seg % segments); };
  for (int j = 0; j < segments; ++j) m.faces.emplace_back(0, id(1, j), id(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.faces.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.faces.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  for (int j = 0; j < segments; ++j) m.faces.emplace_back(south, id(rings - 1, j + 1), id(rings - 1, j));
  return m;
}

namespace {
std::string FreshDir() {
  std::string pattern = "/tmp/graspdb_compiler_test.XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}
}  // namespace

std::string WriteTempStl(const compiler::TriangleMesh& mesh, const std::string& name) {
  const std::string path = FreshDir() + "/" + name;
  compiler::WriteStl(mesh, path);
  return path;
}

std::string WriteTempText(const std::string& text, const std::string& name) {
  const std::string path = FreshDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string SourcePath(const std::string& relative) { return std::string(GRASPDB_SOURCE_DIR) + "/" + relative; }

}  // namespace graspdb::testing
