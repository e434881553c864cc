// graspc: compile object models into grasp databases, and inspect them.
//   graspc compile MESH --gripper FILE -o OUT.graspdb [options]
//   graspc build CATALOG.json -o DIR [--dumps]
//   graspc dump [--json] [--full] FILE
//   graspc diff [--tolerance T] BEFORE AFTER     exit 0 same, 1 different, 2 error
//   graspc verify FILE                           exit 0 valid, 2 invalid
//   graspc report FILE -o OUT.html               the model in a browser (with graspdb::report)
//   graspc robot ARM.urdf [-o ARM.collision] [--package NAME=DIR]   convert its collision meshes
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "graspdb/compiler/catalog.h"
#include "graspdb/compiler/compile.h"
#include "graspdb/compiler/error.h"
#include "graspdb/compiler/mesh.h"
#include "graspdb/grasping/robot_collision_file.h"
#include "graspdb/schema/dump.h"
#include "graspdb/schema/file_io.h"
#include "graspdb/schema/reader.h"
#include "graspdb/schema/writer.h"
#ifdef GRASPDB_HAVE_REPORT
#include "graspdb/report/model_report.h"
#include "graspdb/report/progress.h"
#endif

namespace {

namespace apps = graspdb::apps;
using apps::Failure;

using Files = std::vector<std::pair<std::string, std::string>>;

// Compiles one model into the files to write, the artifact (and optionally
// its dump), added to `files`. Returns the summary line.
std::string CompileOne(const std::string& mesh, const std::string& gripper, const std::string& out,
                       const graspdb::compiler::CompileOptions& options, const std::string& dump_path, Files* files) {
  graspdb::compiler::CompileReport report;
  const graspdb::Artifact artifact = graspdb::compiler::CompileModel(mesh, gripper, options, &report);
  std::vector<unsigned char> bytes;
  std::string error;
  if (!graspdb::schema::SerializeArtifact(artifact, &bytes, &error)) throw Failure(out + ": " + error);
  files->emplace_back(out, std::string(bytes.begin(), bytes.end()));
  if (!dump_path.empty()) files->emplace_back(dump_path, graspdb::schema::DumpText(artifact));
  for (const std::string& w : report.warnings) std::cerr << "graspc: warning: " << w << "\n";
  return report.BriefReport(artifact.Meta("name"), bytes.size());
}

graspdb::Artifact Read(const std::string& path) {
  graspdb::Artifact a;
  const graspdb::schema::LoadResult r = graspdb::schema::ReadArtifactFile(path, &a);
  if (!r) throw Failure(r.message);
  return a;
}

// graspc compile
struct CompileArgs {
  std::string mesh, gripper, out, dump, name, units, mesh_kind = "cad";
  double scale = 1.0, standoff = 0.0;
  std::size_t samples = graspdb::compiler::CompileOptions().samples;
  std::size_t surface_samples = graspdb::compiler::CompileOptions().surface_samples;
  uint64_t seed = graspdb::compiler::CompileOptions().seed;
  bool quiet = false;
};

void AddCompile(CLI::App* app, CompileArgs* a) {
  CLI::App* c = app->add_subcommand("compile", "Compile a mesh and a gripper into a grasp database artifact");
  c->add_option("MESH", a->mesh, "the object's mesh (STL, OBJ, PLY, ... through assimp)")->required();
  c->add_option("--gripper", a->gripper, "the gripper description (JSON, docs/FILES.md)")->required();
  c->add_option("-o,--output", a->out, "the artifact to write (atomically)")->required();
  c->add_option("--name", a->name, "the model's name in the artifact (default: the mesh file's stem)");
  auto* units = c->add_option("--units", a->units, "the mesh's units (converted to metres)")
                    ->check(apps::OneOf({"m", "cm", "mm", "in"}));
  c->add_option("--scale", a->scale, "metres per mesh unit, instead of --units")
      ->check(apps::NumberIn(0, 1e6, "", /*lo_open=*/true))
      ->excludes(units);
  c->add_option("--mesh-kind", a->mesh_kind, "exact CAD tessellation, or a scanned mesh (docs/COMPILER.md)")
      ->check(apps::OneOf({"cad", "scan"}));
  c->add_option("--samples", a->samples, "surface samples for primitive detection")
      ->check(apps::WholeNumberIn(1000, 5000000));
  c->add_option("--surface-samples", a->surface_samples, "surface samples stored for verification")
      ->check(apps::WholeNumberIn(16, 1000000));
  c->add_option("--seed", a->seed, "seed of the surface sampling and RANSAC")->check(apps::WholeNumberIn(0, 1e12));
  c->add_option("--standoff", a->standoff, "pre-grasp standoff, back along the approach")
      ->check(apps::NumberIn(0, 1, "m"))
      ->default_str("the gripper file's");
  c->add_option("--dump", a->dump, "also write the text dump here (with the artifact, or neither)");
  c->add_flag("--quiet", a->quiet, "print no summary line");
}

graspdb::compiler::CompileOptions OptionsFrom(const CLI::App& c, const CompileArgs& a) {
  graspdb::compiler::CompileOptions o;
  o.name = a.name;
  if (!a.units.empty()) graspdb::compiler::UnitScale(a.units, &o.mesh.scale);
  if (c.count("--scale")) o.mesh.scale = a.scale;
  o.mesh_kind = a.mesh_kind == "scan" ? graspdb::compiler::MeshKind::kScan : graspdb::compiler::MeshKind::kCad;
  o.samples = a.samples;
  o.seed = a.seed;
  o.surface_samples = a.surface_samples;
  if (c.count("--standoff")) {
    o.standoff_from_gripper = false;
    o.grasps.pre_grasp_standoff = a.standoff;
  }
  std::string error;
  if (!o.IsValid(&error)) throw Failure(error);
  return o;
}

int Compile(const CLI::App& c, const CompileArgs& a) {
  Files files;
  const std::string line = CompileOne(a.mesh, a.gripper, a.out, OptionsFrom(c, a), a.dump, &files);
  // The artifact and its dump are one result: both land, or neither.
  std::string error;
  if (!graspdb::schema::WriteFilesAtomically(files, &error)) throw Failure(error);
  if (!a.quiet) std::cout << line << "\n";
  return apps::kExitOk;
}

// graspc build
struct BuildArgs {
  std::string catalog, dir;
  bool dumps = false, quiet = false;
};

void AddBuild(CLI::App* app, BuildArgs* a) {
  CLI::App* c = app->add_subcommand("build", "Compile every model of a catalogue (progress on a terminal)");
  c->add_option("CATALOG", a->catalog, "the catalogue (JSON, docs/FILES.md)")->required();
  c->add_option("-o,--output", a->dir, "the directory for the artifacts (created if missing)")->required();
  c->add_flag("--dumps", a->dumps, "also write each artifact's text dump (NAME.graspdb.txt)");
  c->add_flag("--quiet", a->quiet, "print no summary lines and no progress");
}

int Build(const BuildArgs& a) {
  // Like mkdir -p: a fresh checkout has no out/ yet.
  std::error_code ec;
  std::filesystem::create_directories(a.dir, ec);
  if (ec || !std::filesystem::is_directory(a.dir))
    throw Failure(a.dir + ": cannot create: " + (ec ? ec.message() : "not a directory"));
  const graspdb::compiler::Catalog catalog = graspdb::compiler::LoadCatalog(a.catalog);
  int failures = 0;
  Files files;  // every model's, written together at the end
#ifdef GRASPDB_HAVE_REPORT
  graspdb::report::Progress progress("graspc build", double(catalog.models.size()), a.quiet);
#endif
  for (std::size_t i = 0; i < catalog.models.size(); ++i) {
    const auto& m = catalog.models[i];
#ifdef GRASPDB_HAVE_REPORT
    progress.Update(double(i), m.name);
#endif
    const graspdb::compiler::CompileOptions o = graspdb::compiler::CatalogEntryOptions(m);
    const std::string out = a.dir + "/" + m.name + ".graspdb";
    std::string line;
    try {
      line = CompileOne(m.mesh_path, catalog.gripper_path, out, o, a.dumps ? out + ".txt" : "", &files);
    } catch (const std::runtime_error& e) {  // one model's failure; the others still compile
      line.clear();
      std::cerr << "graspc: " << e.what() << "\n";
      ++failures;
    }
#ifdef GRASPDB_HAVE_REPORT
    progress.Clear();
#endif
    if (!line.empty() && !a.quiet) std::cout << line << "\n" << std::flush;
  }
  // A catalogue is one result: with a model that failed, no artifact is
  // replaced (a robot would otherwise load a mix of old and new ones).
  if (failures) throw Failure(std::to_string(failures) + " of " + std::to_string(catalog.models.size()) +
                              " models failed: nothing written to " + a.dir);
  std::string error;
  if (!graspdb::schema::WriteFilesAtomically(files, &error)) throw Failure(error);
  return apps::kExitOk;
}

// graspc dump, diff, verify
struct InspectArgs {
  std::vector<std::string> files;
  bool json = false, full = false, quiet = false;
  double tolerance = graspdb::schema::DiffOptions().tolerance;
  std::string out;
};

void AddInspect(CLI::App* app, InspectArgs* a) {
  CLI::App* dump = app->add_subcommand("dump", "Print an artifact as stable text (one fact per line) or JSON");
  dump->add_option("FILE", a->files, "the artifact")->required()->expected(1)->default_str("");
  dump->add_flag("--json", a->json, "machine-readable JSON (docs/FILES.md) instead of text");
  dump->add_flag("--full", a->full, "every surface sample and distance-grid value, not their checksums");
  CLI::App* diff =
      app->add_subcommand("diff", "Semantic diff of two artifacts; exit status 0 the same, 1 different, 2 an error");
  diff->add_option("ARTIFACTS", a->files, "the two artifacts, BEFORE AFTER")->required()->expected(2)->default_str("");
  diff->add_option("--tolerance", a->tolerance, "differences up to this are equal (m, rad or unitless)")
      ->check(apps::NumberIn(0, 1, ""));
  CLI::App* verify = app->add_subcommand("verify", "Validate an artifact fully; exit status 0 valid, 2 invalid");
  verify->add_option("FILE", a->files, "the artifact")->required()->expected(1)->default_str("");
#ifdef GRASPDB_HAVE_REPORT
  CLI::App* report = app->add_subcommand("report", "Write a self-contained HTML report of an artifact");
  report->add_option("FILE", a->files, "the artifact")->required()->expected(1)->default_str("");
  report->add_option("-o,--output", a->out, "the HTML file to write")->required();
  report->add_flag("--quiet", a->quiet, "print no summary line");
#endif
}

int Dump(const InspectArgs& a) {
  const graspdb::Artifact artifact = Read(a.files[0]);
  graspdb::schema::DumpOptions o;
  o.full = a.full;
  std::cout << (a.json ? graspdb::schema::DumpJson(artifact) : graspdb::schema::DumpText(artifact, o));
  return apps::kExitOk;
}

int Diff(const InspectArgs& a) {
  graspdb::schema::DiffOptions o;
  o.tolerance = a.tolerance;
  const auto result = graspdb::schema::Diff(Read(a.files[0]), Read(a.files[1]), o);
  for (const std::string& line : result.lines) std::cout << line << "\n";
  return result.same() ? apps::kExitOk : apps::kExitNegative;
}

int Verify(const InspectArgs& a) {
  std::shared_ptr<const graspdb::schema::LoadedArtifact> loaded;
  const auto r = graspdb::schema::LoadedArtifact::Open(a.files[0], {}, &loaded);
  if (!r) throw Failure(r.message);
  const auto& v = loaded->view();
  std::cout << a.files[0] << ": valid graspdb " << v.major_version << "." << v.minor_version << " artifact '"
            << v.Meta("name") << "': " << v.primitives.size() << " primitives, " << v.edges.size() << " edges, "
            << v.symmetries.size() << " symmetries, " << v.grasps.size() << " grasps, " << v.surface.size()
            << " surface samples, " << loaded->size_bytes() << " bytes\n";
  return apps::kExitOk;
}

#ifdef GRASPDB_HAVE_REPORT
int Report(const InspectArgs& a) {
  std::shared_ptr<const graspdb::schema::LoadedArtifact> loaded;
  const auto r = graspdb::schema::LoadedArtifact::Open(a.files[0], {}, &loaded);
  if (!r) throw Failure(r.message);
  std::string error;
  if (!graspdb::report::WriteHtml(graspdb::report::ModelReport(loaded->view(), a.files[0]), a.out, &error))
    throw Failure(error);
  if (!a.quiet) std::cout << a.out << ": model report of '" << loaded->view().Meta("name") << "'\n";
  return apps::kExitOk;
}
#endif

// graspc robot: a URDF's mesh collision geometry, as convex hulls the
// runtime reads without a mesh importer (grasping/robot_collision_file.h).
struct RobotArgs {
  std::string urdf, out;
  std::vector<std::string> packages;  // NAME=DIR
};

void AddRobot(CLI::App* app, RobotArgs* a) {
  CLI::App* c = app->add_subcommand(
      "robot", "Convert a robot's mesh collision geometry (URDF) into the convex hulls the runtime reads");
  c->add_option("URDF", a->urdf, "the robot description")->required()->check(CLI::ExistingFile);
  c->add_option("-o,--output", a->out, "the file to write (atomically; default: URDF's stem + .collision beside it)");
  c->add_option("--package", a->packages,
                "where package://NAME/ points, as NAME=DIR (repeatable; else ROS_PACKAGE_PATH is searched)");
}

// The file a URDF <mesh filename> names: package://NAME/rest, file://path,
// or a path relative to the URDF's directory.
std::string ResolveMeshPath(const std::string& filename, const std::string& urdf,
                            const std::map<std::string, std::string>& packages) {
  namespace fs = std::filesystem;
  const std::string package = "package://", file = "file://";
  if (filename.rfind(file, 0) == 0) return filename.substr(file.size());
  if (filename.rfind(package, 0) != 0) return (fs::path(urdf).parent_path() / filename).string();
  const std::string rest = filename.substr(package.size());
  const std::string name = rest.substr(0, rest.find('/'));
  const std::string inside = rest.find('/') == std::string::npos ? "" : rest.substr(rest.find('/') + 1);
  const auto it = packages.find(name);
  if (it != packages.end()) return (fs::path(it->second) / inside).string();
  if (const char* ros = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream dirs(ros);
    for (std::string dir; std::getline(dirs, dir, ':');)
      if (!dir.empty() && fs::is_directory(fs::path(dir) / name)) return (fs::path(dir) / name / inside).string();
  }
  throw Failure(filename + ": no directory for package '" + name + "': give it with --package " + name + "=DIR");
}

int Robot(const RobotArgs& a) {
  std::map<std::string, std::string> packages;
  for (const std::string& p : a.packages) {
    const size_t eq = p.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
      throw Failure("--package " + p + ": expected NAME=DIR");
    packages[p.substr(0, eq)] = p.substr(eq + 1);
  }
  std::ifstream in(a.urdf, std::ios::binary);
  std::stringstream xml;
  xml << in.rdbuf();
  std::vector<graspdb::grasping::ConvertedMesh> meshes;
  std::string error;
  if (!graspdb::grasping::ListMeshCollisions(xml.str(), &meshes, &error)) throw Failure(a.urdf + ": " + error);
  size_t vertices = 0;
  for (graspdb::grasping::ConvertedMesh& m : meshes) {
    const graspdb::compiler::TriangleMesh hull =
        graspdb::compiler::LoadConvexHull(ResolveMeshPath(m.filename, a.urdf, packages), m.scale);
    m.hull = hull.vertices;
    m.faces = hull.faces;
    vertices += m.hull.size();
  }
  const std::string out = a.out.empty() ? graspdb::grasping::RobotCollisionPathFor(a.urdf) : a.out;
  if (!graspdb::schema::WriteFileAtomically(out, graspdb::grasping::RobotCollisionBytes(meshes), &error))
    throw Failure(error);
  std::cout << out << ": " << meshes.size() << " collision mesh(es) of " << a.urdf << " as convex hulls, " << vertices
            << " vertices\n";
  return apps::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspc: compile object models into grasp databases (.graspdb), and inspect them", "graspc"};
  apps::SetUpApp(&app,
                 std::string("graspc ") + GRASPDB_VERSION + " (algorithm " +
                     std::to_string(graspdb::compiler::kAlgorithmVersion) + ", artifact format " +
                     graspdb::schema::ArtifactFormatVersion() + ")",
                 "0 success (diff: the artifacts are the same), 1 diff: they differ, 2 an error (one line on "
                 "stderr; a failed run leaves no partial output).");
  CompileArgs compile;
  BuildArgs build;
  InspectArgs inspect;
  AddCompile(&app, &compile);
  AddBuild(&app, &build);
  AddInspect(&app, &inspect);
  RobotArgs robot;
  AddRobot(&app, &robot);
  return apps::RunTool<graspdb::compiler::CompileError>(app, argc, argv, [&] {
    const CLI::App* sub = app.get_subcommands().front();
    const std::string name = sub->get_name();
    if (name == "compile") return Compile(*sub, compile);
    if (name == "build") return Build(build);
    if (name == "dump") return Dump(inspect);
    if (name == "diff") return Diff(inspect);
    if (name == "robot") return Robot(robot);
#ifdef GRASPDB_HAVE_REPORT
    if (name == "report") return Report(inspect);
#endif
    return Verify(inspect);
  });
}
