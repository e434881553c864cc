// graspsim: simulated transport-box scenes with ground truth, and the
// box-clearing experiment.
//   graspsim scene --objects dumbbell:6,pipe_tee:4 --seed 7 -o out/
//   graspsim clear --objects pipe_tee:10 --runs 10 --seed 3 -o clear/
// The shipped models, arm and databases are found in ../share/graspdb/ beside
// the executable (the build tree has the same layout), or in
// $GRASPDB_DATA_DIR.
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "graspdb/io/joint_limits_file.h"
#include "graspdb/io/world_file.h"
#include "graspdb/schema/file_io.h"
#include "graspdb/sim/box_clearing.h"
#include "graspdb/sim/scan_io.h"
#include "graspdb/sim/scene.h"
#ifdef GRASPDB_HAVE_REPORT
#include "graspdb/report/progress.h"
#include "graspdb/sim/clear_report.h"
#endif

namespace {

namespace apps = graspdb::apps;
namespace grasping = graspdb::grasping;
namespace recognition = graspdb::recognition;
using apps::Failure;

// Where the shipped models, arm and databases are: $GRASPDB_DATA_DIR, or
// share/graspdb beside the directory of this executable.
std::string DataDir() {
  if (const char* env = std::getenv("GRASPDB_DATA_DIR"); env && *env) return env;
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return "";
  std::string dir(exe, size_t(n));
  dir = dir.substr(0, dir.find_last_of('/'));
  return dir.substr(0, dir.find_last_of('/')) + "/share/graspdb";
}

// A shipped file, or a one-line error naming where it was looked for.
std::string Shipped(const std::string& relative, const char* option) {
  const std::string path = DataDir() + "/" + relative;
  if (::access(path.c_str(), R_OK) != 0)
    throw Failure("cannot find the shipped " + relative + " (looked in " + DataDir() + "): give " + option +
                  " or set GRASPDB_DATA_DIR");
  return path;
}

// "MM,DEG" as metres and radians.
graspdb::sim::PoseError ParsePoseError(const std::string& flag, const std::string& text) {
  const size_t comma = text.find(',');
  char *end_mm = nullptr, *end_deg = nullptr;
  const std::string mm = text.substr(0, comma), deg = comma == std::string::npos ? "" : text.substr(comma + 1);
  graspdb::sim::PoseError e;
  e.metres = std::strtod(mm.c_str(), &end_mm) / 1000.0;
  e.radians = std::strtod(deg.c_str(), &end_deg) * M_PI / 180.0;
  if (comma == std::string::npos || mm.empty() || deg.empty() || *end_mm || *end_deg)
    throw Failure(flag + " expects MM,DEG (e.g. 3,2), got '" + text + "'");
  if (!(e.metres >= 0 && e.metres <= 0.1 && e.radians >= 0 && e.radians <= M_PI / 4))
    throw Failure(flag + ": the error must be in [0, 100] mm and [0, 45] degrees");
  return e;
}

// graspsim scene
struct SceneArgs {
  std::string objects, out, catalog, noise = "on";
  uint64_t seed = 1;
  double scale = 1.0, camera_height = 1.0;
};

void AddScene(CLI::App* app, SceneArgs* a) {
  CLI::App* c = app->add_subcommand(
      "scene",
      "Drop objects into the transport box, settle them (MuJoCo) and scan them (a simulated Kinect); "
      "writes DIR/scan.pcd, truth.json, depth.png and labels.png");
  c->add_option("--objects", a->objects, "MODEL:COUNT[,MODEL:COUNT...]; MODEL is a catalogue name or a mesh file")
      ->required();
  c->add_option("-o,--output", a->out, "the directory to write (created if missing)")->required();
  c->add_option("--seed", a->seed, "the scene's seed (drop poses, sensor noise)")->check(apps::WholeNumberIn(0, 1e15));
  c->add_option("--scale", a->scale, "metres per unit of mesh files given as MODEL")
      ->check(apps::NumberIn(0, 1e6, "", /*lo_open=*/true));
  c->add_option("--camera-height", a->camera_height, "the camera above the box floor, looking down")
      ->check(apps::NumberIn(0.5, 3.0, "m"));
  c->add_option("--noise", a->noise, "Kinect v1 noise, quantisation and missing returns")
      ->check(apps::OneOf({"on", "off"}));
  c->add_option("--catalog", a->catalog, "the catalogue of models (default: the shipped one)");
}

int Scene(const SceneArgs& a) {
  graspdb::sim::SceneRequest request;
  request.catalog = a.catalog.empty() ? Shipped("models/objects/catalog.json", "--catalog") : a.catalog;
  request.seed = a.seed;
  request.scale = a.scale;
  request.objects = graspdb::sim::ParseObjectList(a.objects);
  graspdb::sim::PrepareOutputDirectory(a.out);
  const auto scene = graspdb::sim::Scene::Create(request);
  const auto camera = graspdb::sim::PlacedCamera::KinectLookingDown(a.camera_height);
  graspdb::sim::KinectNoise kinect;
  kinect.enabled = a.noise == "on";
  // The noise seed follows the scene seed, so one seed fixes the whole scan.
  const graspdb::sim::Scan scan = graspdb::sim::RenderScan(*scene, camera, kinect, request.seed * 7919 + 1);
  graspdb::sim::WriteScanFiles(a.out, scan);
  const auto& s = scene->last_settle();
  std::cout << "scene: " << scan.truth.size() << " objects settled in " << s.simulated_seconds << " s simulated ("
            << s.wall_seconds << " s wall" << (s.at_rest ? "" : ", time limit reached") << "), rendered in "
            << scan.render_seconds * 1000 << " ms + sensor noise " << scan.noise_seconds * 1000 << " ms; wrote "
            << a.out << "/{scan.pcd,truth.json,depth.png,labels.png}\n";
  return apps::kExitOk;
}

// graspsim clear
struct ClearArgs {
  std::string objects, out, catalog, robot, world, planner = "lbkpiece", keep_failures, execute = "physics";
  std::string joint_limits, collision;  // beside the robot's URDF unless given
  std::string neighbours = "exact", camera_check = "on", arm = "kinematic";
  std::string object_error, camera_error, report, log;
  std::vector<std::string> dbs;
  int runs = 10;
  uint64_t seed = 3;
  double finger_force = 40.0;
  double place_radius = 1.2;
  int places = 4;
  bool quiet = false;
};

void AddClear(CLI::App* app, ClearArgs* a) {
  CLI::App* c = app->add_subcommand(
      "clear",
      "The box-clearing experiment: scan, recognise, pick, check the plan against the true geometry, execute it in "
      "physics (only what is carried out leaves the box) or teleport the object; re-settle, until the box is empty "
      "or nothing can be picked. Writes DIR/table.md and DIR/table.json");
  c->add_option("--objects", a->objects, "MODEL:COUNT[,MODEL:COUNT...] in every run")->required();
  c->add_option("-o,--output", a->out, "the directory to write (created if missing)")->required();
  c->add_option("--runs", a->runs, "boxes to clear")->check(apps::WholeNumberIn(1, 1000));
  c->add_option("--seed", a->seed, "the experiment's seed")->check(apps::WholeNumberIn(0, 1e12));
  c->add_option("--robot", a->robot, "the arm's URDF (default: the shipped iiwa 14)");
  c->add_option(
      "--joint-limits", a->joint_limits,
      "the arm's joint_limits.yaml (MoveIt's format; default: ARM.joint_limits.yaml beside the URDF, if there "
      "is one)");
  c->add_option("--collision", a->collision,
                "the arm's collision meshes as `graspc robot` converted them (default: ARM.collision beside the URDF, "
                "if there is one)");
  c->add_option("--world", a->world, "the world file (default: the arm beside the box)");
  c->add_option("--db", a->dbs, "compiled models to recognise (default: the shipped ones of --objects)")
      ->default_str("");
  c->add_option("--planner", a->planner, "OMPL planner of the joint-space segments")
      ->check(apps::OneOf(grasping::kPlannerKindNames));
  c->add_option("--catalog", a->catalog, "the catalogue of models (default: the shipped one)");
  c->add_option("--neighbours", a->neighbours,
                "recognised neighbours of the target as exact obstacles (their artifacts' shapes), or as height-map "
                "columns of their points (before issue 14)")
      ->check(CLI::IsMember({"exact", "columns"}));
  c->add_option("--place-radius", a->place_radius,
                "put objects down at the free spots nearest the world's place within this radius (m; what is put "
                "down stays)")
      ->check(apps::NumberIn(0.0, 2.0, "m"));
  c->add_option("--places", a->places,
                "free spots on the table the pick may put each object down at, nearest first (1: the nearest only)")
      ->check(apps::WholeNumberIn(1, grasping::PickWorld::kMaxPlaces));
  c->add_option("--keep-failures", a->keep_failures, "write the scan of each run's last, failed pick to DIR/run_N/");
  c->add_option("--execute", a->execute, "execute picks in physics, or remove the picked object by fiat")
      ->check(apps::OneOf(graspdb::sim::kExecuteModeNames));
  c->add_option("--arm", a->arm,
                "in physics, simulate the arm (its URDF links and joints, servos following the plan, the gripper on "
                "its flange; link contacts fail an execution) or move the gripper along the TCP path and check the "
                "arm kinematically")
      ->check(apps::OneOf({"kinematic", "simulated"}));
  c->add_option("--finger-force", a->finger_force, "force limit of each finger in physics")
      ->check(apps::NumberIn(0, 500, "N", /*lo_open=*/true));
  c->add_option("--object-error", a->object_error, "MM,DEG: tell the runtime object poses off by exactly this");
  c->add_option("--camera-error", a->camera_error, "MM,DEG: tell the runtime a camera pose off by exactly this");
  c->add_option("--camera-check", a->camera_check,
                "check the camera's pose against the box in every scan and correct it, refusing a scan beyond the "
                "bound (on), or use it as given (off: before the camera check)")
      ->check(CLI::IsMember({"on", "off"}));
#ifdef GRASPDB_HAVE_REPORT
  c->add_option("--report", a->report, "also write the HTML report: the run table and a view of every attempt");
#endif
  c->add_option("--log", a->log, "write the attempts' log to this file instead of stderr");
  c->add_flag("--quiet", a->quiet, "no progress line and no log on stderr");
}

// The databases given, else the shipped ones of the listed models; owned by `dbs`.
void LoadDatabases(const ClearArgs& a, graspdb::sim::ClearRequest* request,
                   std::vector<std::unique_ptr<recognition::Database>>* dbs) {
  std::vector<std::string> paths = a.dbs;
  if (paths.empty())
    for (const auto& [model, count] : request->objects)
      paths.push_back(Shipped("databases/" + model + ".graspdb", "--db"));
  for (const std::string& path : paths) {
    auto db = std::make_unique<recognition::Database>();
    const auto r = recognition::Database::Load(path, db.get());
    if (!r) throw Failure(r.message);
    request->databases[db->name()] = db.get();
    dbs->push_back(std::move(db));
  }
}

int Clear(const ClearArgs& a) {
  graspdb::sim::ClearRequest request;
  request.catalog = a.catalog.empty() ? Shipped("models/objects/catalog.json", "--catalog") : a.catalog;
  request.runs = a.runs;
  request.seed = a.seed;
  request.failure_dir = a.keep_failures;
  request.finger_force = a.finger_force;
  // Both checked by the options' validators.
  graspdb::EnumFromName(graspdb::sim::kExecuteModeNames, a.execute, &request.execute);
  if (!a.object_error.empty()) request.object_pose_error = ParsePoseError("--object-error", a.object_error);
  if (!a.camera_error.empty()) request.camera_pose_error = ParsePoseError("--camera-error", a.camera_error);
  request.objects = graspdb::sim::ParseObjectList(a.objects);
  graspdb::EnumFromName(grasping::kPlannerKindNames, a.planner, &request.pick.planning.planner);
  request.pick.exact_neighbours = a.neighbours == "exact";
  request.correct_camera = a.camera_check == "on";
  request.simulate_arm = a.arm == "simulated";
  request.place_search_radius = a.place_radius;
  request.places = a.places;
  grasping::RobotModel robot;
  std::string error;
  const std::string robot_path = a.robot.empty() ? Shipped("models/robots/iiwa14_graspdb.urdf", "--robot") : a.robot;
  if (!graspdb::io::LoadRobot(robot_path, a.joint_limits, &robot, &error, nullptr, a.collision)) throw Failure(error);
  request.robot = &robot;
  request.world = grasping::DefaultPickWorld(robot.dof());
  if (!a.world.empty() && !graspdb::io::ReadPickWorld(a.world, robot.dof(), &request.world, &error))
    throw Failure(error);
  std::vector<std::unique_ptr<recognition::Database>> dbs;
  LoadDatabases(a, &request, &dbs);
  graspdb::sim::PrepareOutputDirectory(a.out);
#ifdef GRASPDB_HAVE_REPORT
  // A bad report path fails now, not after the experiment.
  if (!a.report.empty() && !graspdb::report::PrepareOutputPath(a.report, &error)) throw Failure(error);
  // Progress in runs, the current one counted by the share of its objects out of the box.
  graspdb::report::Progress progress("graspsim clear", request.runs, a.quiet);
  auto clear_progress = [&] { progress.Clear(); };
#else
  auto clear_progress = [] {};
#endif
  graspdb::sim::ModelLibrary library(request.catalog);
  request.library = &library;
  // The attempts' log: to --log FILE, else stderr (under the progress line).
  std::ofstream log_file;
  if (!a.log.empty()) {
    log_file.open(a.log);
    if (!log_file) throw Failure("cannot write the log " + a.log);
  }
  request.log = [&](const std::string& m) {
    if (log_file.is_open()) {
      log_file << m << "\n" << std::flush;
      return;
    }
    clear_progress();
    if (!a.quiet) std::cerr << "graspsim: " << m << "\n";
  };
#ifdef GRASPDB_HAVE_REPORT
  std::optional<graspdb::sim::ClearReportBuilder> views;
  if (!a.report.empty()) views.emplace();
  request.on_attempt = [&](const graspdb::sim::ClearAttempt& attempt) {
    if (views) views->Add(attempt);
    const double in_run = attempt.objects ? double(attempt.objects - attempt.present_after) / attempt.objects : 1.0;
    progress.Update(attempt.run - 1 + in_run, "run " + std::to_string(attempt.run) + ", attempt " +
                                                  std::to_string(attempt.attempt) + ", " +
                                                  std::to_string(attempt.present_after) + " left");
  };
#endif
  const graspdb::sim::ClearReport report = graspdb::sim::ClearBoxes(request);
  clear_progress();
  const std::string md = graspdb::sim::ClearTableMarkdown(report);
  std::vector<std::pair<std::string, std::string>> files = {
      {a.out + "/table.md", md}, {a.out + "/table.json", graspdb::sim::ClearTableJson(report)}};
#ifdef GRASPDB_HAVE_REPORT
  if (views) files.emplace_back(a.report, graspdb::report::RenderHtml(views->Finish(report)));
#endif
  if (!graspdb::schema::WriteFilesAtomically(files, &error)) throw Failure(error);
  std::cout << md;
  return apps::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspsim: simulated transport-box scenes with ground truth, and the box-clearing experiment",
               "graspsim"};
  apps::SetUpApp(&app, std::string("graspsim ") + GRASPDB_VERSION,
                 "0 success, 2 an error (one line on stderr; no partial output is left).");
  SceneArgs scene;
  ClearArgs clear;
  AddScene(&app, &scene);
  AddClear(&app, &clear);
  return apps::RunTool<graspdb::sim::SimError>(app, argc, argv, [&] {
    if (app.get_subcommands().front()->get_name() == "scene") return Scene(scene);
    return Clear(clear);
  });
}
