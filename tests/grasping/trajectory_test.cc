// The time-optimal trajectory (trajectory.h) and the sampled motion a plan
// carries (TimeParameterize, JointsAt): properties over random paths, and
// exact cases.
#include "graspdb/grasping/trajectory.h"

#include <gtest/gtest.h>

#include <random>

#include "graspdb/grasping/reach_planning.h"
#include "shipped_arm.h"

namespace graspdb::grasping {
namespace {

// The distance from q to the polyline through `waypoints`.
double DistanceToPolyline(const JointVector& q, const std::vector<JointVector>& waypoints) {
  double best = (q - waypoints.front()).norm();
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const JointVector d = waypoints[i] - waypoints[i - 1];
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((q - waypoints[i - 1]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (q - waypoints[i - 1] - u * d).norm());
  }
  return best;
}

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

// A rest-to-rest straight move of one joint is the trapezoid under that
// joint's limits (less the integration's shares).
TEST(TimeOptimalTrajectoryTest, AStraightMoveIsTheTrapezoid) {
  const RobotModel arm = testing::LoadArm();
  JointVector a = JointVector::Zero(7), b = a;
  b[1] = 1.2;
  TrajectoryOptions options;
  const TimeOptimalTrajectory traj =
      TimeOptimalTrajectory::Compute({a, b}, arm.max_velocity(), arm.max_acceleration(), options);
  ASSERT_TRUE(traj) << traj.message();
  const double v = options.velocity_share * arm.max_velocity()[1];
  const double acc = options.acceleration_share * arm.max_acceleration()[1];
  const double expected = 1.2 >= v * v / acc ? 1.2 / v + v / acc : 2 * std::sqrt(1.2 / acc);
  EXPECT_NEAR(traj.duration(), expected, 2e-3);
}

// Through a gentle corner the arm keeps moving, and the whole move takes
// less time than stopping there.
TEST(TimeOptimalTrajectoryTest, ACornerIsPassedWithoutStopping) {
  const RobotModel arm = testing::LoadArm();
  JointVector a = JointVector::Zero(7), b = a, c = a;
  b[0] = 1.0;
  c[0] = 2.0, c[1] = 0.5;
  const TimeOptimalTrajectory blended =
      TimeOptimalTrajectory::Compute({a, b, c}, arm.max_velocity(), arm.max_acceleration());
  ASSERT_TRUE(blended) << blended.message();
  TrajectoryOptions sharp;
  sharp.max_deviation = 0;
  const TimeOptimalTrajectory first = TimeOptimalTrajectory::Compute({a, b}, arm.max_velocity(), arm.max_acceleration(), sharp);
  const TimeOptimalTrajectory second = TimeOptimalTrajectory::Compute({b, c}, arm.max_velocity(), arm.max_acceleration(), sharp);
  ASSERT_TRUE(first && second);
  EXPECT_GT(blended.Velocity(blended.waypoint_times()[1]).norm(), 0.3 * arm.max_velocity()[0]);
  // Not stopping at b saves a deceleration and an acceleration of joint 0:
  // about v / a = RobotModelOptions::acceleration_time (0.25 s).
  EXPECT_LT(blended.duration(), first.duration() + second.duration() - 0.2);
}

TEST(TimeOptimalTrajectoryTest, RefusesBadInputWithAReason) {
  const JointVector v = JointVector::Ones(2), a = JointVector::Ones(2);
  EXPECT_EQ(TimeOptimalTrajectory::Compute({}, v, a).status(), TrajectoryStatus::kBadInput);
  EXPECT_EQ(TimeOptimalTrajectory::Compute({JointVector::Zero(3)}, v, a).status(), TrajectoryStatus::kBadInput);
  EXPECT_EQ(TimeOptimalTrajectory::Compute({JointVector::Zero(2)}, v, -a).status(), TrajectoryStatus::kBadInput);
  JointVector nan = JointVector::Zero(2);
  nan[0] = std::nan("");
  const TimeOptimalTrajectory bad = TimeOptimalTrajectory::Compute({JointVector::Zero(2), nan}, v, a);
  EXPECT_EQ(bad.status(), TrajectoryStatus::kBadInput);
  EXPECT_NE(bad.message().find("finite"), std::string::npos) << bad.message();
  // One waypoint: a motion that stands there.
  const TimeOptimalTrajectory still = TimeOptimalTrajectory::Compute({JointVector::Ones(2)}, v, a);
  ASSERT_TRUE(still);
  EXPECT_EQ(still.duration(), 0.0);
  EXPECT_EQ(still.Position(1.0), JointVector::Ones(2));
}

std::vector<JointVector> BentPath() {
  std::vector<JointVector> w(4, JointVector::Zero(7));
  w[1][0] = 0.8;
  w[2][0] = 1.2, w[2][2] = 0.6;
  w[3][0] = 1.3, w[3][2] = 1.5, w[3][5] = -0.4;
  return w;
}

// The plan's samples and JointsAt between them follow the trajectory.
TEST(TimeParameterizeTest, SamplesAndJointsAtFollowTheBlendedMotion) {
  const RobotModel arm = testing::LoadArm();
  TimingOptions timing;
  TimedPath path;
  path.joints = BentPath();
  TimeParameterize(arm, &path, timing, timing.max_deviation, [](const std::vector<JointVector>&) { return true; });
  EXPECT_EQ(path.max_deviation, timing.max_deviation);
  TrajectoryOptions options = timing.trajectory;
  options.max_deviation = timing.max_deviation;
  const TimeOptimalTrajectory traj =
      TimeOptimalTrajectory::Compute(path.joints, arm.max_velocity(), arm.max_acceleration(), options);
  ASSERT_TRUE(traj);
  ASSERT_FALSE(path.samples.empty());
  EXPECT_NEAR(path.duration(), traj.duration(), 1e-12);
  EXPECT_EQ(path.samples.t.back(), traj.duration());
  for (size_t i = 1; i < path.samples.t.size(); ++i)
    EXPECT_LE(path.samples.t[i] - path.samples.t[i - 1], timing.sample_period + 1e-12);
  double worst = 0;
  for (double t = 0; t <= traj.duration(); t += 1e-3)
    worst = std::max(worst, (JointsAt(path, t) - traj.Position(t)).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-5);  // rad: about 10 µm at the TCP of a 1 m arm
  // The segment's waypoint times are the trajectory's.
  EXPECT_EQ(path.times, traj.waypoint_times());
}

// A check that refuses every blend leaves a motion that stops at each
// waypoint and stays on the polyline itself; without a check, too.
TEST(TimeParameterizeTest, ARefusedBlendStopsAtEveryWaypointOnThePolyline) {
  const RobotModel arm = testing::LoadArm();
  TimingOptions timing;
  for (const bool with_check : {true, false}) {
    TimedPath path;
    path.joints = BentPath();
    int checks = 0;
    PathCheck refuse = [&checks](const std::vector<JointVector>&) { return ++checks, false; };
    TimeParameterize(arm, &path, timing, timing.max_deviation, with_check ? refuse : PathCheck());
    EXPECT_EQ(checks, with_check ? 5 : 0);  // three blend sizes, two lower speeds
    EXPECT_EQ(path.max_deviation, 0.0);
    ASSERT_EQ(path.times.size(), path.joints.size());
    for (size_t i = 0; i < path.joints.size(); ++i) {
      const auto it = std::find(path.samples.t.begin(), path.samples.t.end(), path.times[i]);
      ASSERT_NE(it, path.samples.t.end()) << "no sample at waypoint " << i;
      const size_t k = size_t(it - path.samples.t.begin());
      EXPECT_LT((path.samples.q[k] - path.joints[i]).norm(), 1e-9);
      EXPECT_LT(path.samples.qd[k].norm(), 1e-6);
    }
    for (const JointVector& q : path.samples.q) EXPECT_LT(DistanceToPolyline(q, path.joints), 1e-9);
  }
}

TEST(TimeParameterizeTest, StretchedAndReversedMotionsKeepTheirShape) {
  const RobotModel arm = testing::LoadArm();
  TimedPath path;
  path.joints = BentPath();
  TimeParameterize(arm, &path, {}, 0.05, [](const std::vector<JointVector>&) { return true; });
  TimedPath slow = path;
  StretchTime(2.0, &slow);
  EXPECT_NEAR(slow.duration(), 2 * path.duration(), 1e-12);
  const size_t k = path.samples.t.size() / 3;
  EXPECT_TRUE(slow.samples.qd[k].isApprox(0.5 * path.samples.qd[k]));
  EXPECT_TRUE(slow.samples.qdd[k].isApprox(0.25 * path.samples.qdd[k]));
  EXPECT_TRUE(JointsAt(slow, 2 * 0.37 * path.duration()).isApprox(JointsAt(path, 0.37 * path.duration()), 1e-9));
  const TimedPath back = Reversed(path, 5.0);
  EXPECT_EQ(back.start, 5.0);
  EXPECT_EQ(back.joints.front(), path.joints.back());
  EXPECT_TRUE(JointsAt(back, 0.3 * path.duration()).isApprox(JointsAt(path, 0.7 * path.duration()), 1e-9));
  EXPECT_TRUE(back.samples.qd[k].isApprox(-path.samples.qd[path.samples.t.size() - 1 - k]));
}

}  // namespace
}  // namespace graspdb::grasping
