// Loads the artifact compiled by graspdb_add_model through the installed runtime.
#include <iostream>

#include "graspdb/runtime/database.h"

int main() {
  graspdb::runtime::Database db;
  const auto result = graspdb::runtime::Database::Load(ARTIFACT, &db);
  if (!result) {
    std::cerr << "robot_app: " << result.message << "\n";
    return 1;
  }
  const auto& a = db.artifact();
  std::cout << "loaded " << db.name() << ": " << a.primitives.size() << " primitives, " << a.grasps.size()
            << " grasps\n";
  return a.grasps.empty() ? 1 : 0;
}
