// Triangle meshes of object models: import through assimp (STL, OBJ, PLY and
// whatever else assimp reads), scaling to metres, and the checks that make a
// mesh usable as a solid object model.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspdb::compiler {

// A closed, outward-oriented triangle mesh in the object frame O (metres).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;  // counter-clockwise seen from outside

  double SurfaceArea() const;
  Eigen::Vector3d FaceNormal(size_t f) const;  // unit, outward
  double FaceArea(size_t f) const;
  Eigen::AlignedBox3d Bounds() const;
  // The centroid of the enclosed solid: its centre of mass at uniform
  // density (CGAL's Polygon_mesh_processing::centroid).
  Eigen::Vector3d Centroid() const;
};

struct MeshLoadOptions {
  // Multiplies the file's coordinates to give metres (0.001 for millimetres).
  double scale = 1.0;
  // Sanity range of the scaled model's bounding-box diagonal (m): outside it
  // the units are almost surely wrong.
  double min_extent = 0.005;
  double max_extent = 2.0;
};

// Length unit names accepted for --units: m, cm, mm, in. Returns false for others.
bool UnitScale(const std::string& unit, double* metres_per_unit);

// Loads, scales, welds identical vertices, drops zero-area faces, and checks
// that the mesh is a closed 2-manifold that encloses a volume; orients it
// outward. Throws CompileError with one line naming `path` and the problem.
TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options);

// The convex hull of every vertex of a mesh file, each coordinate multiplied
// by `scale`'s (a URDF <mesh scale>): CGAL's convex_hull_3, triangles
// outward. For a robot link's collision geometry, where a hull (a superset
// of the link) is the safe simplification; the mesh need not be closed.
// Throws CompileError naming `path`.
TriangleMesh LoadConvexHull(const std::string& path, const Eigen::Vector3d& scale);

// The same checks and orientation on a mesh built in memory; `name` is used
// in error messages.
TriangleMesh CheckMesh(TriangleMesh mesh, const std::string& name, const MeshLoadOptions& options);

// Writes a mesh as binary STL (atomically), for the model generator and tests.
void WriteStl(const TriangleMesh& mesh, const std::string& path);

}  // namespace graspdb::compiler
