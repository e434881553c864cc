#include "graspdb/report/model_report.h"

#include <algorithm>

#include "drawing.h"

namespace graspdb::report {
namespace {

std::string Vector(const Eigen::Vector3d& v, int digits) {
  return Fixed(v.x(), digits) + " " + Fixed(v.y(), digits) + " " + Fixed(v.z(), digits);
}

// A primitive's anchor for labels and edges: plane polygons at their centroid.
Eigen::Vector3d Anchor(const Primitive& p) {
  if (p.type != PrimitiveType::kPlane || p.polygon.empty()) return p.position;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& v : p.polygon) c += v;
  c /= double(p.polygon.size());
  return p.position + c.x() * p.reference.normalized() + c.y() * p.PlaneV().normalized();
}

const char* kTypeColour[] = {"#999999", "#e8a33d", "#4e9bf5", "#5fd068"};  // by PrimitiveType

}  // namespace

Document ModelReport(const schema::ArtifactView& artifact, const std::string& source) {
  Document doc;
  const std::string name = artifact.Meta("name");
  doc.title = "graspdb model: " + name;
  doc.subtitle = source + " · format " + std::to_string(artifact.major_version) + "." +
                 std::to_string(artifact.minor_version) + " · " + std::to_string(artifact.primitives.size()) +
                 " primitives, " + std::to_string(artifact.edges.size()) + " edges, " +
                 std::to_string(artifact.symmetries.size()) + " symmetries, " +
                 std::to_string(artifact.grasps.size()) + " grasps · frame O, metres";

  View& view = doc.views.emplace_back();
  view.name = name;
  view.description = "Object frame O. Drag to orbit, scroll to zoom, right-drag to pan.";

  // Extent of the object, for the camera and the symmetry axes.
  Eigen::AlignedBox3d bounds;
  std::vector<Eigen::Vector3f> samples;
  samples.reserve(artifact.surface.size());
  for (std::size_t i = 0; i < artifact.surface.size(); ++i) {
    samples.push_back(artifact.surface[i].position);
    bounds.extend(samples.back().cast<double>());
  }
  for (const Primitive& p : artifact.primitives) bounds.extend(p.position);
  const Eigen::Vector3d centre = bounds.isEmpty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(bounds.center());
  const double size = bounds.isEmpty() ? 0.1 : std::max(0.05, bounds.diagonal().norm());
  view.LookAt(centre, Eigen::Vector3d(1.0, -1.3, 0.9), 1.6 * size);

  Layer& surface = view.AddLayer("surface samples");
  surface.AddPoints(samples, "#8a9099", 0.002);
  surface.set_count(int(samples.size()));

  Layer& primitives = view.AddLayer("primitives");
  Layer& labels = view.AddLayer("primitive labels");
  for (std::size_t i = 0; i < artifact.primitives.size(); ++i) {
    const Primitive& p = artifact.primitives[i];
    detail::AddPrimitives(&primitives, Eigen::Isometry3d::Identity(), {p}, kTypeColour[int(p.type)], 0.55);
    std::string text = "#" + std::to_string(i) + " " + PrimitiveTypeToString(p.type);
    if (p.type != PrimitiveType::kPlane) text += " r " + Fixed(p.radius * 1000, 1) + " mm";
    labels.AddLabel(Anchor(p), text, kTypeColour[int(p.type)]);
  }
  primitives.set_count(int(artifact.primitives.size()));
  primitives.AddLegend("plane", kTypeColour[int(PrimitiveType::kPlane)]);
  primitives.AddLegend("cylinder", kTypeColour[int(PrimitiveType::kCylinder)]);
  primitives.AddLegend("sphere", kTypeColour[int(PrimitiveType::kSphere)]);

  Layer& edges = view.AddLayer("graph edges");
  std::vector<Eigen::Vector3f> edge_lines;
  for (const PrimitiveEdge& e : artifact.edges) {
    if (e.a >= artifact.primitives.size() || e.b >= artifact.primitives.size()) continue;
    edge_lines.push_back(Anchor(artifact.primitives[e.a]).cast<float>());
    edge_lines.push_back(Anchor(artifact.primitives[e.b]).cast<float>());
  }
  edges.AddLines(edge_lines, {}, "#f0f0f0");
  edges.set_count(int(artifact.edges.size()));
  edges.AddLegend("edge between the anchors of two primitives", "#f0f0f0");

  Layer& symmetries = view.AddLayer("symmetry axes");
  std::vector<Eigen::Vector3f> axis_lines;
  for (std::size_t i = 0; i < artifact.symmetries.size(); ++i) {
    const Symmetry& s = artifact.symmetries[i];
    const Eigen::Vector3d a = s.axis.normalized() * 0.6 * size;
    axis_lines.push_back((s.point - a).cast<float>());
    axis_lines.push_back((s.point + a).cast<float>());
    const std::string order =
        s.kind == SymmetryKind::kContinuousRotation ? "continuous" : "order " + std::to_string(s.order);
    symmetries.AddLabel(s.point + a, "symmetry " + std::to_string(i) + ": " + order, "#e85d75");
  }
  symmetries.AddLines(axis_lines, {}, "#e85d75");
  symmetries.set_count(int(artifact.symmetries.size()));
  symmetries.AddLegend("rotation axis", "#e85d75");

  Layer& grasps = view.AddLayer("grasps (coloured by score)");
  std::vector<Eigen::Vector3f> outline;
  std::vector<Rgb> outline_colours;
  for (const Grasp& g : artifact.grasps) {
    detail::AddGripperOutline(artifact.gripper, g.X_OG, artifact.gripper.ApproachOpening(g.width), &outline);
    outline_colours.resize(outline.size(), ParseColour(HeightColour(g.score)));
  }
  grasps.AddLines(outline, outline_colours);
  grasps.set_count(int(artifact.grasps.size()));
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0}) grasps.AddLegend("score " + Fixed(s, 2), HeightColour(s));

  // The best grasp with the whole gripper, to judge the fit by eye.
  if (!artifact.grasps.empty()) {
    const auto best = std::max_element(artifact.grasps.begin(), artifact.grasps.end(),
                                       [](const Grasp& a, const Grasp& b) { return a.score < b.score; });
    Layer& gripper = view.AddLayer("gripper at the best grasp", false);
    detail::AddGripperBoxes(&gripper, artifact.gripper, best->X_OG, artifact.gripper.ApproachOpening(best->width),
                            "#d0d4da", 0.45);
    gripper.AddAxes(best->X_OG, 0.03);
    gripper.AddLegend("palm and fingers, opened for the approach", "#d0d4da");
  }
  Layer& frame = view.AddLayer("object frame O");
  frame.AddAxes(Eigen::Isometry3d::Identity(), 0.3 * size);
  frame.AddLegend("x", "#ff0000");
  frame.AddLegend("y", "#00ff00");
  frame.AddLegend("z", "#0000ff");

  Table& prim = doc.tables.emplace_back();
  prim.title = "Primitives (O, mm)";
  prim.columns = {"#", "type", "position", "direction", "radius", "half length", "area cm²", "fit rms"};
  for (std::size_t i = 0; i < artifact.primitives.size(); ++i) {
    const Primitive& p = artifact.primitives[i];
    const bool plane = p.type == PrimitiveType::kPlane;
    prim.rows.push_back({std::to_string(i), PrimitiveTypeToString(p.type), Vector(p.position * 1000, 1),
                         Vector(p.direction, 3), plane ? "-" : Fixed(p.radius * 1000, 2),
                         p.type == PrimitiveType::kCylinder ? Fixed(p.half_length * 1000, 1) : "-",
                         Fixed(p.area * 1e4, 1), Fixed(p.fit_rms * 1000, 3)});
  }
  Table& edge_table = doc.tables.emplace_back();
  edge_table.title = "Graph edges";
  edge_table.columns = {"a", "b", "angle °", "distance mm", "gap mm"};
  for (const PrimitiveEdge& e : artifact.edges)
    edge_table.rows.push_back({std::to_string(e.a), std::to_string(e.b), Fixed(e.angle * 180 / M_PI, 1),
                               Fixed(e.distance * 1000, 1), Fixed(e.gap * 1000, 1)});
  Table& sym = doc.tables.emplace_back();
  sym.title = "Symmetries";
  sym.columns = {"#", "kind", "order", "point mm", "axis", "angle °", "residual mm"};
  for (std::size_t i = 0; i < artifact.symmetries.size(); ++i) {
    const Symmetry& s = artifact.symmetries[i];
    sym.rows.push_back({std::to_string(i), SymmetryKindToString(s.kind), std::to_string(s.order),
                        Vector(s.point * 1000, 1), Vector(s.axis, 3), Fixed(s.angle * 180 / M_PI, 1),
                        Fixed(s.residual * 1000, 3)});
  }
  Table& kinds = doc.tables.emplace_back();
  kinds.title = "Grasp library";
  kinds.columns = {"kind", "grasps", "best score", "median score"};
  // Tilted side grasps (format 1.1) and tilted end grasps (1.2) are families of their own here.
  for (GraspKind kind : {GraspKind::kCylinderSide, GraspKind::kCylinderEnd, GraspKind::kSphere, GraspKind::kPlanePair})
    for (const bool tilted : {false, true}) {
      std::vector<double> scores;
      for (const Grasp& g : artifact.grasps)
        if (g.kind == kind && g.Tilted() == tilted) scores.push_back(g.score);
      if (scores.empty()) continue;
      std::sort(scores.begin(), scores.end());
      kinds.rows.push_back({std::string(GraspKindToString(kind)) + (tilted ? " (tilted)" : ""),
                            std::to_string(scores.size()), Fixed(scores.back(), 3),
                            Fixed(scores[scores.size() / 2], 3)});
    }
  Table& meta = doc.tables.emplace_back();
  meta.title = "Meta";
  meta.columns = {"key", "value"};
  for (const auto& [key, value] : artifact.meta) meta.rows.push_back({key, value});
  return doc;
}

}  // namespace graspdb::report
