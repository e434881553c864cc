// Reach planning without a planner: time parameterisation, the joints a
// plan commands at a time, the failure model's order (the planner itself:
// planner_test.cc).
#include "graspdb/grasping/reach_planning.h"

#include <gtest/gtest.h>

#include "shipped_arm.h"


namespace graspdb::grasping {
namespace {

RobotModel Arm() { return testing::LoadArm(); }

JointVector Q(std::initializer_list<double> values) {
  JointVector q(int(values.size()));
  int k = 0;
  for (double v : values) q[k++] = v;
  return q;
}

// The time of a rest-to-rest move of `d` rad under velocity v and acceleration a.
double Trapezoid(double d, double v, double a) { return d >= v * v / a ? d / v + v / a : 2 * std::sqrt(d / a); }

// The previous timing, kept to compare against (TimingOptions::time_optimal off).
TEST(TimeParameterizeTest, ThePreviousTimingGivesEachStepItsSlowestJointsTrapezoid) {
  const RobotModel robot = Arm();
  TimingOptions previous;
  previous.time_optimal = false;
  TimedPath path;
  const JointVector zero = JointVector::Zero(7);
  JointVector big = zero, small = zero;
  big[0] = 1.5;    // long enough to cruise at the velocity limit
  small[3] = 0.01;  // too short: a triangle
  path.joints = {zero, big, big + small};
  TimeParameterize(robot, &path, previous);
  EXPECT_TRUE(path.samples.empty());
  ASSERT_EQ(path.times.size(), 3u);
  EXPECT_EQ(path.times[0], 0.0);
  const double v0 = robot.max_velocity()[0], a0 = robot.max_acceleration()[0];
  const double v3 = robot.max_velocity()[3], a3 = robot.max_acceleration()[3];
  EXPECT_NEAR(path.times[1], Trapezoid(1.5, v0, a0), 1e-12);
  EXPECT_NEAR(path.times[2] - path.times[1], Trapezoid(0.01, v3, a3), 1e-12);
  EXPECT_LT(path.times[2] - path.times[1], 0.5 * path.times[1]);
  // Two joints moving together take the slower one's time.
  TimedPath both;
  JointVector two = zero;
  two[0] = 1.5;
  two[3] = 0.01;
  both.joints = {zero, two};
  TimeParameterize(robot, &both, previous);
  EXPECT_NEAR(both.duration(), std::max(Trapezoid(1.5, v0, a0), Trapezoid(0.01, v3, a3)), 1e-12);
  // Acceleration limits follow RobotModelOptions::acceleration_time.
  EXPECT_NEAR(a0, v0 / RobotModelOptions().acceleration_time, 1e-12);
}

TEST(JointsAtTest, InterpolatesWithinAPathAndHoldsOutsideIt) {
  TimedPath p;
  p.joints = {Q({0, 0}), Q({1, 2}), Q({1, 4})};
  p.times = {0.0, 1.0, 3.0};
  EXPECT_TRUE(JointsAt(p, -1.0).isApprox(Q({0, 0})));
  EXPECT_TRUE(JointsAt(p, 0.25).isApprox(Q({0.25, 0.5})));
  EXPECT_TRUE(JointsAt(p, 2.0).isApprox(Q({1, 3})));
  EXPECT_TRUE(JointsAt(p, 9.0).isApprox(Q({1, 4})));
}

TEST(JointsAtTest, OnAPlansClockStandsStillBetweenSegments) {
  TimedPath a, b;
  a.joints = {Q({0}), Q({1})};
  a.times = {0.0, 1.0};
  a.start = 0.0;
  b.joints = {Q({1}), Q({3})};
  b.times = {0.0, 2.0};
  b.start = 1.5;  // half a second standing at a's end (a gripper command)
  const std::vector<TimedPath> plan = {a, b};
  EXPECT_DOUBLE_EQ(JointsAt(plan, 0.5)[0], 0.5);
  EXPECT_DOUBLE_EQ(JointsAt(plan, 1.25)[0], 1.0);
  EXPECT_DOUBLE_EQ(JointsAt(plan, 2.5)[0], 2.0);
  EXPECT_DOUBLE_EQ(JointsAt(plan, 10.0)[0], 3.0);
}

TEST(SegmentFailureModelTest, OrdersByPriorThenByWhatFailed) {
  SegmentFailureModel model;
  const std::vector<Segment> path = {Segment::kOverBox, Segment::kToPregrasp, Segment::kApproach};
  EXPECT_EQ(model.Order(path), (std::vector<Segment>{Segment::kApproach, Segment::kToPregrasp, Segment::kOverBox}));
  // The approach keeps succeeding, the transfer over the box keeps failing.
  for (int i = 0; i < 20; ++i) {
    model.Record(Segment::kApproach, false);
    model.Record(Segment::kOverBox, true);
  }
  EXPECT_EQ(model.Order(path).front(), Segment::kOverBox);
  EXPECT_GT(model.Probability(Segment::kOverBox), 0.8);
  EXPECT_LT(model.Probability(Segment::kApproach), 0.1);
}

}  // namespace
}  // namespace graspdb::grasping
