// Procedural meshes for compiler tests, good and broken.
#pragma once

#include <string>

#include "graspdb/compiler/mesh.h"

namespace graspdb::testing {

compiler::TriangleMesh BoxMesh(const Eigen::Vector3d& half_extents);
// A torus: no plane, cylinder or sphere anywhere.
compiler::TriangleMesh TorusMesh(double major, double minor, int n_major, int n_minor);
// A UV sphere.
compiler::TriangleMesh SphereMesh(double radius, int rings, int segments);

// Writes `mesh` as binary STL into a fresh temporary directory and returns its path.
std::string WriteTempStl(const compiler::TriangleMesh& mesh, const std::string& name);
std::string WriteTempText(const std::string& text, const std::string& name);

std::string SourcePath(const std::string& relative);  // inside the repository

}  // namespace graspdb::testing
