// An object as the simulator uses it: the mesh it renders, and the collision
// shapes physics uses — the model's own primitives where they reproduce the
// mesh, its convex hull otherwise.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspdb/compiler/mesh.h"
#include "graspdb/compiler/mesh_query.h"
#include "graspdb/schema/types.h"

namespace graspdb::sim {

// The simulator's one exception type; the message is one line naming the
// offending input.
class SimError : public std::runtime_error {
 public:
  explicit SimError(const std::string& m) : std::runtime_error(m) {}
};

struct CollisionShape {
  enum class Type { kSphere, kCylinder, kConvexHull };
  Type type = Type::kSphere;
  Eigen::Isometry3d X_OS = Eigen::Isometry3d::Identity();  // cylinder axis along z of S
  double radius = 0.0;
  double half_length = 0.0;
};

struct ObjectModel {
  std::string name;             // the artifact's meta.name: shipped name, or the mesh file's stem
  compiler::TriangleMesh mesh;  // in O, metres
  std::vector<CollisionShape> shapes;
  // True when the shapes reproduce the mesh (within 0.5 mm at 99 % of the
  // surface samples); false when they are the convex hull of a mesh that is
  // not convex (sound: objects never overlap the mesh, but may rest on its hull).
  bool exact_shapes = false;
  double volume = 0.0;                                 // enclosed by the mesh (m^3)
  double bounding_radius = 0.0;                        // of the mesh about its bounding-box centre (m)
  Eigen::Vector3d center_O = Eigen::Vector3d::Zero();  // the bounding-box centre
  std::vector<SurfaceSample> surface;                  // evenly spread, for interpenetration checks
  std::shared_ptr<const compiler::MeshQuery> query;    // exact distances to the mesh

  // Signed distance of p_O to the mesh surface (negative inside).
  double SignedDistance(const Eigen::Vector3d& p_O) const;
};

// Resolves `spec`: the name of a model in the catalogue, or a path to a
// mesh file (scaled by `scale` to metres). The model's primitives come from
// the compiler, as in its artifact. Throws SimError.
std::shared_ptr<const ObjectModel> LoadObjectModel(const std::string& spec, double scale,
                                                   const std::string& catalog_path);

// The same for a mesh already in memory.
std::shared_ptr<const ObjectModel> MakeObjectModel(const std::string& name, compiler::TriangleMesh mesh);

// Loaded models by (spec, scale), so experiments that create many scenes
// load (and compile) each model once. Owned by the caller; not thread-safe.
class ModelLibrary {
 public:
  explicit ModelLibrary(std::string catalog_path) : catalog_(std::move(catalog_path)) {}
  std::shared_ptr<const ObjectModel> Get(const std::string& spec, double scale);
  const std::string& catalog() const { return catalog_; }

 private:
  std::string catalog_;
  std::vector<std::pair<std::pair<std::string, double>, std::shared_ptr<const ObjectModel>>> loaded_;
};

}  // namespace graspdb::sim
