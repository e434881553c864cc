// Text and JSON renderings of an artifact (FORMAT.md "Text dump").
#include <algorithm>
#include <numeric>

#include "format_util.h"
#include "graspdb/schema/checksum.h"
#include "graspdb/schema/dump.h"
#include "layout.h"

namespace graspdb::schema {
namespace {

using fmt::Fixed;
using fmt::Tuple;

uint32_t SurfaceCrc(const std::vector<SurfaceSample>& s) {
  // Packed exactly as the SURF section stores it, so this equals its CRC.
  std::vector<float> packed;
  packed.reserve(6 * s.size());
  for (const SurfaceSample& x : s) {
    for (int i = 0; i < 3; ++i) packed.push_back(x.position[i]);
    for (int i = 0; i < 3; ++i) packed.push_back(x.normal[i]);
  }
  return Crc32c(packed.data(), packed.size() * sizeof(float));
}

std::string Hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08x", v);
  return buf;
}

// Grasps in key order, so a review diff lines up grasp by grasp.
std::vector<size_t> GraspOrder(const std::vector<Grasp>& grasps, std::vector<std::string>* keys) {
  keys->clear();
  for (const Grasp& g : grasps) keys->push_back(g.Key());
  std::vector<size_t> order(grasps.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return (*keys)[a] < (*keys)[b]; });
  return order;
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

template <typename Vec>
std::string JsonArray(const Vec& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt::Exact(double(v[i]));
  return s + "]";
}

std::string JsonMatrix4(const Eigen::Isometry3d& X) {
  const Eigen::Matrix4d m = X.matrix();
  std::string s = "[";
  for (int r = 0; r < 4; ++r) s += (r ? ", " : "") + JsonArray(Eigen::RowVector4d(m.row(r)));
  return s + "]";
}

}  // namespace

std::string DumpText(const Artifact& a, const DumpOptions& options) {
  std::string out;
  auto line = [&out](const std::string& s) { out += s + "\n"; };
  line("graspdb " + std::to_string(layout::kMajorVersion) + "." + std::to_string(layout::kMinorVersion));
  MetaEntries meta = a.meta;
  std::sort(meta.begin(), meta.end());
  for (const auto& [k, v] : meta) line("meta " + k + " " + v);
  const Gripper& g = a.gripper;
  line("gripper max_opening=" + Fixed(g.max_opening) + " clearance=" + Fixed(g.clearance) +
       " pre_grasp_standoff=" + Fixed(g.pre_grasp_standoff) + " pad_length=" + Fixed(g.pad_length));
  line("gripper finger_size=" + Tuple(g.finger_size) + " palm_size=" + Tuple(g.palm_size) + " X_FG " +
       fmt::Pose(g.X_FG));
  for (size_t i = 0; i < a.primitives.size(); ++i) {
    const Primitive& p = a.primitives[i];
    std::string s = "primitive p" + std::to_string(i) + " " + PrimitiveTypeToString(p.type);
    switch (p.type) {
      case PrimitiveType::kPlane:
        s += " position=" + Tuple(p.position) + " normal=" + Tuple(p.direction) + " u=" + Tuple(p.reference);
        break;
      case PrimitiveType::kCylinder:
        s += " radius=" + Fixed(p.radius) + " position=" + Tuple(p.position) + " axis=" + Tuple(p.direction) +
             " half_length=" + Fixed(p.half_length) + " reference=" + Tuple(p.reference);
        break;
      case PrimitiveType::kSphere:
        s += " radius=" + Fixed(p.radius) + " center=" + Tuple(p.position);
        break;
    }
    line(s + " area=" + Fixed(p.area, 8) + " fit_rms=" + Fixed(p.fit_rms, 8));
    if (!p.polygon.empty()) {
      std::string poly = "polygon p" + std::to_string(i) + " vertices=" + std::to_string(p.polygon.size());
      for (const Eigen::Vector2d& uv : p.polygon) poly += " " + Tuple(uv);
      line(poly);
    }
  }
  for (const PrimitiveEdge& e : a.edges) {
    std::string types = std::string(e.a < a.primitives.size() ? PrimitiveTypeToString(a.primitives[e.a].type) : "?") +
                        "-" + (e.b < a.primitives.size() ? PrimitiveTypeToString(a.primitives[e.b].type) : "?");
    line("edge p" + std::to_string(e.a) + "-p" + std::to_string(e.b) + " " + types +
         " angle_deg=" + Fixed(e.angle * fmt::kRadToDeg, 4) + " distance=" + Fixed(e.distance) +
         " position_a=" + Fixed(e.position_a) + " position_b=" + Fixed(e.position_b) + " gap=" + Fixed(e.gap));
  }
  for (size_t i = 0; i < a.symmetries.size(); ++i) {
    const Symmetry& y = a.symmetries[i];
    std::string s = "symmetry s" + std::to_string(i) + " " + SymmetryKindToString(y.kind);
    if (y.kind == SymmetryKind::kDiscreteRotation)
      s += " order=" + std::to_string(y.order) + " angle_deg=" + Fixed(y.angle * fmt::kRadToDeg, 4);
    line(s + " point=" + Tuple(y.point) + " axis=" + Tuple(y.axis) + " residual=" + Fixed(y.residual, 8));
  }
  std::vector<std::string> keys;
  for (size_t i : GraspOrder(a.grasps, &keys)) {
    const Grasp& gr = a.grasps[i];
    line("grasp " + keys[i] + " width=" + Fixed(gr.width) + " score=" + Fixed(gr.score, 4) + " X_OG " +
         fmt::Pose(gr.X_OG) + " X_OPre " + fmt::Pose(gr.X_OPre));
  }
  line("surface samples=" + std::to_string(a.surface.size()) + " crc32c=" + Hex32(SurfaceCrc(a.surface)));
  const DistanceGrid& d = a.distance_grid;
  line("distance_grid dims=" + std::to_string(d.dims.x()) + "x" + std::to_string(d.dims.y()) + "x" +
       std::to_string(d.dims.z()) + " voxel=" + Fixed(d.voxel) + " origin=" + Tuple(d.origin) +
       " crc32c=" + Hex32(Crc32c(d.values.data(), d.values.size() * sizeof(float))));
  if (options.full) {
    for (size_t i = 0; i < a.surface.size(); ++i)
      line("surface s" + std::to_string(i) + " position=" + Tuple(a.surface[i].position) +
           " normal=" + Tuple(a.surface[i].normal));
    for (size_t i = 0; i < d.values.size(); ++i) line("distance_grid v" + std::to_string(i) + " " + Fixed(d.values[i]));
  }
  return out;
}

std::string DumpJson(const Artifact& a) {
  std::string o = "{\n";
  // The dump's own format (docs/FILES.md), then the artifact's.
  o += "  \"format\": \"" + kArtifactDumpFormat.ToString() + "\",\n";
  o += "  \"artifact_version\": \"" + std::to_string(layout::kMajorVersion) + "." +
       std::to_string(layout::kMinorVersion) + "\",\n";
  // The frames of its poses, worded as in the other JSON files (docs/FILES.md).
  o += "  \"frames\": {\"O\": \"object: the model's mesh frame after the compiler's scale\", "
       "\"F\": \"the robot's flange, where the gripper mounts\", "
       "\"G\": \"gripper TCP: +z approach, +y closing, origin between the fingertips\", "
       "\"Pre\": \"the gripper TCP at the pre-grasp\"},\n";
  MetaEntries meta = a.meta;
  std::sort(meta.begin(), meta.end());
  o += "  \"meta\": {";
  for (size_t i = 0; i < meta.size(); ++i)
    o += std::string(i ? ", " : "") + JsonString(meta[i].first) + ": " + JsonString(meta[i].second);
  o += "},\n";
  const Gripper& g = a.gripper;
  o += "  \"gripper\": {\"name\": " + JsonString(g.name) + ", \"max_opening\": " + fmt::Exact(g.max_opening) +
       ", \"clearance\": " + fmt::Exact(g.clearance) + ", \"pre_grasp_standoff\": " + fmt::Exact(g.pre_grasp_standoff) +
       ", \"finger_size\": " + JsonArray(g.finger_size) + ", \"pad_length\": " + fmt::Exact(g.pad_length) +
       ", \"palm_size\": " + JsonArray(g.palm_size) + ", \"X_FG\": " + JsonMatrix4(g.X_FG) + "},\n";
  o += "  \"primitives\": [";
  for (size_t i = 0; i < a.primitives.size(); ++i) {
    const Primitive& p = a.primitives[i];
    o += std::string(i ? "," : "") + "\n    {\"index\": " + std::to_string(i) + ", \"type\": \"" +
         PrimitiveTypeToString(p.type) + "\"";
    if (p.type != PrimitiveType::kPlane) o += ", \"radius\": " + fmt::Exact(p.radius);
    if (p.type == PrimitiveType::kPlane)
      o += ", \"point\": " + JsonArray(p.position) + ", \"normal\": " + JsonArray(p.direction) +
           ", \"u\": " + JsonArray(p.reference);
    if (p.type == PrimitiveType::kCylinder)
      o += ", \"center\": " + JsonArray(p.position) + ", \"axis\": " + JsonArray(p.direction) +
           ", \"half_length\": " + fmt::Exact(p.half_length) + ", \"reference\": " + JsonArray(p.reference);
    if (p.type == PrimitiveType::kSphere) o += ", \"center\": " + JsonArray(p.position);
    o += ", \"area\": " + fmt::Exact(p.area) + ", \"fit_rms\": " + fmt::Exact(p.fit_rms);
    if (!p.polygon.empty()) {
      o += ", \"polygon\": [";
      for (size_t v = 0; v < p.polygon.size(); ++v) o += (v ? ", " : "") + JsonArray(p.polygon[v]);
      o += "]";
    }
    o += "}";
  }
  o += "\n  ],\n  \"edges\": [";
  for (size_t i = 0; i < a.edges.size(); ++i) {
    const PrimitiveEdge& e = a.edges[i];
    o += std::string(i ? "," : "") + "\n    {\"a\": " + std::to_string(e.a) + ", \"b\": " + std::to_string(e.b) +
         ", \"angle\": " + fmt::Exact(e.angle) + ", \"distance\": " + fmt::Exact(e.distance) +
         ", \"position_a\": " + fmt::Exact(e.position_a) + ", \"position_b\": " + fmt::Exact(e.position_b) +
         ", \"gap\": " + fmt::Exact(e.gap) + "}";
  }
  o += "\n  ],\n  \"symmetries\": [";
  for (size_t i = 0; i < a.symmetries.size(); ++i) {
    const Symmetry& y = a.symmetries[i];
    o += std::string(i ? "," : "") + "\n    {\"kind\": \"" + SymmetryKindToString(y.kind) +
         "\", \"order\": " + std::to_string(y.order) + ", \"point\": " + JsonArray(y.point) +
         ", \"axis\": " + JsonArray(y.axis) + ", \"angle\": " + fmt::Exact(y.angle) +
         ", \"residual\": " + fmt::Exact(y.residual) + "}";
  }
  o += "\n  ],\n  \"grasps\": [";
  std::vector<std::string> keys;
  bool first = true;
  for (size_t i : GraspOrder(a.grasps, &keys)) {
    const Grasp& gr = a.grasps[i];
    o += std::string(first ? "" : ",") + "\n    {\"key\": " + JsonString(keys[i]) + ", \"kind\": \"" +
         GraspKindToString(gr.kind) + "\", \"primitive\": " + std::to_string(gr.primitive) +
         (gr.secondary != kNoPrimitive ? ", \"secondary\": " + std::to_string(gr.secondary) : std::string()) +
         ", \"parameters\": " + JsonArray(gr.parameters) + ", \"width\": " + fmt::Exact(gr.width) +
         ", \"score\": " + fmt::Exact(gr.score) + ", \"X_OG\": " + JsonMatrix4(gr.X_OG) +
         ", \"X_OPre\": " + JsonMatrix4(gr.X_OPre) + "}";
    first = false;
  }
  const DistanceGrid& d = a.distance_grid;
  o += "\n  ],\n  \"surface\": {\"count\": " + std::to_string(a.surface.size()) + ", \"crc32c\": \"" +
       Hex32(SurfaceCrc(a.surface)) + "\"},\n";
  o += "  \"distance_grid\": {\"dims\": " + JsonArray(d.dims) + ", \"voxel\": " + fmt::Exact(d.voxel) +
       ", \"origin\": " + JsonArray(d.origin) + ", \"crc32c\": \"" +
       Hex32(Crc32c(d.values.data(), d.values.size() * sizeof(float))) + "\"}\n}\n";
  return o;
}

}  // namespace graspdb::schema
