// The pick's diagnosis (issue 14): each removed candidate's stage test run
// again, asking what it met instead of whether it met anything.
#include "graspdb/grasping/pick_diagnosis.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <set>

namespace graspdb::grasping {

namespace {

using recognition::RecognizedObject;

// The scene one object is diagnosed in: the pick's height map of it, and
// two maps that tell the map's cells apart (neighbours' points only, and
// every measured obstacle point, both without the unseen cells' fill).
class ObjectScene {
 public:
  ObjectScene(const PickRequest& request, const PickWorld& world, const std::vector<Eigen::Vector3f>& points_W,
              size_t o)
      : request_(request), world_(world), object_(request.recognition->objects[o]) {
    const std::vector<RecognizedObject>& objects = request.recognition->objects;
    PickWorkspace workspace;
    scene_ = BuildTargetScene(points_W, request, o, world, &workspace);
    const std::vector<char>& own = workspace.own;
    const bool exact = request.options.exact_neighbours;
    const std::vector<float>* bottoms = exact ? &workspace.bottoms_W : nullptr;
    const std::vector<float>* tops = exact ? &workspace.tops_W : nullptr;
    // A neighbour's point: one the pick took as a neighbour's, or (without
    // exact neighbours) one of another recognised object's own points.
    std::vector<char> not_neighbour(points_W.size(), 1), other;
    if (request.options.exact_neighbours) {
      for (size_t i = 0; i < points_W.size(); ++i)
        if (workspace.neighbour[i]) not_neighbour[i] = 0;
    } else {
      for (size_t n = 0; n < objects.size(); ++n) {
        if (n == o) continue;
        MarkOwnPoints(points_W, objects[n], *request.databases[objects[n].database], world, request.options, &other);
        for (size_t i = 0; i < points_W.size(); ++i)
          if (other[i] && !own[i]) not_neighbour[i] = 0;
      }
    }
    HeightMapOptions measured = request.options.height_map;
    measured.fill_unknown = false;
    const Eigen::Vector2d centre = object_.X_WO.translation().head<2>();
    neighbours_ = HeightMap::Build(points_W, not_neighbour, centre, world.box.InnerXY(), measured, bottoms, tops);
    measured_ = HeightMap::Build(points_W, own, centre, world.box.InnerXY(), measured, bottoms, tops);
  }

  const TargetScene& scene() const { return scene_; }
  const HeightMap& map() const { return scene_.map; }
  const RecognizedObject& object() const { return object_; }
  const schema::ArtifactView& model() const { return request_.databases[object_.database]->artifact(); }

  // The arm with the object's gripper open to `opening`.
  const RobotModel& ArmAt(double opening) {
    std::unique_ptr<RobotModel>& slot = arms_[opening];
    if (!slot) {
      slot = std::make_unique<RobotModel>(*request_.robot);
      slot->AttachGripper(model().gripper, opening);
    }
    return *slot;
  }

  // What a contact met, with the height map's cells told apart.
  Blocker Classify(const Contact& c) const {
    switch (c.obstacle) {
      case Contact::Obstacle::kTarget:
        return Blocker::kTarget;
      case Contact::Obstacle::kSelf:
        return Blocker::kSelf;
      case Contact::Obstacle::kNeighbour:
        return Blocker::kNeighbour;
      case Contact::Obstacle::kSolid: {
        // PickWorld::Solids(): floor, four walls, table, then obstacles_W
        // (the request's, then the other arm's boxes ArmWorld added).
        const int box_solids = int(world_.box.Solids().size());
        if (c.index == 0) return Blocker::kFloor;
        if (c.index < box_solids - 1) return Blocker::kWall;
        if (c.index == box_solids - 1) return Blocker::kTable;
        return c.index < box_solids + int(request_.world.obstacles_W.size()) ? Blocker::kObstacle : Blocker::kOtherArm;
      }
      case Contact::Obstacle::kHeightMap:
        break;
    }
    const double margin = request_.options.collision_margin;
    auto meets = [&](const HeightMap& m) {
      return c.sphere_radius > 0 ? m.CollidesSphere(c.box_W.X_WB.translation(), c.sphere_radius, margin)
                                 : m.Collides(c.box_W, margin);
    };
    if (meets(neighbours_)) return request_.options.exact_neighbours ? Blocker::kBelowNeighbour : Blocker::kNeighbour;
    if (meets(measured_)) return Blocker::kUnexplained;
    return Blocker::kUnseen;
  }

  std::vector<BlockerContact> Describe(const std::vector<Contact>& contacts, const RobotModel& arm) const {
    std::vector<BlockerContact> out;
    for (const Contact& c : contacts) {
      BlockerContact b{arm.bodies()[size_t(c.body)].name, Classify(c)};
      if (std::none_of(out.begin(), out.end(),
                       [&](const BlockerContact& k) { return k.body == b.body && k.blocker == b.blocker; }))
        out.push_back(b);
    }
    return out;
  }

 private:
  const PickRequest& request_;
  const PickWorld& world_;
  const RecognizedObject& object_;
  TargetScene scene_;
  HeightMap neighbours_, measured_;
  std::map<double, std::unique_ptr<RobotModel>> arms_;
};

// Stage 2 again: the gripper at its narrowest opening (the one most likely
// free), not backed off, at the grasp and then the pre-grasp.
void DiagnoseHeightMap(ObjectScene& scene, const PickWorld& world, const PickOptions& options, const GraspCandidate& c,
                       CandidateDiagnosis* d) {
  // The pick set an opening: it found grasp and pre-grasp free (at that
  // opening and backed-off depth), and the lift removed it (BlockedLift).
  if (c.opening > 0) {
    const RobotModel& closed_arm = scene.ArmAt(c.width);
    const CollisionWorld closed = scene.scene().World(&closed_arm, world, options.collision_margin);
    d->detail = "lift (straight up and backing out)";
    if (const std::optional<Eigen::Isometry3d> X_WUp = BlockedLift(closed, c, options))
      d->contacts = scene.Describe(closed.GripperContacts(*X_WUp, false), closed_arm);
    return;
  }
  const RobotModel& arm = scene.ArmAt(scene.model().gripper.ApproachOpening(c.width));
  const CollisionWorld check = scene.scene().World(&arm, world, options.collision_margin);
  d->detail = "grasp";
  std::vector<Contact> contacts = check.GripperContacts(c.X_WG, false);
  if (contacts.empty()) {
    d->detail = "pre-grasp";
    contacts = check.GripperContacts(c.X_WPre, false);
  }
  d->contacts = scene.Describe(contacts, arm);
}

// Stage 3 again: collision-free IK for the pre-grasp and then the grasp;
// where there is none, the first solution that ignores collisions, and what
// it meets (or no IK at all).
void DiagnoseIk(ObjectScene& scene, const PickWorld& world, const PickOptions& options, const GraspCandidate& c,
                const std::optional<JointVector>& q_over, CandidateDiagnosis* d) {
  const RobotModel& arm = scene.ArmAt(c.opening);
  CollisionWorld check = scene.scene().World(&arm, world, options.collision_margin);
  check.SetTarget(scene.model().distance_grid, scene.object().X_WO);
  const Eigen::Isometry3d X_BW = world.X_WB.inverse();
  std::vector<JointVector> seeds = {world.q_start};
  if (q_over) seeds.insert(seeds.begin(), *q_over);
  auto free = [&](const JointVector& q) { return !check.RobotCollides(q, false); };
  auto any = [](const JointVector&) { return true; };
  d->detail = "pre-grasp";
  const IkResult pre = SolveIkFromSeeds(arm, X_BW * c.X_WPre, seeds, options.ik, free);
  if (!pre) {
    const IkResult reach = SolveIkFromSeeds(arm, X_BW * c.X_WPre, seeds, options.ik, any);
    if (!reach) return d->contacts.push_back({"", Blocker::kNoIk});
    d->contacts = scene.Describe(check.RobotContacts(reach.q, false), arm);
    return;
  }
  d->detail = "grasp";
  const IkResult grasp = SolveIk(arm, X_BW * c.X_WG, pre.q, options.ik);
  if (!grasp || !arm.WithinLimits(grasp.q)) return d->contacts.push_back({"", Blocker::kNoIk});
  d->contacts = scene.Describe(check.RobotContacts(grasp.q, true), arm);
}

// The candidates of object o in Pick's rank order (grasp score, then the
// artifact's order).
std::vector<size_t> RankedCandidatesOf(const std::vector<GraspCandidate>& all, size_t o) {
  std::vector<size_t> order;
  for (size_t i = 0; i < all.size(); ++i)
    if (all[i].object == o) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const GraspCandidate &x = all[a], &y = all[b];
    if (x.score != y.score) return x.score > y.score;
    return std::make_pair(x.grasp, x.variant) < std::make_pair(y.grasp, y.variant);
  });
  return order;
}

// An object Pick evaluated and found nothing for: it has candidates, and
// pruning ran on it (some was removed past "from below", or all approach
// from below). Candidates left standing were not reached: planning stopped
// at max_planned, or the pick picked another object.
bool Diagnosable(const std::vector<GraspCandidate>& all, const std::vector<size_t>& mine) {
  if (mine.empty()) return false;
  bool evaluated = false, all_below = true;
  for (size_t i : mine) {
    if (!all[i].removed_by) {
      all_below = false;
      continue;
    }
    if (*all[i].removed_by != PickStage::kFromBelow) evaluated = true, all_below = false;
  }
  return evaluated || all_below;
}

}  // namespace

PickDiagnosis DiagnosePick(const PickRequest& request, const PickResult& result) {
  PickDiagnosis diagnosis;
  if (!request.recognition || !request.scan || !request.robot) return diagnosis;
  const PickWorld world = ArmWorld(request, result.arm);
  std::vector<Eigen::Vector3f> points_W;
  WorldPoints(*request.scan, &points_W);
  const std::vector<GraspCandidate>& all = result.all_candidates;
  std::optional<JointVector> q_over;
  bool q_over_solved = false;
  for (size_t o = 0; o < request.recognition->objects.size(); ++o) {
    if (result && result.object == int(o)) continue;
    const std::vector<size_t> mine = RankedCandidatesOf(all, o);
    if (!Diagnosable(all, mine)) continue;
    ObjectScene scene(request, world, points_W, o);
    ObjectDiagnosis od;
    od.object = o;
    od.model = scene.object().model;
    for (size_t i : mine) {
      const GraspCandidate& c = all[i];
      CandidateDiagnosis d;
      d.candidate = i;
      if (!c.removed_by) {  // not reached (PickOptions::max_planned)
        d.evaluated = false;
        od.candidates.push_back(std::move(d));
        continue;
      }
      d.stage = *c.removed_by;
      switch (d.stage) {
        case PickStage::kFromBelow:
          d.contacts.push_back({"", Blocker::kFromBelow});
          break;
        case PickStage::kHeightMap:
          DiagnoseHeightMap(scene, world, request.options, c, &d);
          break;
        case PickStage::kIk:
          if (!q_over_solved) {
            const CollisionWorld check =
                scene.scene().World(&scene.ArmAt(c.opening), world, request.options.collision_margin);
            q_over = SolveOverBox(check, world, request.options);
            q_over_solved = true;
          }
          DiagnoseIk(scene, world, request.options, c, q_over, &d);
          break;
        case PickStage::kPlanning:
          d.detail = c.failure;
          d.contacts.push_back({"", Blocker::kPlanning});
          break;
      }
      if (od.best < 0 && d.stage != PickStage::kFromBelow) od.best = int(od.candidates.size());
      od.candidates.push_back(std::move(d));
    }
    if (od.best < 0 && !od.candidates.empty()) od.best = 0;
    diagnosis.objects.push_back(std::move(od));
  }
  return diagnosis;
}

std::string StageLabel(const CandidateDiagnosis& d) {
  if (!d.evaluated) return "not reached (max_planned candidates planned before)";
  switch (d.stage) {
    case PickStage::kFromBelow:
      return "from below";
    case PickStage::kHeightMap:
      return "height map and box, at the " + d.detail;
    case PickStage::kIk:
      return "IK, at the " + d.detail;
    case PickStage::kPlanning: {
      // The segment's name: the message up to its first colon.
      const size_t colon = d.detail.find(':');
      return "planning: " + (colon == std::string::npos ? d.detail : d.detail.substr(0, colon));
    }
  }
  return "unknown";
}

std::string BlockerRow(const CandidateDiagnosis& d, const BlockerContact& c) {
  return StageLabel(d) + " | " + (c.body.empty() ? "-" : c.body) + " | " + BlockerToString(c.blocker);
}

void BlockerTally::Add(const PickDiagnosis& diagnosis) {
  for (const ObjectDiagnosis& od : diagnosis.objects)
    for (const std::string& key : {od.model, std::string("all")}) {
      Counts& k = models[key];
      ++k.objects;
      k.candidates += int(od.candidates.size());
      for (const CandidateDiagnosis& d : od.candidates) {
        ++k.stages[StageLabel(d)];
        for (const BlockerContact& c : d.contacts) ++k.rows[BlockerRow(d, c)];
      }
      if (od.best >= 0) {
        const CandidateDiagnosis& best = od.candidates[size_t(od.best)];
        if (!best.contacts.empty()) ++k.best_rows[BlockerRow(best, best.contacts.front())];
      }
    }
}

std::vector<std::string> BlockerTally::Columns() const {
  std::vector<std::string> columns = {"stage", "body", "meets"};
  for (const auto& [name, counts] : models)
    if (name != "all") columns.push_back(name + " (candidates)");
  columns.push_back("all (candidates)");
  columns.push_back("objects whose best candidate it stopped");
  return columns;
}

std::vector<std::vector<std::string>> BlockerTally::Rows() const {
  std::vector<std::vector<std::string>> rows;
  if (models.empty()) return rows;
  std::vector<const Counts*> columns;
  for (const auto& [name, counts] : models)
    if (name != "all") columns.push_back(&counts);
  const Counts& all = models.at("all");
  columns.push_back(&all);
  auto cell = [](const Counts& k, const std::map<std::string, int>& counts, const std::string& key) {
    const auto it = counts.find(key);
    const int n = it == counts.end() ? 0 : it->second;
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%d (%.1f %%)", n, 100.0 * n / std::max(1, k.candidates));
    return std::string(buffer);
  };
  // Each stage's total, then its rows, most frequent first.
  for (const auto& [stage, total] : all.stages) {
    std::vector<std::string> head = {stage, "(all)", ""};
    for (const Counts* k : columns) head.push_back(cell(*k, k->stages, stage));
    head.push_back("");
    rows.push_back(std::move(head));
    std::vector<std::pair<int, std::string>> ordered;
    for (const auto& [row, count] : all.rows)
      if (row.compare(0, stage.size() + 3, stage + " | ") == 0) ordered.push_back({-count, row});
    std::sort(ordered.begin(), ordered.end());
    for (const auto& [negative, row] : ordered) {
      const size_t a = row.find(" | "), b = row.find(" | ", a + 3);
      std::vector<std::string> line = {"", row.substr(a + 3, b - a - 3), row.substr(b + 3)};
      for (const Counts* k : columns) line.push_back(cell(*k, k->rows, row));
      const auto best = all.best_rows.find(row);
      line.push_back(std::to_string(best == all.best_rows.end() ? 0 : best->second));
      rows.push_back(std::move(line));
    }
  }
  std::vector<std::string> last = {"objects / candidates diagnosed", "", ""};
  for (const Counts* k : columns) last.push_back(std::to_string(k->objects) + " / " + std::to_string(k->candidates));
  last.push_back(std::to_string(all.objects));
  rows.push_back(std::move(last));
  return rows;
}

std::string BlockerTally::Markdown() const {
  if (models.empty()) return "(no object without a feasible grasp)\n";
  const std::vector<std::string> columns = Columns();
  std::string out = "|", rule = "|";
  for (const std::string& c : columns) out += " " + c + " |", rule += "---|";
  out += "\n" + rule + "\n";
  for (const std::vector<std::string>& row : Rows()) {
    out += "|";
    for (const std::string& cell : row) out += " " + cell + " |";
    out += "\n";
  }
  return out;
}

}  // namespace graspdb::grasping
