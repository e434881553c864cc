// Recognition time against catalogue size (DESIGN.md, Benchmarks): the same
// simulated piles (shipped models only) recognised with catalogues of 1, 5,
// 10 and 50 artifacts (catalog_variants.h: the shipped models, then scaled
// variants of them). A detection of a variant is a false positive.
//   catalog_bench [--scenes N] [--sizes 1,5,10,50]

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <set>
#include <sstream>

#include "catalog_variants.h"
#include "graspdb/recognition/recognition.h"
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
    } else if (!std::strcmp(argv[i], "--models-per-set") && i + 1 < argc) {
      options.models_per_primitive_set = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--coarse-stride") && i + 1 < argc) {
      options.coarse_sample_stride = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--coarse-poses") && i + 1 < argc) {
      options.coarse_poses_kept = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
      sizes.clear();
      std::stringstream list(argv[++i]);
      for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::atoi(item.c_str()));
    } else {
      std::cerr << "usage: catalog_bench [--scenes N] [--sizes 1,5,10,50] [--face-oversize K] [--coarse-poses K (0: every pose verified in full)] [--coarse-stride K] [--models-per-set K (0: no catalogue index)]\n";
      return 2;
    }
  }
  const int largest = *std::max_element(sizes.begin(), sizes.end());
  const std::string source = GRASPDB_SOURCE_DIR;
  const compiler::Catalog catalog = compiler::LoadCatalog(source + "/models/objects/catalog.json");

  bench::CatalogVariants variants;
  std::string error;
  if (!variants.Compile(source, largest, &error)) {
    std::cerr << "catalog_bench: " << error << "\n";
    return 1;
  }
  const std::vector<std::string>& paths = variants.paths();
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

  std::printf("%d scenes (seeds 1..%d, standard box, noise on); %d variants compiled in %.1f s.\n\n", scene_count,
              scene_count, variants.variants(), variants.compile_s());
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
      bench::AddCatalogueRecall(e, s, dbs, &score.truth_visible, &score.found_visible);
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
  return 0;
}
