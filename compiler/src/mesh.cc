// Mesh import (assimp) and solid-model checks (CGAL Polygon Mesh Processing).
#include "graspdb/compiler/mesh.h"

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "graspdb/compiler/error.h"
#include "graspdb/schema/file_io.h"

namespace graspdb::compiler {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

std::string Num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

struct PositionHash {
  size_t operator()(const Eigen::Vector3d& v) const {
    size_t h = 0;
    for (int i = 0; i < 3; ++i) {
      uint64_t bits;
      const double d = v[i] == 0.0 ? 0.0 : v[i];  // -0 and +0 weld
      std::memcpy(&bits, &d, 8);
      h = h * 1000003u ^ std::hash<uint64_t>()(bits);
    }
    return h;
  }
};

// Welds exactly equal positions and drops faces that collapse or have no area.
TriangleMesh Weld(const std::vector<Eigen::Vector3d>& positions, const std::vector<Eigen::Vector3i>& faces) {
  TriangleMesh mesh;
  std::unordered_map<Eigen::Vector3d, int, PositionHash> index;
  std::vector<int> remap(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    const auto [it, inserted] = index.emplace(positions[i], int(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(positions[i]);
    remap[i] = it->second;
  }
  for (const Eigen::Vector3i& f : faces) {
    const Eigen::Vector3i g(remap[size_t(f[0])], remap[size_t(f[1])], remap[size_t(f[2])]);
    if (g[0] == g[1] || g[1] == g[2] || g[0] == g[2]) continue;
    const Eigen::Vector3d& a = mesh.vertices[size_t(g[0])];
    if ((mesh.vertices[size_t(g[1])] - a).cross(mesh.vertices[size_t(g[2])] - a).norm() == 0.0) continue;
    mesh.faces.push_back(g);
  }
  return mesh;
}

}  // namespace

double TriangleMesh::FaceArea(size_t f) const {
  const Eigen::Vector3i& t = faces[f];
  const Eigen::Vector3d& a = vertices[size_t(t[0])];
  return 0.5 * (vertices[size_t(t[1])] - a).cross(vertices[size_t(t[2])] - a).norm();
}

Eigen::Vector3d TriangleMesh::FaceNormal(size_t f) const {
  const Eigen::Vector3i& t = faces[f];
  const Eigen::Vector3d& a = vertices[size_t(t[0])];
  return (vertices[size_t(t[1])] - a).cross(vertices[size_t(t[2])] - a).normalized();
}

double TriangleMesh::SurfaceArea() const {
  double area = 0.0;
  for (size_t f = 0; f < faces.size(); ++f) area += FaceArea(f);
  return area;
}

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

Eigen::Vector3d TriangleMesh::Centroid() const {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> index;
  index.reserve(vertices.size());
  for (const Eigen::Vector3d& v : vertices) index.push_back(sm.add_vertex(Kernel::Point_3(v.x(), v.y(), v.z())));
  for (const Eigen::Vector3i& f : faces) sm.add_face(index[size_t(f[0])], index[size_t(f[1])], index[size_t(f[2])]);
  const Kernel::Point_3 c = PMP::centroid(sm);
  return Eigen::Vector3d(c.x(), c.y(), c.z());
}

bool UnitScale(const std::string& unit, double* metres_per_unit) {
  static const std::map<std::string, double> kUnits = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}};
  const auto it = kUnits.find(unit);
  if (it == kUnits.end()) return false;
  *metres_per_unit = it->second;
  return true;
}

TriangleMesh CheckMesh(TriangleMesh mesh, const std::string& name, const MeshLoadOptions& options) {
  if (mesh.faces.empty()) throw CompileError(name + ": the mesh has no triangles with area");
  const Eigen::AlignedBox3d box = mesh.Bounds();
  const double diagonal = box.diagonal().norm();
  if (!std::isfinite(diagonal)) throw CompileError(name + ": the mesh has non-finite vertex coordinates");
  if (diagonal > options.max_extent)
    throw CompileError(name + ": the model is " + Num(diagonal) + " m across (bounding-box diagonal), more than " +
                       Num(options.max_extent) +
                       " m: wrong units? Pass --units mm (or --scale) for a model drawn in millimetres");
  if (diagonal < options.min_extent)
    throw CompileError(name + ": the model is " + Num(diagonal) + " m across, less than " + Num(options.min_extent) +
                       " m: wrong units? Check --units / --scale");

  // Edge use counts: each edge of a closed 2-manifold belongs to exactly two faces.
  std::map<std::pair<int, int>, int> edge_use;
  for (const Eigen::Vector3i& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      ++edge_use[{std::min(a, b), std::max(a, b)}];
    }
  size_t boundary = 0, non_manifold = 0;
  for (const auto& [edge, count] : edge_use) {
    if (count == 1) ++boundary;
    if (count > 2) ++non_manifold;
  }
  if (non_manifold > 0)
    throw CompileError(name + ": non-manifold mesh: " + std::to_string(non_manifold) +
                       " edge(s) shared by more than two faces (a solid's surface has exactly two per edge)");
  if (boundary > 0)
    throw CompileError(name + ": the mesh is not closed: " + std::to_string(boundary) +
                       " edge(s) border a single face (objects must be closed solids)");

  std::vector<Kernel::Point_3> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) polygons.push_back({size_t(f[0]), size_t(f[1]), size_t(f[2])});
  // Consistent orientation; fails on non-manifold vertices (two sheets touching at a point).
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    const size_t before = points.size();
    const bool oriented = PMP::orient_polygon_soup(points, polygons);
    if (!oriented || points.size() != before)
      throw CompileError(
          name + ": non-manifold mesh: " + std::to_string(points.size() - before) +
          " vertices join surface sheets that only touch at a point, or faces cannot be oriented consistently");
  }
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  if (!CGAL::is_closed(sm)) throw CompileError(name + ": the mesh is not closed after orientation");
  const double volume = PMP::volume(sm);
  if (!(std::abs(volume) > 1e-12 * std::pow(diagonal, 3) && std::abs(volume) > 1e-15))
    throw CompileError(name + ": degenerate mesh: it encloses no volume (" + Num(volume) + " m^3); is it flat?");
  if (!PMP::is_outward_oriented(sm)) PMP::reverse_face_orientations(sm);

  TriangleMesh out;
  out.vertices.reserve(sm.number_of_vertices());
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    Eigen::Vector3i t;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = int(v.idx());
    out.faces.push_back(t);
  }
  return out;
}

namespace {

// The triangles of a mesh file (assimp, every mesh of the file in one frame),
// each coordinate multiplied by `scale`'s. Throws CompileError naming `path`.
void ImportTriangles(const std::string& path, const Eigen::Vector3d& scale, std::vector<Eigen::Vector3d>* positions,
                     std::vector<Eigen::Vector3i>* faces) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw CompileError(path + ": cannot open: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw CompileError(path + ": not a regular file");
  if (st.st_size == 0) throw CompileError(path + ": empty file (0 bytes)");
  if (!((scale.array() > 0).all() && scale.allFinite()))
    throw CompileError(path + ": scale must be positive numbers, got " + Num(scale.minCoeff()));

  Assimp::Importer importer;
  // Only positions matter; dropping everything else lets JoinIdenticalVertices
  // weld vertices that differ only in normals or texture coordinates.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                          aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                                          aiComponent_TEXTURES | aiComponent_LIGHTS |
                                                          aiComponent_CAMERAS | aiComponent_MATERIALS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) throw CompileError(path + ": cannot read the mesh: " + importer.GetErrorString());

  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const int base = int(positions->size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      positions->push_back(Eigen::Vector3d(double(p.x), double(p.y), double(p.z)).cwiseProduct(scale));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      faces->emplace_back(base + int(face.mIndices[0]), base + int(face.mIndices[1]), base + int(face.mIndices[2]));
    }
  }
  if (faces->empty()) throw CompileError(path + ": the file holds no triangles");
}

}  // namespace

TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options) {
  if (!(options.scale > 0 && std::isfinite(options.scale)))
    throw CompileError(path + ": scale must be a positive number, got " + Num(options.scale));
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3i> faces;
  ImportTriangles(path, Eigen::Vector3d::Constant(options.scale), &positions, &faces);
  return CheckMesh(Weld(positions, faces), path, options);
}

TriangleMesh LoadConvexHull(const std::string& path, const Eigen::Vector3d& scale) {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3i> faces;
  ImportTriangles(path, scale, &positions, &faces);
  std::vector<Kernel::Point_3> points;
  points.reserve(positions.size());
  for (const Eigen::Vector3d& p : positions) points.emplace_back(p.x(), p.y(), p.z());
  SurfaceMesh hull;
  CGAL::convex_hull_3(points.begin(), points.end(), hull);
  if (hull.number_of_faces() < 4) throw CompileError(path + ": the mesh is flat (its convex hull has no volume)");
  TriangleMesh out;
  std::map<SurfaceMesh::Vertex_index, int> index;
  for (const SurfaceMesh::Vertex_index v : hull.vertices()) {
    index[v] = int(out.vertices.size());
    const Kernel::Point_3& p = hull.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (const SurfaceMesh::Face_index f : hull.faces()) {
    Eigen::Vector3i tri;
    int k = 0;
    for (const SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      if (k < 3) tri[k] = index[v];
      ++k;
    }
    if (k == 3) out.faces.push_back(tri);
  }
  return out;
}

void WriteStl(const TriangleMesh& mesh, const std::string& path) {
  std::string bytes(80, '\0');
  const char header[] = "graspdb binary STL, metres";
  std::memcpy(bytes.data(), header, sizeof header - 1);
  const uint32_t n = uint32_t(mesh.faces.size());
  bytes.append(reinterpret_cast<const char*>(&n), 4);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    float rec[12];
    const Eigen::Vector3d nrm = mesh.FaceNormal(f);
    for (int i = 0; i < 3; ++i) rec[i] = float(nrm[i]);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) rec[3 + 3 * k + i] = float(mesh.vertices[size_t(mesh.faces[f][k])][i]);
    bytes.append(reinterpret_cast<const char*>(rec), sizeof rec);
    bytes.append(2, '\0');
  }
  std::string error;
  if (!schema::WriteFileAtomically(path, bytes, &error)) throw CompileError(error);
}

}  // namespace graspdb::compiler
