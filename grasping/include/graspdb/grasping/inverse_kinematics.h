// Inverse kinematics of the TCP: damped least squares on the geometric
// Jacobian with joint limits, restarted from several seeds, and a
// collision-free variant that tries seeds until a solution passes a check.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "graspdb/grasping/robot_model.h"
#include "graspdb/schema/enum_names.h"

namespace graspdb::grasping {

struct IkOptions {
  int max_iterations = 200;
  double position_tolerance = 1e-4;  // m
  double angle_tolerance = 1e-3;     // rad
  double damping = 0.02;             // lambda of damped least squares (m)
  double max_step = 0.25;            // largest joint change per iteration (rad)
  int random_seeds = 12;             // tried after the given seeds
  uint32_t seed = 1;                 // of the random seeds (deterministic)
  [[nodiscard]] bool IsValid(std::string* error) const;
};

enum class IkStatus {
  kOk,
  kNotConverged,  // no seed reached the pose within the tolerances and iterations
  kRejected,      // solutions were found, but none within the limits that the caller's check accepted
};
inline constexpr const char* kIkStatusNames[] = {"ok", "not_converged", "rejected"};
inline const char* IkStatusToString(IkStatus status) { return EnumName(kIkStatusNames, status); }

struct IkResult {
  IkStatus status = IkStatus::kNotConverged;
  JointVector q;       // rad: the solution, or the last iterate
  int iterations = 0;  // in all attempts
  int attempts = 0;    // seeds tried
  double position_error = 0, angle_error = 0;
  explicit operator bool() const { return status == IkStatus::kOk; }
};

// One solve from `seed` for the TCP pose X_BG (robot base frame B).
IkResult SolveIk(const RobotModel& robot, const Eigen::Isometry3d& X_BG, const JointVector& seed,
                 const IkOptions& options);

// Tries the given seeds in order, then random ones within the limits, until
// a solution is within limits and `accept(q)` holds (e.g. collision-free).
IkResult SolveIkFromSeeds(const RobotModel& robot, const Eigen::Isometry3d& X_BG, const std::vector<JointVector>& seeds,
                          const IkOptions& options, const std::function<bool(const JointVector&)>& accept);

}  // namespace graspdb::grasping
