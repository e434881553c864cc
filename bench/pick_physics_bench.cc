// Physical picks beyond box clearing (issue 7's remaining targets):
//  - coverage: the share of settled object poses (piles of 10, true poses)
//    that have at least one feasible grasp (through the height map, IK and
//    every planned segment, lift and carry included);
//  - the paper's single-object experiment: one object at a random settled
//    pose, recognised, picked and executed in physics; time to the first
//    collision-free grasp, to the first reachable one (IK), per successful
//    reach plan, and the success rate.
//  - with --push, the share of objects without a feasible grasp that have
//    one after a single push (planned on the same pile, checked
//    independently, executed in physics on a fresh copy of it, scanned
//    again) — issue 14's "after at most one push".
// Usage: pick_physics_bench [--piles N] [--singles N] [--cans N [--cans-first-seed S] [--lone MODEL]] [--baseline DIR] [--columns] [--push]
//                           [--no-roll] [--unexplained-columns] [--arm kinematic|simulated]
//   --baseline DIR: coverage also with the artifacts in DIR (e.g. an earlier
//     commit's databases/), in the same run, for a before/after;
//   --columns: coverage also with the neighbours as height-map columns;
//   --cans N: N single cans (scene seeds from --cans-first-seed, 7000), the
//     ones without a grasp pushed (a roll, by a wall) and picked after;
//     with --lone MODEL, N of MODEL, each the last of 6 dropped (anywhere
//     in the box, as clearing leaves its last object);
//   --no-roll: the singles' and cans' pushes are slides only (the roll's A/B);
//   --unexplained-columns: unexplained scan points raise their columns to
//     the floor (PickOptions::unexplained_to_floor, the A/B of its bands);
//   --arm simulated: picks and pushes executed by the simulated arm
//     (sim::SceneRequest::arm), not the gripper moved along the TCP path;
//   --piles 0: no coverage.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench_cli.h"
#include "graspdb/grasping/pick.h"
#include "graspdb/grasping/pick_diagnosis.h"
#include "graspdb/io/joint_limits_file.h"
#include "graspdb/report/progress.h"
#include "graspdb/grasping/push.h"
#include "graspdb/sim/motion_check.h"
#include "graspdb/sim/pick_execution.h"
#include "graspdb/sim/push_execution.h"
#include "graspdb/sim/scene.h"

namespace {

using namespace graspdb;

const std::string kSource = GRASPDB_SOURCE_DIR;
const char* kModels[] = {"dumbbell", "pipe_tee", "pipe_elbow", "can", "box"};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v[i];
}

// The shipped models' artifacts in `dir`, in kModels' order.
struct DatabaseSet {
  std::vector<std::unique_ptr<recognition::Database>> dbs;
  std::vector<const recognition::Database*> list;
  bool Load(const std::string& dir) {
    for (const char* m : kModels) {
      auto db = std::make_unique<recognition::Database>();
      const auto r = recognition::Database::Load(dir + "/" + m + ".graspdb", db.get());
      if (!r) {
        std::fprintf(stderr, "pick_physics_bench: %s\n", r.message.c_str());
        return false;
      }
      list.push_back(db.get());
      dbs.push_back(std::move(db));
    }
    return true;
  }
};

struct Setup {
  std::vector<const recognition::Database*> list;
  grasping::RobotModel robot;
  bool quiet = false;  // no progress line
  bool simulate_arm = false;  // --arm simulated
  grasping::PushOptions push;  // the singles' and cans' pushes (--no-roll: slides only)
  bool unexplained_to_floor = false;  // --unexplained-columns (PickOptions::unexplained_to_floor)
  sim::ModelLibrary library{kSource + "/models/objects/catalog.json"};
  size_t Index(const std::string& model) const {
    for (size_t i = 0; i < list.size(); ++i)
      if (list[i]->name() == model) return i;
    return list.size();
  }
};

sim::SceneRequest SceneFor(Setup& s, std::vector<std::pair<std::string, int>> objects, uint64_t seed) {
  sim::SceneRequest r;
  r.objects = std::move(objects);
  r.seed = seed;
  r.catalog = kSource + "/models/objects/catalog.json";
  r.library = &s.library;
  r.gripper = s.list.front()->artifact().gripper;
  if (s.simulate_arm) {
    const grasping::PickWorld world = grasping::DefaultPickWorld(s.robot.dof());
    r.arm = sim::SceneRequest::Arm{&s.robot, world.X_WB, world.q_start};
  }
  return r;
}

// Every object of the scan at its true pose, its own pixels as support:
// the others are recognised neighbours of the one picked.
recognition::RecognitionResult TruthAsRecognised(const Setup& s, const sim::Scan& scan) {
  return sim::TrueRecognition(scan, [&](const std::string& model) { return s.Index(model); });
}

// The pick of object i alone (the others its neighbours), in the default world.
// A pick of `cloud` with `databases` in the default world, the bench's options set.
grasping::PickRequest BaseRequest(const Setup& s, const std::vector<const recognition::Database*>& databases,
                                  const recognition::ScanCloud& cloud) {
  grasping::PickRequest request;
  request.databases = databases;
  request.scan = &cloud;
  request.robot = &s.robot;
  request.world = grasping::DefaultPickWorld(s.robot.dof());
  request.options.unexplained_to_floor = s.unexplained_to_floor;
  return request;
}

grasping::PickRequest PickOf(const Setup& s, const std::vector<const recognition::Database*>& databases,
                             const recognition::ScanCloud& cloud, const recognition::RecognitionResult& all, size_t i,
                             bool exact_neighbours) {
  grasping::PickRequest request = BaseRequest(s, databases, cloud);
  request.recognition = &all;
  request.only_object = i;
  request.options.exact_neighbours = exact_neighbours;
  return request;
}

struct PushCounts {
  int tried = 0, planned = 0, colliding = 0, executed = 0, moved = 0, force_limited = 0, lost = 0;
  double stroke_peak_force = 0, peak_force = 0, stroke_sustained_force = 0;
};

// One push of the object `request` could not pick (scene object `index`),
// planned on that scan, checked against the truth and executed on a fresh
// copy of the pile (`pile` settles as the scan's did); then a new scan at
// the true poses and the same pick of that object. 1 if it now has a
// feasible grasp.
int PushThenPick(Setup& s, const std::vector<const recognition::Database*>& databases, const sim::SceneRequest& pile,
                 const grasping::PickRequest& request, size_t index, bool exact_neighbours, PushCounts* n) {
  ++n->tried;
  const grasping::PushResult push = grasping::PlanPush(request, s.push);
  if (!push) return 0;
  ++n->planned;
  const auto scene = sim::Scene::Create(pile);
  grasping::RobotModel closed = s.robot;
  closed.AttachGripper(databases.front()->artifact().gripper, 0.0);
  const Eigen::Isometry3d X_WB = request.world.X_WB;
  if (sim::CheckMotion(*scene, int(index), closed, X_WB, push.segments).colliding) return ++n->colliding, 0;
  const int before = int(scene->objects().size());
  const sim::PushExecution done = sim::ExecutePush(scene.get(), int(index), closed, X_WB, push);
  ++n->executed;
  n->moved += bool(done);
  n->force_limited += done.force_limited;
  n->stroke_peak_force = std::max(n->stroke_peak_force, done.stroke_peak_force);
  n->stroke_sustained_force = std::max(n->stroke_sustained_force, done.stroke_sustained_force);
  n->peak_force = std::max(n->peak_force, done.peak_force);
  int present = 0;
  for (const sim::SceneObject& o : scene->objects()) present += o.present;
  n->lost += before - present;
  if (!scene->objects()[index].present) return 0;
  const sim::Scan scan = sim::RenderScan(*scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), 11);
  const recognition::ScanCloud cloud = sim::ToScanCloud(scan);
  const recognition::RecognitionResult all = TruthAsRecognised(s, scan);
  for (size_t i = 0; i < scan.truth.size(); ++i)
    if (scan.truth[i].index == index) return bool(grasping::Pick(PickOf(s, databases, cloud, all, i, exact_neighbours)));
  return 0;
}

// Coverage on `piles` piles of each kind: every present object at its true
// pose, its own pixels as support, picked alone.
void Coverage(Setup& s, const std::vector<const recognition::Database*>& databases, const std::string& label,
              int piles, bool exact_neighbours, bool push = false) {
  std::printf("\nCoverage: settled objects (true poses) with at least one feasible grasp; artifacts %s; neighbours %s\n",
              label.c_str(),
              exact_neighbours ? "exact (their artifacts' shapes; PickOptions::exact_neighbours, the default)"
                               : "as height-map columns of their points (exact_neighbours = false, before issue 14)");
  std::printf("%-28s %8s %9s %9s", "piles", "objects", "feasible", "share");
  if (push) std::printf(" %9s %9s", "≤1 push", "share");
  std::printf("\n");
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, int>>>> kinds = {
      {"10 pipe tees", {{"pipe_tee", 10}}},
      {"mixed (2 of each model)", {{"dumbbell", 2}, {"pipe_tee", 2}, {"pipe_elbow", 2}, {"can", 2}, {"box", 2}}}};
  for (const auto& [name, objects] : kinds) {
    int total = 0, feasible = 0;
    std::map<std::string, std::pair<int, int>> per_model;
    std::map<std::string, int> freed;  // per model: infeasible objects a push made graspable
    PushCounts pushes;
    grasping::BlockerTally blockers;  // of the objects without a feasible grasp
    report::Progress progress("coverage: " + name, piles, s.quiet);
    for (int p = 0; p < piles; ++p) {
      progress.Update(p);
      const auto scene = sim::Scene::Create(SceneFor(s, objects, 9100 + uint64_t(p)));
      const sim::Scan scan = sim::RenderScan(*scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), 11);
      const recognition::ScanCloud cloud = sim::ToScanCloud(scan);
      const recognition::RecognitionResult all = TruthAsRecognised(s, scan);
      for (size_t i = 0; i < all.objects.size(); ++i) {
        const grasping::PickRequest request = PickOf(s, databases, cloud, all, i, exact_neighbours);
        const grasping::PickResult pick = grasping::Pick(request);
        const bool ok = bool(pick);
        const std::string& model = all.objects[i].model;
        if (!ok) {
          blockers.Add(grasping::DiagnosePick(request, pick));
          if (push) freed[model] += PushThenPick(s, databases, SceneFor(s, objects, 9100 + uint64_t(p)), request,
                                                 scan.truth[i].index, exact_neighbours, &pushes);
        }
        ++total;
        feasible += ok;
        per_model[model].first += 1;
        per_model[model].second += ok;
      }
    }
    progress.Clear();
    int freed_total = 0;
    for (const auto& [model, n] : freed) freed_total += n;
    auto row = [&](const std::string& label, int n, int ok, int after) {
      std::printf("%-28s %8d %9d %8.1f %%", label.c_str(), n, ok, 100.0 * ok / std::max(1, n));
      if (push) std::printf(" %9d %8.1f %%", ok + after, 100.0 * (ok + after) / std::max(1, n));
      std::printf("\n");
    };
    row(name, total, feasible, freed_total);
    for (const auto& [model, counts] : per_model) row("  " + model, counts.first, counts.second, freed[model]);
    if (push)
      std::printf("pushes: %d planned of %d tried, %d colliding under the independent check, %d executed "
                  "(%d moved the object, %d stopped at the force limit; peak force %.1f N on the strokes, %.1f N held "
                  "for 10 ms, %.1f N in all), %d objects lost\n",
                  pushes.planned, pushes.tried, pushes.colliding, pushes.executed, pushes.moved,
                  pushes.force_limited, pushes.stroke_peak_force, pushes.stroke_sustained_force, pushes.peak_force,
                  pushes.lost);
    std::printf(
        "\nWhy the %s objects without a feasible grasp have none (every candidate's stage and contacts):\n\n%s\n",
        name.c_str(), blockers.Markdown().c_str());
  }
}

// The single object's scan and its pick in the default world.
struct SinglePick {
  std::size_t object = 0;  // the scene object it is (the only one present)
  recognition::ScanCloud cloud;
  grasping::PickRequest request;
  grasping::PickResult pick;
};

void PickSingle(const Setup& s, const sim::Scene& scene, uint64_t noise_seed, SinglePick* out) {
  out->cloud = sim::ToScanCloud(
      sim::RenderScan(scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), noise_seed));
  out->request = BaseRequest(s, s.list, out->cloud);
  out->pick = grasping::Pick(out->request);
}

// The single's planned pick executed in physics (the object is scene object 0).
sim::ExecutionResult ExecuteSingle(const Setup& s, sim::Scene* scene, const SinglePick& single) {
  grasping::RobotModel arm = s.robot;
  arm.AttachGripper(s.list.front()->artifact().gripper, single.pick.grasp.opening);
  return sim::ExecutePick(scene, single.object, arm, single.request.world.X_WB, single.pick, sim::ExecutionOptions());
}

// As box clearing does when nothing can be grasped: one push of the object,
// planned on the scan, checked independently and executed in physics;
// false (with `why`) if none was planned, checked free and moved it.
bool PushSingle(const Setup& s, sim::Scene* scene, const SinglePick& failed, std::string* why,
                std::optional<grasping::PushKind>* planned = nullptr) {
  grasping::PickRequest request = failed.request;
  request.recognition = &failed.pick.recognition;
  const grasping::PushResult push = grasping::PlanPush(request, s.push);
  if (!push) return *why = "push: " + push.message, false;
  if (planned) *planned = push.kind;
  grasping::RobotModel closed = s.robot;
  closed.AttachGripper(s.list.front()->artifact().gripper, 0.0);
  const Eigen::Isometry3d X_WB = request.world.X_WB;
  if (sim::CheckMotion(*scene, int(failed.object), closed, X_WB, push.segments).colliding)
    return *why = "push: colliding under the independent check", false;
  const sim::PushExecution done = sim::ExecutePush(scene, int(failed.object), closed, X_WB, push);
  if (!done) return *why = "push: " + done.message, false;
  return true;
}

// Lone objects: `dropped` objects of one model dropped (scene seeds
// first_seed...), all but one (seed modulo `dropped`) taken out, the box
// settled again. One dropped (the cans' experiment, as before) lands over
// the same corner every time, the scene's first drop cell; the last of a
// pile of kLoneDrop lies anywhere, by a wall as often as a pile pushes its
// objects there: as clearing leaves its last object. Each is recognised
// and picked; those without a grasp diagnosed, pushed (a roll, for a lying
// can by a wall), scanned again and picked in physics. Each one without a
// pick is listed with where it lies: its distance to the nearest wall and
// its z axis' height (+-1: lying flat, for the elbow).
constexpr int kLoneDrop = 6;
void LoneObjects(Setup& s, const std::string& model, int dropped, int scenes, uint64_t first_seed) {
  std::printf("\nLone %s, the last of %d dropped (scene seeds %llu-%llu): recognised and picked; those without a grasp "
              "pushed, scanned again, picked in physics\n",
              model.c_str(), dropped, (unsigned long long)first_seed,
              (unsigned long long)(first_seed + uint64_t(scenes) - 1));
  int without = 0, unrecognised = 0, rolls = 0, slides = 0, moved = 0, planned_after = 0, held_after = 0;
  std::vector<std::string> failures;
  grasping::BlockerTally blockers;  // of those without a feasible grasp before any push
  report::Progress progress("lone objects", scenes, s.quiet);
  const primitives::TransportBox box;
  for (int k = 0; k < scenes; ++k) {
    progress.Update(k, model);
    const uint64_t seed = first_seed + uint64_t(k);
    const auto scene = sim::Scene::Create(SceneFor(s, {{model, dropped}}, seed));
    const std::size_t kept = std::size_t(seed % uint64_t(dropped));
    if (dropped > 1) {
      for (std::size_t i = 0; i < std::size_t(dropped); ++i)
        if (i != kept) scene->Remove(i);
      scene->Settle();
    }
    const Eigen::Isometry3d& X_WO = scene->objects()[kept].X_WO;
    char where[160];
    const double to_wall = std::min(0.5 * box.inner_size.x() - std::abs(X_WO.translation().x()),
                                    0.5 * box.inner_size.y() - std::abs(X_WO.translation().y()));
    std::snprintf(where, sizeof where, "seed %llu (at %.3f %.3f %.3f, origin %.0f mm from a wall, z axis %+.2f): ",
                  (unsigned long long)seed, X_WO.translation().x(), X_WO.translation().y(), X_WO.translation().z(),
                  1000 * to_wall, X_WO.linear()(2, 2));
    const std::string label = where;
    SinglePick single;
    single.object = kept;
    PickSingle(s, *scene, 100 + seed, &single);
    if (single.pick.status == grasping::PickStatus::kNoObjects) {
      ++unrecognised;
      failures.push_back(label + single.pick.message);
      continue;
    }
    if (single.pick.status != grasping::PickStatus::kNoFeasibleGrasp) continue;
    ++without;
    grasping::PickRequest diagnosed = single.request;
    diagnosed.recognition = &single.pick.recognition;
    blockers.Add(grasping::DiagnosePick(diagnosed, single.pick));
    std::string why;
    std::optional<grasping::PushKind> kind;
    const bool pushed = PushSingle(s, scene.get(), single, &why, &kind);
    if (kind) ++(*kind == grasping::PushKind::kRoll ? rolls : slides);
    if (!pushed) {
      failures.push_back(label + why);
      continue;
    }
    ++moved;
    PickSingle(s, *scene, 200 + seed, &single);
    if (!single.pick) {
      failures.push_back(label + "after the " + grasping::PushKindToString(*kind) + ": " + single.pick.message);
      continue;
    }
    ++planned_after;
    const sim::ExecutionResult done = ExecuteSingle(s, scene.get(), single);
    held_after += bool(done);
    if (!done) failures.push_back(label + done.message);
  }
  progress.Clear();
  std::printf("| objects | not recognised | without a grasp | rolls planned | slides planned | pushed (checked, moved "
              ">= 1 cm) | grasp planned after | picked and held |\n|---|---|---|---|---|---|---|---|\n");
  std::printf("| %d | %d | %d | %d | %d | %d | %d | %d |\n", scenes, unrecognised, without, rolls, slides, moved,
              planned_after, held_after);
  for (const std::string& f : failures) std::printf("  failed: %s\n", f.c_str());
  if (!blockers.models.empty())
    std::printf("\nWhy those without a feasible grasp (before a push) have none:\n\n%s\n", blockers.Markdown().c_str());
}

void SingleObject(Setup& s, int runs) {
  std::printf("\nSingle object at a random settled pose: recognise, pick (after a push when nothing can be grasped), "
              "execute in physics (%d runs)\n", runs);
  std::vector<double> collision_free, reachable, per_plan;
  int picked_ok = 0, executed_ok = 0, pushes = 0, pushed_then_picked = 0;
  std::vector<std::string> failures;
  grasping::BlockerTally blockers;  // of the singles without a feasible grasp before any push
  report::Progress progress("single-object picks", runs, s.quiet);
  for (int run = 0; run < runs; ++run) {
    progress.Update(run, kModels[run % 5]);
    const std::string model = kModels[run % 5];
    const std::string label = model + " (run " + std::to_string(run) + "): ";
    const auto scene = sim::Scene::Create(SceneFor(s, {{model, 1}}, 7000 + uint64_t(run)));
    SinglePick single;
    PickSingle(s, *scene, 100 + uint64_t(run), &single);
    if (single.pick.status == grasping::PickStatus::kNoFeasibleGrasp) {
      grasping::PickRequest diagnosed = single.request;
      diagnosed.recognition = &single.pick.recognition;
      blockers.Add(grasping::DiagnosePick(diagnosed, single.pick));
      ++pushes;
      std::string why;
      if (!PushSingle(s, scene.get(), single, &why)) {
        failures.push_back(label + single.pick.message + "; " + why);
        continue;
      }
      PickSingle(s, *scene, 200 + uint64_t(run), &single);
      pushed_then_picked += bool(single.pick);
    }
    const grasping::PickResult& pick = single.pick;
    if (!pick) {
      failures.push_back(label + pick.message);
      continue;
    }
    ++picked_ok;
    collision_free.push_back(1000 * pick.timings.collision_free_s);  // ms
    reachable.push_back(1000 * pick.timings.selection_s);
    per_plan.push_back(1000 * pick.timings.planning_s / double(pick.candidates.planning + 1));
    const sim::ExecutionResult done = ExecuteSingle(s, scene.get(), single);
    executed_ok += bool(done);
    if (!done) failures.push_back(label + done.message);
  }
  progress.Clear();
  std::printf("%-44s %10s %10s %10s %10s\n", "time (ms, from the start of the pick)", "median", "p95", "max", "paper");
  auto row = [](const char* name, const std::vector<double>& v, const char* paper) {
    std::printf("%-44s %10.1f %10.1f %10.1f %10s\n", name, Quantile(v, 0.5), Quantile(v, 0.95), Quantile(v, 1.0),
                paper);
  };
  row("to a collision-free grasp (height map, box)", collision_free, "14900");
  row("to a reachable grasp (IK)", reachable, "2450");
  row("per successful reach plan (all segments)", per_plan, "450");
  std::printf("planned %d of %d (%d after a push; %d pushes tried); executed successfully %d of %d (%.1f %%)\n",
              picked_ok, runs, pushed_then_picked, pushes, executed_ok, runs, 100.0 * executed_ok / std::max(1, runs));
  for (const std::string& f : failures) std::printf("  failed: %s\n", f.c_str());
  if (!blockers.models.empty())
    std::printf("\nWhy the singles without a feasible grasp (before a push) have none (every candidate's stage and contacts):\n\n%s\n",
                blockers.Markdown().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const bool quiet = bench::TakeFlag(&argc, argv, "--quiet");
  const bool columns = bench::TakeFlag(&argc, argv, "--columns");
  const bool push = bench::TakeFlag(&argc, argv, "--push");
  const bool no_roll = bench::TakeFlag(&argc, argv, "--no-roll");
  const bool unexplained_columns = bench::TakeFlag(&argc, argv, "--unexplained-columns");
  int piles = 10, singles = 25, cans = 0;
  uint64_t cans_first_seed = 7000;
  std::string baseline, arm = "kinematic", lone;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--piles")
      piles = std::atoi(argv[i + 1]);
    else if (a == "--singles")
      singles = std::atoi(argv[i + 1]);
    else if (a == "--cans")
      cans = std::atoi(argv[i + 1]);
    else if (a == "--cans-first-seed")
      cans_first_seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (a == "--lone")
      lone = argv[i + 1];
    else if (a == "--baseline")
      baseline = argv[i + 1];
    else if (a == "--arm" && (std::string(argv[i + 1]) == "kinematic" || std::string(argv[i + 1]) == "simulated"))
      arm = argv[i + 1];
    else {
      std::fprintf(stderr,
                   "usage: pick_physics_bench [--piles N] [--singles N] [--cans N [--cans-first-seed S] [--lone MODEL]] "
                   "[--baseline DIR] "
                   "[--columns] [--push] [--no-roll] [--unexplained-columns] [--arm kinematic|simulated] [--quiet]\n");
      return 2;
    }
  }
  if (argc % 2 == 0) {
    std::fprintf(stderr, "pick_physics_bench: %s needs a value\n", argv[argc - 1]);
    return 2;
  }
  if (!lone.empty() && std::none_of(std::begin(kModels), std::end(kModels), [&](const char* m) { return lone == m; })) {
    std::fprintf(stderr, "pick_physics_bench: --lone %s is not a shipped model\n", lone.c_str());
    return 2;
  }
  if (piles < 0 || singles < 0 || cans < 0) {
    std::fprintf(stderr, "pick_physics_bench: --piles, --singles and --cans must be at least 0\n");
    return 2;
  }
  Setup s;
  s.quiet = quiet;
  s.push.roll = !no_roll;
  s.unexplained_to_floor = unexplained_columns;
  s.simulate_arm = arm == "simulated";
  std::string error;
  if (!io::LoadRobot(kSource + "/models/robots/iiwa14_graspdb.urdf", "", &s.robot, &error)) {
    std::fprintf(stderr, "pick_physics_bench: %s\n", error.c_str());
    return 1;
  }
  DatabaseSet shipped, before;
  if (!shipped.Load(kSource + "/databases") || (!baseline.empty() && !before.Load(baseline))) return 1;
  s.list = shipped.list;
  if (singles > 0) SingleObject(s, singles);
  if (cans > 0) LoneObjects(s, lone.empty() ? "can" : lone, lone.empty() ? 1 : kLoneDrop, cans, cans_first_seed);
  // Before and after in the same run, as asked: the neighbours as map
  // columns, the baseline's artifacts, then the shipped ones as the runtime
  // uses them by default.
  if (piles == 0) return 0;
  if (columns) Coverage(s, s.list, "databases/", piles, false);
  if (!baseline.empty()) Coverage(s, before.list, baseline, piles, true);
  Coverage(s, s.list, "databases/", piles, true, push);
  return 0;
}
