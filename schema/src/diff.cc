// Semantic diff of two artifacts: what a reviewer wants to know when a model,
// the gripper or the compiler changed.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "format_util.h"
#include "graspdb/schema/dump.h"

namespace graspdb::schema {
namespace {

using fmt::Fixed;
using fmt::Tuple;

// Primitives further apart than this (metres, with radians weighted as
// 0.1 m) are different primitives, not a changed one.
constexpr double kMatchThreshold = 0.02;

double DirectionAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool undirected) {
  if (a.isZero() && b.isZero()) return 0.0;
  double c = a.normalized().dot(b.normalized());
  if (undirected) c = std::abs(c);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double PrimitiveDistance(const Primitive& a, const Primitive& b) {
  if (a.type != b.type) return INFINITY;
  const bool undirected = a.type == PrimitiveType::kCylinder;
  return (a.position - b.position).norm() + std::abs(a.radius - b.radius) + std::abs(a.half_length - b.half_length) +
         0.1 * DirectionAngle(a.direction, b.direction, undirected);
}

// Greedy one-to-one matching by increasing cost below `threshold`.
template <typename T, typename Cost>
std::vector<int> Match(const std::vector<T>& a, const std::vector<T>& b, Cost cost, double threshold) {
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) {
      const double c = cost(a[i], b[j]);
      if (c < threshold) pairs.emplace_back(c, i, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> a_to_b(a.size(), -1);
  std::vector<bool> b_used(b.size(), false);
  for (const auto& [c, i, j] : pairs) {
    if (a_to_b[i] >= 0 || b_used[j]) continue;
    a_to_b[i] = int(j);
    b_used[j] = true;
  }
  return a_to_b;
}

class Differ {
 public:
  Differ(double tol, std::vector<std::string>* lines) : tol_(tol), lines_(lines) {}

  void Scalar(const std::string& what, double a, double b) {
    if (std::abs(a - b) > tol_) changes_.push_back(what + " " + Fixed(a, 8) + " -> " + Fixed(b, 8));
  }
  // An angle between two directions (radians, compared with the tolerance in
  // radians), printed in degrees.
  void Angle(const std::string& what, double radians) {
    if (radians > tol_) changes_.push_back(what + " turned " + Fixed(radians * fmt::kRadToDeg, 4) + " deg");
  }
  void Vector(const std::string& what, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    if ((a - b).norm() > tol_) changes_.push_back(what + " " + Tuple(a) + " -> " + Tuple(b));
  }
  void Pose(const std::string& what, const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    const double dt = (a.translation() - b.translation()).norm();
    const double dr = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
    if (dt > tol_ || dr > tol_)
      changes_.push_back(what + " moved " + Fixed(dt * 1000, 4) + " mm, " + Fixed(dr * fmt::kRadToDeg, 4) + " deg");
  }
  // Emits one "~" line for `subject` if anything changed since the last flush.
  void Flush(const std::string& subject) {
    if (changes_.empty()) return;
    std::string s = "~ " + subject + ":";
    for (size_t i = 0; i < changes_.size(); ++i) s += (i ? ", " : " ") + changes_[i];
    lines_->push_back(s);
    changes_.clear();
  }

 private:
  double tol_;
  std::vector<std::string>* lines_;
  std::vector<std::string> changes_;
};

std::string Describe(const Primitive& p, size_t index) {
  std::string s = "p" + std::to_string(index) + " " + PrimitiveTypeToString(p.type);
  if (p.type != PrimitiveType::kPlane) s += " radius=" + Fixed(p.radius);
  return s + " position=" + Tuple(p.position);
}

}  // namespace

DiffResult Diff(const Artifact& before, const Artifact& after, const DiffOptions& options) {
  DiffResult result;
  std::vector<std::string>& out = result.lines;
  Differ d(options.tolerance, &out);

  // Meta, key by key.
  std::map<std::string, std::string> ma(before.meta.begin(), before.meta.end()),
      mb(after.meta.begin(), after.meta.end());
  for (const auto& [k, v] : ma) {
    auto it = mb.find(k);
    if (it == mb.end())
      out.push_back("- meta " + k + " " + v);
    else if (it->second != v)
      out.push_back("~ meta " + k + ": " + v + " -> " + it->second);
  }
  for (const auto& [k, v] : mb)
    if (!ma.count(k)) out.push_back("+ meta " + k + " " + v);

  const Gripper &ga = before.gripper, &gb = after.gripper;
  d.Scalar("max_opening", ga.max_opening, gb.max_opening);
  d.Scalar("clearance", ga.clearance, gb.clearance);
  d.Scalar("pre_grasp_standoff", ga.pre_grasp_standoff, gb.pre_grasp_standoff);
  d.Vector("finger_size", ga.finger_size, gb.finger_size);
  d.Scalar("pad_length", ga.pad_length, gb.pad_length);
  d.Vector("palm_size", ga.palm_size, gb.palm_size);
  d.Pose("X_FG", ga.X_FG, gb.X_FG);
  d.Flush("gripper");

  // Primitives, matched by geometry so a renumbering is not a change.
  const std::vector<int> pmap = Match(before.primitives, after.primitives, PrimitiveDistance, kMatchThreshold);
  std::vector<bool> b_matched(after.primitives.size(), false);
  for (size_t i = 0; i < before.primitives.size(); ++i) {
    const Primitive& pa = before.primitives[i];
    if (pmap[i] < 0) {
      out.push_back("- primitive " + Describe(pa, i));
      continue;
    }
    const Primitive& pb = after.primitives[size_t(pmap[i])];
    b_matched[size_t(pmap[i])] = true;
    d.Scalar("radius", pa.radius, pb.radius);
    d.Vector("position", pa.position, pb.position);
    d.Angle("direction", DirectionAngle(pa.direction, pb.direction, pa.type == PrimitiveType::kCylinder));
    d.Angle("reference", DirectionAngle(pa.reference, pb.reference, false));  // grasp angles count from it
    d.Scalar("half_length", pa.half_length, pb.half_length);
    d.Scalar("area", pa.area, pb.area);
    d.Scalar("fit_rms", pa.fit_rms, pb.fit_rms);
    if (pa.polygon.size() != pb.polygon.size()) {
      d.Scalar("polygon_vertices", double(pa.polygon.size()), double(pb.polygon.size()));
    } else {
      double moved = 0.0;
      for (size_t v = 0; v < pa.polygon.size(); ++v) moved = std::max(moved, (pa.polygon[v] - pb.polygon[v]).norm());
      d.Scalar("polygon_vertex_moved", 0.0, moved);
    }
    std::string subject = "primitive p" + std::to_string(i);
    if (size_t(pmap[i]) != i) subject += " (now p" + std::to_string(pmap[i]) + ")";
    d.Flush(subject + " " + PrimitiveTypeToString(pa.type));
  }
  for (size_t j = 0; j < after.primitives.size(); ++j)
    if (!b_matched[j]) out.push_back("+ primitive " + Describe(after.primitives[j], j));

  // Edges, through the primitive matching.
  auto edge_key = [](uint32_t a, uint32_t b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  std::map<std::pair<uint32_t, uint32_t>, const PrimitiveEdge*> eb;
  for (const PrimitiveEdge& e : after.edges) eb[edge_key(e.a, e.b)] = &e;
  std::map<std::pair<uint32_t, uint32_t>, bool> seen;
  for (const PrimitiveEdge& e : before.edges) {
    const std::string name = "edge p" + std::to_string(e.a) + "-p" + std::to_string(e.b);
    if (pmap[e.a] < 0 || pmap[e.b] < 0) {
      out.push_back("- " + name);
      continue;
    }
    const auto key = edge_key(uint32_t(pmap[e.a]), uint32_t(pmap[e.b]));
    auto it = eb.find(key);
    if (it == eb.end()) {
      out.push_back("- " + name);
      continue;
    }
    seen[key] = true;
    const PrimitiveEdge& f = *it->second;
    d.Scalar("angle", e.angle, f.angle);
    d.Scalar("distance", e.distance, f.distance);
    // The matching may have swapped the endpoints: then a's position is b's.
    const bool swapped = uint32_t(pmap[e.a]) != f.a;
    d.Scalar("position_a", e.position_a, swapped ? f.position_b : f.position_a);
    d.Scalar("position_b", e.position_b, swapped ? f.position_a : f.position_b);
    d.Scalar("gap", e.gap, f.gap);
    d.Flush(name);
  }
  for (const PrimitiveEdge& f : after.edges)
    if (!seen.count(edge_key(f.a, f.b))) out.push_back("+ edge p" + std::to_string(f.a) + "-p" + std::to_string(f.b));

  // Symmetries, matched by kind, order and axis.
  auto sym_cost = [](const Symmetry& a, const Symmetry& b) {
    if (a.kind != b.kind || a.order != b.order) return double(INFINITY);
    const Eigen::Vector3d offset = b.point - a.point;  // from a's line to b's point
    return DirectionAngle(a.axis, b.axis, true) * 0.1 + (offset - offset.dot(a.axis) * a.axis).norm() +
           std::abs(a.angle - b.angle) * 0.1;
  };
  const std::vector<int> smap = Match(before.symmetries, after.symmetries, sym_cost, kMatchThreshold);
  std::vector<bool> s_matched(after.symmetries.size(), false);
  auto describe_sym = [](const Symmetry& y, size_t i) {
    std::string s = "symmetry s" + std::to_string(i) + " " + SymmetryKindToString(y.kind);
    if (y.kind == SymmetryKind::kDiscreteRotation) s += " order=" + std::to_string(y.order);
    return s + " axis=" + Tuple(y.axis);
  };
  for (size_t i = 0; i < before.symmetries.size(); ++i) {
    if (smap[i] < 0) {
      out.push_back("- " + describe_sym(before.symmetries[i], i));
      continue;
    }
    s_matched[size_t(smap[i])] = true;
    const Symmetry &ya = before.symmetries[i], &yb = after.symmetries[size_t(smap[i])];
    // Any point on the axis describes the same line: compare the line itself.
    const Eigen::Vector3d offset = (yb.point - ya.point);
    d.Scalar("axis_offset", 0.0, (offset - offset.dot(ya.axis) * ya.axis).norm());
    d.Angle("axis", DirectionAngle(ya.axis, yb.axis, true));
    d.Scalar("angle", ya.angle, yb.angle);
    d.Scalar("residual", ya.residual, yb.residual);
    d.Flush(describe_sym(ya, i));
  }
  for (size_t j = 0; j < after.symmetries.size(); ++j)
    if (!s_matched[j]) out.push_back("+ " + describe_sym(after.symmetries[j], j));

  // Grasps by key, with `before`'s primitive indices translated to `after`'s.
  std::map<std::string, const Grasp*> grasps_after;
  // Keys are unique by construction (each sample of a primitive is drawn once).
  for (const Grasp& g : after.grasps) grasps_after[g.Key()] = &g;
  std::map<std::string, bool> grasp_seen;
  std::vector<std::string> removed, changed_lines;
  for (const Grasp& g : before.grasps) {
    Grasp mapped = g;
    const bool primitive_kept = pmap[g.primitive] >= 0 && (g.secondary == kNoPrimitive || pmap[g.secondary] >= 0);
    if (primitive_kept) {
      mapped.primitive = uint32_t(pmap[g.primitive]);
      if (g.secondary != kNoPrimitive) mapped.secondary = uint32_t(pmap[g.secondary]);
    }
    const std::string key = mapped.Key();
    auto it = primitive_kept ? grasps_after.find(key) : grasps_after.end();
    if (it == grasps_after.end()) {
      removed.push_back("- grasp " + g.Key());
      continue;
    }
    grasp_seen[key] = true;
    const Grasp& h = *it->second;
    d.Scalar("width", g.width, h.width);
    d.Scalar("score", g.score, h.score);
    d.Pose("X_OG", g.X_OG, h.X_OG);
    d.Pose("X_OPre", g.X_OPre, h.X_OPre);
    d.Flush("grasp " + g.Key());
  }
  std::sort(removed.begin(), removed.end());
  out.insert(out.end(), removed.begin(), removed.end());
  std::vector<std::string> added;
  for (const auto& [key, g] : grasps_after)
    if (!grasp_seen.count(key)) added.push_back("+ grasp " + key);
  out.insert(out.end(), added.begin(), added.end());

  // The bulky verification data: equal counts compare element-wise.
  bool surface_changed = before.surface.size() != after.surface.size();
  for (size_t i = 0; !surface_changed && i < before.surface.size(); ++i)
    surface_changed = (before.surface[i].position - after.surface[i].position).norm() > options.tolerance ||
                      (before.surface[i].normal - after.surface[i].normal).norm() > options.tolerance;
  if (surface_changed)
    out.push_back("~ surface: " + std::to_string(before.surface.size()) + " -> " +
                  std::to_string(after.surface.size()) + " samples (positions or normals differ)");
  const DistanceGrid &da = before.distance_grid, &db = after.distance_grid;
  bool grid_changed = da.dims != db.dims || std::abs(da.voxel - db.voxel) > options.tolerance ||
                      (da.origin - db.origin).norm() > options.tolerance;
  double max_value_change = 0.0;
  if (!grid_changed)
    for (size_t i = 0; i < da.values.size(); ++i)
      max_value_change = std::max(max_value_change, double(std::abs(da.values[i] - db.values[i])));
  if (grid_changed || max_value_change > options.tolerance)
    out.push_back("~ distance_grid: " + std::to_string(da.dims.x()) + "x" + std::to_string(da.dims.y()) + "x" +
                  std::to_string(da.dims.z()) + " -> " + std::to_string(db.dims.x()) + "x" +
                  std::to_string(db.dims.y()) + "x" + std::to_string(db.dims.z()) +
                  (grid_changed ? std::string(" (layout differs)")
                                : " (values differ by up to " + Fixed(max_value_change * 1000, 4) + " mm)"));
  return result;
}

}  // namespace graspdb::schema
