// The reach planner (OMPL) on the shipped arm beside an empty box, and its
// determinism: a plan depends on its seed only (in pick_test, under ASan in
// CI but for the determinism cases, tests/CMakeLists.txt).
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "shipped_arm.h"

#include "graspdb/grasping/pick.h"
#include "graspdb/grasping/reach_planning.h"
#include "graspdb/recognition/database.h"

namespace graspdb::grasping {
namespace {

RobotModel Arm() { return testing::LoadArm(); }

// The shipped arm beside an empty box: the default world's solids, no height map.
struct Planning {
  RobotModel robot = Arm();
  PickWorld world = DefaultPickWorld(7);
  std::unique_ptr<CollisionWorld> check;
  Planning() {
    // The shipped gripper, as an artifact carries it.
    recognition::Database db;
    EXPECT_TRUE(recognition::Database::Load(std::string(GRASPDB_SOURCE_DIR) + "/databases/can.graspdb", &db));
    robot.AttachGripper(db.artifact().gripper, 0.08);
    check = std::make_unique<CollisionWorld>(&robot, world.X_WB, nullptr, world.box.Solids(), 0.005);
  }
  // A collision-free configuration with the TCP at `p_W`, pointing down.
  JointVector Above(const Eigen::Vector3d& p_W) const {
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    X_WG.translation() = p_W;
    const IkResult ik = SolveIkFromSeeds(robot, world.X_WB.inverse() * X_WG, {world.q_start}, IkOptions(),
                                         [&](const JointVector& q) { return !check->RobotCollides(q, false); });
    EXPECT_TRUE(ik) << IkStatusToString(ik.status);
    return ik.q;
  }
};

TEST(ReachPlannerTest, PlansAFreeJointMoveAndItsDenseCheckHolds) {
  Planning p;
  const JointVector from = p.Above({-0.15, 0.0, 0.45}), to = p.Above({0.15, 0.05, 0.35});
  PlanningOptions options;
  ReachPlanner planner(p.check.get(), options);
  const SegmentOutcome s = planner.PlanJoint(Segment::kToPregrasp, from, to, std::chrono::steady_clock::now() +
                                                                                   std::chrono::seconds(5));
  ASSERT_TRUE(s) << s.message;
  EXPECT_EQ(s.path.segment, Segment::kToPregrasp);
  EXPECT_TRUE(s.path.joints.front().isApprox(from));
  EXPECT_TRUE(s.path.joints.back().isApprox(to));
  EXPECT_EQ(s.path.times.size(), s.path.joints.size());
  EXPECT_TRUE(planner.PathValid(s.path.joints, false));
}

TEST(ReachPlannerTest, AStartInCollisionIsRefusedWithItsStatus) {
  Planning p;
  // The TCP 5 cm under the box floor.
  JointVector inside = p.Above({0.0, 0.0, 0.3});
  Eigen::Isometry3d X_WG = p.world.X_WB * p.robot.TcpPose(inside);
  X_WG.translation().z() = -0.05;
  const IkResult ik = SolveIk(p.robot, p.world.X_WB.inverse() * X_WG, inside, IkOptions());
  ASSERT_TRUE(ik);
  ASSERT_TRUE(p.check->RobotCollides(ik.q, false));
  ReachPlanner planner(p.check.get(), PlanningOptions());
  const SegmentOutcome s =
      planner.PlanJoint(Segment::kOverBox, ik.q, inside, std::chrono::steady_clock::time_point::max());
  EXPECT_EQ(s.status, SegmentStatus::kStartInCollision);
  EXPECT_FALSE(s.message.empty());
  EXPECT_FALSE(planner.PathValid({ik.q, inside}, false));
}

TEST(ReachPlannerTest, AStraightLineFollowsTheTcpAndStopsAtTheFloor) {
  Planning p;
  const JointVector from = p.Above({0.05, 0.0, 0.35});
  const Eigen::Isometry3d X_WFrom = p.world.X_WB * p.robot.TcpPose(from);
  ReachPlanner planner(p.check.get(), PlanningOptions());
  // 10 cm straight down: free.
  Eigen::Isometry3d X_WTo = Eigen::Translation3d(0, 0, -0.10) * X_WFrom;
  const SegmentOutcome down = planner.PlanLine(Segment::kApproach, from, p.world.X_WB.inverse() * X_WTo, IkOptions());
  ASSERT_TRUE(down) << down.message;
  for (const JointVector& q : down.path.joints) {
    const Eigen::Vector3d tcp = (p.world.X_WB * p.robot.TcpPose(q)).translation();
    EXPECT_NEAR(tcp.x(), X_WFrom.translation().x(), 1e-3);
    EXPECT_NEAR(tcp.y(), X_WFrom.translation().y(), 1e-3);
  }
  // Through the floor: the line is in collision.
  X_WTo = Eigen::Translation3d(0, 0, -0.40) * X_WFrom;
  const SegmentOutcome through = planner.PlanLine(Segment::kApproach, from, p.world.X_WB.inverse() * X_WTo, IkOptions());
  EXPECT_EQ(through.status, SegmentStatus::kInCollision);
}

// OMPL's own plan (no straight move, no simplification) between two fixed
// configurations, with the given seed.
std::vector<JointVector> OmplPath(const Planning& p, uint32_t seed, bool forward = true) {
  const JointVector a = p.Above({-0.15, 0.0, 0.45}), b = p.Above({0.15, 0.05, 0.35});
  PlanningOptions options;
  options.straight_first = false;
  options.simplify = false;
  options.seed = seed;
  // Ended by the iteration limit or a solution, never by the clock, which
  // would make the plan depend on the machine (and is slow under ASan).
  options.segment_time_limit = 600;
  ReachPlanner planner(p.check.get(), options);
  const SegmentOutcome s = planner.PlanJoint(Segment::kToPregrasp, forward ? a : b, forward ? b : a,
                                             std::chrono::steady_clock::time_point::max());
  EXPECT_TRUE(s) << s.message;
  return s.path.joints;
}

bool Same(const std::vector<JointVector>& a, const std::vector<JointVector>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return false;
  return true;
}

TEST(ReachPlannerTest, APlanDependsOnItsSeedAndNotOnWhatWasPlannedBefore) {
  Planning p;
  const std::vector<JointVector> first = OmplPath(p, 7);
  ASSERT_GT(first.size(), 2u) << "OMPL did not plan";
  // Plans in between with other seeds draw from OMPL's process-wide stream.
  for (const uint32_t seed : {1u, 2u, 3u}) OmplPath(p, seed, false);
  EXPECT_TRUE(Same(OmplPath(p, 7), first)) << "the same seed gave another plan after other plans";
  int other = 0;
  for (const uint32_t seed : {8u, 9u, 10u}) other += !Same(OmplPath(p, seed), first);
  EXPECT_EQ(other, 3) << "another seed gave the same plan: the seed does not reach OMPL";
}

TEST(ReachPlannerTest, AFreshProcessPlansTheSameAsOneThatPlannedBefore) {
  Planning p;
  for (const uint32_t seed : {4u, 5u}) OmplPath(p, seed, false);
  const std::vector<JointVector> here = OmplPath(p, 7);
  // The child plans first thing (the fork copies no planner) and sends its joints.
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    Planning fresh;
    for (const JointVector& q : OmplPath(fresh, 7))
      if (write(fds[1], q.data(), sizeof(double) * size_t(q.size())) < 0) _exit(2);
    _exit(0);
  }
  close(fds[1]);
  std::vector<double> received;
  double buffer[64];
  ssize_t n;
  while ((n = read(fds[0], buffer, sizeof buffer)) > 0) received.insert(received.end(), buffer, buffer + n / 8);
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::vector<double> mine;
  for (const JointVector& q : here) mine.insert(mine.end(), q.data(), q.data() + q.size());
  EXPECT_EQ(received, mine);
}

}  // namespace
}  // namespace graspdb::grasping
