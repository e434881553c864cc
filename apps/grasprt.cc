// grasprt: the robot-side tool. Runtime only: it links neither assimp nor
// the compiler, and it never reads a mesh.
//   grasprt detect --db A.graspdb [--db ...] --scan scan.pcd -o result.json [--background bg.pcd]
//   grasprt primitives --scan scan.pcd [--db ... | --radius-range 0.01:0.10] -o prims.json
//   grasprt pick --db A.graspdb [--db ...] --scan scan.pcd --robot ARM.urdf [--world W.json] -o pick.json
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspdb/report/pick_report.h"

#include "graspdb/runtime/database.h"
#include "graspdb/runtime/pick.h"
#include "graspdb/runtime/recognition.h"
#include "graspdb/runtime/scan.h"
#include "graspdb/schema/file_io.h"

namespace {

using graspdb::runtime::Database;
using nlohmann::json;

struct Failure {
  std::string message;
};

const char kUsage[] =
    "usage: grasprt <command> [options]\n"
    "  detect --db A.graspdb [--db ...] --scan SCAN.pcd -o RESULT.json [--background BG.pcd]\n"
    "         [--crop on|off] [--deadline-ms N] [--seed N]\n"
    "  primitives --scan SCAN.pcd [--db A.graspdb ... | --radius-range MIN:MAX] -o PRIMS.json [--crop on|off]\n"
    "  pick --db A.graspdb [--db ...] --scan SCAN.pcd --robot ARM.urdf [--world WORLD.json] -o PICK.json\n"
    "       [--planner lbkpiece|rrtconnect] [--deadline-ms N] [--seed N] [--report PICK.html]\n"
    "       exit status: 0 a plan, 1 no feasible pick (status and reason in PICK.json), 2 an error\n";

struct Args {
  std::vector<std::string> dbs;
  std::string scan, out, background, radius_range, crop = "auto", robot, world, planner = "lbkpiece", report;
  double deadline_ms = 0;
  uint32_t seed = 1;
};

double Number(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(x)) throw Failure{flag + " expects a number, got '" + v + "'"};
  return x;
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 2; i < argc; ++i) {
    const std::string f = argv[i];
    if (i + 1 >= argc) throw Failure{"option " + f + " needs a value (see grasprt --help)"};
    const std::string v = argv[++i];
    if (f == "--db")
      a.dbs.push_back(v);
    else if (f == "--scan")
      a.scan = v;
    else if (f == "-o")
      a.out = v;
    else if (f == "--background")
      a.background = v;
    else if (f == "--radius-range")
      a.radius_range = v;
    else if (f == "--crop") {
      if (v != "on" && v != "off") throw Failure{"--crop expects on or off, got '" + v + "'"};
      a.crop = v;
    } else if (f == "--robot")
      a.robot = v;
    else if (f == "--world")
      a.world = v;
    else if (f == "--planner")
      a.planner = v;
    else if (f == "--report")
      a.report = v;
    else if (f == "--deadline-ms") {
      a.deadline_ms = Number(f, v);
      if (!(a.deadline_ms > 0 && a.deadline_ms <= 3.6e6))
        throw Failure{"--deadline-ms expects a number in (0, 3600000], got '" + v + "'"};
    } else if (f == "--seed") {
      const double seed = Number(f, v);
      if (seed < 0 || seed > 4294967295.0 || seed != std::floor(seed))
        throw Failure{"--seed expects a whole number in [0, 4294967295], got '" + v + "'"};
      a.seed = uint32_t(seed);
    } else
      throw Failure{"unknown option " + f + " (see grasprt --help)"};
  }
  if (a.scan.empty()) throw Failure{"--scan SCAN.pcd is required"};
  if (a.out.empty()) throw Failure{"-o OUT.json is required"};
  return a;
}

json Matrix4(const Eigen::Isometry3d& X) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({X.matrix()(r, 0), X.matrix()(r, 1), X.matrix()(r, 2), X.matrix()(r, 3)});
  return rows;
}

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::vector<Database> LoadDatabases(const std::vector<std::string>& paths) {
  std::vector<Database> dbs(paths.size());
  for (size_t i = 0; i < paths.size(); ++i) {
    const auto r = Database::Load(paths[i], &dbs[i]);
    if (!r) throw Failure{r.message};
  }
  return dbs;
}

// `warn`: print the loader's warnings (pick refuses a scan without
// VIEWPOINT itself, so the warning would only repeat its error).
graspdb::runtime::ScanCloud LoadScan(const std::string& path, bool warn = true) {
  graspdb::runtime::ScanCloud scan;
  const auto r = graspdb::runtime::LoadScanPcd(path, &scan);
  if (!r) throw Failure{r.message};
  if (warn && !r.warning.empty()) std::cerr << "grasprt: warning: " << r.warning << "\n";
  return scan;
}

void Write(const std::string& path, const json& j) {
  std::string error;
  if (!graspdb::schema::WriteFileAtomically(path, j.dump(1) + "\n", &error)) throw Failure{error};
}

// The default crop is the transport box, which needs the world frame: a
// scan without VIEWPOINT is not cropped unless asked to.
bool Crop(const Args& a, const graspdb::runtime::ScanCloud& scan) {
  return a.crop == "auto" ? scan.has_viewpoint : a.crop == "on";
}

int Detect(const Args& a) {
  if (a.dbs.empty()) throw Failure{"detect needs at least one --db"};
  const std::vector<Database> dbs = LoadDatabases(a.dbs);
  const graspdb::runtime::ScanCloud scan = LoadScan(a.scan);
  graspdb::runtime::RecognitionRequest req;
  for (const Database& d : dbs) req.databases.push_back(&d);
  req.scan = &scan;
  req.options.seed = a.seed;
  req.options.preprocess.crop = Crop(a, scan);
  if (a.deadline_ms > 0)
    req.deadline = std::chrono::steady_clock::now() + std::chrono::microseconds(long(a.deadline_ms * 1000));
  req.log = [](const std::string& m) { std::cerr << "grasprt: " << m << "\n"; };
  graspdb::runtime::RecognitionWorkspace ws;
  const graspdb::runtime::RecognitionResult r = graspdb::runtime::Recognize(req, &ws);
  if (!r) throw Failure{std::string(graspdb::runtime::RecognitionStatusToString(r.status)) + ": " + r.message};
  json objects = json::array();
  for (const auto& o : r.objects)
    objects.push_back({{"model", o.model},
                       {"X_WO", Matrix4(o.X_WO)},
                       {"score", o.score},
                       {"visible_points", o.visible_points},
                       {"rank", o.rank}});
  const auto& t = r.timings;
  json out = {{"objects", objects},
              {"background_points", r.background.size()},
              {"timings_ms",
               {{"preprocess", t.preprocess},
                {"primitives", t.primitives},
                {"graph", t.graph},
                {"matching", t.matching},
                {"verification", t.verification},
                {"icp", t.icp},
                {"total", t.total}}}};
  Write(a.out, out);
  if (!a.background.empty()) {
    std::string error;
    if (!graspdb::runtime::WritePointsPcd(a.background, scan, r.background, &error)) throw Failure{error};
  }
  std::cout << "detect: " << r.objects.size() << " objects, " << r.scene_primitives.size() << " primitives, "
            << r.hypotheses << " poses verified, " << t.total << " ms\n";
  return 0;
}

int Primitives(const Args& a) {
  const std::vector<Database> dbs = LoadDatabases(a.dbs);
  if (!dbs.empty() && !a.radius_range.empty()) throw Failure{"give --db or --radius-range, not both"};
  graspdb::runtime::PrimitivesRequest req;
  // Options are checked before the scan is read.
  if (!a.radius_range.empty()) {
    const size_t colon = a.radius_range.find(':');
    if (colon == std::string::npos)
      throw Failure{"--radius-range expects MIN:MAX in metres, got '" + a.radius_range + "'"};
    req.min_radius = Number("--radius-range", a.radius_range.substr(0, colon));
    req.max_radius = Number("--radius-range", a.radius_range.substr(colon + 1));
    if (!(req.min_radius >= 0 && req.max_radius > req.min_radius)) throw Failure{"--radius-range needs 0 <= MIN < MAX"};
  }
  const graspdb::runtime::ScanCloud scan = LoadScan(a.scan);
  for (const Database& d : dbs) req.databases.push_back(&d);
  req.scan = &scan;
  req.options.preprocess.crop = Crop(a, scan);
  const graspdb::runtime::PrimitivesResult r = graspdb::runtime::DetectScanPrimitives(req);
  if (!r.ok) throw Failure{r.message};
  if (!r.message.empty()) std::cerr << "grasprt: warning: " << r.message << "\n";
  json list = json::array();
  for (const auto& d : r.primitives) {
    const auto& p = d.primitive;
    json j = {{"type", graspdb::PrimitiveTypeToString(p.type)}, {"support", d.support}};
    if (p.type == graspdb::PrimitiveType::kPlane) {
      j["normal"] = Vec(p.direction);
      j["point"] = Vec(p.position);
    } else {
      j["radius"] = p.radius;
      j["center"] = Vec(p.position);
      if (p.type == graspdb::PrimitiveType::kCylinder) {
        j["axis"] = Vec(p.direction);
        j["half_length"] = p.half_length;
      }
    }
    list.push_back(j);
  }
  Write(a.out, {{"primitives", list}});
  std::cout << "primitives: " << r.primitives.size() << " found in " << r.milliseconds << " ms\n";
  return 0;
}

json JointsJson(const graspdb::runtime::JointVector& q) {
  json j = json::array();
  for (int k = 0; k < q.size(); ++k) j.push_back(q[k]);
  return j;
}

int Pick(const Args& a) {
  namespace rt = graspdb::runtime;
  const auto start = std::chrono::steady_clock::now();
  if (a.dbs.empty()) throw Failure{"pick needs at least one --db"};
  if (a.robot.empty()) throw Failure{"pick needs --robot ARM.urdf"};
  rt::PlanningOptions planning;
  if (!rt::StringToPlannerKind(a.planner, &planning.planner))
    throw Failure{"--planner expects lbkpiece or rrtconnect, got '" + a.planner + "'"};
  rt::RobotModel robot;
  std::string error;
  if (!rt::RobotModel::LoadUrdf(a.robot, {}, &robot, &error)) throw Failure{error};
  for (const std::string& w : robot.warnings()) std::cerr << "grasprt: warning: " << w << "\n";
  rt::PickWorld world = rt::DefaultPickWorld(robot.dof());
  if (!a.world.empty()) {
    std::ifstream in(a.world, std::ios::binary);
    if (!in) throw Failure{"cannot read world file " + a.world};
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!rt::ParsePickWorld(text, robot.dof(), &world, &error)) throw Failure{a.world + ": " + error};
  } else if (robot.dof() != 7) {
    throw Failure{"the default world is for a 7-joint arm; give --world for this " + std::to_string(robot.dof()) +
                  "-joint robot"};
  }
  const std::vector<Database> dbs = LoadDatabases(a.dbs);
  const rt::ScanCloud scan = LoadScan(a.scan, false);
  if (!scan.has_viewpoint) throw Failure{"the scan has no VIEWPOINT (camera pose X_WC): picking needs the world frame"};
  const auto deadline = a.deadline_ms > 0 ? start + std::chrono::microseconds(long(a.deadline_ms * 1000))
                                          : std::chrono::steady_clock::time_point::max();
  rt::RecognitionRequest rreq;
  for (const Database& d : dbs) rreq.databases.push_back(&d);
  rreq.scan = &scan;
  rreq.options.seed = a.seed;
  rreq.options.preprocess.crop = Crop(a, scan);
  rreq.deadline = deadline;
  rreq.log = [](const std::string& m) { std::cerr << "grasprt: " << m << "\n"; };
  rt::RecognitionWorkspace ws;
  const rt::RecognitionResult rec = rt::Recognize(rreq, &ws);
  if (!rec) throw Failure{std::string(rt::RecognitionStatusToString(rec.status)) + ": " + rec.message};

  rt::PickRequest req;
  req.databases = rreq.databases;
  req.scan = &scan;
  req.recognition = &rec;
  req.robot = &robot;
  req.world = world;
  req.options.planning = planning;
  req.options.seed = a.seed;
  req.options.ik.seed = a.seed;
  req.deadline = deadline;
  const rt::PickResult r = rt::Pick(req);
  if (r.status == rt::PickStatus::kInvalidRequest) throw Failure{r.reason};

  json out = {{"status", rt::PickStatusToString(r.status)}, {"reason", r.reason}};
  out["object"] = nullptr;
  out["grasp"] = nullptr;
  if (r) {
    const rt::RecognizedObject& o = rec.objects[r.object];
    out["object"] = {{"model", o.model}, {"rank", o.rank}, {"score", o.score}, {"X_WO", Matrix4(o.X_WO)}};
    out["grasp"] = {{"key", r.grasp.key},
                    {"X_WG", Matrix4(r.grasp.X_WG)},
                    {"X_WPre", Matrix4(r.grasp.X_WPre)},
                    {"width", r.grasp.width},
                    {"opening", r.grasp.opening},
                    {"score", r.grasp.score}};
  }
  json segments = json::array();
  for (const rt::TimedPath& p : r.segments) {
    json joints = json::array();
    for (const auto& q : p.joints) joints.push_back(JointsJson(q));
    segments.push_back({{"name", p.name}, {"start", p.start}, {"joints", joints}, {"t", p.times}});
  }
  out["segments"] = segments;
  json gripper = json::array();
  for (const rt::GripperEvent& e : r.gripper)
    gripper.push_back({{"t", e.t}, {"command", e.command}, {"width", e.width}});
  out["gripper"] = gripper;
  out["arm"] = r.arm;
  out["joint_names"] = robot.joint_names();
  out["planner"] = a.planner;
  out["planning_order"] = r.planning_order;
  const auto& c = r.candidates;
  out["candidates"] = {{"total", c.total}, {"from_below", c.from_below}, {"height_map", c.height_map},
                       {"ik", c.ik},       {"planning", c.planning},     {"not_evaluated", c.not_evaluated}};
  const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  out["timings_ms"] = {{"recognition", rec.timings.total},
                       {"selection", r.timings.selection},
                       {"ik", r.timings.ik},
                       {"planning", r.timings.planning},
                       {"total", total}};
  // pick.json and the report are written together, or neither.
  std::vector<std::pair<std::string, std::string>> files = {{a.out, out.dump(1) + "\n"}};
  if (!a.report.empty()) {
    graspdb::report::PickReportInput input;
    input.request = &req;
    input.pick = &r;
    if (!graspdb::report::PrepareOutputPath(a.report, &error)) throw Failure{error};
    files.emplace_back(a.report, graspdb::report::RenderHtml(graspdb::report::PickReport(input, a.scan)));
  }
  if (!graspdb::schema::WriteFilesAtomically(files, &error)) throw Failure{error};
  std::cout << "pick: " << rt::PickStatusToString(r.status);
  if (r)
    std::cout << ", " << rec.objects[r.object].model << " (rank " << rec.objects[r.object].rank << ") by "
              << r.grasp.key;
  else
    std::cout << ": " << r.reason;
  std::cout << "; candidates " << c.total << ", from below " << c.from_below << ", height map " << c.height_map
            << ", ik " << c.ik << ", planning " << c.planning << "; " << rec.objects.size() << " objects in "
            << rec.timings.total << " ms, selection " << r.timings.selection << " ms, planning " << r.timings.planning
            << " ms\n";
  return r ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = argv[1];
  try {
    if (command == "detect") return Detect(Parse(argc, argv));
    if (command == "primitives") return Primitives(Parse(argc, argv));
    if (command == "pick") return Pick(Parse(argc, argv));
    if (command == "--help" || command == "help" || command == "-h") {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "grasprt: unknown command '" << command << "'\n" << kUsage;
  } catch (const Failure& f) {
    std::cerr << "grasprt: " << f.message << "\n";
  } catch (const std::exception& e) {
    std::cerr << "grasprt: internal error: " << e.what() << "\n";
  }
  return 2;
}
