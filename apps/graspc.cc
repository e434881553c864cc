// graspc: compile object models into grasp databases, and inspect them.
//   graspc compile MESH --gripper FILE -o OUT.graspdb [options]
//   graspc build CATALOG.json -o DIR [--dumps]
//   graspc dump [--json] [--full] FILE
//   graspc diff [--tolerance T] BEFORE AFTER     exit 0 same, 1 different, 2 error
//   graspc verify FILE                           exit 0 valid, 2 invalid
//   graspc report FILE -o OUT.html               the model in a browser
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "graspdb/compiler/catalog.h"
#include "graspdb/compiler/compile.h"
#include "graspdb/compiler/error.h"
#include "graspdb/report/model_report.h"
#include "graspdb/report/progress.h"
#include "graspdb/schema/dump.h"
#include "graspdb/schema/file_io.h"
#include "graspdb/schema/reader.h"
#include "graspdb/schema/writer.h"

namespace {

using graspdb::compiler::CompileError;
constexpr int kExitError = 2;

const char kUsage[] =
    "usage: graspc <command> [options]\n"
    "  compile MESH --gripper FILE -o OUT.graspdb [--name NAME] [--units m|cm|mm|in] [--scale S]\n"
    "          [--samples N] [--seed N] [--standoff METRES] [--mesh-kind cad|scan] [--surface-samples N]\n"
    "          [--dump OUT.txt] [--quiet]\n"
    "  build CATALOG.json -o DIR [--dumps] [--quiet]\n"
    "                                         compile every model of a catalogue (progress on a terminal)\n"
    "  dump [--json] [--full] FILE.graspdb    stable text (or JSON) rendering\n"
    "  diff [--tolerance T] BEFORE AFTER      semantic diff; exit 0 same, 1 different, 2 error\n"
    "  verify FILE.graspdb                    full validation; exit 0 valid, 2 invalid\n"
    "  report FILE.graspdb -o OUT.html        self-contained HTML: primitives, graph, symmetries, grasps\n"
    "  --version\n";

// Minimal option parser: flags in `valued` take the next argument.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  std::vector<std::string> switches;

  Args(int argc, char** argv, int first, const std::vector<std::string>& valued,
       const std::vector<std::string>& flags) {
    for (int i = first; i < argc; ++i) {
      const std::string a = argv[i];
      if (a.size() > 1 && a[0] == '-') {
        if (std::find(valued.begin(), valued.end(), a) != valued.end()) {
          if (i + 1 >= argc) throw CompileError("option " + a + " needs a value");
          options[a] = argv[++i];
        } else if (std::find(flags.begin(), flags.end(), a) != flags.end()) {
          switches.push_back(a);
        } else {
          throw CompileError("unknown option " + a + " (see graspc --help)");
        }
      } else {
        positional.push_back(a);
      }
    }
  }
  bool Has(const std::string& flag) const {
    return std::find(switches.begin(), switches.end(), flag) != switches.end();
  }
  std::string Get(const std::string& key, const std::string& fallback = "") const {
    auto it = options.find(key);
    return it == options.end() ? fallback : it->second;
  }
};

double ParseNumber(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
    throw CompileError("option " + flag + " expects a number, got '" + text + "'");
  return v;
}

size_t ParseCount(const std::string& flag, const std::string& text) {
  const double v = ParseNumber(flag, text);
  if (v < 0 || v != std::floor(v) || v > 1e12)
    throw CompileError("option " + flag + " expects a whole number, got '" + text + "'");
  return size_t(v);
}

// Compiles one model and writes the artifact (and optionally its dump).
// Returns the summary line.
std::string CompileOne(const std::string& mesh, const std::string& gripper, const std::string& out,
                       const graspdb::compiler::CompileOptions& options, const std::string& dump_path) {
  graspdb::compiler::CompileReport report;
  const graspdb::Artifact artifact = graspdb::compiler::CompileModel(mesh, gripper, options, &report);
  std::vector<unsigned char> bytes;
  std::string error;
  if (!graspdb::schema::SerializeArtifact(artifact, &bytes, &error)) throw CompileError(out + ": " + error);
  // The artifact and its dump are one result: both land, or neither.
  std::vector<std::pair<std::string, std::string>> files = {{out, std::string(bytes.begin(), bytes.end())}};
  if (!dump_path.empty()) files.emplace_back(dump_path, graspdb::schema::DumpText(artifact));
  if (!graspdb::schema::WriteFilesAtomically(files, &error)) throw CompileError(error);
  for (const std::string& w : report.warnings) std::cerr << "graspc: warning: " << w << "\n";
  return report.BriefReport(artifact.Meta("name"), bytes.size());
}

graspdb::compiler::CompileOptions OptionsFrom(const Args& args) {
  graspdb::compiler::CompileOptions o;
  o.name = args.Get("--name");
  if (args.options.count("--units") && args.options.count("--scale"))
    throw CompileError("give either --units or --scale, not both");
  if (args.options.count("--units")) {
    if (!graspdb::compiler::UnitScale(args.Get("--units"), &o.mesh.scale))
      throw CompileError("option --units expects m, cm, mm or in, got '" + args.Get("--units") + "'");
  }
  if (args.options.count("--scale")) {
    o.mesh.scale = ParseNumber("--scale", args.Get("--scale"));
    if (!(o.mesh.scale > 0)) throw CompileError("option --scale must be positive, got '" + args.Get("--scale") + "'");
  }
  if (args.options.count("--mesh-kind")) {
    const std::string kind = args.Get("--mesh-kind");
    if (kind != "cad" && kind != "scan")
      throw CompileError("option --mesh-kind expects cad or scan, got '" + kind + "'");
    o.mesh_kind = kind == "scan" ? graspdb::compiler::MeshKind::kScan : graspdb::compiler::MeshKind::kCad;
  }
  if (args.options.count("--samples")) o.samples = ParseCount("--samples", args.Get("--samples"));
  if (args.options.count("--seed")) o.seed = ParseCount("--seed", args.Get("--seed"));
  if (args.options.count("--surface-samples"))
    o.surface_samples = ParseCount("--surface-samples", args.Get("--surface-samples"));
  if (args.options.count("--standoff")) {
    o.standoff_from_gripper = false;
    o.grasps.pre_grasp_standoff = ParseNumber("--standoff", args.Get("--standoff"));
  }
  std::string error;
  if (!o.IsValid(&error)) throw CompileError(error);
  return o;
}

int Compile(int argc, char** argv) {
  const Args args(argc, argv, 2,
                  {"--gripper", "-o", "--name", "--units", "--scale", "--samples", "--seed", "--standoff", "--dump",
                   "--mesh-kind", "--surface-samples"},
                  {"--quiet"});
  if (args.positional.size() != 1) throw CompileError("compile takes one mesh file (see graspc --help)");
  if (args.Get("--gripper").empty()) throw CompileError("compile needs --gripper FILE");
  if (args.Get("-o").empty()) throw CompileError("compile needs -o OUT.graspdb");
  const std::string line =
      CompileOne(args.positional[0], args.Get("--gripper"), args.Get("-o"), OptionsFrom(args), args.Get("--dump"));
  if (!args.Has("--quiet")) std::cout << line << "\n";
  return 0;
}

int Build(int argc, char** argv) {
  const Args args(argc, argv, 2, {"-o"}, {"--dumps", "--quiet"});
  if (args.positional.size() != 1) throw CompileError("build takes one catalogue file");
  const std::string dir = args.Get("-o");
  if (dir.empty()) throw CompileError("build needs -o DIR");
  // Like mkdir -p: a fresh checkout has no out/ yet.
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw CompileError(dir + ": cannot create: " + (ec ? ec.message() : "not a directory"));
  const graspdb::compiler::Catalog catalog = graspdb::compiler::LoadCatalog(args.positional[0]);
  int failures = 0;
  graspdb::report::Progress progress("graspc build", double(catalog.models.size()), args.Has("--quiet"));
  for (std::size_t i = 0; i < catalog.models.size(); ++i) {
    const auto& m = catalog.models[i];
    progress.Update(double(i), m.name);
    graspdb::compiler::CompileOptions o;
    o.name = m.name;
    graspdb::compiler::UnitScale(m.units, &o.mesh.scale);
    if (m.scanned) o.mesh_kind = graspdb::compiler::MeshKind::kScan;
    const std::string out = dir + "/" + m.name + ".graspdb";
    try {
      const std::string line =
          CompileOne(m.mesh_path, catalog.gripper_path, out, o, args.Has("--dumps") ? out + ".txt" : "");
      progress.Clear();
      if (!args.Has("--quiet")) std::cout << line << "\n" << std::flush;
    } catch (const CompileError& e) {
      progress.Clear();
      std::cerr << "graspc: " << e.what() << "\n";
      ++failures;
    }
  }
  progress.Clear();
  return failures ? kExitError : 0;
}

graspdb::Artifact Read(const std::string& path) {
  graspdb::Artifact a;
  const graspdb::schema::LoadResult r = graspdb::schema::ReadArtifactFile(path, &a);
  if (!r) throw CompileError(r.message);
  return a;
}

int Dump(int argc, char** argv) {
  const Args args(argc, argv, 2, {}, {"--json", "--full"});
  if (args.positional.size() != 1) throw CompileError("dump takes one artifact");
  const graspdb::Artifact a = Read(args.positional[0]);
  graspdb::schema::DumpOptions o;
  o.full = args.Has("--full");
  std::cout << (args.Has("--json") ? graspdb::schema::DumpJson(a) : graspdb::schema::DumpText(a, o));
  return 0;
}

int Diff(int argc, char** argv) {
  const Args args(argc, argv, 2, {"--tolerance"}, {});
  if (args.positional.size() != 2) throw CompileError("diff takes two artifacts");
  graspdb::schema::DiffOptions o;
  if (args.options.count("--tolerance")) o.tolerance = ParseNumber("--tolerance", args.Get("--tolerance"));
  if (!(o.tolerance >= 0)) throw CompileError("--tolerance must be >= 0");
  const auto result = graspdb::schema::Diff(Read(args.positional[0]), Read(args.positional[1]), o);
  for (const std::string& line : result.lines) std::cout << line << "\n";
  return result.same() ? 0 : 1;
}

int Verify(int argc, char** argv) {
  const Args args(argc, argv, 2, {}, {});
  if (args.positional.size() != 1) throw CompileError("verify takes one artifact");
  std::shared_ptr<const graspdb::schema::MappedArtifact> mapped;
  const auto r = graspdb::schema::MappedArtifact::Open(args.positional[0], {}, &mapped);
  if (!r) {
    std::cerr << "graspc: " << r.message << "\n";
    return kExitError;
  }
  const auto& v = mapped->view();
  std::cout << args.positional[0] << ": valid graspdb " << v.major_version << "." << v.minor_version << " artifact '"
            << v.Meta("name") << "': " << v.primitives.size() << " primitives, " << v.edges.size() << " edges, "
            << v.symmetries.size() << " symmetries, " << v.grasps.size() << " grasps, " << v.surface.size()
            << " surface samples, " << mapped->size_bytes() << " bytes\n";
  return 0;
}

int Report(int argc, char** argv) {
  const Args args(argc, argv, 2, {"-o"}, {"--quiet"});
  if (args.positional.size() != 1) throw CompileError("report takes one artifact");
  const std::string out = args.Get("-o");
  if (out.empty()) throw CompileError("report needs -o OUT.html");
  std::shared_ptr<const graspdb::schema::MappedArtifact> mapped;
  const auto r = graspdb::schema::MappedArtifact::Open(args.positional[0], {}, &mapped);
  if (!r) throw CompileError(r.message);
  std::string error;
  if (!graspdb::report::WriteHtml(graspdb::report::ModelReport(mapped->view(), args.positional[0]), out, &error))
    throw CompileError(error);
  if (!args.Has("--quiet")) std::cout << out << ": model report of '" << mapped->view().Meta("name") << "'\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return kExitError;
  }
  const std::string command = argv[1];
  try {
    if (command == "compile") return Compile(argc, argv);
    if (command == "build") return Build(argc, argv);
    if (command == "dump") return Dump(argc, argv);
    if (command == "diff") return Diff(argc, argv);
    if (command == "verify") return Verify(argc, argv);
    if (command == "report") return Report(argc, argv);
    if (command == "--version") {
      std::cout << "graspc " << GRASPDB_VERSION << " (algorithm " << graspdb::compiler::kAlgorithmVersion
                << ", format 1.0)\n";
      return 0;
    }
    if (command == "--help" || command == "help" || command == "-h") {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "graspc: unknown command '" << command << "'\n" << kUsage;
    return kExitError;
  } catch (const CompileError& e) {
    std::cerr << "graspc: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "graspc: internal error: " << e.what() << "\n";
  }
  return kExitError;
}
