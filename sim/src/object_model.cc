// Object models for simulation: the render mesh and collision shapes.
#include "graspdb/sim/object_model.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>

#include "graspdb/compiler/catalog.h"
#include "graspdb/compiler/compile.h"
#include "graspdb/compiler/error.h"
#include "graspdb/compiler/gripper_file.h"
#include "graspdb/compiler/surface_sampling.h"

namespace graspdb::sim {
namespace {

double ShapeSignedDistance(const CollisionShape& s, const Eigen::Vector3d& p_O) {
  const Eigen::Vector3d p = s.X_OS.inverse() * p_O;
  switch (s.type) {
    case CollisionShape::Type::kSphere:
      return p.norm() - s.radius;
    case CollisionShape::Type::kCylinder: {
      const Eigen::Vector2d d(Eigen::Vector2d(p.x(), p.y()).norm() - s.radius, std::abs(p.z()) - s.half_length);
      return std::min(std::max(d.x(), d.y()), 0.0) + d.cwiseMax(0.0).norm();
    }
    case CollisionShape::Type::kConvexHull:
      return 0.0;
  }
  return 0.0;
}

// Cylinders and spheres of the compiled model, if their union reproduces
// the mesh; empty otherwise.
std::vector<CollisionShape> PrimitiveShapes(const std::vector<Primitive>& primitives,
                                            const std::vector<SurfaceSample>& surface) {
  std::vector<CollisionShape> shapes;
  for (const Primitive& p : primitives) {
    CollisionShape s;
    if (p.type == PrimitiveType::kSphere) {
      s.type = CollisionShape::Type::kSphere;
      s.X_OS.translation() = p.position;
      s.radius = p.radius;
    } else if (p.type == PrimitiveType::kCylinder) {
      s.type = CollisionShape::Type::kCylinder;
      s.X_OS.translation() = p.position;
      s.X_OS.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p.direction).toRotationMatrix();
      s.radius = p.radius;
      s.half_length = p.half_length;
    } else {
      continue;  // planes: a cap of a cylinder, or a face of a polyhedron (hull)
    }
    shapes.push_back(s);
  }
  if (shapes.empty()) return shapes;
  // The union's surface must pass through the mesh's surface.
  size_t close = 0;
  for (const SurfaceSample& x : surface) {
    double d = INFINITY;
    for (const CollisionShape& s : shapes) d = std::min(d, ShapeSignedDistance(s, x.position.cast<double>()));
    if (std::abs(d) <= 5e-4) ++close;
  }
  if (double(close) < 0.99 * double(surface.size())) shapes.clear();
  return shapes;
}

// Every vertex on the inner side of every face's plane (checked only for
// small meshes: polyhedra; a large mesh is treated as not convex).
bool IsConvex(const compiler::TriangleMesh& m) {
  if (m.faces.size() > 4000) return false;
  const double tol = 1e-6 * (1.0 + m.Bounds().diagonal().norm());
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const Eigen::Vector3d n = m.FaceNormal(f);
    const Eigen::Vector3d& a = m.vertices[size_t(m.faces[f][0])];
    for (const auto& v : m.vertices)
      if ((v - a).dot(n) > tol) return false;
  }
  return true;
}

double MeshVolume(const compiler::TriangleMesh& m) {
  double v = 0.0;
  for (const auto& f : m.faces)
    v += m.vertices[size_t(f[0])].dot(m.vertices[size_t(f[1])].cross(m.vertices[size_t(f[2])])) / 6.0;
  return std::abs(v);
}

}  // namespace

double ObjectModel::SignedDistance(const Eigen::Vector3d& p_O) const {
  const double d = query->Distance(p_O);
  return query->Inside(p_O) ? -d : d;
}

std::shared_ptr<const ObjectModel> MakeObjectModel(const std::string& name, compiler::TriangleMesh mesh) {
  auto m = std::make_shared<ObjectModel>();
  m->name = name;
  m->mesh = std::move(mesh);
  m->volume = MeshVolume(m->mesh);
  const Eigen::AlignedBox3d box = m->mesh.Bounds();
  m->center_O = box.center();
  for (const auto& v : m->mesh.vertices) m->bounding_radius = std::max(m->bounding_radius, (v - m->center_O).norm());
  const primitives::OrientedPoints dense = compiler::SampleSurface(m->mesh, 20000, 1);
  m->surface = compiler::EvenSubset(dense, m->mesh.SurfaceArea(), 2048);
  m->query = std::make_shared<compiler::MeshQuery>(m->mesh);

  // The model's primitives, exactly as its artifact would hold them.
  std::vector<Primitive> primitives;
  try {
    compiler::CompileOptions o;
    o.name = name;
    compiler::CompileReport report;
    primitives = compiler::DetectModelPrimitives(m->mesh, o, &report).primitives;
  } catch (const compiler::CompileError&) {
    // Not made of primitives: the convex hull below.
  }
  m->shapes = PrimitiveShapes(primitives, m->surface);
  m->exact_shapes = !m->shapes.empty();
  if (m->shapes.empty()) {
    CollisionShape hull;
    hull.type = CollisionShape::Type::kConvexHull;
    m->shapes.push_back(hull);
    // A convex polyhedron (a box) is its own hull.
    const bool all_planes =
        !primitives.empty() && std::all_of(primitives.begin(), primitives.end(),
                                           [](const Primitive& p) { return p.type == PrimitiveType::kPlane; });
    m->exact_shapes = all_planes && IsConvex(m->mesh);
  }
  return m;
}

std::shared_ptr<const ObjectModel> ModelLibrary::Get(const std::string& spec, double scale) {
  for (const auto& [key, model] : loaded_)
    if (key.first == spec && key.second == scale) return model;
  loaded_.emplace_back(std::make_pair(spec, scale), LoadObjectModel(spec, scale, catalog_));
  return loaded_.back().second;
}

std::shared_ptr<const ObjectModel> LoadObjectModel(const std::string& spec, double scale,
                                                   const std::string& catalog_path) {
  std::string mesh_path = spec, name;
  double metres_per_unit = scale;
  // A catalogue name wins over a file of the same name in the working
  // directory; anything else must be a mesh file.
  compiler::Catalog catalog;
  std::string catalog_error;
  try {
    catalog = compiler::LoadCatalog(catalog_path);
  } catch (const compiler::CompileError& e) {
    catalog_error = e.what();
  }
  const auto it = std::find_if(catalog.models.begin(), catalog.models.end(),
                               [&](const compiler::CatalogEntry& e) { return e.name == spec; });
  if (it != catalog.models.end()) {
    mesh_path = it->mesh_path;
    name = it->name;
    compiler::UnitScale(it->units, &metres_per_unit);
  } else {
    struct stat st {};
    if (::stat(spec.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
      if (!catalog_error.empty()) throw SimError(catalog_error);
      std::string names;
      for (const auto& e : catalog.models) names += (names.empty() ? "" : ", ") + e.name;
      throw SimError("unknown model '" + spec + "': neither a mesh file nor a model of " + catalog_path + " (" + names +
                     ")");
    }
    const size_t slash = spec.find_last_of('/');
    name = spec.substr(slash == std::string::npos ? 0 : slash + 1);
    const size_t dot = name.find_last_of('.');
    if (dot != std::string::npos && dot > 0) name = name.substr(0, dot);
  }
  compiler::MeshLoadOptions o;
  o.scale = metres_per_unit;
  try {
    return MakeObjectModel(name, compiler::LoadMesh(mesh_path, o));
  } catch (const compiler::CompileError& e) {
    throw SimError(e.what());
  }
}

}  // namespace graspdb::sim
