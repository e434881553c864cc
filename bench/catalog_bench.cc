// Recognition time against catalogue size (DESIGN.md, Benchmarks): the same
// simulated piles (shipped models only) recognised with catalogues of 1, 5,
// 10 and 50 artifacts. The catalogue beyond the five shipped models holds
// scaled variants of them (x0.6 ... x1.5), compiled here with graspc's
// library: parts of the same families in other sizes, as a real catalogue
// of pipe fittings would hold. A detection of a variant is a false positive.
//   catalog_bench [--scenes N] [--sizes 1,5,10,50]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "graspdb/compiler/catalog.h"
#include "graspdb/compiler/compile.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/schema/writer.h"
#include "recognition_eval.h"

namespace {

using namespace graspdb;

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double P95(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(0.95 * double(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  int scene_count = 10;
  std::vector<int> sizes = {1, 5, 10, 50};
  recognition::RecognitionOptions options;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc) {
      scene_count = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--face-oversize") && i + 1 < argc) {
      options.face_oversize = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
      sizes.clear();
      std::stringstream list(argv[++i]);
      for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::atoi(item.c_str()));
    } else {
      std::cerr << "usage: catalog_bench [--scenes N] [--sizes 1,5,10,50] [--face-oversize K]\n";
      return 2;
    }
  }
  const int largest = *std::max_element(sizes.begin(), sizes.end());
  const std::string source = GRASPDB_SOURCE_DIR;
  const compiler::Catalog catalog = compiler::LoadCatalog(source + "/models/objects/catalog.json");

  // The artifacts: the shipped ones, then variants, model by model.
  char tmpl[] = "/tmp/graspdb_catalog_XXXXXX";
  if (!::mkdtemp(tmpl)) {
    std::cerr << "catalog_bench: cannot create a temporary directory\n";
    return 1;
  }
  const std::string dir = tmpl;
  std::vector<std::string> paths;
  for (const std::string& name : bench::ModelNames()) paths.push_back(source + "/databases/" + name + ".graspdb");
  const double factors[] = {0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3, 1.4, 1.5};
  const auto c0 = std::chrono::steady_clock::now();
  for (double f : factors)
    for (const compiler::CatalogEntry& m : catalog.models) {
      if (int(paths.size()) >= largest) break;
      compiler::CompileOptions o = compiler::CatalogEntryOptions(m);
      o.mesh.scale *= f;
      char suffix[16];
      std::snprintf(suffix, sizeof suffix, "_x%.1f", f);
      o.name = m.name + suffix;
      compiler::CompileReport report;
      const Artifact a = compiler::CompileModel(m.mesh_path, catalog.gripper_path, o, &report);
      std::string error;
      const std::string path = dir + "/" + o.name + ".graspdb";
      if (!schema::WriteArtifactFile(path, a, &error)) {
        std::cerr << "catalog_bench: " << error << "\n";
        return 1;
      }
      paths.push_back(path);
    }
  const double compile_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  std::vector<recognition::Database> databases(paths.size());
  for (size_t i = 0; i < paths.size(); ++i) {
    const auto r = recognition::Database::Load(paths[i], &databases[i]);
    if (!r) {
      std::cerr << "catalog_bench: " << r.message << "\n";
      return 1;
    }
  }

  sim::ModelLibrary library(source + "/models/objects/catalog.json");
  std::vector<bench::EvalScene> scenes;
  for (int s = 1; s <= scene_count; ++s) scenes.push_back(bench::MakeScene(uint64_t(s), &library, 0.2, true));

  std::printf("%d scenes (seeds 1..%d, standard box, noise on); %zu variants compiled in %.1f s.\n\n", scene_count,
              scene_count, paths.size() - bench::ModelNames().size(), compile_s);
  std::printf(
      "| artifacts | distinct cylinder radii | time median / p95 (ms) | primitives | matching | verification | icp "
      "| recall of its shipped models (>= 50 %% visible) | detections of variants |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  recognition::RecognitionWorkspace ws;
  for (int size : sizes) {
    std::vector<const recognition::Database*> dbs;
    for (int i = 0; i < size && i < int(databases.size()); ++i) dbs.push_back(&databases[size_t(i)]);
    std::vector<double> total, prim, match, verify, icp;
    bench::Score score;
    int variants = 0;
    for (const bench::EvalScene& e : scenes) {
      recognition::RecognitionRequest req;
      req.databases = dbs;
      req.scan = &e.cloud;
      req.options = options;
      (void)recognition::Recognize(req, &ws);  // warm-up
      const recognition::RecognitionResult r = recognition::Recognize(req, &ws);
      total.push_back(1000 * r.timings.total_s);  // ms
      prim.push_back(1000 * r.timings.primitives_s);
      match.push_back(1000 * r.timings.matching_s);
      verify.push_back(1000 * r.timings.verification_s);
      icp.push_back(1000 * r.timings.icp_s);
      std::vector<bench::Detection> detections;
      for (const auto& o : r.objects) {
        if (o.database >= bench::ModelNames().size()) ++variants;
        detections.push_back({o.model, o.X_WO});
      }
      // Recall over the objects whose model is in this catalogue.
      bench::Score s;
      bench::ScoreScene(e, detections, dbs, &s);
      for (size_t t = 0; t < e.scan.truth.size(); ++t) {
        bool in_catalogue = false;
        for (const auto* d : dbs) in_catalogue = in_catalogue || d->name() == e.scan.truth[t].model;
        if (!in_catalogue || e.scan.truth[t].visible_fraction < 0.5) continue;
        ++score.truth_visible;
        score.found_visible += s.by_visibility[t].second;
      }
    }
    std::set<long> radii;
    for (const auto* d : dbs)
      for (const Primitive& p : d->artifact().primitives)
        if (p.type == PrimitiveType::kCylinder) radii.insert(std::lround(p.radius * 2000));  // 0.5 mm bins
    std::printf("| %d | %zu | %.0f / %.0f | %.0f | %.1f | %.0f | %.0f | %.1f %% (%d/%d) | %d |\n", int(dbs.size()),
                radii.size(), Median(total), P95(total), Median(prim), Median(match), Median(verify), Median(icp),
                100.0 * score.found_visible / std::max(1, score.truth_visible), score.found_visible,
                score.truth_visible, variants);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
