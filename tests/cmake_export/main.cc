// A robot application built against the installed graspdb package: loads
// the artifact compiled by graspdb_add_model, then detects and picks in one
// library call.
//   robot_app [SCAN.pcd ROBOT.urdf]
#include <iostream>

#include "graspdb/runtime/database.h"
#include "graspdb/runtime/pick.h"
#include "graspdb/runtime/robot_model.h"
#include "graspdb/runtime/scan.h"

int main(int argc, char** argv) {
  namespace rt = graspdb::runtime;
  rt::Database db;
  const auto result = rt::Database::Load(ARTIFACT, &db);
  if (!result) {
    std::cerr << "robot_app: " << result.message << "\n";
    return 1;
  }
  const auto& a = db.artifact();
  std::cout << "loaded " << db.name() << ": " << a.primitives.size() << " primitives, " << a.grasps.size()
            << " grasps\n";
  if (a.grasps.empty()) return 1;
  if (argc < 3) return 0;

  rt::ScanCloud scan;
  const rt::ScanLoadResult loaded = rt::LoadScanPcd(argv[1], &scan);
  if (!loaded) {
    std::cerr << "robot_app: " << loaded.message << "\n";
    return 1;
  }
  rt::RobotModel robot;
  std::string error;
  if (!rt::RobotModel::LoadUrdf(argv[2], {}, &robot, &error)) {
    std::cerr << "robot_app: " << error << "\n";
    return 1;
  }
  rt::PickRequest request;
  request.databases = {&db};
  request.scan = &scan;  // the cloud in the camera frame, with its pose X_WC
  request.robot = &robot;
  request.world = rt::DefaultPickWorld(robot.dof());  // base, box, q_start, place
  request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  const rt::PickResult pick = rt::Pick(request);
  std::cout << "detected " << pick.recognition.objects.size() << " objects; pick: "
            << rt::PickStatusToString(pick.status);
  if (pick) {
    std::cout << " " << pick.recognition.objects[pick.object].model << " by " << pick.grasp.key << ", "
              << pick.segments.size() << " segments, " << pick.gripper.size() << " gripper commands";
  } else {
    std::cout << ": " << pick.reason;
  }
  std::cout << "\n";
  return pick.status == rt::PickStatus::kInvalidRequest ? 1 : 0;
}
