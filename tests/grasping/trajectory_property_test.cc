// The time-optimal trajectory's properties over random paths: every motion
// Compute accepts stays within the limits, continuous and near its path.
// 300 paths evaluated every 0.25 ms: in the main build (label costly), not
// under ASan.
#include <gtest/gtest.h>

#include <random>

#include "graspdb/grasping/trajectory.h"
#include "polyline_distance.h"
#include "shipped_arm.h"

namespace graspdb::grasping {
namespace {

using testing::DistanceToPolyline;

struct RandomPath {
  std::vector<JointVector> waypoints;
  JointVector vmax, amax;
};

// 2–12 waypoints in 7 joints, steps up to 1 rad per joint (a tenth of them
// repeated and, with `tiny_steps`, a tenth 1000 times shorter), the shipped
// arm's limits scaled by 0.5–2 per joint.
RandomPath MakeRandomPath(std::mt19937& rng, const RobotModel& arm, bool tiny_steps) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), scale(0.5, 2.0);
  std::uniform_int_distribution<int> count(2, 12), kind(0, 9);
  RandomPath p;
  p.vmax = arm.max_velocity(), p.amax = arm.max_acceleration();
  for (int k = 0; k < 7; ++k) p.vmax[k] *= scale(rng), p.amax[k] *= scale(rng);
  JointVector q = JointVector::Zero(7);
  const int n = count(rng);
  p.waypoints.push_back(q);
  for (int i = 1; i < n; ++i) {
    JointVector step(7);
    for (int k = 0; k < 7; ++k) step[k] = unit(rng);
    const int what = kind(rng);
    if (what == 0 && tiny_steps) step *= 1e-3;
    if (what == 1) step.setZero();  // a repeated waypoint
    q += step;
    p.waypoints.push_back(q);
  }
  return p;
}

// Every motion Compute accepts stays within the limits and near the path;
// it refuses only a few (then TimeParameterize blends less or stops). On
// seeds 1–7 (not this one) it refused 0–2 of 150 paths with steps like a
// planner's, 3–12 of 150 with tiny steps (tight blends at low speed).
void CheckRandomPaths(bool tiny_steps, int min_computed) {
  const RobotModel arm = testing::LoadArm();
  std::mt19937 rng(20261225);
  const double deviation = 0.05, dt = 2.5e-4;
  int computed = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const RandomPath p = MakeRandomPath(rng, arm, tiny_steps);
    TrajectoryOptions options;
    options.max_deviation = deviation;
    const TimeOptimalTrajectory traj = TimeOptimalTrajectory::Compute(p.waypoints, p.vmax, p.amax, options);
    if (!traj) {
      // A corner that turns straight back, or a motion whose own check
      // found it over a limit (the caller then falls back).
      EXPECT_EQ(traj.status(), TrajectoryStatus::kIntegrationFailed) << traj.message();
      continue;
    }
    ++computed;
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double T = traj.duration();
    if (std::all_of(p.waypoints.begin(), p.waypoints.end(), [&](const JointVector& q) { return q == p.waypoints[0]; })) {
      EXPECT_EQ(T, 0.0);  // a path without length takes no time
      continue;
    }
    ASSERT_GT(T, 0);
    EXPECT_LT((traj.Position(0) - p.waypoints.front()).norm(), 1e-9);
    EXPECT_LT((traj.Position(T) - p.waypoints.back()).norm(), 1e-6);
    EXPECT_LT(traj.Velocity(0).norm(), 1e-9);
    EXPECT_LT(traj.Velocity(T).norm(), 1e-6);
    JointVector q_prev = traj.Position(0), qd_prev = traj.Velocity(0);
    double worst_v = 0, worst_a = 0, worst_off = 0, worst_jump_q = 0, worst_jump_qd = 0;
    for (double t = dt; t <= T + 1e-12; t += dt) {
      const JointVector q = traj.Position(t), qd = traj.Velocity(t), qdd = traj.Acceleration(t);
      worst_v = std::max(worst_v, (qd.cwiseAbs().array() / p.vmax.array()).maxCoeff());
      worst_a = std::max(worst_a, (qdd.cwiseAbs().array() / p.amax.array()).maxCoeff());
      worst_off = std::max(worst_off, DistanceToPolyline(q, p.waypoints));
      // Continuity: over dt the position moves at most vmax dt, the velocity
      // changes by at most amax dt.
      worst_jump_q = std::max(worst_jump_q, ((q - q_prev).cwiseAbs().array() / (p.vmax.array() * dt)).maxCoeff());
      worst_jump_qd = std::max(worst_jump_qd, ((qd - qd_prev).cwiseAbs().array() / (p.amax.array() * dt)).maxCoeff());
      q_prev = q, qd_prev = qd;
    }
    EXPECT_LE(worst_v, 1.0);
    EXPECT_LE(worst_a, 1.0);
    EXPECT_LE(worst_off, deviation + 1e-9);
    EXPECT_LE(worst_jump_q, 1.0 + 1e-6);
    EXPECT_LE(worst_jump_qd, 1.0 + 1e-6);
    // Each waypoint is passed, within the deviation, at its time.
    const std::vector<double>& times = traj.waypoint_times();
    ASSERT_EQ(times.size(), p.waypoints.size());
    for (size_t i = 0; i < times.size(); ++i) {
      if (i > 0) {
        EXPECT_GE(times[i], times[i - 1]);
      }
      EXPECT_LE((traj.Position(times[i]) - p.waypoints[i]).norm(), deviation + 1e-6) << "waypoint " << i;
    }
  }
  EXPECT_GE(computed, min_computed);
}

TEST(TimeOptimalTrajectoryTest, RandomPathsStayWithinTheLimitsAndNearThePath) { CheckRandomPaths(false, 147); }
TEST(TimeOptimalTrajectoryTest, RandomPathsWithTinyStepsToo) { CheckRandomPaths(true, 135); }

}  // namespace
}  // namespace graspdb::grasping
