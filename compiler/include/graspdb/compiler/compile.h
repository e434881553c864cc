// The whole offline compilation: mesh + gripper -> artifact.
#pragma once

#include <string>
#include <vector>

#include "graspdb/compiler/catalog.h"
#include "graspdb/compiler/distance_grid.h"
#include "graspdb/compiler/grasps.h"
#include "graspdb/compiler/mesh.h"
#include "graspdb/compiler/symmetry.h"
#include "graspdb/primitives/point_set.h"
#include "graspdb/primitives/primitive_detection.h"
#include "graspdb/schema/types.h"

namespace graspdb::compiler {

// Bumped by hand whenever the compiler's output for equal inputs changes on
// purpose; it is part of every artifact's meta and input hash, so
// `databases/` goes stale exactly when it should.
inline constexpr int kAlgorithmVersion = 5;  // 4: scores lowered by the weight's lever; 5: tilted end grasps

// Where a mesh comes from decides its tolerance (docs/COMPILER.md).
enum class MeshKind {
  kCad,   // exact CAD tessellation: epsilon from facet sag and roughness only
  kScan,  // a scanned object: epsilon may grow (doubling, up to 1 % of the
          // model's size) until primitives explain half its surface
};

struct CompileOptions {
  std::string name;          // model name; default: the mesh file's stem
  std::string source_label;  // what error messages name (CompileModel: the mesh path); not an output option
  MeshLoadOptions mesh;      // scale (units) and extent sanity range
  MeshKind mesh_kind = MeshKind::kCad;
  size_t samples = 20000;                     // dense surface samples for primitive detection
  uint64_t seed = 1;                          // sampling and RANSAC seed
  size_t surface_samples = 2048;              // verification samples stored in the artifact
  double crease_angle = 30.0 * M_PI / 180.0;  // dihedral angle of a sharp edge
  double min_primitive_fraction = 0.005;      // smallest primitive support (share of samples)
  GraspSamplingOptions grasps;
  bool standoff_from_gripper = true;  // take pre_grasp_standoff from the gripper file
  DistanceGridOptions distance_grid;

  [[nodiscard]] bool IsValid(std::string* error) const;
  // Canonical "key=value" lines of every option that affects the output.
  std::vector<std::pair<std::string, std::string>> AsMeta() const;
};

// What happened, for the one-line summary and the benchmark.
struct CompileReport {
  size_t mesh_vertices = 0;
  size_t mesh_faces = 0;
  double epsilon = 0.0;       // RANSAC epsilon derived from the mesh (m)
  double normal_angle = 0.0;  // RANSAC normal threshold (rad)
  double facet_sag = 0.0;
  double roughness = 0.0;     // local quadric residual of the samples (m)
  size_t rejected_loose = 0;  // RANSAC patches refused: fit no better than epsilon
  size_t planes = 0, cylinders = 0, spheres = 0;
  double coverage = 0.0;  // share of samples supporting a primitive
  size_t merged_fragments = 0;
  size_t continuous_symmetries = 0, discrete_symmetries = 0;
  PruneReport grasps;
  std::vector<std::string> warnings;
  double seconds = 0.0;  // wall time (not stored in the artifact)

  std::string BriefReport(const std::string& name, size_t artifact_bytes) const;
};

// The model's primitives and their graph from its mesh (samples, tolerances,
// RANSAC, the fit-quality filter): the part of the pipeline that needs no
// gripper. Fills the primitive fields of `report`; throws CompileError.
struct ModelPrimitives {
  std::vector<Primitive> primitives;
  std::vector<std::vector<int>> supports;  // indices into `samples`
  std::vector<PrimitiveEdge> edges;
  primitives::OrientedPoints samples;      // dense surface samples, O frame
  primitives::DetectionOptions detection;  // with the epsilon finally used
  double area = 0.0;                       // mesh surface area (m^2)
  double diagonal = 0.0;                   // bounding-box diagonal (m)
};
ModelPrimitives DetectModelPrimitives(const TriangleMesh& mesh, const CompileOptions& options, CompileReport* report);

// The options `graspc build` compiles a catalogue entry with: its name,
// its units' scale and its mesh kind; every other option at its default.
CompileOptions CatalogEntryOptions(const CatalogEntry& entry);

// Compiles; throws CompileError (one line naming the file and the problem).
Artifact CompileModel(const std::string& mesh_path, const std::string& gripper_path, const CompileOptions& options,
                      CompileReport* report);

// The core on inputs already in memory (tests, generated models).
Artifact CompileMesh(const TriangleMesh& mesh, const Gripper& gripper, const CompileOptions& options,
                     const MetaEntries& input_meta, CompileReport* report);

// Lower-case hex SHA-256 (OpenSSL) of bytes and of a file's contents.
std::string Sha256Hex(const std::string& bytes);
std::string Sha256OfFile(const std::string& path);

}  // namespace graspdb::compiler
