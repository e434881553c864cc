// graspsim: simulated transport-box scenes with ground truth.
//   graspsim scene --objects dumbbell:6,pipe_tee:4 --seed 7 -o out/
//            [--scale S] [--camera-height METRES] [--noise on|off] [--catalog FILE]
//   graspsim clear --objects pipe_tee:10 --runs 10 --seed 3 -o clear/
//            [--robot ARM.urdf] [--world WORLD.json] [--db A.graspdb ...] [--planner lbkpiece|rrtconnect]
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graspdb/report/progress.h"
#include "graspdb/schema/file_io.h"
#include "graspdb/sim/box_clearing.h"
#include "graspdb/sim/clear_report.h"
#include "graspdb/sim/scan_io.h"
#include "graspdb/sim/scene.h"

#ifndef GRASPDB_SOURCE_DIR
#error "GRASPDB_SOURCE_DIR must be defined by the build"
#endif

namespace {

using graspdb::sim::SimError;

const char kUsage[] =
    "usage: graspsim scene --objects MODEL:COUNT[,MODEL:COUNT...] -o DIR [--seed N] [--scale S]\n"
    "                      [--camera-height METRES] [--noise on|off] [--catalog FILE]\n"
    "  MODEL is a model of the catalogue (default models/objects/catalog.json) or a mesh file.\n"
    "  Writes DIR/scan.pcd, DIR/truth.json, DIR/depth.png, DIR/labels.png.\n"
    "       graspsim clear --objects MODEL:COUNT[,...] -o DIR [--runs N] [--seed N] [--robot ARM.urdf]\n"
    "                      [--world WORLD.json] [--db A.graspdb ...] [--planner lbkpiece|rrtconnect] [--catalog FILE]\n"
    "                      [--keep-failures DIR] [--execute physics|teleport] [--finger-force N]\n"
    "                      [--object-error MM,DEG] [--camera-error MM,DEG] [--report CLEAR.html] [--log FILE] [--quiet]\n"
    "  The box-clearing experiment: scan, recognise, pick, check the plan against the true geometry, execute\n"
    "  it in physics (the gripper closes on the object, lifts it and carries it out; only what is carried\n"
    "  out leaves the box) or, with --execute teleport, remove the picked object by fiat; re-settle, until\n"
    "  the box is empty or nothing can be picked. --object-error and --camera-error tell the runtime\n"
    "  object poses or a camera pose that are off by exactly MM millimetres and DEG degrees. Writes\n"
    "  DIR/table.md and DIR/table.json. Defaults: the shipped arm, world and databases; 40 N per finger.\n";

double Number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) throw SimError(flag + " expects a number, got '" + text + "'");
  return v;
}

// A whole number in [lo, hi] for `flag`.
double WholeNumber(const std::string& flag, const std::string& text, double lo, double hi) {
  const double v = Number(flag, text);
  if (v < lo || v > hi || v != std::floor(v))
    throw SimError(flag + " expects a whole number in [" + std::to_string(uint64_t(lo)) + ", " +
                   std::to_string(uint64_t(hi)) + "], got '" + text + "'");
  return v;
}

int Scene(int argc, char** argv) {
  graspdb::sim::SceneRequest request;
  request.catalog = std::string(GRASPDB_SOURCE_DIR) + "/models/objects/catalog.json";
  std::string out, objects;
  double height = 1.0;
  bool noise = true;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) throw SimError("option " + a + " needs a value (see graspsim --help)");
    const std::string v = argv[++i];
    if (a == "--objects")
      objects = v;
    else if (a == "-o")
      out = v;
    else if (a == "--seed")
      request.seed = uint64_t(WholeNumber(a, v, 0, 1e15));
    else if (a == "--scale")
      request.scale = Number(a, v);
    else if (a == "--camera-height")
      height = Number(a, v);
    else if (a == "--catalog")
      request.catalog = v;
    else if (a == "--noise") {
      if (v != "on" && v != "off") throw SimError("--noise expects on or off, got '" + v + "'");
      noise = v == "on";
    } else
      throw SimError("unknown option " + a + " (see graspsim --help)");
  }
  if (objects.empty()) throw SimError("scene needs --objects MODEL:COUNT,...");
  if (out.empty()) throw SimError("scene needs -o DIR");
  if (!(height >= 0.5 && height <= 3.0))
    throw SimError("--camera-height must be in [0.5, 3] m, got " + std::to_string(height));
  request.objects = graspdb::sim::ParseObjectList(objects);
  graspdb::sim::PrepareOutputDirectory(out);

  const auto scene = graspdb::sim::Scene::Create(request);
  const graspdb::sim::Camera camera = graspdb::sim::Camera::KinectLookingDown(height);
  graspdb::sim::KinectNoise kinect;
  kinect.enabled = noise;
  // The noise seed follows the scene seed, so one seed fixes the whole scan.
  const graspdb::sim::Scan scan = graspdb::sim::RenderScan(*scene, camera, kinect, request.seed * 7919 + 1);
  graspdb::sim::WriteScanFiles(out, scan);
  const auto& s = scene->last_settle();
  std::cout << "scene: " << scan.truth.size() << " objects settled in " << s.simulated_seconds << " s simulated ("
            << s.wall_seconds << " s wall" << (s.at_rest ? "" : ", time limit reached") << "), rendered in "
            << scan.render_seconds * 1000 << " ms + sensor noise " << scan.noise_seconds * 1000 << " ms; wrote " << out
            << "/{scan.pcd,truth.json,depth.png,labels.png}\n";
  return 0;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SimError("cannot read " + path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// "MM,DEG" as metres and radians.
graspdb::sim::PoseError ParsePoseError(const std::string& flag, const std::string& text) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) throw SimError(flag + " expects MM,DEG (e.g. 3,2), got '" + text + "'");
  graspdb::sim::PoseError e;
  e.metres = Number(flag, text.substr(0, comma)) / 1000.0;
  e.radians = Number(flag, text.substr(comma + 1)) * M_PI / 180.0;
  if (e.metres < 0 || e.metres > 0.1 || e.radians < 0 || e.radians > M_PI / 4)
    throw SimError(flag + ": the error must be in [0, 100] mm and [0, 45] degrees");
  return e;
}

int Clear(int argc, char** argv) {
  namespace rt = graspdb::runtime;
  const std::string source = GRASPDB_SOURCE_DIR;
  graspdb::sim::ClearRequest request;
  request.catalog = source + "/models/objects/catalog.json";
  std::string out, objects, robot_path = source + "/models/robots/iiwa14_graspdb.urdf", world_path,
                            planner = "lbkpiece";
  std::vector<std::string> db_paths;
  std::string report_path, log_path;
  bool quiet = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quiet") {
      quiet = true;
      continue;
    }
    if (i + 1 >= argc) throw SimError("option " + a + " needs a value (see graspsim --help)");
    const std::string v = argv[++i];
    if (a == "--objects")
      objects = v;
    else if (a == "-o")
      out = v;
    else if (a == "--runs")
      request.runs = int(WholeNumber(a, v, 1, 1000));
    else if (a == "--seed")
      request.seed = uint64_t(WholeNumber(a, v, 0, 1e12));
    else if (a == "--robot")
      robot_path = v;
    else if (a == "--world")
      world_path = v;
    else if (a == "--db")
      db_paths.push_back(v);
    else if (a == "--planner")
      planner = v;
    else if (a == "--catalog")
      request.catalog = v;
    else if (a == "--keep-failures")
      request.failure_dir = v;
    else if (a == "--report")
      report_path = v;
    else if (a == "--log")
      log_path = v;
    else if (a == "--execute") {
      if (!graspdb::sim::StringToExecuteMode(v, &request.execute))
        throw SimError("--execute expects physics or teleport, got '" + v + "'");
    } else if (a == "--finger-force") {
      request.finger_force = Number(a, v);
      if (!(request.finger_force > 0 && request.finger_force <= 500))
        throw SimError("--finger-force must be in (0, 500] N");
    } else if (a == "--object-error")
      request.object_pose_error = ParsePoseError(a, v);
    else if (a == "--camera-error")
      request.camera_pose_error = ParsePoseError(a, v);
    else
      throw SimError("unknown option " + a + " (see graspsim --help)");
  }
  if (objects.empty()) throw SimError("clear needs --objects MODEL:COUNT,...");
  if (out.empty()) throw SimError("clear needs -o DIR");
  request.objects = graspdb::sim::ParseObjectList(objects);
  if (!rt::StringToPlannerKind(planner, &request.pick.planning.planner))
    throw SimError("--planner expects lbkpiece or rrtconnect, got '" + planner + "'");
  rt::RobotModel robot;
  std::string error;
  if (!rt::RobotModel::LoadUrdf(robot_path, {}, &robot, &error)) throw SimError(error);
  request.robot = &robot;
  request.world = rt::DefaultPickWorld(robot.dof());
  if (!world_path.empty() && !rt::ParsePickWorld(ReadText(world_path), robot.dof(), &request.world, &error))
    throw SimError(world_path + ": " + error);
  // Databases: the ones given, else the shipped ones of the listed models.
  std::vector<std::unique_ptr<rt::Database>> dbs;
  if (db_paths.empty())
    for (const auto& [model, count] : request.objects) db_paths.push_back(source + "/databases/" + model + ".graspdb");
  for (const std::string& path : db_paths) {
    auto db = std::make_unique<rt::Database>();
    const auto r = rt::Database::Load(path, db.get());
    if (!r) throw SimError(r.message);
    request.databases[db->name()] = db.get();
    dbs.push_back(std::move(db));
  }
  graspdb::sim::PrepareOutputDirectory(out);
  // A bad report path fails now, not after the experiment.
  if (!report_path.empty() && !graspdb::report::PrepareOutputPath(report_path, &error)) throw SimError(error);
  graspdb::sim::ModelLibrary library(request.catalog);
  request.library = &library;
  // Progress in runs, the current one counted by the share of its objects out of the box.
  graspdb::report::Progress progress("graspsim clear", request.runs, quiet);
  // The attempts' log: to --log FILE, else stderr (under the progress line).
  std::ofstream log_file;
  if (!log_path.empty()) {
    log_file.open(log_path);
    if (!log_file) throw SimError("cannot write the log " + log_path);
  }
  request.log = [&](const std::string& m) {
    if (log_file.is_open()) {
      log_file << m << "\n" << std::flush;
      return;
    }
    progress.Clear();
    if (!quiet) std::cerr << "graspsim: " << m << "\n";
  };
  std::optional<graspdb::sim::ClearReportBuilder> views;
  if (!report_path.empty()) views.emplace();
  request.on_attempt = [&](const graspdb::sim::ClearAttempt& a) {
    if (views) views->Add(a);
    const double in_run = a.objects ? double(a.objects - a.present_after) / a.objects : 1.0;
    progress.Update(a.run - 1 + in_run, "run " + std::to_string(a.run) + ", attempt " + std::to_string(a.attempt) +
                                            ", " + std::to_string(a.present_after) + " left");
  };
  const graspdb::sim::ClearReport report = graspdb::sim::ClearBoxes(request);
  progress.Clear();
  const std::string md = graspdb::sim::ClearTableMarkdown(report);
  std::vector<std::pair<std::string, std::string>> files = {{out + "/table.md", md},
                                                            {out + "/table.json", graspdb::sim::ClearTableJson(report)}};
  if (views) files.emplace_back(report_path, graspdb::report::RenderHtml(views->Finish(report)));
  if (!graspdb::schema::WriteFilesAtomically(files, &error)) throw SimError(error);
  std::cout << md;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = argv[1];
  try {
    if (command == "scene") return Scene(argc, argv);
    if (command == "clear") return Clear(argc, argv);
    if (command == "--help" || command == "help" || command == "-h") {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "graspsim: unknown command '" << command << "'\n" << kUsage;
  } catch (const SimError& e) {
    std::cerr << "graspsim: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "graspsim: internal error: " << e.what() << "\n";
  }
  return 2;
}
