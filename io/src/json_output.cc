// The tools' JSON outputs, written with nlohmann-json.
#include "graspdb/io/json_output.h"

#include "graspdb/detail/json_pose.h"

namespace graspdb::io {
namespace {

using json = detail::OrderedJson;
constexpr auto Matrix4 = detail::JsonMatrix4;
constexpr auto Header = detail::JsonHeader;

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json Joints(const grasping::JointVector& q) {
  json j = json::array();
  for (int k = 0; k < q.size(); ++k) j.push_back(q[k]);
  return j;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> FrameDescriptions(std::initializer_list<const char*> frames) {
  static const std::pair<const char*, const char*> kFrames[] = {
      {"W", "world: the transport box's floor centre, z up (m)"},
      {"C", "camera optical frame: +z forward, +x right, +y down"},
      {"O", "object: the model's mesh frame after the compiler's scale"},
      {"G", "gripper TCP: +z approach, +y closing, origin between the fingertips"},
      {"Pre", "the gripper TCP at the pre-grasp"},
  };
  std::vector<std::pair<std::string, std::string>> described;
  for (const char* name : frames)
    for (const auto& [id, meaning] : kFrames)
      if (std::string(id) == name) described.emplace_back(id, meaning);
  return described;
}

std::string RecognitionJson(const recognition::RecognitionResult& r) {
  json out = Header(kRecognitionFormat, {"W", "O"});
  out["status"] = recognition::RecognitionStatusToString(r.status);
  out["message"] = r.message;
  json objects = json::array();
  for (const auto& o : r.objects) {
    const json object = {{"rank", o.rank},
                         {"model", o.model},
                         {"X_WO", Matrix4(o.X_WO)},
                         {"score", o.score},
                         {"visible_points", o.visible_points}};
    objects.push_back(object);
  }
  out["objects"] = objects;
  out["background_points"] = r.background.size();
  const auto& t = r.timings;
  const json timings = {{"preprocess_s", t.preprocess_s},
                        {"primitives_s", t.primitives_s},
                        {"graph_s", t.graph_s},
                        {"matching_s", t.matching_s},
                        {"verification_s", t.verification_s},
                        {"icp_s", t.icp_s},
                        {"total_s", t.total_s}};
  out["timings"] = timings;
  return out.dump(1) + "\n";
}

std::string PrimitivesJson(const recognition::PrimitivesResult& r) {
  json out = Header(kPrimitivesFormat, {"W"});
  out["status"] = recognition::RecognitionStatusToString(r.status);
  out["message"] = r.message;
  json list = json::array();
  for (const auto& d : r.primitives) {
    const Primitive& p = d.primitive;
    json j = {{"type", PrimitiveTypeToString(p.type)}, {"support", d.support}};
    if (p.type == PrimitiveType::kPlane) {
      j["normal"] = Vec(p.direction);
      j["point"] = Vec(p.position);
    } else {
      j["radius"] = p.radius;
      j["center"] = Vec(p.position);
      if (p.type == PrimitiveType::kCylinder) {
        j["axis"] = Vec(p.direction);
        j["half_length"] = p.half_length;
      }
    }
    list.push_back(j);
  }
  out["primitives"] = list;
  out["timings"] = {{"detection_s", r.detection_s}, {"total_s", r.total_s}};
  return out.dump(1) + "\n";
}

std::string PickJson(const PickJsonInput& in) {
  const grasping::PickResult& r = *in.pick;
  json out = Header(kPickFormat, {"W", "O", "G", "Pre"});
  out["status"] = grasping::PickStatusToString(r.status);
  out["message"] = r.message;
  out["object"] = nullptr;
  out["grasp"] = nullptr;
  if (r) {
    const recognition::RecognizedObject& o = in.recognition->objects[size_t(r.object)];
    out["object"] = {{"model", o.model}, {"rank", o.rank}, {"score", o.score}, {"X_WO", Matrix4(o.X_WO)}};
    out["grasp"] = {{"key", r.grasp.key},     {"X_WG", Matrix4(r.grasp.X_WG)}, {"X_WPre", Matrix4(r.grasp.X_WPre)},
                    {"width", r.grasp.width}, {"opening", r.grasp.opening},    {"score", r.grasp.score}};
  }
  out["arm"] = r.arm;
  out["joint_names"] = in.joint_names;
  out["planner"] = grasping::PlannerKindToString(in.planner);
  json order = json::array();
  for (grasping::Segment s : r.planning_order) order.push_back(grasping::SegmentToString(s));
  out["planning_order"] = order;
  json segments = json::array();
  for (const grasping::TimedPath& p : r.segments) {
    auto rows = [](const std::vector<grasping::JointVector>& values) {
      json list = json::array();
      for (const auto& q : values) list.push_back(Joints(q));
      return list;
    };
    json segment = {{"name", grasping::SegmentToString(p.segment)},
                    {"start_s", p.start},
                    {"joints", rows(p.joints)},
                    {"t_s", p.times},
                    {"max_deviation", p.max_deviation}};
    if (!p.samples.empty())
      segment["samples"] = {{"period_s", in.sample_period},
                            {"t_s", p.samples.t},
                            {"q", rows(p.samples.q)},
                            {"qd", rows(p.samples.qd)},
                            {"qdd", rows(p.samples.qdd)}};
    segments.push_back(segment);
  }
  out["segments"] = segments;
  json gripper = json::array();
  for (const grasping::GripperEvent& e : r.gripper)
    gripper.push_back({{"t_s", e.t}, {"command", grasping::GripperCommandToString(e.command)}, {"width", e.width}});
  out["gripper"] = gripper;
  const auto& c = r.candidates;
  out["candidates"] = {{"total", c.total}, {"from_below", c.from_below}, {"height_map", c.height_map},
                       {"ik", c.ik},       {"planning", c.planning},     {"not_evaluated", c.not_evaluated}};
  out["timings"] = {{"recognition_s", in.recognition->timings.total_s},
                    {"selection_s", r.timings.selection_s},
                    {"ik_s", r.timings.ik_s},
                    {"planning_s", r.timings.planning_s},
                    {"total_s", in.total_s}};
  return out.dump(1) + "\n";
}

}  // namespace graspdb::io
