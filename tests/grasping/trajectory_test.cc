// The time-optimal trajectory (trajectory.h) and the sampled motion a plan
// carries (TimeParameterize, JointsAt): exact cases (the properties over
// random paths: trajectory_property_test.cc).
#include "graspdb/grasping/trajectory.h"

#include <gtest/gtest.h>

#include "graspdb/grasping/reach_planning.h"
#include "polyline_distance.h"
#include "shipped_arm.h"

namespace graspdb::grasping {
namespace {

using testing::DistanceToPolyline;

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

// How far the motion (JointsAt every 2 ms) strays from the nearest of the
// checked polylines.
double LargestDistanceFromChecked(const TimedPath& path, const std::vector<std::vector<JointVector>>& checked) {
  double worst = 0;
  for (double t = 0; t <= path.duration(); t += 2e-3) {
    double nearest = 1e9;
    for (const std::vector<JointVector>& p : checked) nearest = std::min(nearest, DistanceToPolyline(JointsAt(path, t), p));
    worst = std::max(worst, nearest);
  }
  return worst;
}

// With the polyline checked, the check sees the blends alone, each from the
// line it leaves to the line it rejoins, and the motion never strays more
// than check_sagitta from what was checked (the polyline or a blend's chords).
TEST(TimeParameterizeTest, OnlyTheBlendsAreCheckedAgainAndTheMotionKeepsToWhatWasChecked) {
  const RobotModel arm = testing::LoadArm();
  TimingOptions timing;
  TimedPath path;
  path.joints = BentPath();
  std::vector<std::vector<JointVector>> checked;
  ASSERT_TRUE(TimeParameterize(arm, &path, timing, timing.max_deviation, [&](const std::vector<JointVector>& q) {
    return checked.push_back(q), true;
  }));
  ASSERT_EQ(checked.size(), path.joints.size() - 2);  // one per corner
  for (const std::vector<JointVector>& blend : checked) {
    ASSERT_GE(blend.size(), 3u);
    EXPECT_LT(DistanceToPolyline(blend.front(), path.joints), 1e-9);
    EXPECT_LT(DistanceToPolyline(blend.back(), path.joints), 1e-9);
    EXPECT_GT(DistanceToPolyline(blend[blend.size() / 2], path.joints), 0.5 * timing.max_deviation);
  }
  checked.push_back(path.joints);
  // JointsAt is within 1e-5 rad of the trajectory.
  EXPECT_LT(LargestDistanceFromChecked(path, checked), timing.check_sagitta + 2e-5);
}

// A polyline nobody checked: the check follows the whole blended path in
// one go; where it refuses that, the polyline is checked, once, and a free
// polyline is followed with a stop at every waypoint; a colliding one is
// refused, the path left untimed.
TEST(TimeParameterizeTest, AnUncheckedPolylineIsCheckedWhereTheMotionGoes) {
  const RobotModel arm = testing::LoadArm();
  TimingOptions timing;
  const std::vector<JointVector> polyline = BentPath();
  {
    TimedPath path;
    path.joints = polyline;
    std::vector<std::vector<JointVector>> checked;
    ASSERT_TRUE(TimeParameterize(
        arm, &path, timing, timing.max_deviation,
        [&](const std::vector<JointVector>& q) { return checked.push_back(q), true; }, PolylineCheck::kLeftToTiming));
    ASSERT_EQ(checked.size(), 1u);
    EXPECT_EQ(checked[0].front(), polyline.front());
    EXPECT_EQ(checked[0].back(), polyline.back());
    EXPECT_EQ(path.max_deviation, timing.max_deviation);
    EXPECT_LT(LargestDistanceFromChecked(path, checked), timing.check_sagitta + 2e-5);
  }
  {
    // Free only on the polyline itself.
    TimedPath path;
    path.joints = polyline;
    int polyline_checks = 0, other_checks = 0;
    const PathCheck on_polyline = [&](const std::vector<JointVector>& q) {
      if (q == polyline) return ++polyline_checks, true;
      return ++other_checks, false;
    };
    ASSERT_TRUE(TimeParameterize(arm, &path, timing, timing.max_deviation, on_polyline, PolylineCheck::kLeftToTiming));
    EXPECT_EQ(polyline_checks, 1);
    EXPECT_EQ(other_checks, 5);  // the whole blended path, then the blends alone at four more tries
    EXPECT_EQ(path.max_deviation, 0.0);
    for (const JointVector& q : path.samples.q) EXPECT_LT(DistanceToPolyline(q, polyline), 1e-9);
  }
  for (const bool time_optimal : {true, false}) {
    TimedPath path;
    path.joints = polyline;
    TimingOptions options = timing;
    options.time_optimal = time_optimal;
    int checks = 0;
    EXPECT_FALSE(TimeParameterize(
        arm, &path, options, timing.max_deviation, [&](const std::vector<JointVector>&) { return ++checks, false; },
        PolylineCheck::kLeftToTiming));
    EXPECT_EQ(checks, time_optimal ? 2 : 1);  // the blended path and the polyline; the polyline alone
    EXPECT_TRUE(path.samples.empty() && path.times.empty());
    // Nothing to check with: refused as well.
    EXPECT_FALSE(TimeParameterize(arm, &path, options, timing.max_deviation, {}, PolylineCheck::kLeftToTiming));
  }
}

}  // namespace
}  // namespace graspdb::grasping
