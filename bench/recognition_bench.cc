// Recognition on simulated piles: recall by visibility, precision, pose
// error (ADD-S and symmetry-aware rotation), time per scan by stage; and the
// primitive stage against CGAL's Efficient RANSAC without predetermined
// radii, on the same scenes.
//   recognition_bench [--scenes N] [--first-seed S] [--drop-area A] [--verbose]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "graspdb/runtime/preprocess.h"
#include "graspdb/runtime/recognition.h"
#include "recognition_eval.h"

namespace {

using namespace graspdb;

struct PrimitiveStats {
  std::vector<double> ms, radius_error;
  int found = 0, spurious = 0;
};

// A scene primitive is genuine when it lies on a primitive of a true object
// (same type; axis, centre or plane within 5 mm and 10 degrees).
void ScorePrimitives(const bench::EvalScene& e, const std::vector<runtime::DetectedPrimitive>& found,
                     const std::vector<const runtime::Database*>& dbs, double ms, PrimitiveStats* s) {
  s->ms.push_back(ms);
  for (const auto& d : found) {
    const Primitive& p = d.primitive;
    double best_err = INFINITY;
    bool genuine = false;
    for (const auto& t : e.scan.truth) {
      const runtime::Database* db = nullptr;
      for (const auto* x : dbs)
        if (x->name() == t.model) db = x;
      if (!db) continue;
      for (const Primitive& m : db->artifact().primitives) {
        if (m.type != p.type) continue;
        const Eigen::Vector3d c = t.X_WO * m.position, a = t.X_WO.linear() * m.direction;
        bool close = false;
        if (p.type == PrimitiveType::kCylinder)
          close = (p.position - c).cross(a).norm() < 0.005 && std::abs(p.direction.dot(a)) > std::cos(10 * M_PI / 180);
        if (p.type == PrimitiveType::kSphere) close = (p.position - c).norm() < 0.005;
        if (p.type == PrimitiveType::kPlane)
          close = p.direction.dot(a) > std::cos(10 * M_PI / 180) && std::abs((p.position - c).dot(a)) < 0.005;
        if (close) {
          genuine = true;
          if (p.type != PrimitiveType::kPlane) best_err = std::min(best_err, std::abs(p.radius - m.radius));
        }
      }
    }
    ++s->found;
    if (!genuine) ++s->spurious;
    if (genuine && std::isfinite(best_err)) s->radius_error.push_back(best_err);
  }
}

std::string F(double v, int decimals = 1) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 50;
  uint64_t first = 1;
  double drop_area = 0.35;
  bool verbose = false, noise = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc) scenes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--first-seed") && i + 1 < argc) first = uint64_t(std::atoll(argv[++i]));
    else if (!std::strcmp(argv[i], "--drop-area") && i + 1 < argc) drop_area = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--verbose")) verbose = true;
    else if (!std::strcmp(argv[i], "--noise-off")) noise = false;
  }
  const std::string source = GRASPDB_SOURCE_DIR;
  sim::ModelLibrary library(source + "/models/objects/catalog.json");
  std::vector<runtime::Database> databases(bench::ModelNames().size());
  std::vector<const runtime::Database*> dbs;
  for (size_t i = 0; i < databases.size(); ++i) {
    const auto r = runtime::Database::Load(source + "/databases/" + bench::ModelNames()[i] + ".graspdb", &databases[i]);
    if (!r) {
      std::cerr << r.message << "\n";
      return 2;
    }
    dbs.push_back(&databases[i]);
  }

  bench::Score score;
  PrimitiveStats ours, free_radii;
  std::vector<double> total, preprocess, primitives, graph, matching, verification, icp;
  int partly = 0, objects = 0, skipped = 0;
  runtime::RecognitionWorkspace ws;
  for (uint64_t seed = first; seed < first + uint64_t(scenes); ++seed) {
    bench::EvalScene e;
    try {
      e = bench::MakeScene(seed, &library, drop_area, noise);
    } catch (const sim::SimError& err) {
      std::cerr << "seed " << seed << ": " << err.what() << " (skipped)\n";
      ++skipped;
      continue;
    }
    for (const auto& t : e.scan.truth) {
      ++objects;
      partly += t.visible_fraction >= 0.2 && t.visible_fraction <= 0.8;
    }
    runtime::RecognitionRequest req;
    req.databases = dbs;
    req.scan = &e.cloud;
    const runtime::RecognitionResult r = runtime::Recognize(req, &ws);
    std::vector<bench::Detection> detections;
    for (const auto& o : r.objects) detections.push_back({o.model, o.X_WO});
    const int before = score.correct, truth_before = score.truth_visible, found_before = score.found_visible;
    bench::ScoreScene(e, detections, dbs, &score);
    total.push_back(r.timings.total);
    preprocess.push_back(r.timings.preprocess);
    primitives.push_back(r.timings.primitives);
    graph.push_back(r.timings.graph);
    matching.push_back(r.timings.matching);
    verification.push_back(r.timings.verification);
    icp.push_back(r.timings.icp);
    ScorePrimitives(e, r.scene_primitives, dbs, r.timings.primitives, &ours);
    // The peer for the primitive stage: Efficient RANSAC with free radii
    // (10-100 mm) on the same preprocessed points, same tolerances.
    {
      runtime::PrimitivesRequest pr;
      pr.scan = &e.cloud;
      const auto t0 = std::chrono::steady_clock::now();
      runtime::PrimitivesResult p = runtime::DetectScanPrimitives(pr);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      // Its time without preprocessing, as ours is reported.
      ScorePrimitives(e, p.primitives, dbs, ms - r.timings.preprocess, &free_radii);
    }
    if (verbose)
      std::cout << "seed " << seed << ": " << e.scan.truth.size() << " objects, " << detections.size() << " detections, "
                << score.correct - before << " correct, visible>=50%: " << score.found_visible - found_before << "/"
                << score.truth_visible - truth_before << ", " << F(r.timings.total) << " ms\n";
  }

  const double recall = double(score.found_visible) / std::max(1, score.truth_visible);
  const double precision = double(score.correct) / std::max(1, score.detections);
  std::cout << "\n" << scenes - skipped << " scenes (seeds " << first << ".." << first + uint64_t(scenes) - 1 << ", "
            << skipped << " skipped), " << objects << " objects, drop area " << drop_area << " of the floor; "
            << partly << " objects (" << F(100.0 * partly / std::max(1, objects)) << " %) 20-80 % visible.\n\n";
  std::cout << "| metric | ours | target | paper |\n|---|---|---|---|\n";
  std::cout << "| recall, objects >= 50 % visible | " << F(100 * recall) << " % (" << score.found_visible << "/"
            << score.truth_visible << ") | >= 95 % | 76 % |\n";
  std::cout << "| recall, all objects present | " << F(100.0 * score.found_all / std::max(1, score.truth_all)) << " % ("
            << score.found_all << "/" << score.truth_all << ") | | 76 % |\n";
  std::cout << "| precision | " << F(100 * precision) << " % (" << score.correct << "/" << score.detections
            << ") | >= 98 % | |\n";
  std::cout << "| ADD-S median / p95 | " << F(1000 * bench::Quantile(score.adds, 0.5), 2) << " / "
            << F(1000 * bench::Quantile(score.adds, 0.95), 2) << " mm | <= 2 mm | |\n";
  std::cout << "| rotation error median / p95 (symmetry-aware) | " << F(bench::Quantile(score.rotation, 0.5) * 180 / M_PI, 2)
            << " / " << F(bench::Quantile(score.rotation, 0.95) * 180 / M_PI, 2) << " deg | <= 1 deg | |\n";
  std::cout << "| time per scan median / p95 | " << F(bench::Quantile(total, 0.5)) << " / " << F(bench::Quantile(total, 0.95))
            << " ms | <= 300 ms | 5 s |\n\n";
  std::cout << "| stage | median (ms) | p95 (ms) |\n|---|---|---|\n";
  const std::pair<const char*, std::vector<double>*> stages[] = {{"preprocess", &preprocess}, {"primitives", &primitives},
                                                                 {"graph", &graph},           {"matching", &matching},
                                                                 {"verification", &verification}, {"icp", &icp},
                                                                 {"total", &total}};
  for (const auto& [name, v] : stages)
    std::cout << "| " << name << " | " << F(bench::Quantile(*v, 0.5)) << " | " << F(bench::Quantile(*v, 0.95)) << " |\n";
  std::cout << "\nRecall by visible fraction:\n\n| visible | objects | found |\n|---|---|---|\n";
  for (int b = 0; b < 5; ++b) {
    int n = 0, f = 0;
    for (const auto& [v, found] : score.by_visibility)
      if (v >= 0.2 * b && (v < 0.2 * (b + 1) || (b == 4 && v <= 1.0))) {
        ++n;
        f += found;
      }
    std::cout << "| " << F(20.0 * b, 0) << "-" << F(20.0 * (b + 1), 0) << " % | " << n << " | "
              << (n ? F(100.0 * f / n) + " %" : std::string("-")) << " |\n";
  }
  std::cout << "\nPrimitive stage, same scenes and preprocessing:\n\n| detector | time median (ms) | primitives | spurious | "
               "radius error median (mm) |\n|---|---|---|---|---|\n";
  for (const auto& [name, s] : {std::pair<const char*, PrimitiveStats*>{"Efficient RANSAC + predetermined radii (ours)", &ours},
                                {"CGAL Efficient RANSAC, free radii 10-100 mm", &free_radii}})
    std::cout << "| " << name << " | " << F(bench::Quantile(s->ms, 0.5)) << " | " << s->found << " | " << s->spurious << " ("
              << F(100.0 * s->spurious / std::max(1, s->found)) << " %) | " << F(1000 * bench::Quantile(s->radius_error, 0.5), 2)
              << " |\n";
  return 0;
}
