// A whole pick's latency (issue 16, item 1): simulated box scenes of 10
// objects mixed from the shipped models, each picked once by Pick with its own
// recognition, as `grasprt pick` does: recognition, grasp selection, IK,
// planning and the whole pick, median / p95 / p99 over every pick (failures
// and timeouts included), with catalogues of 1, 5, 10 and 50 artifacts
// (catalog_variants.h). Every scene starts cold: fresh recognition and pick
// workspaces (--warm: one pair kept across the scenes, as a robot's loop
// keeps them, to measure what they save). One failure model is kept across the scenes of a catalogue, as
// a robot keeps it between picks. --threads N: recognition's and the
// pick's (RecognitionOptions::threads, PickOptions::threads; default 1, as
// the build before them ran).
//
// Today's figures first: --json FILE writes every pick's times; --compare
// FILE (written by another build, e.g. a worktree of the previous main, on
// the same scenes) prints that build's rows first and the ratios of this
// one's to them.
//   pick_latency_bench [--scenes 50] [--first-seed 1] [--sizes 1,5,10,50] [--threads 1]
//                      [--label NAME] [--json FILE] [--compare FILE] [--warm] [--quiet]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_cli.h"
#include "catalog_variants.h"
#include "concurrent_picks.h"
#include "graspdb/grasping/pick.h"
#include "graspdb/report/progress.h"
#include "recognition_eval.h"

namespace {

using namespace graspdb;
using nlohmann::json;

// The stages timed, in the order printed.
const std::vector<std::string>& Stages() {
  static const std::vector<std::string> stages = {"recognition", "selection", "ik", "planning", "pick"};
  return stages;
}

// One catalogue's run: per stage, every pick's time (ms).
struct Run {
  int artifacts = 0, picks = 0, ok = 0, timeouts = 0;
  int truth_visible = 0, found_visible = 0, false_detections = 0;
  std::map<std::string, std::vector<double>> ms;
};

json ToJson(const Run& r) {
  return {{"artifacts", r.artifacts}, {"picks", r.picks}, {"ok", r.ok}, {"timeouts", r.timeouts},
          {"truth_visible", r.truth_visible}, {"found_visible", r.found_visible},
          {"false_detections", r.false_detections}, {"ms", r.ms}};
}

Run FromJson(const json& j) {
  Run r;
  r.artifacts = j.at("artifacts");
  r.picks = j.at("picks");
  r.ok = j.at("ok");
  r.timeouts = j.at("timeouts");
  r.truth_visible = j.at("truth_visible");
  r.found_visible = j.at("found_visible");
  r.false_detections = j.at("false_detections");
  r.ms = j.at("ms").get<std::map<std::string, std::vector<double>>>();
  return r;
}

double Median(const Run& r, const std::string& stage) { return bench::Quantile(r.ms.at(stage), 0.5); }

// Recognition's own steps (RecognitionTimings), medians.
const std::vector<std::string>& RecognitionSteps() {
  static const std::vector<std::string> steps = {"preprocess", "primitives", "graph", "matching", "verification",
                                                 "icp"};
  return steps;
}

void PrintRecognitionSteps(const std::string& label, const Run& r) {
  std::printf("| %s | %d |", label.c_str(), r.artifacts);
  for (const std::string& s : RecognitionSteps()) std::printf(" %.1f |", Median(r, "recognition." + s));
  std::printf("\n");
}

void PrintHeader() {
  std::printf("| build | artifacts | picks | ok | timeouts |");
  for (const std::string& s : Stages()) std::printf(" %s ms: median / p95 / p99 |", s.c_str());
  std::printf(" recall (>= 50 %% visible) | false detections |\n|---|---|---|---|---|");
  for (size_t i = 0; i < Stages().size(); ++i) std::printf("---|");
  std::printf("---|---|\n");
}

void PrintRow(const std::string& label, const Run& r) {
  std::printf("| %s | %d | %d | %d | %d |", label.c_str(), r.artifacts, r.picks, r.ok, r.timeouts);
  for (const std::string& s : Stages()) {
    const std::vector<double>& v = r.ms.at(s);
    std::printf(" %.1f / %.1f / %.1f |", bench::Quantile(v, 0.5), bench::Quantile(v, 0.95), bench::Quantile(v, 0.99));
  }
  std::printf(" %.1f %% (%d/%d) | %d |\n", 100.0 * r.found_visible / std::max(1, r.truth_visible), r.found_visible,
              r.truth_visible, r.false_detections);
}

// This build's quantiles over the other's, per stage.
void PrintRatio(const Run& now, const Run& before) {
  std::printf("| ratio | %d | | | |", now.artifacts);
  for (const std::string& s : Stages()) {
    const std::vector<double>&a = now.ms.at(s), &b = before.ms.at(s);
    auto ratio = [&](double q) { return bench::Quantile(a, q) / std::max(1e-9, bench::Quantile(b, q)); };
    std::printf(" %.2f / %.2f / %.2f |", ratio(0.5), ratio(0.95), ratio(0.99));
  }
  std::printf(" | |\n");
}

}  // namespace

int main(int argc, char** argv) {
  const bool quiet = bench::TakeFlag(&argc, argv, "--quiet");
  const bool warm = bench::TakeFlag(&argc, argv, "--warm");
  int scene_count = 50;
  uint64_t first_seed = 1;
  std::vector<int> sizes = {1, 5, 10, 50};
  int threads = 1;
  std::string label = "this build", json_out, compare;
  for (int i = 1; i < argc; i += 2) {
    const std::string f = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "pick_latency_bench: %s needs a value\n", f.c_str());
      return 2;
    }
    const std::string v = argv[i + 1];
    if (f == "--scenes") {
      scene_count = std::atoi(v.c_str());
    } else if (f == "--first-seed") {
      first_seed = std::strtoull(v.c_str(), nullptr, 10);
    } else if (f == "--sizes") {
      sizes.clear();
      std::stringstream list(v);
      for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::atoi(item.c_str()));
    } else if (f == "--threads") {
      threads = std::atoi(v.c_str());
    } else if (f == "--label") {
      label = v;
    } else if (f == "--json") {
      json_out = v;
    } else if (f == "--compare") {
      compare = v;
    } else {
      std::fprintf(stderr,
                   "usage: pick_latency_bench [--scenes 50] [--first-seed 1] [--sizes 1,5,10,50] [--threads 1] [--label NAME] "
                   "[--json FILE] [--compare FILE] [--warm] [--quiet]\n");
      return 2;
    }
  }
  if (scene_count < 1 || threads < 1 || sizes.empty() || *std::min_element(sizes.begin(), sizes.end()) < 1) {
    std::fprintf(stderr, "pick_latency_bench: --scenes, --threads and every --sizes entry must be at least 1\n");
    return 2;
  }
  // The other build's runs, checked to be on the same scenes.
  json before;
  std::map<int, Run> previous;
  if (!compare.empty()) {
    std::ifstream in(compare);
    before = json::parse(in, nullptr, false);
    if (!in || before.is_discarded() || !before.contains("runs")) {
      std::fprintf(stderr, "pick_latency_bench: %s is not a pick_latency_bench --json file\n", compare.c_str());
      return 2;
    }
    if (before.value("scenes", 0) != scene_count || before.value("first_seed", uint64_t(0)) != first_seed) {
      std::fprintf(stderr, "pick_latency_bench: %s has %d scenes from seed %llu, not %d from %llu\n", compare.c_str(),
                   before.value("scenes", 0), (unsigned long long)before.value("first_seed", uint64_t(0)),
                   scene_count, (unsigned long long)first_seed);
      return 2;
    }
    try {
      for (const json& j : before.at("runs")) {
        Run r = FromJson(j);
        for (const std::string& stage : Stages())
          if (!r.ms.count(stage)) throw std::runtime_error("a run has no " + stage + " times");
        const int artifacts = r.artifacts;
        previous[artifacts] = std::move(r);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pick_latency_bench: %s: %s\n", compare.c_str(), e.what());
      return 2;
    }
    if (before.value("warm", false) != warm) {
      std::fprintf(stderr, "pick_latency_bench: %s was run %s --warm; run this one the same way\n", compare.c_str(),
                   warm ? "without" : "with");
      return 2;
    }
  }

  const std::string source = GRASPDB_SOURCE_DIR;
  bench::CatalogVariants catalogue;
  std::string error;
  if (!catalogue.Compile(source, *std::max_element(sizes.begin(), sizes.end()), &error)) {
    std::fprintf(stderr, "pick_latency_bench: %s\n", error.c_str());
    return 1;
  }
  std::vector<recognition::Database> databases(catalogue.paths().size());
  for (size_t i = 0; i < databases.size(); ++i)
    if (const auto r = recognition::Database::Load(catalogue.paths()[i], &databases[i]); !r) {
      std::fprintf(stderr, "pick_latency_bench: %s\n", r.message.c_str());
      return 1;
    }
  grasping::RobotModel robot;
  if (!bench::LoadShippedArm(source, &robot)) return 1;

  // The scenes: 10 objects mixed from the shipped models over the whole box, Kinect noise.
  sim::ModelLibrary library(source + "/models/objects/catalog.json");
  std::vector<bench::EvalScene> scenes;
  {
    report::Progress progress("pick_latency_bench scenes", scene_count, quiet);
    for (int s = 0; s < scene_count; ++s) {
      progress.Update(s);
      scenes.push_back(bench::MakeScene(first_seed + uint64_t(s), &library, 1.0, true,
                                        primitives::TransportBox().inner_size, bench::ModelNames(), 10));
    }
  }

  std::vector<Run> runs;
  report::Progress progress("pick_latency_bench picks", double(sizes.size() * scenes.size()), quiet);
  for (size_t k = 0; k < sizes.size(); ++k) {
    Run run;
    std::vector<const recognition::Database*> dbs;
    for (int i = 0; i < sizes[k] && i < int(databases.size()); ++i) dbs.push_back(&databases[size_t(i)]);
    run.artifacts = int(dbs.size());
    grasping::SegmentFailureModel failures;
    recognition::RecognitionWorkspace kept_recognition_workspace;
    grasping::PickWorkspace kept_pick_workspace;
    for (size_t s = 0; s < scenes.size(); ++s) {
      progress.Update(double(k * scenes.size() + s), std::to_string(run.artifacts) + " artifacts");
      recognition::RecognitionWorkspace fresh_recognition_workspace;
      grasping::PickWorkspace fresh_pick_workspace;
      recognition::RecognitionWorkspace& recognition_workspace =
          warm ? kept_recognition_workspace : fresh_recognition_workspace;
      grasping::PickWorkspace& pick_workspace = warm ? kept_pick_workspace : fresh_pick_workspace;
      grasping::PickRequest request;
      request.databases = dbs;
      request.scan = &scenes[s].cloud;
      request.recognition_options.preprocess.crop = true;
      request.recognition_options.threads = threads;
      request.options.threads = threads;
      request.recognition_workspace = &recognition_workspace;
      request.robot = &robot;
      request.world = grasping::DefaultPickWorld(robot.dof());
      request.failure_model = &failures;
      request.workspace = &pick_workspace;
      const grasping::PickResult pick = grasping::Pick(request);
      ++run.picks;
      run.ok += bool(pick);
      run.timeouts += pick.status == grasping::PickStatus::kTimeout;
      run.ms["recognition"].push_back(1000 * pick.recognition_s);
      run.ms["selection"].push_back(1000 * pick.timings.selection_s);
      run.ms["ik"].push_back(1000 * pick.timings.ik_s);
      run.ms["planning"].push_back(1000 * pick.timings.planning_s);
      run.ms["pick"].push_back(1000 * pick.timings.total_s);
      const recognition::RecognitionTimings& rt = pick.recognition.timings;
      const double steps_s[] = {rt.preprocess_s, rt.primitives_s, rt.graph_s, rt.matching_s, rt.verification_s, rt.icp_s};
      for (size_t i = 0; i < RecognitionSteps().size(); ++i)
        run.ms["recognition." + RecognitionSteps()[i]].push_back(1000 * steps_s[i]);
      // Recall of the catalogue's models, and detections that match no object.
      std::vector<bench::Detection> detections;
      for (const auto& o : pick.recognition.objects) detections.push_back({o.model, o.X_WO});
      bench::Score score;
      bench::ScoreScene(scenes[s], detections, dbs, &score);
      run.false_detections += score.detections - score.correct;
      bench::AddCatalogueRecall(scenes[s], score, dbs, &run.truth_visible, &run.found_visible);
    }
    runs.push_back(std::move(run));
  }
  progress.Clear();

  std::printf(
      "pick_latency_bench: %d box scenes of 10 objects (seeds %llu-%llu, mixed from the shipped models, Kinect noise), "
      "the shipped arm and world, %d thread(s), %s; %d variants compiled in %.1f s\n\n",
      scene_count, (unsigned long long)first_seed, (unsigned long long)(first_seed + uint64_t(scene_count) - 1),
      threads, warm ? "workspaces kept across the scenes (--warm)" : "cold workspaces per scene", catalogue.variants(), catalogue.compile_s());
  if (!compare.empty())
    std::printf("Beside: %s (%s), %d thread(s).\n\n", before.value("label", compare).c_str(), compare.c_str(),
                before.value("threads", 1));
  PrintHeader();
  for (const auto& [artifacts, r] : previous) PrintRow(before.value("label", compare), r);
  for (const Run& r : runs) PrintRow(label, r);
  for (const Run& r : runs)
    if (previous.count(r.artifacts)) PrintRatio(r, previous.at(r.artifacts));
  std::printf("\nRecognition's steps, medians (ms):\n\n| build | artifacts |");
  for (const std::string& s : RecognitionSteps()) std::printf(" %s |", s.c_str());
  std::printf("\n|---|---|");
  for (size_t i = 0; i < RecognitionSteps().size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const auto& [artifacts, r] : previous) {
    bool all = true;
    for (const std::string& step : RecognitionSteps()) all = all && r.ms.count("recognition." + step);
    if (all) PrintRecognitionSteps(before.value("label", compare), r);
  }
  for (const Run& r : runs) PrintRecognitionSteps(label, r);
  // How the catalogue scales, in this build.
  std::map<int, const Run*> by_size;
  for (const Run& r : runs) by_size[r.artifacts] = &r;
  if (by_size.count(5) && by_size.count(50))
    std::printf("\nWhole pick, 50 artifacts over 5: %.2f (median); recognition %.2f.\n",
                Median(*by_size[50], "pick") / Median(*by_size[5], "pick"),
                Median(*by_size[50], "recognition") / Median(*by_size[5], "recognition"));
  std::printf(
      "\nselection: to the first candidate through IK (PickTimings::selection_s); ik and planning: summed over the "
      "candidates tried; pick: the whole call, recognition included. Every pick counts, failed or timed out.\n");

  if (!json_out.empty()) {
    json out = {{"label", label}, {"scenes", scene_count}, {"first_seed", first_seed}, {"objects", 10},
                {"threads", threads}, {"warm", warm}, {"runs", json::array()}};
    for (const Run& r : runs) out["runs"].push_back(ToJson(r));
    const std::string tmp = json_out + ".tmp";
    std::ofstream file(tmp);
    file << out.dump(1) << "\n";
    file.close();
    if (!file || std::rename(tmp.c_str(), json_out.c_str()) != 0) {
      std::fprintf(stderr, "pick_latency_bench: cannot write %s\n", json_out.c_str());
      return 1;
    }
  }
  return 0;
}
