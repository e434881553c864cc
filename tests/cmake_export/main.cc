// A robot application built against the installed graspdb package: loads
// the artifact compiled by graspdb_add_model, then detects and picks in one
// library call.
//   robot_app [SCAN.pcd ROBOT.urdf]
#include <iostream>

#include "graspdb/grasping/pick.h"
#include "graspdb/grasping/robot_model.h"
#include "graspdb/io/pcd_file.h"
#include "graspdb/recognition/database.h"

int main(int argc, char** argv) {
  namespace grasping = graspdb::grasping;
  namespace recognition = graspdb::recognition;
  recognition::Database db;
  const auto result = recognition::Database::Load(ARTIFACT, &db);
  if (!result) {
    std::cerr << "robot_app: " << result.message << "\n";
    return 1;
  }
  const auto& a = db.artifact();
  std::cout << "loaded " << db.name() << ": " << a.primitives.size() << " primitives, " << a.grasps.size()
            << " grasps\n";
  if (a.grasps.empty()) return 1;
  if (argc < 3) return 0;

  recognition::ScanCloud scan;
  const graspdb::io::ScanLoadResult loaded = graspdb::io::LoadScanPcd(argv[1], &scan);
  if (!loaded) {
    std::cerr << "robot_app: " << loaded.message << "\n";
    return 1;
  }
  grasping::RobotModel robot;
  std::string error;
  if (!grasping::RobotModel::LoadUrdf(argv[2], {}, &robot, &error)) {
    std::cerr << "robot_app: " << error << "\n";
    return 1;
  }
  grasping::PickRequest request;
  request.databases = {&db};
  request.scan = &scan;  // the cloud in the camera frame, with its pose X_WC
  request.robot = &robot;
  request.world = grasping::DefaultPickWorld(robot.dof());  // base, box, q_start, place
  request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  const grasping::PickResult pick = grasping::Pick(request);
  std::cout << "detected " << pick.recognition.objects.size()
            << " objects; pick: " << grasping::PickStatusToString(pick.status);
  if (pick) {
    std::cout << " " << pick.recognition.objects[pick.object].model << " by " << pick.grasp.key << ", "
              << pick.segments.size() << " segments, " << pick.gripper.size() << " gripper commands";
  } else {
    std::cout << ": " << pick.message;
  }
  std::cout << "\n";
  return pick.status == grasping::PickStatus::kInvalidRequest ? 1 : 0;
}
