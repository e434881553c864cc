// The compile pipeline: mesh -> samples -> primitives -> graph -> symmetries
// -> grasps -> verification data -> artifact.
#include "graspdb/compiler/compile.h"

#include <openssl/evp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "graspdb/compiler/error.h"
#include "graspdb/compiler/gripper_file.h"
#include "graspdb/compiler/surface_sampling.h"
#include "graspdb/primitives/primitive_detection.h"
#include "graspdb/primitives/primitive_graph.h"
#include "graspdb/schema/writer.h"

#ifndef GRASPDB_VERSION
#error "GRASPDB_VERSION must be defined by the build"
#endif

namespace graspdb::compiler {
namespace {

std::string Exact(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A list of angles as the meta spells it: each exactly, space-separated.
std::string ExactList(const std::vector<double>& values) {
  std::string list;
  for (const double v : values) list += (list.empty() ? "" : " ") + Exact(v);
  return list;
}

// Tilts of extra grasps: at least 0.05 degrees and short of a right angle
// either way, and distinct at the keys' 0.1 degree (a key names one grasp).
bool TiltsValid(const std::vector<double>& tilts) {
  std::vector<long> keyed;
  for (const double t : tilts) {
    if (!(std::abs(t) >= 0.05 * M_PI / 180 && std::abs(t) < M_PI / 2 - 1e-6)) return false;
    keyed.push_back(std::lround(t * 1800 / M_PI));
  }
  std::sort(keyed.begin(), keyed.end());
  return std::adjacent_find(keyed.begin(), keyed.end()) == keyed.end();
}

std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string Basename(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string Stem(const std::string& path) {
  const std::string base = Basename(path);
  const size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1)
    throw CompileError("SHA-256 failed (OpenSSL)");
  std::string hex;
  char buf[3];
  for (unsigned i = 0; i < length; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", digest[i]);
    hex += buf;
  }
  return hex;
}

std::string Sha256OfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CompileError(path + ": cannot open");
  std::stringstream s;
  s << in.rdbuf();
  return Sha256Hex(s.str());
}

bool CompileOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    *error = m;
    return false;
  };
  if (samples < 1000 || samples > 5000000)
    return fail("samples must be in [1000, 5000000], got " + std::to_string(samples));
  if (surface_samples < 16 || surface_samples > 1000000) return fail("surface_samples must be in [16, 1000000]");
  if (!(crease_angle > 0 && crease_angle < M_PI / 2)) return fail("crease_angle must be in (0, 90) degrees");
  if (!(min_primitive_fraction > 0 && min_primitive_fraction < 0.5))
    return fail("min_primitive_fraction must be in (0, 0.5)");
  if (!(grasps.cylinder_step > 0 && grasps.plane_step > 0 && grasps.angle_step > 0))
    return fail("grasp steps must be > 0");
  const std::string tilt_rule = " grasp tilts must be distinct, in (-90, 90) degrees and at least 0.05 from 0";
  if (!TiltsValid(grasps.side_tilts)) return fail("side" + tilt_rule);
  if (!TiltsValid(grasps.end_tilts)) return fail("end" + tilt_rule);
  if (!(grasps.pre_grasp_standoff >= 0 && grasps.pre_grasp_standoff <= 1.0))
    return fail("pre-grasp standoff must be in [0, 1] m");
  if (grasps.sphere_directions < 1 || grasps.sphere_directions > 10000 || grasps.sphere_rolls < 1 ||
      grasps.plane_directions < 1)
    return fail("sphere_directions, sphere_rolls and plane_directions must be >= 1");
  if (distance_grid.cells_on_longest_side < 4 || distance_grid.cells_on_longest_side > 512)
    return fail("distance grid resolution must be in [4, 512] cells");
  if (!(mesh.scale > 0 && std::isfinite(mesh.scale))) return fail("scale must be a positive number");
  return true;
}

std::vector<std::pair<std::string, std::string>> CompileOptions::AsMeta() const {
  std::vector<std::pair<std::string, std::string>> m = {
      {"param.crease_angle", Exact(crease_angle)},
      {"param.distance_grid.cells", std::to_string(distance_grid.cells_on_longest_side)},
      {"param.distance_grid.min_voxel", Exact(distance_grid.min_voxel)},
      {"param.distance_grid.padding", std::to_string(distance_grid.padding_cells)},
      {"param.grasp.angle_step", Exact(grasps.angle_step)},
      {"param.grasp.cylinder_step", Exact(grasps.cylinder_step)},
      {"param.grasp.end_tilts", ExactList(grasps.end_tilts)},
      {"param.grasp.face_margin", Exact(grasps.face_margin)},
      {"param.grasp.palm_margin", Exact(grasps.palm_margin)},
      {"param.grasp.plane_directions", std::to_string(grasps.plane_directions)},
      {"param.grasp.plane_step", Exact(grasps.plane_step)},
      {"param.grasp.side_tilts", ExactList(grasps.side_tilts)},
      {"param.grasp.sphere_directions", std::to_string(grasps.sphere_directions)},
      {"param.grasp.sphere_rolls", std::to_string(grasps.sphere_rolls)},
      {"param.grasp.weight_torque", Exact(grasps.weight_torque)},
      {"param.mesh_kind", mesh_kind == MeshKind::kScan ? "scan" : "cad"},
      {"param.min_primitive_fraction", Exact(min_primitive_fraction)},
      {"param.samples", std::to_string(samples)},
      {"param.scale", Exact(mesh.scale)},
      {"param.seed", std::to_string(seed)},
      {"param.surface_samples", std::to_string(surface_samples)},
  };
  if (!standoff_from_gripper) m.emplace_back("param.grasp.pre_grasp_standoff", Exact(grasps.pre_grasp_standoff));
  return m;
}

std::string CompileReport::BriefReport(const std::string& name, size_t artifact_bytes) const {
  std::ostringstream s;
  s << name << ": primitives " << (planes + cylinders + spheres) << " (" << planes << " plane, " << cylinders
    << " cylinder, " << spheres << " sphere), symmetries " << continuous_symmetries << " continuous + "
    << discrete_symmetries << " discrete, grasps " << grasps.kept << " kept of " << grasps.sampled << " sampled ("
    << grasps.too_wide << " too wide, " << grasps.colliding << " colliding), " << Fixed(seconds, 2) << " s, "
    << (artifact_bytes + 512) / 1024 << " KiB";
  return s.str();
}

ModelPrimitives DetectModelPrimitives(const TriangleMesh& mesh, const CompileOptions& options, CompileReport* report) {
  if (options.name.empty()) throw CompileError("the model needs a name");
  // Messages name the mesh file when there is one.
  const std::string& name = options.source_label.empty() ? options.name : options.source_label;
  std::string error;
  if (!options.IsValid(&error)) throw CompileError(name + ": " + error);
  // Tolerances from the mesh itself: how far its facets sag from the exact
  // surfaces, how much their normals spread on smooth parts.
  const MeshTolerances tol = EstimateTolerances(mesh, options.crease_angle);
  const double area = mesh.SurfaceArea();
  const double diagonal = mesh.Bounds().diagonal().norm();
  primitives::OrientedPoints samples = SampleSurface(mesh, options.samples, options.seed);
  const double spacing = std::sqrt(area / double(options.samples));

  const double roughness = EstimateRoughness(samples, 20, 1000);

  primitives::DetectionOptions det;
  const double base_epsilon = std::max({2.0 * tol.facet_sag, 4.0 * roughness, 1e-5 * diagonal});
  det.normal_angle = std::clamp(tol.normal_spread + 1.0 * M_PI / 180.0, 2.0 * M_PI / 180.0, 25.0 * M_PI / 180.0);
  det.cluster_epsilon = 3.0 * spacing;
  det.min_points = std::max<size_t>(30, size_t(options.min_primitive_fraction * double(options.samples)));
  det.probability = 0.001;
  det.seed = uint32_t(options.seed);
  det.area_per_point = area / double(options.samples);
  // A "cylinder" wider than the object is a slightly curved plane of a scan.
  det.max_radius = diagonal;

  // A primitive of the model explains its points with margin: an exactly
  // tessellated primitive leaves an RMS of about 0.15 epsilon after the
  // refit (0.3 facet sags), noise sigma leaves sigma <= epsilon / 3. Patches
  // that RANSAC grows on a freeform surface (a torus, a blob) stop where
  // their deviation reaches epsilon, and leave 0.4-0.6 epsilon. Scanned
  // meshes deviate from their ideal shape more than their local noise says,
  // so epsilon doubles until the accepted primitives explain half the
  // surface, up to 1 % of the model's size -- for scans only: a CAD model's
  // tolerance is its tessellation, and a looser one would let a torus pass
  // as a chain of cylinders.
  constexpr double kRmsPerEpsilon = 0.35;
  const double max_epsilon =
      options.mesh_kind == MeshKind::kScan ? std::max(base_epsilon, 0.01 * diagonal) : base_epsilon;
  primitives::DetectionResult detected;
  double best_coverage = -1.0;
  size_t refused = 0;
  for (double eps = base_epsilon; eps <= max_epsilon * (1 + 1e-9); eps *= 2) {
    primitives::DetectionOptions trial = det;
    trial.epsilon = eps;
    primitives::DetectionResult r = primitives::DetectPrimitives(samples, trial);
    size_t loose = 0;
    for (auto it = r.primitives.begin(); it != r.primitives.end();) {
      if (it->primitive.fit_rms > kRmsPerEpsilon * eps) {
        r.unassigned_points += it->support.size();
        it = r.primitives.erase(it);
        ++loose;
      } else {
        ++it;
      }
    }
    const double coverage = 1.0 - double(r.unassigned_points) / double(samples.size());
    if (coverage > best_coverage) {
      best_coverage = coverage;
      detected = std::move(r);
      det.epsilon = eps;
      refused = loose;
    }
    if (best_coverage >= 0.5) break;
  }
  report->epsilon = det.epsilon;
  report->normal_angle = det.normal_angle;
  report->facet_sag = tol.facet_sag;
  report->roughness = roughness;
  report->rejected_loose = refused;
  constexpr double kMinCoverage = 0.25;
  if (detected.primitives.empty() || best_coverage < kMinCoverage)
    throw CompileError(name + ": no primitive found: the best decomposition (epsilon " + Fixed(det.epsilon * 1000, 4) +
                       " mm) explains " + Fixed(100 * std::max(0.0, best_coverage), 1) + " % of the surface, " +
                       std::to_string(refused) +
                       " patches fit no better than epsilon: the model is not made of planes, "
                       "cylinders and spheres");
  report->merged_fragments = detected.merged_fragments;
  report->coverage = 1.0 - double(detected.unassigned_points) / double(samples.size());
  if (report->coverage < 0.9)
    report->warnings.push_back(name + ": primitives cover only " + Fixed(100 * report->coverage, 1) +
                               " % of the surface; recognition will lean on verification");

  ModelPrimitives out;
  for (auto& d : detected.primitives) {
    out.primitives.push_back(d.primitive);
    out.supports.push_back(std::move(d.support));
    switch (d.primitive.type) {
      case PrimitiveType::kPlane:
        ++report->planes;
        break;
      case PrimitiveType::kCylinder:
        ++report->cylinders;
        break;
      case PrimitiveType::kSphere:
        ++report->spheres;
        break;
    }
  }
  primitives::GraphOptions graph;
  graph.adjacency_distance = 2.0 * det.cluster_epsilon;
  out.edges = primitives::BuildPrimitiveGraph(out.primitives, out.supports, samples, graph);
  out.samples = samples;
  out.detection = det;
  out.area = area;
  out.diagonal = diagonal;
  return out;
}

Artifact CompileMesh(const TriangleMesh& mesh, const Gripper& gripper, const CompileOptions& options,
                     const MetaEntries& input_meta, CompileReport* report) {
  const auto start = std::chrono::steady_clock::now();
  *report = CompileReport{};
  report->mesh_vertices = mesh.vertices.size();
  report->mesh_faces = mesh.faces.size();
  const ModelPrimitives model = DetectModelPrimitives(mesh, options, report);
  // Messages name the mesh file when there is one.
  const std::string& name = options.source_label.empty() ? options.name : options.source_label;
  Artifact a;
  a.primitives = model.primitives;
  a.edges = model.edges;
  const primitives::OrientedPoints& samples = model.samples;
  const primitives::DetectionOptions& det = model.detection;
  const double area = model.area;
  const double diagonal = model.diagonal;

  const MeshQuery query(mesh);
  SymmetryOptions sym;
  sym.distance_tolerance = std::max(2.0 * det.epsilon, 2e-4 * diagonal);
  sym.normal_tolerance = det.normal_angle + 2.0 * M_PI / 180.0;
  a.symmetries = FindSymmetries(query, samples, a.primitives, sym);
  for (const Symmetry& s : a.symmetries)
    (s.kind == SymmetryKind::kContinuousRotation ? report->continuous_symmetries : report->discrete_symmetries)++;

  GraspSamplingOptions grasp_options = options.grasps;
  if (options.standoff_from_gripper) grasp_options.pre_grasp_standoff = gripper.pre_grasp_standoff;
  const std::vector<Grasp> candidates = SampleGrasps(a.primitives, gripper, grasp_options);
  a.grasps = PruneGrasps(candidates, mesh, query, gripper, &report->grasps);
  RankByWeightTorque(mesh.Centroid(), diagonal / 2, grasp_options.weight_torque, &a.grasps);
  if (a.grasps.empty())
    report->warnings.push_back(name + ": no grasp kept: " + std::to_string(report->grasps.too_wide) +
                               " candidates are wider than the gripper opening (" +
                               Fixed(gripper.max_opening * 1000, 1) + " mm minus " +
                               Fixed(gripper.clearance * 1000, 1) + " mm clearance), " +
                               std::to_string(report->grasps.colliding) + " collide with the object");

  a.gripper = gripper;
  a.gripper.pre_grasp_standoff = grasp_options.pre_grasp_standoff;  // --standoff overrides the gripper file
  a.surface = EvenSubset(samples, area, options.surface_samples);
  a.distance_grid = ComputeDistanceGrid(query, options.distance_grid);

  // Meta: what went in, never when or where it was built.
  MetaEntries& m = a.meta;
  m = input_meta;
  m.emplace_back("name", options.name);
  m.emplace_back("algorithm_version", std::to_string(kAlgorithmVersion));
  m.emplace_back("compiler", std::string("graspc ") + GRASPDB_VERSION);
  m.emplace_back("gripper.name", gripper.name);
  std::string params;
  for (const auto& kv : options.AsMeta()) {
    m.push_back(kv);
    params += kv.first + "=" + kv.second + "\n";
  }
  m.emplace_back("params.sha256", Sha256Hex(params));
  std::string inputs =
      "algorithm_version=" + std::to_string(kAlgorithmVersion) + "\nparams=" + Sha256Hex(params) + "\n";
  for (const auto& [k, v] : input_meta)
    if (k.size() > 7 && k.compare(k.size() - 7, 7, ".sha256") == 0) inputs += k + "=" + v + "\n";
  m.emplace_back("inputs.sha256", Sha256Hex(inputs));
  // Derived from the mesh through libm: canonical like every stored value.
  m.emplace_back("detect.epsilon", Exact(schema::CanonicalF64(det.epsilon)));
  m.emplace_back("detect.normal_angle", Exact(schema::CanonicalF64(det.normal_angle)));
  m.emplace_back("detect.facet_sag", Exact(schema::CanonicalF64(report->facet_sag)));
  m.emplace_back("detect.roughness", Exact(schema::CanonicalF64(report->roughness)));
  m.emplace_back("stats.coverage", Fixed(report->coverage, 4));
  m.emplace_back("stats.grasps_colliding", std::to_string(report->grasps.colliding));
  m.emplace_back("stats.grasps_sampled", std::to_string(report->grasps.sampled));
  m.emplace_back("stats.grasps_too_wide", std::to_string(report->grasps.too_wide));
  std::sort(m.begin(), m.end());

  report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return a;
}

CompileOptions CatalogEntryOptions(const CatalogEntry& entry) {
  CompileOptions o;
  o.name = entry.name;
  UnitScale(entry.units, &o.mesh.scale);  // LoadCatalog checked the unit
  if (entry.scanned) o.mesh_kind = MeshKind::kScan;
  return o;
}

Artifact CompileModel(const std::string& mesh_path, const std::string& gripper_path, const CompileOptions& options,
                      CompileReport* report) {
  const auto start = std::chrono::steady_clock::now();
  CompileOptions o = options;
  if (o.name.empty()) o.name = Stem(mesh_path);
  const TriangleMesh mesh = LoadMesh(mesh_path, o.mesh);
  const Gripper gripper = LoadGripper(gripper_path);
  const MetaEntries input_meta = {
      {"input.gripper.file", Basename(gripper_path)},
      {"input.gripper.sha256", Sha256OfFile(gripper_path)},
      {"input.model.file", Basename(mesh_path)},
      {"input.model.sha256", Sha256OfFile(mesh_path)},
  };
  o.source_label = mesh_path;
  Artifact a = CompileMesh(mesh, gripper, o, input_meta, report);
  report->mesh_vertices = mesh.vertices.size();
  report->mesh_faces = mesh.faces.size();
  report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return a;
}

}  // namespace graspdb::compiler
