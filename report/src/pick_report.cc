#include "graspdb/report/pick_report.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drawing.h"

namespace graspdb::report {
namespace {

using grasping::JointVector;

const char* kChosen = "#ffffff";

// The objects the pick chose from: the request's, or those it recognised itself.
const recognition::RecognitionResult& RecognitionOf(const PickReportInput& input) {
  return input.request->recognition ? *input.request->recognition : input.pick->recognition;
}

// The arm's bodies as report shapes.
std::vector<Animation::Body> ArmBodies(const grasping::RobotModel& robot) {
  std::vector<Animation::Body> bodies;
  for (int b = 0; b < int(robot.bodies().size()); ++b) {
    Animation::Body body;
    body.colour = b >= robot.gripper_body_begin() && robot.has_gripper() ? "#d9dde3" : "#8f98a6";
    for (const grasping::CollisionShape& s : robot.bodies()[b].shapes) {
      BodyShape shape;
      shape.X_BS = s.X_LS;
      shape.size = s.size;
      using Type = grasping::CollisionShape::Type;
      shape.type = s.type == Type::kBox || s.type == Type::kConvex ? BodyShape::Type::kBox
                   : s.type == Type::kCylinder                     ? BodyShape::Type::kCylinder
                                                                   : BodyShape::Type::kSphere;
      // A converted mesh's hull is drawn as its bounding box.
      if (s.type == Type::kConvex) shape.X_BS = s.X_LS * Eigen::Translation3d(s.hull_center_S);
      body.shapes.push_back(shape);
    }
    bodies.push_back(std::move(body));
  }
  return bodies;
}

// The held object, drawn as its box in O around the surface samples.
Eigen::AlignedBox3d ObjectBox(const schema::ArtifactView& artifact) {
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < artifact.surface.size(); ++i) box.extend(artifact.surface[i].position.cast<double>());
  return box;
}

void AddHeightMap(const grasping::HeightMap& map, double floor_z, Layer* layer) {
  const int M = map.options().cells, lo = M / 4, hi = 3 * M / 4;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<uint32_t> triangles;
  std::vector<Rgb> colours;
  const double top = std::max(floor_z + 0.05, map.max_height());
  for (int l = 0; l < map.options().levels; ++l) {
    const double w = map.CellWidth(l);
    const Eigen::Vector2d origin = map.centre() - Eigen::Vector2d::Constant(0.5 * M * w);
    for (int j = 0; j < M; ++j)
      for (int i = 0; i < M; ++i) {
        // A coarser grid's inner part is drawn by the finer grid.
        if (l > 0 && i >= lo && i < hi && j >= lo && j < hi) continue;
        const float h = map.Height(l, i, j);
        if (!std::isfinite(h) || h < -1e30f) continue;
        const uint32_t first = uint32_t(vertices.size());
        const Eigen::Vector2d c0 = origin + w * Eigen::Vector2d(i, j), c1 = c0 + Eigen::Vector2d(w, w);
        vertices.insert(vertices.end(), {Eigen::Vector3f(c0.x(), c0.y(), h), Eigen::Vector3f(c1.x(), c0.y(), h),
                                         Eigen::Vector3f(c1.x(), c1.y(), h), Eigen::Vector3f(c0.x(), c1.y(), h)});
        triangles.insert(triangles.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
        const Rgb c = ParseColour(HeightColour((h - floor_z) / (top - floor_z)));
        colours.insert(colours.end(), 4, c);
      }
  }
  layer->AddMesh(vertices, triangles, colours, "#ffffff", 0.55);
  layer->set_count(int(triangles.size() / 6));
  layer->AddLegend("low (box floor)", HeightColour(0));
  layer->AddLegend("mid", HeightColour(0.5));
  layer->AddLegend("high (" + Fixed(top * 100, 1) + " cm)", HeightColour(1));
}

void AddArmMotion(const PickReportInput& input, const grasping::PickResult& pick,
                  const recognition::RecognitionResult& recognition, View* view) {
  const grasping::PickRequest& request = *input.request;
  if (pick.segments.empty() || !request.robot) return;
  const recognition::RecognizedObject& object = recognition.objects[std::size_t(pick.object)];
  const recognition::Database& db = *request.databases[object.database];
  const Gripper& gripper = db.artifact().gripper;
  // Two copies of the arm: jaws as opened for the approach, and closed on the object.
  grasping::RobotModel open = *request.robot, closed = *request.robot;
  open.AttachGripper(gripper, pick.grasp.opening);
  closed.AttachGripper(gripper, pick.grasp.width);
  const Eigen::Isometry3d X_WB =
      pick.arm == 1 && request.world.second_arm ? request.world.second_arm->X_WB : request.world.X_WB;

  double t_close = std::numeric_limits<double>::infinity(), t_release = t_close;
  for (const grasping::GripperEvent& e : pick.gripper) {
    if (e.command == grasping::GripperCommand::kClose) t_close = e.t;
    if (e.command == grasping::GripperCommand::kOpen && e.t > 0) t_release = e.t;
  }
  auto holding = [&](double t) { return t >= t_close && t < t_release; };
  // The opening lives in the gripper shapes, not in the poses (both copies
  // give the same BodyPoses): the closed jaws are extra bodies shown while
  // holding, the open ones otherwise.
  const std::vector<Animation::Body> open_bodies = ArmBodies(open), closed_bodies = ArmBodies(closed);
  Animation animation;
  animation.bodies = open_bodies;
  const int arm_bodies = int(animation.bodies.size());
  const int gripper_begin = open.has_gripper() ? open.gripper_body_begin() : arm_bodies;
  for (int b = gripper_begin; b < arm_bodies; ++b) animation.bodies[b].only_in_state = 0;
  for (int b = gripper_begin; b < arm_bodies; ++b) {
    animation.bodies.push_back(closed_bodies[b]);
    animation.bodies.back().only_in_state = 1;
  }
  const Eigen::AlignedBox3d box_O = ObjectBox(db.artifact());
  Animation::Body held;
  held.colour = ModelColour(object.database);
  held.only_in_state = 1;
  held.shapes.push_back(
      {BodyShape::Type::kBox, Eigen::Isometry3d(Eigen::Translation3d(box_O.center())), box_O.sizes()});
  animation.bodies.push_back(held);
  // The object in the TCP frame, as grasped.
  const Eigen::Isometry3d X_GO = pick.grasp.X_WG.inverse() * object.X_WO;

  Layer& ghosts = view->AddLayer("arm at each segment's end", false);
  Layer& tcp = view->AddLayer("TCP path");
  std::vector<Eigen::Vector3f> tcp_lines;
  std::vector<Rgb> tcp_colours;
  std::vector<Eigen::Isometry3d> X_BL;
  const double dt = 1.0 / std::max(1.0, input.frame_rate);
  for (std::size_t s = 0; s < pick.segments.size(); ++s) {
    const grasping::TimedPath& segment = pick.segments[s];
    const double duration = segment.duration();
    const std::string name = grasping::SegmentToString(segment.segment);
    animation.segments.push_back({name, segment.start, segment.start + duration});
    const Colour colour = ModelColour(s + 2);
    tcp.AddLegend(name, colour);
    const int steps = std::max(1, int(std::ceil(duration / dt)));
    Eigen::Vector3f previous;
    for (int k = 0; k <= steps; ++k) {
      const double local = duration * double(k) / steps;
      const double t = segment.start + local;
      const JointVector q = grasping::JointsAt(segment, local);
      open.BodyPoses(q, &X_BL);
      std::vector<Eigen::Isometry3d> frame;
      for (int b = 0; b < arm_bodies; ++b) frame.push_back(X_WB * X_BL[b]);
      for (int b = gripper_begin; b < arm_bodies; ++b) frame.push_back(X_WB * X_BL[b]);
      const Eigen::Isometry3d X_WG = X_WB * open.TcpPose(q);
      frame.push_back(X_WG * X_GO);
      animation.times.push_back(t);
      animation.poses_W.push_back(std::move(frame));
      animation.states.push_back(holding(t) ? 1 : 0);
      const Eigen::Vector3f p = X_WG.translation().cast<float>();
      if (k > 0) {
        tcp_lines.insert(tcp_lines.end(), {previous, p});
        tcp_colours.insert(tcp_colours.end(), 2, ParseColour(colour));
      }
      previous = p;
    }
    // A ghost of the arm where the segment ends.
    open.BodyPoses(segment.joints.back(), &X_BL);
    const std::vector<Animation::Body>& bodies = holding(segment.start + duration) ? closed_bodies : open_bodies;
    for (std::size_t b = 0; b < bodies.size(); ++b)
      for (const BodyShape& shape : bodies[b].shapes) ghosts.AddShape(X_WB * X_BL[b], shape, colour, 0.22);
    ghosts.AddLegend(name, colour);
  }
  tcp.AddLines(tcp_lines, tcp_colours);
  // Opens at the grasp: the moment the jaws close.
  for (const Animation::Segment& s : animation.segments)
    if (s.name == grasping::SegmentToString(grasping::Segment::kLift)) animation.start = s.start;
  Layer& motion = view->AddLayer("arm motion (animated)");
  motion.SetAnimation(animation);
  motion.AddLegend("arm", "#8f98a6");
  motion.AddLegend("gripper", "#d9dde3");
  motion.AddLegend("held object (its box)", ModelColour(object.database));
}

}  // namespace

const std::vector<CandidateStage>& CandidateStages() {
  static const std::vector<CandidateStage> stages = {
      {"from_below", "removed: approach from below", "#5c6370"},
      {"height_map", "removed: height map or box", "#f5a142"},
      {"ik", "removed: no collision-free IK", "#b58cf0"},
      {"planning", "removed: no plan", "#e85d75"},
      {"", "passed every stage tried, not planned", "#5fd068"},
      {"not_evaluated", "not evaluated (objects not reached)", "#3d6b8a"},
  };
  return stages;
}

bool IsValid(const PickReportInput& input, std::string* error) {
  auto fail = [&](const char* what) {
    if (error) *error = std::string("pick report: ") + what;
    return false;
  };
  if (!input.request || !input.request->scan) return fail("no request or no scan");
  if (!input.pick) return fail("no pick result");
  if (!input.request->robot) return fail("no robot");
  const recognition::RecognitionResult& recognition = RecognitionOf(input);
  for (const recognition::RecognizedObject& o : recognition.objects)
    if (o.database >= input.request->databases.size() || !input.request->databases[o.database])
      return fail("a recognised object's database is missing");
  if (input.pick->object >= int(recognition.objects.size()))
    return fail("the picked object is not among the recognised");
  return true;
}

View PickView(const PickReportInput& input, const std::string& name) {
  const grasping::PickRequest& request = *input.request;
  const grasping::PickResult& pick = *input.pick;
  const recognition::RecognitionResult& recognition = RecognitionOf(input);
  View view;
  view.name = name;
  view.description = pick ? "Picked rank " + std::to_string(pick.grasp.object_rank) + " (" +
                                recognition.objects[std::size_t(pick.object)].model + ") with arm " +
                                std::to_string(pick.arm) + ". World frame W, z up."
                          : std::string("No pick: ") + grasping::PickStatusToString(pick.status) + ": " + pick.message;
  // W's origin is the box floor's centre: look into the box from above, from
  // the side away from the robot (the default world's arm stands at -y).
  const Eigen::Vector3d towards_camera =
      request.world.X_WB.translation().y() <= 0 ? Eigen::Vector3d(0.35, 0.9, 1.5) : Eigen::Vector3d(0.35, -0.9, 1.5);
  view.LookAt(Eigen::Vector3d(0, -0.1, 0.3 * request.world.box.wall_height), towards_camera, 1.45);

  // The scan: points on recognised objects in their model's colour, the rest grey.
  std::vector<Eigen::Vector3f> points_W;
  grasping::WorldPoints(*request.scan, &points_W);
  std::vector<int> owner(points_W.size(), -1);
  for (std::size_t k = 0; k < recognition.objects.size(); ++k)
    for (int i : recognition.objects[k].support)
      if (i >= 0 && std::size_t(i) < owner.size()) owner[i] = int(k);
  std::size_t valid = 0;
  for (const Eigen::Vector3f& p : points_W) valid += p.allFinite();
  const std::size_t stride =
      std::max<std::size_t>(1, (valid + input.max_points - 1) / std::max<std::size_t>(1, input.max_points));
  std::vector<Eigen::Vector3f> background, on_objects;
  std::vector<Rgb> object_colours;
  std::size_t seen = 0;
  for (std::size_t i = 0; i < points_W.size(); ++i) {
    if (!points_W[i].allFinite() || seen++ % stride != 0) continue;
    if (owner[i] < 0) {
      background.push_back(points_W[i]);
    } else {
      on_objects.push_back(points_W[i]);
      object_colours.push_back(ParseColour(ModelColour(recognition.objects[std::size_t(owner[i])].database)));
    }
  }
  Layer& bg = view.AddLayer("scan: background");
  bg.AddPoints(background, "#7d838c", 0.0035);
  bg.set_count(int(background.size()));
  bg.AddLegend("supports no recognised object", "#7d838c");
  Layer& fg = view.AddLayer("scan: object points");
  fg.AddPoints(on_objects, object_colours, 0.0035);
  fg.set_count(int(on_objects.size()));
  fg.AddLegend("supports a recognised object (its model's colour)", "#4e9bf5");

  Layer& objects = view.AddLayer("recognised objects");
  Layer& labels = view.AddLayer("object labels");
  std::vector<bool> legend_done(request.databases.size(), false);
  for (std::size_t k = 0; k < recognition.objects.size(); ++k) {
    const recognition::RecognizedObject& o = recognition.objects[k];
    const schema::ArtifactView& artifact = request.databases[o.database]->artifact();
    const Colour colour = ModelColour(o.database);
    detail::AddPrimitives(&objects, o.X_WO, artifact.primitives, colour, int(k) == pick.object ? 0.8 : 0.5);
    labels.AddLabel(o.X_WO.translation() + Eigen::Vector3d(0, 0, 0.04),
                    "#" + std::to_string(o.rank) + " " + o.model + " " + Fixed(o.score, 2), colour);
    if (!legend_done[o.database]) objects.AddLegend(o.model, colour);
    legend_done[o.database] = true;
  }
  objects.set_count(int(recognition.objects.size()));

  // Candidates, one layer per fate.
  std::vector<std::vector<Eigen::Vector3f>> by_stage(CandidateStages().size());
  std::vector<int> counts(CandidateStages().size(), 0);
  // Pick prunes object by object and stops at the first plan, so an object
  // none of whose candidates was removed was never evaluated (PickResult
  // counts those as not_evaluated).
  std::vector<bool> evaluated(recognition.objects.size(), false);
  for (const grasping::GraspCandidate& c : pick.all_candidates)
    if (c.object < evaluated.size() && c.removed_by) evaluated[c.object] = true;
  if (pick) evaluated[std::size_t(pick.object)] = true;
  for (const grasping::GraspCandidate& c : pick.all_candidates) {
    if (c.object >= recognition.objects.size()) continue;
    const std::string fate = c.removed_by          ? grasping::PickStageToString(*c.removed_by)
                             : evaluated[c.object] ? ""
                                                   : "not_evaluated";
    const bool chosen =
        pick && c.object == std::size_t(pick.object) && c.grasp == pick.grasp.grasp && c.variant == pick.grasp.variant;
    if (chosen) continue;
    for (std::size_t s = 0; s < CandidateStages().size(); ++s)
      if (fate == CandidateStages()[s].removed_by) {
        ++counts[s];
        if (s == 0 && !input.draw_from_below) continue;
        const Gripper& gripper = request.databases[recognition.objects[c.object].database]->artifact().gripper;
        detail::AddGripperOutline(gripper, c.X_WG, c.opening > 0 ? c.opening : gripper.ApproachOpening(c.width),
                                  &by_stage[s]);
      }
  }
  for (std::size_t s = 0; s < CandidateStages().size(); ++s) {
    const CandidateStage& stage = CandidateStages()[s];
    // The first stage removes most and hides the rest: off until asked for.
    Layer& layer = view.AddLayer(std::string("grasps ") + stage.label, s != 0);
    layer.AddLines(by_stage[s], {}, stage.colour);
    layer.set_count(counts[s]);
    layer.AddLegend(stage.label, stage.colour);
  }

  if (pick) {
    const recognition::RecognizedObject& object = recognition.objects[std::size_t(pick.object)];
    const recognition::Database& db = *request.databases[object.database];
    const Gripper& gripper = db.artifact().gripper;
    Layer& chosen = view.AddLayer("chosen grasp and pre-grasp");
    detail::AddGripperBoxes(&chosen, gripper, pick.grasp.X_WG, pick.grasp.opening, kChosen, 0.55);
    detail::AddGripperBoxes(&chosen, gripper, pick.grasp.X_WPre, pick.grasp.opening, "#5fd068", 0.25);
    chosen.AddAxes(pick.grasp.X_WG, 0.04);
    chosen.AddLines({pick.grasp.X_WPre.translation().cast<float>(), pick.grasp.X_WG.translation().cast<float>()}, {},
                    "#5fd068");
    chosen.AddLabel(pick.grasp.X_WPre.translation(), "pre-grasp", "#5fd068");
    chosen.AddLegend("grasp (TCP frame G: x red, y green = closing, z blue = approach)", kChosen);
    chosen.AddLegend("pre-grasp", "#5fd068");

    // The map as the pick built it (the neighbours' points lowered when
    // they are exact obstacles).
    grasping::PickRequest with = request;
    with.recognition = &recognition;
    grasping::PickWorkspace scratch;
    const grasping::TargetScene target =
        grasping::BuildTargetScene(points_W, with, std::size_t(pick.object), request.world, &scratch);
    Layer& height = view.AddLayer("height map around the target", false);
    AddHeightMap(target.map, 0.0, &height);  // z = 0: the box floor
    AddArmMotion(input, pick, recognition, &view);
  }

  Layer& box = view.AddLayer("transport box");
  Layer& table = view.AddLayer("table", false);
  const std::vector<primitives::OrientedBox> solids = request.world.box.Solids();
  // Solids() ends with the table top, which would fill the view.
  for (std::size_t i = 0; i < solids.size(); ++i)
    (i + 1 < solids.size() ? box : table).AddBox(solids[i].X_WB, 2 * solids[i].half_extents, "#8a7358", 0.3);
  box.AddLegend("floor and walls", "#8a7358");
  table.AddLegend("table top", "#8a7358");
  Layer& frame = view.AddLayer("world frame W", false);
  frame.AddAxes(Eigen::Isometry3d::Identity(), 0.2);
  frame.AddAxes(request.world.X_WB, 0.15);
  frame.AddLegend("W and the robot base", "#ffffff");

  // Tables.
  Table& timing = view.tables.emplace_back();
  timing.title = "Stage timings (ms)";
  timing.columns = {"recognition", "collision-free grasps", "selection", "IK", "planning", "pick total"};
  const double recognition_s = request.recognition ? recognition.timings.total_s : pick.recognition_s;
  auto ms = [](double seconds) { return Fixed(1000 * seconds, 1); };
  timing.rows.push_back({recognition_s > 0 ? ms(recognition_s) : "-", ms(pick.timings.collision_free_s),
                         ms(pick.timings.selection_s), ms(pick.timings.ik_s), ms(pick.timings.planning_s),
                         ms(pick.timings.total_s)});
  Table& cand = view.tables.emplace_back();
  cand.title = "Candidate grasps by the stage that removed them";
  cand.columns = {"total", "from below", "height map / box", "IK", "planning", "not evaluated"};
  const grasping::CandidateCounts& n = pick.candidates;
  cand.rows.push_back({std::to_string(n.total), std::to_string(n.from_below), std::to_string(n.height_map),
                       std::to_string(n.ik), std::to_string(n.planning), std::to_string(n.not_evaluated)});
  Table& objs = view.tables.emplace_back();
  objs.title = "Recognised objects (W)";
  objs.columns = {"rank", "model", "score", "visible points", "x m", "y m", "z m"};
  for (const recognition::RecognizedObject& o : recognition.objects) {
    const Eigen::Vector3d p = o.X_WO.translation();
    objs.rows.push_back({std::to_string(o.rank), o.model, Fixed(o.score, 3), std::to_string(o.visible_points),
                         Fixed(p.x(), 3), Fixed(p.y(), 3), Fixed(p.z(), 3)});
  }
  if (!pick.segments.empty()) {
    Table& seg = view.tables.emplace_back();
    seg.title = "Planned segments";
    seg.columns = {"segment", "start s", "duration s", "waypoints"};
    for (const grasping::TimedPath& s : pick.segments)
      seg.rows.push_back({grasping::SegmentToString(s.segment), Fixed(s.start, 2), Fixed(s.duration(), 2),
                          std::to_string(s.joints.size())});
    Table& grip = view.tables.emplace_back();
    grip.title = "Gripper commands";
    grip.columns = {"t s", "command", "width mm"};
    for (const grasping::GripperEvent& e : pick.gripper)
      grip.rows.push_back({Fixed(e.t, 2), grasping::GripperCommandToString(e.command), Fixed(e.width * 1000, 1)});
  }
  return view;
}

Document PickReport(const PickReportInput& input, const std::string& source) {
  Document doc;
  const grasping::PickResult& pick = *input.pick;
  doc.title = "graspdb pick: " + std::string(grasping::PickStatusToString(pick.status));
  doc.subtitle = source;
  doc.views.push_back(PickView(input, "pick"));
  return doc;
}

}  // namespace graspdb::report
