// grasprt: the robot-side tool. It links the runtime (recognition and
// grasping) and io, never the compiler or assimp, and never reads a mesh.
//   grasprt detect --db A.graspdb [--db ...] --scan scan.pcd -o result.json [--background bg.pcd]
//   grasprt primitives --scan scan.pcd [--db ... | --radius-range 0.01:0.10] -o prims.json
//   grasprt pick --db A.graspdb [--db ...] --scan scan.pcd --robot ARM.urdf [--world W.json] -o pick.json
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "graspdb/grasping/pick.h"
#include "graspdb/io/joint_limits_file.h"
#include "graspdb/io/json_output.h"
#include "graspdb/io/pcd_file.h"
#include "graspdb/io/world_file.h"
#include "graspdb/recognition/camera_correction.h"
#include "graspdb/recognition/database.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/schema/file_io.h"
#ifdef GRASPDB_HAVE_REPORT
#include "graspdb/report/pick_report.h"
#endif

namespace {

using graspdb::apps::Failure;
using graspdb::recognition::Database;
using Clock = std::chrono::steady_clock;
namespace apps = graspdb::apps;
namespace grasping = graspdb::grasping;
namespace recognition = graspdb::recognition;

// The options of every subcommand (each uses its own).
struct Args {
  std::vector<std::string> dbs;
  std::string scan, out, background, radius_range, crop = "auto", robot, world, planner = "lbkpiece", report;
  std::string camera_check = "on";
  std::string joint_limits, collision;  // beside the robot's URDF unless given
  double deadline_ms = 0;
  double max_scan_age = 0, scan_stamp = -1;
  uint32_t seed = 1;
  int threads = 0;
};

void AddScanOptions(CLI::App* c, Args* a) {
  c->add_option("--scan", a->scan, "the scan: a PCD file, VIEWPOINT = the camera pose X_WC")->required();
  c->add_option("-o,--output", a->out, "the JSON file to write (atomically)")->required();
  c->add_option("--crop", a->crop, "crop to the transport box (auto: when the scan has a VIEWPOINT)")
      ->check(apps::OneOf({"auto", "on", "off"}));
}

void AddRecognitionOptions(CLI::App* c, Args* a) {
  c->add_option("--db", a->dbs, "a compiled model (.graspdb); repeat for several")->required()->default_str("");
  c->add_option("--deadline-ms", a->deadline_ms,
                "time budget in ms (0: the libraries' defaults, 5 s to recognise and then 10 s to pick); past "
                "it the call returns status timeout (exit 1) with what it did")
      ->check(apps::NumberIn(0, 3.6e6, "ms"));
  c->add_option("--seed", a->seed, "seed of RANSAC (and of IK and planning for pick)")
      ->check(apps::WholeNumberIn(0, 4294967295));
  c->add_option("--threads", a->threads,
                "threads for the hypotheses' verification (and for pick the candidates' tests); 0: the machine's. "
                "The output is the same whatever the count")
      ->check(apps::WholeNumberIn(0, 256));
}

void AddCommands(CLI::App* app, Args* a) {
  CLI::App* detect = app->add_subcommand("detect", "Recognise the compiled objects in a scan");
  AddRecognitionOptions(detect, a);
  AddScanOptions(detect, a);
  detect->add_option("--background", a->background, "also write the points that support no object (PCD)");

  CLI::App* prims = app->add_subcommand("primitives", "Detect the shape primitives in a scan");
  AddScanOptions(prims, a);
  auto* db = prims->add_option("--db", a->dbs, "detect with these models' radii; repeat for several")->default_str("");
  prims->add_option("--radius-range", a->radius_range, "detect free radii in MIN:MAX (m), without --db")->excludes(db);

  CLI::App* pick = app->add_subcommand(
      "pick",
      "Recognise, then plan a pick: exit status 0 a plan, 1 no feasible pick (status and message in the "
      "output), 2 an error");
  AddRecognitionOptions(pick, a);
  AddScanOptions(pick, a);
  pick->add_option("--robot", a->robot, "the arm's URDF (serial chain; the artifact's gripper is mounted)")->required();
  pick->add_option("--joint-limits", a->joint_limits,
                   "the arm's joint_limits.yaml (MoveIt's format; default: ARM.joint_limits.yaml beside the URDF, "
                   "if there is one)");
  pick->add_option("--collision", a->collision,
                   "the arm's collision meshes as `graspc robot` converted them (default: ARM.collision beside the "
                   "URDF, if there is one)");
  pick->add_option("--world", a->world, "the world file: base, box, start, place (default: the shipped arm's)");
  pick->add_option("--planner", a->planner, "OMPL planner of the joint-space segments")
      ->check(apps::OneOf(grasping::kPlannerKindNames));
  pick->add_option("--scan-stamp", a->scan_stamp,
                   "when the sensor captured the scan, in s since the Unix epoch (the camera driver's stamp)")
      ->check(apps::NumberIn(0, 1e11, "s"));
  pick->add_option("--max-scan-age", a->max_scan_age,
                   "refuse a scan older than this (s; needs --scan-stamp; 0: no check)")
      ->check(apps::NumberIn(0, 3600, "s"));
  pick->add_option("--camera-check", a->camera_check,
                   "fit the scan's VIEWPOINT to the world file's box and correct it, refusing a scan more than 15 mm / "
                   "1.5 deg off (on), or use it as given (off)")
      ->check(apps::OneOf({"on", "off"}));
#ifdef GRASPDB_HAVE_REPORT
  pick->add_option("--report", a->report, "also write the pick's HTML report (with the JSON, or neither)");
#endif
}

std::vector<Database> LoadDatabases(const std::vector<std::string>& paths) {
  std::vector<Database> dbs(paths.size());
  for (size_t i = 0; i < paths.size(); ++i) {
    const auto r = Database::Load(paths[i], &dbs[i]);
    if (!r) throw Failure(r.message);
  }
  return dbs;
}

// `warn`: print the loader's warnings (pick refuses a scan without
// VIEWPOINT itself, so the warning would only repeat its error).
recognition::ScanCloud LoadScan(const std::string& path, bool warn = true) {
  recognition::ScanCloud scan;
  const auto r = graspdb::io::LoadScanPcd(path, &scan);
  if (!r) throw Failure(r.message);
  if (warn && !r.warning.empty()) std::cerr << "grasprt: warning: " << r.warning << "\n";
  return scan;
}

// The default crop is the transport box, which needs the world frame: a
// scan without VIEWPOINT is not cropped unless asked to.
bool Crop(const Args& a, const recognition::ScanCloud& scan) {
  return a.crop == "auto" ? scan.has_viewpoint : a.crop == "on";
}

Clock::time_point Deadline(const Args& a, Clock::time_point start) {
  return a.deadline_ms > 0 ? start + std::chrono::microseconds(long(a.deadline_ms * 1000)) : Clock::time_point::max();
}

recognition::RecognitionResult RecognizeScan(const Args& a, const std::vector<Database>& dbs,
                                             const recognition::ScanCloud& scan, Clock::time_point deadline,
                                             std::vector<const Database*>* pointers) {
  recognition::RecognitionRequest req;
  for (const Database& d : dbs) req.databases.push_back(&d);
  *pointers = req.databases;
  req.scan = &scan;
  req.options.seed = a.seed;
  req.options.threads = a.threads;
  req.options.preprocess.crop = Crop(a, scan);
  req.deadline = deadline;
  req.log = [](const std::string& m) { std::cerr << "grasprt: " << m << "\n"; };
  recognition::RecognitionWorkspace ws;
  recognition::RecognitionResult r = recognition::Recognize(req, &ws);
  // A timeout is an answer (written, exit 1), not an error.
  if (!r && r.status != recognition::RecognitionStatus::kTimeout)
    throw Failure(std::string(recognition::RecognitionStatusToString(r.status)) + ": " + r.message);
  return r;
}

void Write(const std::string& path, const std::string& text) {
  std::string error;
  if (!graspdb::schema::WriteFileAtomically(path, text, &error)) throw Failure(error);
}

int Detect(const Args& a) {
  const auto start = Clock::now();
  const std::vector<Database> dbs = LoadDatabases(a.dbs);
  const recognition::ScanCloud scan = LoadScan(a.scan);
  std::vector<const Database*> pointers;
  const recognition::RecognitionResult r = RecognizeScan(a, dbs, scan, Deadline(a, start), &pointers);
  Write(a.out, graspdb::io::RecognitionJson(r));
  if (!a.background.empty()) {
    std::string error;
    if (!graspdb::io::WritePointsPcd(a.background, scan, r.background, &error)) throw Failure(error);
  }
  if (!r) {
    std::cout << "detect: " << recognition::RecognitionStatusToString(r.status) << ": " << r.message << " after "
              << 1000 * r.timings.total_s << " ms\n";
    return apps::kExitNegative;
  }
  std::cout << "detect: " << r.objects.size() << " objects, " << r.scene_primitives.size() << " primitives, "
            << r.poses_looked_at << " poses looked at, " << r.hypotheses << " verified in full, "
            << 1000 * r.timings.total_s << " ms\n";
  return apps::kExitOk;
}

int Primitives(const Args& a) {
  recognition::PrimitivesRequest req;
  // Options are checked before the scan is read.
  if (!a.radius_range.empty()) {
    const size_t colon = a.radius_range.find(':');
    char *end_min = nullptr, *end_max = nullptr;
    const std::string lo = a.radius_range.substr(0, colon),
                      hi = colon == std::string::npos ? "" : a.radius_range.substr(colon + 1);
    req.min_radius = std::strtod(lo.c_str(), &end_min);
    req.max_radius = std::strtod(hi.c_str(), &end_max);
    if (colon == std::string::npos || lo.empty() || hi.empty() || *end_min || *end_max)
      throw Failure("--radius-range expects MIN:MAX in metres, got '" + a.radius_range + "'");
    if (!(req.min_radius >= 0 && req.max_radius > req.min_radius)) throw Failure("--radius-range needs 0 <= MIN < MAX");
  }
  const std::vector<Database> dbs = LoadDatabases(a.dbs);
  const recognition::ScanCloud scan = LoadScan(a.scan);
  for (const Database& d : dbs) req.databases.push_back(&d);
  req.scan = &scan;
  req.options.preprocess.crop = Crop(a, scan);
  const recognition::PrimitivesResult r = recognition::DetectScanPrimitives(req);
  if (!r) throw Failure(r.message);
  if (!r.message.empty()) std::cerr << "grasprt: warning: " << r.message << "\n";
  Write(a.out, graspdb::io::PrimitivesJson(r));
  std::cout << "primitives: " << r.primitives.size() << " found in " << 1000 * r.total_s << " ms\n";
  return apps::kExitOk;
}

// The robot, and its world from --world or the default one for 7 joints.
grasping::PickWorld LoadWorld(const Args& a, const grasping::RobotModel& robot) {
  grasping::PickWorld world = grasping::DefaultPickWorld(robot.dof());
  std::string error;
  if (!a.world.empty()) {
    if (!graspdb::io::ReadPickWorld(a.world, robot.dof(), &world, &error)) throw Failure(error);
  } else if (robot.dof() != 7) {
    throw Failure("the default world is for a 7-joint arm; give --world for this " + std::to_string(robot.dof()) +
                  "-joint robot");
  }
  return world;
}

// The scan's camera pose checked against the box (recognition/camera_correction.h):
// corrected, kept, or refused (exit 2) when it is further off than a
// correction may be.
// A timeout keeps X_WC: recognition then returns its own timeout at once.
void CheckCamera(const graspdb::primitives::TransportBox& box, Clock::time_point deadline,
                 recognition::ScanCloud* scan) {
  const recognition::CameraCorrectionResult c = recognition::CorrectCameraPose(*scan, box, {}, deadline);
  if (!c) throw Failure(std::string("camera check: ") + c.message);
  if (c.status != recognition::CameraCorrectionStatus::kWithinTolerance)
    std::cerr << "grasprt: camera " << recognition::CameraCorrectionStatusToString(c.status) << ": " << c.message
              << "\n";
  scan->X_WC = c.X_WC;
}

int Pick(const Args& a) {
  const auto start = Clock::now();
  grasping::PlanningOptions planning;
  graspdb::EnumFromName(grasping::kPlannerKindNames, a.planner, &planning.planner);  // checked by its validator
  grasping::RobotModel robot;
  std::string error;
  graspdb::io::JointLimitsReport limits;
  if (!graspdb::io::LoadRobot(a.robot, a.joint_limits, &robot, &error, &limits, a.collision)) throw Failure(error);
  for (const std::string& w : robot.warnings()) std::cerr << "grasprt: warning: " << w << "\n";
  if (!limits.fallback_joints.empty())
    std::cerr << "grasprt: note: no acceleration limit for " << limits.fallback_joints.size()
              << " joint(s) (no joint_limits.yaml, or none given there): velocity limit / 0.25 s assumed\n";
  const grasping::PickWorld world = LoadWorld(a, robot);
  const std::vector<Database> dbs = LoadDatabases(a.dbs);
  recognition::ScanCloud scan = LoadScan(a.scan, false);
  if (!scan.has_viewpoint) throw Failure("the scan has no VIEWPOINT (camera pose X_WC): picking needs the world frame");
  if (a.scan_stamp >= 0)
    scan.captured_at = std::chrono::system_clock::time_point(std::chrono::duration_cast<std::chrono::system_clock::duration>(
        std::chrono::duration<double>(a.scan_stamp)));
  const auto deadline = Deadline(a, start);
  if (a.camera_check == "on") CheckCamera(world.box, deadline, &scan);
  grasping::PickRequest req;
  const recognition::RecognitionResult rec = RecognizeScan(a, dbs, scan, deadline, &req.databases);
  req.scan = &scan;
  req.recognition = &rec;
  req.robot = &robot;
  req.world = world;
  req.options.planning = planning;
  if (a.max_scan_age > 0) req.max_scan_age = a.max_scan_age;
  req.options.planning.seed = a.seed;
  req.options.ik.seed = a.seed;
  req.options.threads = a.threads;
  req.deadline = deadline;
  grasping::PickResult r;
  if (rec) {
    r = grasping::Pick(req);
  } else {  // recognition used up the deadline: a pick result that says so
    r.status = grasping::PickStatus::kTimeout;
    r.message = "recognition: " + rec.message;
    r.recognition_s = rec.timings.total_s;
    r.timings.total_s = std::chrono::duration<double>(Clock::now() - start).count();
  }
  if (r.status == grasping::PickStatus::kInvalidRequest) throw Failure(r.message);

  graspdb::io::PickJsonInput json;
  json.pick = &r;
  json.recognition = &rec;
  json.joint_names = robot.joint_names();
  json.planner = planning.planner;
  json.sample_period = planning.timing.sample_period;
  json.total_s = std::chrono::duration<double>(Clock::now() - start).count();
  // pick.json and the report are written together, or neither.
  std::vector<std::pair<std::string, std::string>> files = {{a.out, graspdb::io::PickJson(json)}};
#ifdef GRASPDB_HAVE_REPORT
  if (!a.report.empty()) {
    graspdb::report::PickReportInput input;
    input.request = &req;
    input.pick = &r;
    if (!graspdb::report::PrepareOutputPath(a.report, &error)) throw Failure(error);
    files.emplace_back(a.report, graspdb::report::RenderHtml(graspdb::report::PickReport(input, a.scan)));
  }
#endif
  if (!graspdb::schema::WriteFilesAtomically(files, &error)) throw Failure(error);
  const grasping::CandidateCounts& c = r.candidates;
  std::cout << "pick: " << grasping::PickStatusToString(r.status);
  if (r)
    std::cout << ", " << rec.objects[r.object].model << " (rank " << rec.objects[r.object].rank << ") by "
              << r.grasp.key;
  else
    std::cout << ": " << r.message;
  std::cout << "; candidates " << c.total << ", from below " << c.from_below << ", height map " << c.height_map
            << ", ik " << c.ik << ", planning " << c.planning << "; " << rec.objects.size() << " objects in "
            << 1000 * rec.timings.total_s << " ms, selection " << 1000 * r.timings.selection_s << " ms, planning "
            << 1000 * r.timings.planning_s << " ms\n";
  return r ? apps::kExitOk : apps::kExitNegative;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grasprt: find compiled objects in a depth scan and plan a pick (the robot side of graspdb)", "grasprt"};
  apps::SetUpApp(&app, std::string("grasprt ") + GRASPDB_VERSION,
                 "0 success, 1 pick: no feasible pick (pick.json says why), 2 an error (one line on stderr; no "
                 "partial output is left).");
  Args args;
  AddCommands(&app, &args);
  return apps::RunTool(app, argc, argv, [&] {
    const std::string name = app.get_subcommands().front()->get_name();
    if (name == "detect") return Detect(args);
    if (name == "primitives") return Primitives(args);
    return Pick(args);
  });
}
