// The world file of a pick: where the robot stands, the box, the start.
#include <nlohmann/json.hpp>

#include "graspdb/runtime/pick.h"

namespace graspdb::runtime {
namespace {

using nlohmann::json;

Eigen::Vector3d Vector3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error(what + " must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) throw std::runtime_error(what + " must be an array of 3 numbers");
    v[i] = j[i].get<double>();
  }
  if (!v.allFinite()) throw std::runtime_error(what + " must be finite");
  return v;
}

double Number(const json& j, const std::string& what) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) throw std::runtime_error(what + " must be a number");
  return j.get<double>();
}

void OnlyKeys(const json& j, std::initializer_list<const char*> keys, const std::string& where) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) throw std::runtime_error("unknown key '" + it.key() + "' in " + where);
  }
}

}  // namespace

bool ParsePickWorld(const std::string& json_text, int dof, PickWorld* world, std::string* error) {
  try {
    const json j = json::parse(json_text);
    if (!j.is_object()) throw std::runtime_error("a world file is a JSON object");
    OnlyKeys(j, {"format", "comment", "units", "robot_base", "box", "q_start", "over_box_height"}, "the world");
    if (j.value("format", "") != "graspdb-world/1")
      throw std::runtime_error("format must be \"graspdb-world/1\", got \"" + j.value("format", "") + "\"");
    if (j.contains("units") && j["units"] != "m") throw std::runtime_error("units must be \"m\" (metres, radians)");
    PickWorld w = DefaultPickWorld(dof);
    if (j.contains("robot_base")) {
      const json& b = j["robot_base"];
      if (!b.is_object()) throw std::runtime_error("robot_base must be an object {\"xyz\", \"rpy\"}");
      OnlyKeys(b, {"xyz", "rpy"}, "robot_base");
      if (b.contains("xyz")) w.X_WB.translation() = Vector3(b["xyz"], "robot_base.xyz");
      if (b.contains("rpy")) {
        const Eigen::Vector3d rpy = Vector3(b["rpy"], "robot_base.rpy");
        w.X_WB.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                              .toRotationMatrix();
      }
    }
    if (j.contains("box")) {
      const json& b = j["box"];
      if (!b.is_object()) throw std::runtime_error("box must be an object");
      OnlyKeys(b, {"inner_size", "wall_height", "wall_thickness", "floor_thickness"}, "box");
      if (b.contains("inner_size")) {
        if (!b["inner_size"].is_array() || b["inner_size"].size() != 2 || !b["inner_size"][0].is_number() ||
            !b["inner_size"][1].is_number())
          throw std::runtime_error("box.inner_size must be [x, y] in metres");
        w.box.inner_size = Eigen::Vector2d(b["inner_size"][0].get<double>(), b["inner_size"][1].get<double>());
      }
      if (b.contains("wall_height")) w.box.wall_height = Number(b["wall_height"], "box.wall_height");
      if (b.contains("wall_thickness")) w.box.wall_thickness = Number(b["wall_thickness"], "box.wall_thickness");
      if (b.contains("floor_thickness")) w.box.floor_thickness = Number(b["floor_thickness"], "box.floor_thickness");
    }
    if (j.contains("q_start")) {
      const json& q = j["q_start"];
      if (!q.is_array() || int(q.size()) != dof)
        throw std::runtime_error("q_start must have " + std::to_string(dof) + " joint values (rad)");
      for (int k = 0; k < dof; ++k) w.q_start[k] = Number(q[k], "q_start[" + std::to_string(k) + "]");
    }
    if (j.contains("over_box_height")) w.over_box_height = Number(j["over_box_height"], "over_box_height");
    *world = w;
    return true;
  } catch (const std::exception& e) {
    *error = std::string("world file: ") + e.what();
    return false;
  }
}

}  // namespace graspdb::runtime
