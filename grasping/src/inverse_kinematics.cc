#include "graspdb/grasping/inverse_kinematics.h"

#include <random>

#include "graspdb/schema/enum_names.h"

namespace graspdb::grasping {

bool IkOptions::IsValid(std::string* error) const {
  if (max_iterations < 1 || !(position_tolerance > 0) || !(angle_tolerance > 0) || !(damping >= 0) || !(max_step > 0) ||
      random_seeds < 0) {
    *error = "ik options need max_iterations >= 1, positive tolerances and max_step, damping >= 0, random_seeds >= 0";
    return false;
  }
  return true;
}

namespace {

// Pose error of X toward the target, as (translation, rotation vector) in B.
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - X.translation();
  const Eigen::AngleAxisd aa(target.linear() * X.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

}  // namespace

IkResult SolveIk(const RobotModel& robot, const Eigen::Isometry3d& X_BG, const JointVector& seed,
                 const IkOptions& options) {
  IkResult r;
  r.attempts = 1;
  JointVector q = seed.cwiseMax(robot.lower()).cwiseMin(robot.upper());
  const double lambda2 = options.damping * options.damping;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::Matrix<double, 6, 1> e = PoseError(robot.TcpPose(q), X_BG);
    r.position_error = e.head<3>().norm();
    r.angle_error = e.tail<3>().norm();
    if (r.position_error < options.position_tolerance && r.angle_error < options.angle_tolerance) {
      r.status = IkStatus::kOk;
      break;
    }
    r.iterations = it + 1;
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J = robot.TcpJacobian(q);
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    JointVector dq = J.transpose() * JJt.ldlt().solve(e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > options.max_step) dq *= options.max_step / largest;
    q = (q + dq).cwiseMax(robot.lower()).cwiseMin(robot.upper());
  }
  r.q = q;
  return r;
}

IkResult SolveIkFromSeeds(const RobotModel& robot, const Eigen::Isometry3d& X_BG, const std::vector<JointVector>& seeds,
                          const IkOptions& options, const std::function<bool(const JointVector&)>& accept) {
  std::mt19937 rng(options.seed);
  IkResult total;
  bool converged = false;
  const size_t attempts = seeds.size() + size_t(options.random_seeds);
  for (size_t a = 0; a < attempts; ++a) {
    JointVector seed(robot.dof());
    if (a < seeds.size()) {
      seed = seeds[a];
    } else {
      for (int k = 0; k < robot.dof(); ++k)
        seed[k] = robot.lower()[k] + (robot.upper()[k] - robot.lower()[k]) * (double(rng()) / double(rng.max()));
    }
    IkResult r = SolveIk(robot, X_BG, seed, options);
    total.iterations += r.iterations;
    total.attempts = int(a) + 1;
    total.position_error = r.position_error;
    total.angle_error = r.angle_error;
    total.q = r.q;
    if (!r) continue;
    converged = true;
    if (robot.WithinLimits(r.q) && (!accept || accept(r.q))) {
      total.status = IkStatus::kOk;
      return total;
    }
  }
  total.status = converged ? IkStatus::kRejected : IkStatus::kNotConverged;
  return total;
}

}  // namespace graspdb::grasping
