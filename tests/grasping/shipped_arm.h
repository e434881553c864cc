// The shipped arm (models/robots/iiwa14_graspdb.urdf) for the grasping tests.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "graspdb/grasping/robot_model.h"

namespace graspdb::testing {

inline const std::string kShippedArm = std::string(GRASPDB_SOURCE_DIR) + "/models/robots/iiwa14_graspdb.urdf";

// A URDF loaded with the default options (a test failure if it does not load).
inline grasping::RobotModel LoadArm(const std::string& path = kShippedArm) {
  grasping::RobotModel robot;
  std::string error;
  EXPECT_TRUE(grasping::RobotModel::LoadUrdf(path, {}, &robot, &error)) << path << ": " << error;
  return robot;
}

}  // namespace graspdb::testing
