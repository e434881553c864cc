// Gripper description files (JSON), strictly validated: an unknown key is an
// error, so a typo never silently falls back to a default.
#include "graspdb/compiler/gripper_file.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "graspdb/compiler/error.h"
#include "graspdb/compiler/mesh.h"

namespace graspdb::compiler {
namespace {

using nlohmann::json;

class Reader {
 public:
  Reader(const std::string& name, double scale) : name_(name), scale_(scale) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    throw CompileError(name_ + ": gripper field '" + field + "': " + problem);
  }

  void OnlyKeys(const json& j, const std::string& where, const std::set<std::string>& allowed) const {
    if (!j.is_object()) Fail(where, "expected an object");
    for (const auto& [key, value] : j.items())
      if (!allowed.count(key)) Fail(where.empty() ? key : where + "." + key, "unknown key");
  }

  const json& Child(const json& j, const std::string& key, const std::string& where) const {
    if (!j.contains(key)) Fail(where.empty() ? key : where + "." + key, "missing");
    return j.at(key);
  }

  double Number(const json& j, const std::string& field) const {
    if (!j.is_number()) Fail(field, "expected a number, got " + j.dump());
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(field, "not finite");
    return v;
  }

  // A length in the file's units, converted to metres, within (lo, hi] m
  // ([lo, hi] with `allow_lo`). The bounds match what the artifact reader
  // accepts, so a gripper that parses always serializes.
  double Length(const json& parent, const std::string& key, const std::string& where, double lo, double hi,
                bool allow_lo = false) const {
    const std::string field = where.empty() ? key : where + "." + key;
    const double v = Number(Child(parent, key, where), field) * scale_;
    if (!((allow_lo ? v >= lo : v > lo) && v <= hi)) {
      std::ostringstream s;
      s << "expected a length in " << (allow_lo ? "[" : "(") << lo << ", " << hi << "] m, got " << v << " m";
      Fail(field, s.str());
    }
    return v;
  }

  Eigen::Vector3d Triple(const json& j, const std::string& field, double scale) const {
    if (!j.is_array() || j.size() != 3) Fail(field, "expected an array of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = Number(j[size_t(i)], field) * scale;
    return v;
  }

 private:
  std::string name_;
  double scale_;
};

}  // namespace

Gripper ParseGripper(const std::string& text, const std::string& name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw CompileError(name + ": malformed gripper file: " + e.what());
  }
  Reader probe(name, 1.0);
  probe.OnlyKeys(j, "",
                 {"format", "name", "units", "max_opening", "clearance", "pre_grasp_standoff", "finger", "palm",
                  "tcp_in_flange", "comment"});
  const json& format = probe.Child(j, "format", "");
  std::string error;
  if (!format.is_string() || !schema::CheckFileFormat(format.get<std::string>(), kGripperFormat, &error))
    probe.Fail("format", format.is_string() ? error : "expected a string, got " + format.dump());
  double scale = 1.0;
  if (j.contains("units")) {
    if (!j["units"].is_string() || !UnitScale(j["units"].get<std::string>(), &scale))
      probe.Fail("units", "expected one of m, cm, mm, in, got " + j["units"].dump());
  }
  Reader r(name, scale);
  Gripper g;
  const json& gname = r.Child(j, "name", "");
  if (!gname.is_string() || gname.get<std::string>().empty()) r.Fail("name", "expected a non-empty string");
  g.name = gname.get<std::string>();
  for (unsigned char c : g.name)
    if (c < 0x20 || c == 0x7F) r.Fail("name", "contains a control character");
  g.max_opening = r.Length(j, "max_opening", "", 1e-4, 0.5, true);
  g.clearance = r.Length(j, "clearance", "", 0.0, 0.1, true);
  g.pre_grasp_standoff = r.Length(j, "pre_grasp_standoff", "", 0.0, 1.0, true);

  const json& finger = r.Child(j, "finger", "");
  r.OnlyKeys(finger, "finger", {"width", "thickness", "length", "pad_length"});
  g.finger_size = Eigen::Vector3d(r.Length(finger, "width", "finger", 1e-4, 0.5, true),
                                  r.Length(finger, "thickness", "finger", 1e-4, 0.5, true),
                                  r.Length(finger, "length", "finger", 1e-4, 0.5, true));
  g.pad_length = r.Length(finger, "pad_length", "finger", 0.0, 0.5);
  if (g.pad_length > g.finger_size.z()) r.Fail("finger.pad_length", "longer than the finger");

  const json& palm = r.Child(j, "palm", "");
  r.OnlyKeys(palm, "palm", {"size"});
  g.palm_size = r.Triple(r.Child(palm, "size", "palm"), "palm.size", scale);
  for (int i = 0; i < 3; ++i)
    if (!(g.palm_size[i] >= 1e-4 && g.palm_size[i] <= 1.0)) r.Fail("palm.size", "each side must be in [0.0001, 1] m");
  if (g.palm_size.y() + 1e-9 < g.max_opening + 2 * g.finger_size.y())
    r.Fail("palm.size",
           "the palm (y) must be at least max_opening + 2 finger thicknesses wide, the fingers slide on it");
  if (g.clearance >= g.max_opening) r.Fail("clearance", "must be smaller than max_opening");

  if (j.contains("tcp_in_flange")) {
    const json& tcp = j["tcp_in_flange"];
    r.OnlyKeys(tcp, "tcp_in_flange", {"xyz", "rpy"});
    const Eigen::Vector3d xyz = r.Triple(r.Child(tcp, "xyz", "tcp_in_flange"), "tcp_in_flange.xyz", scale);
    const Eigen::Vector3d rpy = r.Triple(r.Child(tcp, "rpy", "tcp_in_flange"), "tcp_in_flange.rpy", 1.0);
    g.X_FG = Eigen::Isometry3d::Identity();
    g.X_FG.translation() = xyz;
    // URDF convention: fixed-axis roll (x), pitch (y), yaw (z).
    g.X_FG.linear() =
        (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  } else {
    // Default: TCP straight out of the flange behind palm and fingers.
    g.X_FG = Eigen::Isometry3d::Identity();
    g.X_FG.translation() = Eigen::Vector3d(0, 0, g.palm_size.z() + g.finger_size.z());
  }
  return g;
}

Gripper LoadGripper(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CompileError(path + ": cannot open the gripper file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (buffer.str().empty()) throw CompileError(path + ": empty gripper file");
  return ParseGripper(buffer.str(), path);
}

}  // namespace graspdb::compiler
