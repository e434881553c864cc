// A whole pick on simulated scans: candidates, IK, segments, the
// independent check against the true geometry, determinism and bad requests.
#include "graspdb/grasping/pick.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "graspdb/grasping/pick_diagnosis.h"
#include "graspdb/io/world_file.h"
#include "graspdb/sim/box_clearing.h"
#include "graspdb/sim/motion_check.h"

namespace graspdb {
namespace {

const std::string kSource = GRASPDB_SOURCE_DIR;

struct Fixture {
  recognition::Database db;
  grasping::RobotModel robot;
  std::unique_ptr<sim::Scene> scene;
  recognition::ScanCloud cloud;
  recognition::RecognitionResult recognition;
};

std::unique_ptr<Fixture> MakeFixture(uint64_t seed, int count) {
  auto f = std::make_unique<Fixture>();
  EXPECT_TRUE(recognition::Database::Load(kSource + "/databases/pipe_tee.graspdb", &f->db));
  std::string error;
  EXPECT_TRUE(grasping::RobotModel::LoadUrdf(kSource + "/models/robots/iiwa14_graspdb.urdf", {}, &f->robot, &error))
      << error;
  sim::SceneRequest r;
  r.objects = {{"pipe_tee", count}};
  r.seed = seed;
  r.catalog = kSource + "/models/objects/catalog.json";
  f->scene = sim::Scene::Create(r);
  f->cloud =
      sim::ToScanCloud(sim::RenderScan(*f->scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), seed));
  recognition::RecognitionRequest rr;
  rr.databases = {&f->db};
  rr.scan = &f->cloud;
  recognition::RecognitionWorkspace ws;
  f->recognition = recognition::Recognize(rr, &ws);
  return f;
}

grasping::PickRequest Request(const Fixture& f) {
  grasping::PickRequest r;
  r.databases = {&f.db};
  r.scan = &f.cloud;
  r.recognition = &f.recognition;
  r.robot = &f.robot;
  r.world = grasping::DefaultPickWorld(7);
  // These tests check what a pick finds, not how fast: under the sanitizers
  // on a loaded machine the 10 s default budget ran out (the budget and
  // deadline tests set their own).
  r.options.max_seconds = 600;
  return r;
}

TEST(PickTest, PlansAPickThatTheIndependentCheckConfirms) {
  const auto f = MakeFixture(4, 3);
  ASSERT_FALSE(f->recognition.objects.empty());
  const grasping::PickRequest request = Request(*f);
  const grasping::PickResult r = grasping::Pick(request);
  ASSERT_TRUE(r) << r.message;
  const grasping::CandidateCounts& c = r.candidates;
  EXPECT_GT(c.total, 0);
  EXPECT_LE(c.from_below + c.height_map + c.ik + c.planning + c.not_evaluated, c.total - 1);
  ASSERT_EQ(r.segments.size(), 5u);
  using grasping::Segment;
  const Segment order[] = {Segment::kOverBox, Segment::kToPregrasp, Segment::kApproach, Segment::kLift,
                           Segment::kRetreat};
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(r.segments[i].segment, order[i]);
  EXPECT_TRUE(r.segments[0].joints.front().isApprox(request.world.q_start));
  for (size_t i = 1; i < r.segments.size(); ++i)
    EXPECT_TRUE(r.segments[i].joints.front().isApprox(r.segments[i - 1].joints.back()));
  for (const grasping::TimedPath& p : r.segments) {
    ASSERT_EQ(p.times.size(), p.joints.size());
    for (size_t i = 1; i < p.times.size(); ++i) EXPECT_GT(p.times[i], p.times[i - 1]);
    for (const auto& q : p.joints) EXPECT_TRUE(f->robot.WithinLimits(q));
    // The motion: from rest at the first waypoint to rest at the last, within
    // the limits (the carrying segments within their lower acceleration share).
    const grasping::JointSamples& m = p.samples;
    ASSERT_FALSE(m.empty());
    EXPECT_EQ(m.t.back(), p.duration());
    EXPECT_LT((m.q.front() - p.joints.front()).norm(), 1e-9);
    EXPECT_LT((m.q.back() - p.joints.back()).norm(), 1e-6);
    EXPECT_LT(m.qd.front().norm() + m.qd.back().norm(), 1e-6);
    const bool holding = p.segment == Segment::kLift || p.segment == Segment::kRetreat;
    const double a_share = holding ? grasping::TimingOptions().holding_acceleration_share : 1.0;
    for (size_t i = 0; i < m.t.size(); ++i) {
      EXPECT_TRUE(f->robot.WithinLimits(m.q[i]));
      EXPECT_LE((m.qd[i].cwiseAbs().array() / f->robot.max_velocity().array()).maxCoeff(), 1.0);
      EXPECT_LE((m.qdd[i].cwiseAbs().array() / f->robot.max_acceleration().array()).maxCoeff(), a_share + 1e-9);
    }
  }
  // The arm ends at the grasp, with the gripper mounted as the artifact says.
  grasping::RobotModel arm = f->robot;
  const Gripper& gripper = f->db.artifact().gripper;
  arm.AttachGripper(gripper, r.grasp.opening);
  const Eigen::Isometry3d X_WG = request.world.X_WB * arm.TcpPose(r.segments[2].joints.back());
  EXPECT_LT((X_WG.translation() - r.grasp.X_WG.translation()).norm(), 1e-3);
  EXPECT_GT(-r.grasp.X_WG.linear().col(2).z(), std::cos(request.options.max_approach_angle));
  // The picked object is one that is really there, and the motion is free
  // against the true meshes.
  const recognition::RecognizedObject& o = f->recognition.objects[r.object];
  int target = -1;
  for (size_t i = 0; i < f->scene->objects().size(); ++i)
    if ((f->scene->objects()[i].X_WO.translation() - o.X_WO.translation()).norm() < 0.02) target = int(i);
  ASSERT_GE(target, 0);
  const sim::MotionCheckResult check = sim::CheckMotion(*f->scene, target, arm, request.world.X_WB, r.segments);
  EXPECT_FALSE(check.colliding) << check.contact;
  EXPECT_GT(check.states, 20);
}

// Where a pick puts the held object's centre down (W): the centre of its
// box in G, as the planner holds it from the grasp (the lift's start), at
// the retreat's last joints.
Eigen::Vector3d HeldCentreAtPutDown(const Fixture& f, const grasping::PickRequest& request,
                                    const grasping::PickResult& r) {
  grasping::RobotModel arm = f.robot;
  arm.AttachGripper(f.db.artifact().gripper, r.grasp.width);
  const grasping::TimedPath* lift = nullptr;
  for (const grasping::TimedPath& s : r.segments)
    if (s.segment == grasping::Segment::kLift) lift = &s;
  EXPECT_NE(lift, nullptr);
  if (!lift) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Isometry3d X_WGrasp = request.world.X_WB * arm.TcpPose(lift->joints.front());
  const Eigen::Isometry3d X_GO = X_WGrasp.inverse() * f.recognition.objects[size_t(r.object)].X_WO;
  Eigen::AlignedBox3d held_G;
  const auto& surface = f.db.artifact().surface;
  for (size_t i = 0; i < surface.size(); ++i) held_G.extend(X_GO * surface[i].position.cast<double>());
  return request.world.X_WB * arm.TcpPose(r.q_place) * held_G.center();
}

TEST(PickTest, LiftsHoldsAndCarriesTheObjectOutWithGripperCommands) {
  const auto f = MakeFixture(4, 3);
  const grasping::PickRequest request = Request(*f);
  const grasping::PickResult r = grasping::Pick(request);
  ASSERT_TRUE(r) << r.message;
  ASSERT_EQ(r.segments.size(), 5u);
  // One clock: segments in order, never overlapping.
  for (size_t i = 1; i < r.segments.size(); ++i)
    EXPECT_GE(r.segments[i].start, r.segments[i - 1].start + r.segments[i - 1].duration() - 1e-9);
  const grasping::TimedPath &approach = r.segments[2], &lift = r.segments[3], &retreat = r.segments[4];
  // Open on the way in, close at the grasp, open at the place.
  ASSERT_EQ(r.gripper.size(), 3u);
  EXPECT_EQ(r.gripper[0].command, grasping::GripperCommand::kOpen);
  EXPECT_EQ(r.gripper[1].command, grasping::GripperCommand::kClose);
  EXPECT_EQ(r.gripper[2].command, grasping::GripperCommand::kOpen);
  EXPECT_NEAR(r.gripper[1].t, approach.start + approach.duration(), 1e-9);
  EXPECT_DOUBLE_EQ(r.gripper[1].width, r.grasp.width);
  // The jaws approach at least the compiler's opening apart, at most the stroke.
  const Gripper& gripper = f->db.artifact().gripper;
  EXPECT_DOUBLE_EQ(r.gripper[0].width, r.grasp.opening);
  EXPECT_GE(r.grasp.opening, gripper.ApproachOpening(r.grasp.width) - 1e-12);
  EXPECT_LE(r.grasp.opening, gripper.max_opening + 1e-12);
  EXPECT_GE(lift.start, r.gripper[1].t + request.options.gripper_dwell - 1e-9);
  EXPECT_NEAR(r.gripper[2].t, retreat.start + retreat.duration(), 1e-9);
  EXPECT_GE(r.gripper[2].t - (lift.start + lift.duration()), request.options.min_hold_time - 1e-9);
  // The lift goes straight up by at least 10 cm; the retreat ends over the place.
  grasping::RobotModel arm = f->robot;
  arm.AttachGripper(f->db.artifact().gripper, r.grasp.width);
  const Eigen::Isometry3d X_WG0 = request.world.X_WB * arm.TcpPose(lift.joints.front());
  const Eigen::Isometry3d X_WG1 = request.world.X_WB * arm.TcpPose(lift.joints.back());
  EXPECT_GE(X_WG1.translation().z() - X_WG0.translation().z(), 0.10 - 1e-3);
  EXPECT_LT((X_WG1.translation() - X_WG0.translation()).head<2>().norm(), 2e-3);
  // The held object's centre (of its box in G, as the planner holds it)
  // ends over the place, not the TCP.
  const Eigen::Isometry3d X_WPlace = request.world.X_WB * arm.TcpPose(retreat.joints.back());
  EXPECT_LT((HeldCentreAtPutDown(*f, request, r) - request.world.place_W).head<2>().norm(), 2e-3);
  EXPECT_GT(X_WPlace.translation().z(), request.world.place_W.z());
  EXPECT_TRUE(r.q_place.isApprox(retreat.joints.back()));
}

// A crate on the world's place blocks every turn of the held object there:
// the pick puts it down at the next place it is given, and without one it
// says the retreat failed (issue 14: three tee boxes ended so).
TEST(PickTest, AnObjectGoesDownAtTheNextPlaceWhenTheFirstIsBlocked) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest request = Request(*f);
  primitives::OrientedBox crate;
  crate.X_WB.translation() = request.world.place_W + Eigen::Vector3d(0, 0, 0.1);
  crate.half_extents = Eigen::Vector3d(0.08, 0.08, 0.1);
  request.world.obstacles_W.push_back(crate);
  request.options.max_planned = 2;  // every candidate fails late; two show it
  const grasping::PickResult blocked = grasping::Pick(request);
  EXPECT_EQ(blocked.status, grasping::PickStatus::kNoFeasibleGrasp);
  EXPECT_NE(blocked.message.find("retreat"), std::string::npos) << blocked.message;

  const Eigen::Vector3d next_W = request.world.place_W + Eigen::Vector3d(0, 0.23, 0);
  request.world.more_places_W = {next_W};
  const grasping::PickResult r = grasping::Pick(request);
  ASSERT_TRUE(r) << r.message;
  // The held object's centre (its box in G, as the planner holds it) ends
  // over the next place.
  EXPECT_LT((HeldCentreAtPutDown(*f, request, r) - next_W).head<2>().norm(), 2e-3);

  // A further place inside the box, or too many, is a bad request.
  request.world.more_places_W = {Eigen::Vector3d(0.1, 0.0, 0.0)};
  EXPECT_EQ(grasping::Pick(request).status, grasping::PickStatus::kInvalidRequest);
  request.world.more_places_W.assign(grasping::PickWorld::kMaxPlaces, next_W);
  EXPECT_EQ(grasping::Pick(request).status, grasping::PickStatus::kInvalidRequest);
}

TEST(PickTest, DetectsAndPicksInOneCall) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest request = Request(*f);
  request.recognition = nullptr;  // Pick recognises first
  const grasping::PickResult r = grasping::Pick(request);
  ASSERT_TRUE(r) << r.message;
  ASSERT_EQ(r.recognition.objects.size(), f->recognition.objects.size());
  EXPECT_GT(r.recognition_s, 0.0);
  const grasping::PickResult given = grasping::Pick(Request(*f));
  EXPECT_EQ(r.grasp.key, given.grasp.key);
  EXPECT_TRUE(r.recognition.objects[size_t(r.object)].X_WO.isApprox(f->recognition.objects[size_t(given.object)].X_WO));
}

TEST(PickTest, TheSecondArmPicksWhenTheFirstCannotReach) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest request = Request(*f);
  const grasping::PickWorld standard = grasping::DefaultPickWorld(7);
  request.world.X_WB.translation() = Eigen::Vector3d(0, -3.0, 0);  // far out of reach
  request.world.second_arm = grasping::PickWorld::Arm{standard.X_WB, standard.q_start, std::nullopt, {}};
  const grasping::PickResult r = grasping::Pick(request);
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(r.arm, 1);
  EXPECT_TRUE(r.segments.front().joints.front().isApprox(standard.q_start));
  // With the reachable arm first (and the other 3 m away), the first arm picks.
  request.world.X_WB = standard.X_WB;
  request.world.second_arm->X_WB.translation() = Eigen::Vector3d(0, 3.0, 0);
  EXPECT_EQ(grasping::Pick(request).arm, 0);
}

// The other arm, at its current joints, is in the planning scene: with both
// bases at one place every motion of either meets the other (before, each
// arm planned as if the other were not there and "picked").
TEST(PickTest, TheOtherArmAtItsJointsIsAnObstacle) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest request = Request(*f);
  // Every candidate fails, which under ASan takes longer than the default
  // 10 s budget: the outcome is asked of the planning scene, not the clock.
  const auto no_hurry = std::chrono::steady_clock::now() + std::chrono::minutes(30);
  request.deadline = no_hurry;
  const grasping::PickWorld standard = grasping::DefaultPickWorld(7);
  request.world.second_arm = grasping::PickWorld::Arm{standard.X_WB, standard.q_start, std::nullopt, {}};
  const grasping::PickResult r = grasping::Pick(request);
  EXPECT_EQ(r.status, grasping::PickStatus::kNoFeasibleGrasp) << r.message;
  // The boxes enclose every collision sphere of the arm they stand for.
  const std::vector<primitives::OrientedBox> boxes = grasping::ArmObstacles(f->robot, standard.X_WB, standard.q_start);
  std::vector<Eigen::Isometry3d> X_BL;
  f->robot.BodyPoses(standard.q_start, &X_BL);
  int outside = 0, spheres = 0;
  for (size_t i = 0; i < f->robot.bodies().size(); ++i)
    for (const grasping::CollisionSphere& sphere : f->robot.bodies()[i].spheres) {
      ++spheres;
      const Eigen::Vector3d c_W = standard.X_WB * X_BL[i] * sphere.center_L;
      bool inside = false;
      for (const primitives::OrientedBox& b : boxes) {
        const Eigen::Vector3d c_b = b.X_WB.inverse() * c_W;
        inside = inside || (c_b.cwiseAbs() - b.half_extents).maxCoeff() <= 1e-9;
      }
      outside += !inside;
    }
  EXPECT_GT(spheres, 10);
  EXPECT_EQ(outside, 0);
  // Objects put down on the table are obstacles too: one over the box's
  // centre blocks the way in.
  grasping::PickRequest blocked = Request(*f);
  blocked.deadline = no_hurry;
  primitives::OrientedBox lid;
  lid.X_WB.translation() = Eigen::Vector3d(0, 0, 0.30);
  lid.half_extents = Eigen::Vector3d(0.4, 0.3, 0.02);
  blocked.world.obstacles_W = {lid};
  EXPECT_EQ(grasping::Pick(blocked).status, grasping::PickStatus::kNoFeasibleGrasp);
}

// A scan older than max_scan_age, or without a capture stamp, is refused.
TEST(PickTest, AStaleOrUnstampedScanIsRefused) {
  auto f = MakeFixture(4, 3);
  grasping::PickRequest request = Request(*f);
  request.max_scan_age = 1.0;
  grasping::PickResult r = grasping::Pick(request);
  EXPECT_EQ(r.status, grasping::PickStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("no capture stamp"), std::string::npos) << r.message;
  f->cloud.captured_at = std::chrono::system_clock::now() - std::chrono::seconds(5);
  r = grasping::Pick(request);
  EXPECT_EQ(r.status, grasping::PickStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("over max_scan_age (1.00 s)"), std::string::npos) << r.message;
  f->cloud.captured_at = std::chrono::system_clock::now() + std::chrono::seconds(30);
  EXPECT_NE(grasping::Pick(request).message.find("in the future"), std::string::npos);
  f->cloud.captured_at = std::chrono::system_clock::now();
  EXPECT_TRUE(grasping::Pick(request)) << "a fresh scan is picked from";
}

bool SamePlan(const grasping::PickResult& a, const grasping::PickResult& b) {
  if (a.grasp.key != b.grasp.key || a.segments.size() != b.segments.size()) return false;
  for (size_t s = 0; s < a.segments.size(); ++s)
    if (a.segments[s].joints != b.segments[s].joints || a.segments[s].times != b.segments[s].times ||
        a.segments[s].samples.t != b.segments[s].samples.t || a.segments[s].samples.q != b.segments[s].samples.q ||
        a.segments[s].samples.qd != b.segments[s].samples.qd)
      return false;
  return true;
}

// The same plan, and the same fate for every candidate, on one thread and
// on three (more than the machine's two cores, so the candidates' tests
// interleave).
TEST(PickTest, TheSameInputsGiveTheSamePlanWhateverTheThreadCount) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest one = Request(*f), three = Request(*f);
  one.options.threads = 1;
  three.options.threads = 3;
  const grasping::PickResult a = grasping::Pick(one);
  const grasping::PickResult b = grasping::Pick(three);
  ASSERT_TRUE(a && b);
  EXPECT_TRUE(SamePlan(a, b));
  ASSERT_EQ(a.all_candidates.size(), b.all_candidates.size());
  for (size_t i = 0; i < a.all_candidates.size(); ++i) {
    EXPECT_EQ(a.all_candidates[i].removed_by, b.all_candidates[i].removed_by) << "candidate " << i;
    EXPECT_TRUE(a.all_candidates[i].X_WG.matrix() == b.all_candidates[i].X_WG.matrix()) << "candidate " << i;
  }
  EXPECT_EQ(a.candidates.height_map, b.candidates.height_map);
}

// With the straight joint moves and the simplification (which often ends
// in the straight move) off, OMPL's own paths make the joint-space segments.
TEST(PickTest, TwoOrdersOfTheSameRequestsGiveTheSamePlans) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest one = Request(*f), two = Request(*f);
  for (grasping::PickRequest* r : {&one, &two}) {
    r->options.planning.straight_first = r->options.planning.simplify = false;
    // Segments end by a solution, never by the clock (machine-dependent,
    // and twenty times slower under ASan).
    r->options.planning.segment_time_limit = 600;
  }
  one.options.planning.seed = 11;
  two.options.planning.seed = 12;
  const grasping::PickResult one_first = grasping::Pick(one), two_second = grasping::Pick(two);
  const grasping::PickResult two_first = grasping::Pick(two), one_second = grasping::Pick(one);
  ASSERT_TRUE(one_first && two_first) << one_first.message << " / " << two_first.message;
  EXPECT_TRUE(SamePlan(one_first, one_second));
  EXPECT_TRUE(SamePlan(two_first, two_second));
  EXPECT_FALSE(SamePlan(one_first, two_first)) << "the planning seed does not reach the plan";
}

TEST(PickTest, TooManyCandidatesAreRefusedBeforeAnyIsBuilt) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest request = Request(*f);
  const grasping::PickResult all = grasping::Pick(request);
  ASSERT_GT(all.candidates.total, 100);
  request.options.max_candidates = uint64_t(all.candidates.total) - 1;
  const grasping::PickResult r = grasping::Pick(request);
  EXPECT_EQ(r.status, grasping::PickStatus::kInvalidRequest);
  EXPECT_NE(r.message.find(std::to_string(all.candidates.total) + " candidates, over max_candidates"),
            std::string::npos)
      << r.message;
  EXPECT_TRUE(r.all_candidates.empty());
  request.options.max_candidates = uint64_t(all.candidates.total);
  EXPECT_TRUE(grasping::Pick(request)) << "the count must be exact";
}

// A deadline, or without one the finite default budget, ends a pick with a
// result that says timeout and what was done (the default was infinite).
TEST(PickTest, ADeadlineOrTheDefaultBudgetEndsAPickWithATimeoutResult) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest recognising = Request(*f);
  recognising.recognition = nullptr;
  recognising.recognition_options.preprocess.crop = true;
  recognising.deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
  const grasping::PickResult early = grasping::Pick(recognising);
  EXPECT_EQ(early.status, grasping::PickStatus::kTimeout);
  EXPECT_NE(early.message.find("recognition: deadline passed"), std::string::npos) << early.message;
  EXPECT_GT(early.timings.total_s, 0);
  // No deadline, but a budget of 1 microsecond: the pick times out too.
  grasping::PickRequest budget = Request(*f);
  budget.options.max_seconds = 1e-6;
  const grasping::PickResult late = grasping::Pick(budget);
  EXPECT_EQ(late.status, grasping::PickStatus::kTimeout);
  EXPECT_NE(late.message.find("the deadline passed"), std::string::npos) << late.message;
  EXPECT_EQ(grasping::PickOptions().max_seconds, 10.0);
  EXPECT_EQ(recognition::RecognitionOptions().max_seconds, 5.0);
  budget.options.max_seconds = 0;
  EXPECT_EQ(grasping::Pick(budget).status, grasping::PickStatus::kInvalidRequest);
}

// IK of the TCP pointing straight down at p_W, from the world's start.
grasping::IkResult IkPointingDown(const grasping::RobotModel& arm, const grasping::PickWorld& world,
                                  const Eigen::Vector3d& p_W) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_WG.translation() = p_W;
  return grasping::SolveIkFromSeeds(arm, world.X_WB.inverse() * X_WG, {world.q_start}, grasping::IkOptions(), nullptr);
}

TEST(PickTest, TheIndependentCheckSeesACollidingMotion) {
  const auto f = MakeFixture(4, 3);
  grasping::RobotModel arm = f->robot;
  arm.AttachGripper(f->db.artifact().gripper, 0.05);
  // From the start to the palm inside the first object.
  const grasping::PickWorld world = grasping::DefaultPickWorld(7);
  const grasping::IkResult ik =
      IkPointingDown(arm, world, f->scene->objects()[0].X_WO.translation() - Eigen::Vector3d(0, 0, 0.03));
  ASSERT_TRUE(ik);
  grasping::TimedPath down;
  down.segment = grasping::Segment::kOverBox;
  down.joints = {world.q_start, ik.q};
  const sim::MotionCheckResult check = sim::CheckMotion(*f->scene, -1, arm, world.X_WB, {down});
  EXPECT_TRUE(check.colliding);
  EXPECT_NE(check.contact.find("over_box"), std::string::npos) << check.contact;
}

// The rest of the cell is truth for the check too: a box from the world's
// obstacles on the way, or the other arm standing where this one moves.
TEST(PickTest, TheIndependentCheckSeesTheCellsObstaclesAndTheOtherArm) {
  const auto f = MakeFixture(4, 3);
  grasping::RobotModel arm = f->robot;
  arm.AttachGripper(f->db.artifact().gripper, 0.05);
  const grasping::PickWorld world = grasping::DefaultPickWorld(7);
  const Eigen::Vector3d over_W(0, 0, 0.45);  // over the box, clear of the pile
  const grasping::IkResult ik = IkPointingDown(arm, world, over_W);
  ASSERT_TRUE(ik);
  grasping::TimedPath over;
  over.segment = grasping::Segment::kOverBox;
  over.joints = {world.q_start, ik.q};
  ASSERT_FALSE(sim::CheckMotion(*f->scene, -1, arm, world.X_WB, {over}).colliding);
  sim::CellObstacles cell;
  primitives::OrientedBox post;
  post.X_WB.translation() = over_W + Eigen::Vector3d(0, 0, 0.1);  // where the wrist ends
  post.half_extents = Eigen::Vector3d(0.02, 0.02, 0.02);
  cell.boxes_W = {post};
  const sim::MotionCheckResult boxed = sim::CheckMotion(*f->scene, -1, arm, world.X_WB, {over}, 0.004, -1, &cell);
  EXPECT_TRUE(boxed.colliding);
  EXPECT_NE(boxed.contact.find("vs obstacle #0"), std::string::npos) << boxed.contact;
  cell.boxes_W.clear();
  cell.other_arm = &f->robot;
  cell.X_WB_other = world.X_WB;
  cell.q_other = world.q_start;
  const sim::MotionCheckResult armed = sim::CheckMotion(*f->scene, -1, arm, world.X_WB, {over}, 0.004, -1, &cell);
  EXPECT_TRUE(armed.colliding);
  EXPECT_NE(armed.contact.find("vs the other arm's"), std::string::npos) << armed.contact;
}

TEST(PickTest, TheIndependentCheckCannotBeSteppedOver) {
  // The gripper swept sideways across an object, from 12 cm on one side to
  // 12 cm on the other, at the height (found by bisection) where it only
  // just touches it on the way: a grazing contact between two free ends,
  // found by the reference (exact shapes, no inflation, 2 mm steps). The
  // default check (4 mm steps, shapes grown 2 mm) must find each one: a
  // contact lies within 2 mm of a tested state. The old check (1 cm steps,
  // exact shapes) is run beside it to show what it let through.
  const auto f = MakeFixture(4, 3);
  grasping::RobotModel arm = f->robot;
  arm.AttachGripper(f->db.artifact().gripper, 0.05);
  const grasping::PickWorld world = grasping::DefaultPickWorld(7);
  auto check = [&](const grasping::TimedPath& m, double step, double inflation) {
    return sim::CheckMotion(*f->scene, -1, arm, world.X_WB, {m}, step, inflation).colliding;
  };
  int grazing = 0, old_missed = 0;
  for (size_t object = 0; object < f->scene->objects().size(); ++object)
    for (const double yaw : {0.0, M_PI / 2}) {
      const Eigen::Vector3d p_W = f->scene->objects()[object].X_WO.translation();
      const Eigen::Vector3d side(0.12 * std::cos(yaw), 0.12 * std::sin(yaw), 0);
      // The sweep at height h above the object's origin; false without IK.
      auto sweep = [&](double h, grasping::TimedPath* m) {
        m->segment = grasping::Segment::kOverBox;
        m->joints.clear();
        for (const double sign : {-1.0, 1.0}) {
          const grasping::IkResult ik = IkPointingDown(arm, world, p_W + sign * side + Eigen::Vector3d(0, 0, h));
          if (!ik) return false;
          m->joints.push_back(ik.q);
        }
        return true;
      };
      auto ends_free = [&](const grasping::TimedPath& m) {
        for (const grasping::JointVector& q : m.joints) {
          grasping::TimedPath still = m;
          still.joints = {q};
          if (check(still, 0.002, 0.0)) return false;
        }
        return true;
      };
      grasping::TimedPath low, high;
      if (!sweep(0.0, &low) || !sweep(0.25, &high) || !check(low, 0.002, 0.0) || check(high, 0.002, 0.0)) continue;
      double touching = 0.0, free = 0.25;
      grasping::TimedPath graze = low;
      for (int i = 0; i < 12; ++i) {
        const double mid = 0.5 * (touching + free);
        grasping::TimedPath m;
        if (!sweep(mid, &m)) break;
        if (check(m, 0.002, 0.0)) {
          touching = mid;
          graze = m;
        } else {
          free = mid;
        }
      }
      if (touching == 0.0 || !ends_free(graze)) continue;
      ++grazing;
      EXPECT_TRUE(check(graze, 0.004, -1)) << "object " << object << ": the sweep touches, the check passed it";
      old_missed += !check(graze, 0.01, 0.0);
    }
  EXPECT_GE(grazing, 2);
  // These sweeps are fine enough to catch the old check (else the test
  // would not show anything).
  EXPECT_GE(old_missed, 1);
  std::printf("grazing sweeps: %d; the 1 cm / exact-shape check missed %d of them\n", grazing, old_missed);
}

// Objects put down on the table stay in the planning scene: each next pick
// is planned with them as obstacles and puts its object down beside them.
TEST(PickTest, ObjectsPutDownOnTheTableAreObstaclesOfTheNextPicks) {
  recognition::Database db;
  ASSERT_TRUE(recognition::Database::Load(kSource + "/databases/pipe_tee.graspdb", &db));
  grasping::RobotModel robot;
  std::string error;
  ASSERT_TRUE(grasping::RobotModel::LoadUrdf(kSource + "/models/robots/iiwa14_graspdb.urdf", {}, &robot, &error));
  sim::ClearRequest request;
  request.objects = {{"pipe_tee", 4}};
  request.runs = 1;
  request.seed = 4;
  request.catalog = kSource + "/models/objects/catalog.json";
  request.databases = {{"pipe_tee", &db}};
  request.robot = &robot;
  request.world = grasping::DefaultPickWorld(7);
  request.execute = sim::ExecuteMode::kTeleport;
  request.pick.max_seconds = 600;  // the picks, not the clock, decide (ASan is slow)
  struct Seen {
    size_t obstacles;
    Eigen::Vector3d place_W, put_down_W;
  };
  std::vector<Seen> picks;
  request.on_attempt = [&](const sim::ClearAttempt& a) {
    if (a.outcome != "removed (teleport)") return;
    grasping::RobotModel arm = robot;
    arm.AttachGripper(db.artifact().gripper, a.pick->grasp.opening);
    const Eigen::Vector3d tcp =
        (a.request->world.X_WB * arm.TcpPose(a.pick->segments.back().joints.back())).translation();
    picks.push_back({a.request->world.obstacles_W.size(), a.request->world.place_W, tcp});
  };
  const sim::ClearReport report = sim::ClearBoxes(request);
  ASSERT_GE(picks.size(), 3u) << "too few picks to see it: " << report.runs[0].stop_reason;
  for (size_t k = 0; k < picks.size(); ++k) {
    EXPECT_EQ(picks[k].obstacles, k) << "pick " << k << " knew of every object put down before it";
    // Down near its own place (the TCP is above it by the grasp), not on another.
    EXPECT_LT((picks[k].put_down_W - picks[k].place_W).head<2>().norm(), 0.15) << k;
    for (size_t j = 0; j < k; ++j)
      EXPECT_GE((picks[k].place_W - picks[j].place_W).head<2>().norm(), 0.119) << j << " and " << k;
  }
}

TEST(PickTest, NoFeasibleGraspIsAnOutcomeWithAReason) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest request = Request(*f);
  request.world.X_WB.translation() = Eigen::Vector3d(0, -3.0, 0);  // far out of reach
  const grasping::PickResult r = grasping::Pick(request);
  EXPECT_EQ(r.status, grasping::PickStatus::kNoFeasibleGrasp);
  EXPECT_FALSE(r.message.empty());

  // A place no turn of the held object reaches: an outcome too (it went on
  // with two empty paths and threw out of Pick).
  request = Request(*f);
  request.world.place_W = Eigen::Vector3d(1.6, 0.0, -0.01);
  request.options.max_seconds = 600;  // every candidate fails late; under ASan that is slow
  request.options.max_planned = 2;    // two candidates show it (each plans the approach and lift first)
  const grasping::PickResult unreachable = grasping::Pick(request);
  EXPECT_EQ(unreachable.status, grasping::PickStatus::kNoFeasibleGrasp);
  EXPECT_NE(unreachable.message.find("above the place"), std::string::npos) << unreachable.message;

  recognition::RecognitionResult none;
  request = Request(*f);
  request.recognition = &none;
  EXPECT_EQ(grasping::Pick(request).status, grasping::PickStatus::kNoObjects);
}

// A grasp backed off along its approach (its fingertips near the floor)
// still closes across a round primitive's widest line, with the contact at
// least pad_contact_margin up the pads: backed off past it, the fingertips
// pressed on a lying can above that line and squeezed it out of the jaws
// in physics. Single cans at the settled poses of the single-object
// experiment (seeds 7003, 7013, 7023: lying, one by a wall).
TEST(PickTest, ABackedOffSideGraspStillClosesAcrossTheCansWidestLine) {
  recognition::Database db;
  ASSERT_TRUE(recognition::Database::Load(kSource + "/databases/can.graspdb", &db));
  grasping::RobotModel robot;
  std::string error;
  ASSERT_TRUE(grasping::RobotModel::LoadUrdf(kSource + "/models/robots/iiwa14_graspdb.urdf", {}, &robot, &error));
  const grasping::PickOptions defaults;
  int fitted = 0;
  for (const uint64_t seed : {7003, 7013, 7023}) {
    sim::SceneRequest scene_request;
    scene_request.objects = {{"can", 1}};
    scene_request.seed = seed;
    scene_request.catalog = kSource + "/models/objects/catalog.json";
    const auto scene = sim::Scene::Create(scene_request);
    const recognition::ScanCloud cloud =
        sim::ToScanCloud(sim::RenderScan(*scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), seed));
    grasping::PickRequest request;
    request.databases = {&db};
    request.scan = &cloud;
    request.robot = &robot;
    request.world = grasping::DefaultPickWorld(7);
    request.options.max_seconds = 600;
    const grasping::PickResult r = grasping::Pick(request);
    ASSERT_EQ(r.recognition.objects.size(), 1u) << "seed " << seed;
    const Eigen::Isometry3d& X_WO = r.recognition.objects[0].X_WO;
    for (const grasping::GraspCandidate& c : r.all_candidates) {
      // Candidates the gripper was fitted to (past the height map).
      if (c.removed_by == grasping::PickStage::kFromBelow || c.removed_by == grasping::PickStage::kHeightMap) continue;
      const Grasp& g = db.artifact().grasps[c.grasp];
      if (g.kind != GraspKind::kCylinderSide) continue;
      const Primitive& p = db.artifact().primitives[g.primitive];
      const Eigen::Vector3d axis_point = X_WO * p.position, axis = X_WO.linear() * p.direction;
      const Eigen::Vector3d tcp = c.X_WG.translation(), x = c.X_WG.linear().col(0), z = c.X_WG.linear().col(2);
      // The line where a pad meets the side, at the TCP's place across the pad.
      const Eigen::Vector3d on_line = axis_point + ((tcp - axis_point).dot(x) / axis.dot(x)) * axis;
      EXPECT_GE((tcp - on_line).dot(z), defaults.pad_contact_margin - 1e-6)
          << "seed " << seed << ", grasp " << g.Key() << " backed off " << c.retreat << " m";
      ++fitted;
    }
  }
  EXPECT_GT(fitted, 10);
}

// The diagnosis names, for every candidate of an object with no feasible
// grasp, the stage that removed it and what its test met.
TEST(PickDiagnosisTest, EveryRemovedCandidateHasAStageAndItsCollisionsAContact) {
  const auto f = MakeFixture(3, 10);
  const sim::Scan scan = sim::RenderScan(*f->scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), 3);
  const recognition::ScanCloud cloud = sim::ToScanCloud(scan);
  const recognition::RecognitionResult all = sim::TrueRecognition(scan);
  grasping::PickRequest request = Request(*f);
  request.scan = &cloud;
  request.recognition = &all;
  grasping::BlockerTally tally;
  int infeasible = 0, height_map = 0, ik = 0;
  for (size_t o = 0; o < all.objects.size(); ++o) {
    request.only_object = o;
    const grasping::PickResult r = grasping::Pick(request);
    const grasping::PickDiagnosis d = grasping::DiagnosePick(request, r);
    if (r) {
      EXPECT_TRUE(d.objects.empty()) << "a feasible object is not diagnosed";
      continue;
    }
    ++infeasible;
    ASSERT_EQ(d.objects.size(), 1u);
    const grasping::ObjectDiagnosis& od = d.objects[0];
    EXPECT_EQ(od.object, o);
    EXPECT_GE(od.best, 0);
    size_t mine = 0;
    for (const grasping::GraspCandidate& c : r.all_candidates) mine += c.object == o;
    EXPECT_EQ(od.candidates.size(), mine) << "every candidate of the object is diagnosed";
    for (const grasping::CandidateDiagnosis& c : od.candidates) {
      const grasping::GraspCandidate& candidate = r.all_candidates[c.candidate];
      EXPECT_EQ(candidate.object, o);
      EXPECT_EQ(c.evaluated, bool(candidate.removed_by));
      if (!c.evaluated) continue;  // planning stopped at max_planned before it
      EXPECT_EQ(c.stage, *candidate.removed_by);
      ASSERT_FALSE(c.contacts.empty()) << grasping::StageLabel(c);
      if (c.stage == grasping::PickStage::kHeightMap) {
        ++height_map;
        for (const grasping::BlockerContact& b : c.contacts) {
          EXPECT_EQ(b.body.rfind("gripper_", 0), 0u) << "only the gripper is tested at this stage: " << b.body;
          EXPECT_NE(b.blocker, grasping::Blocker::kNoIk);
          EXPECT_NE(b.blocker, grasping::Blocker::kSelf);
        }
      }
      if (c.stage == grasping::PickStage::kIk) ++ik;
    }
    tally.Add(d);
  }
  EXPECT_GT(infeasible, 0) << "seed 3's pile has objects without a feasible grasp";
  EXPECT_GT(height_map, 0);
  EXPECT_EQ(tally.models.at("all").objects, infeasible);
  EXPECT_NE(tally.Markdown().find("height map and box"), std::string::npos) << tally.Markdown();
}

// Issue 14, item 3: scan points no recognised object explains occupy the
// unseen space behind them, as deep as a neighbour's shadow
// (PickOptions::unexplained_to_floor = false), not their columns to the
// floor. The highest tee of a settled pile of ten is taken out of the
// recognition, its points then unexplained, and every other tee picked
// alone: no grasp whose gripper truly meets the tee taken out (exact, at
// the grasp and backed off as far as a pick may back off) is kept, and
// the first plans near it pass the independent check against the true scene. What
// the bands keep that the columns do not: HeightMapTest.APointWithABottomOccupiesOnlyItsBand.
TEST(PickTest, AGraspThatMeetsAnUnrecognisedObjectIsRejectedByItsPoints) {
  const auto f = MakeFixture(3, 10);
  const sim::Scan scan = sim::RenderScan(*f->scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), 3);
  const recognition::ScanCloud cloud = sim::ToScanCloud(scan);
  const recognition::RecognitionResult all = sim::TrueRecognition(scan);
  size_t n = 0;  // the highest
  for (size_t i = 0; i < all.objects.size(); ++i)
    if (all.objects[i].X_WO.translation().z() > all.objects[n].X_WO.translation().z()) n = i;
  recognition::RecognitionResult without = all;
  without.objects.erase(without.objects.begin() + long(n));
  grasping::PickRequest request = Request(*f);
  request.scan = &cloud;
  request.recognition = &without;
  request.options.max_planned = 3;  // the candidates' stage 2 is what is tested; a plan or two is enough
  const Gripper& gripper = f->db.artifact().gripper;
  std::map<double, std::unique_ptr<grasping::RobotModel>> arms;  // by opening
  auto meets_the_tee = [&](double opening, const Eigen::Isometry3d& X_WG) {
    std::unique_ptr<grasping::RobotModel>& arm = arms[opening];
    if (!arm) arm = std::make_unique<grasping::RobotModel>(f->robot), arm->AttachGripper(gripper, opening);
    grasping::CollisionWorld tee(arm.get(), request.world.X_WB, nullptr, {}, 0.0);
    tee.AddNeighbour(f->db.artifact().distance_grid, all.objects[n].X_WO);
    return tee.GripperCollides(X_WG, false);
  };
  // Its points, as the map of another tee's pick takes them: a band from
  // each point down, as deep as the shadows, or (unexplained_to_floor) a
  // column to the floor.
  {
    std::vector<Eigen::Vector3f> points_W;
    grasping::WorldPoints(cloud, &points_W);
    const grasping::PlacedGrid tee = grasping::PlacedGrid::At(f->db.artifact().distance_grid, all.objects[n].X_WO);
    for (const bool to_floor : {false, true}) {
      request.options.unexplained_to_floor = to_floor;
      grasping::PickWorkspace ws;
      const grasping::TargetScene scene = grasping::BuildTargetScene(points_W, request, 0, request.world, &ws);
      int on_the_tee = 0;
      for (size_t i = 0; i < points_W.size(); ++i) {
        if (!points_W[i].allFinite() || ws.own[i] || ws.neighbour[i] ||
            std::abs(grasping::DistanceLowerBound(tee, points_W[i].cast<double>())) > 0.003)
          continue;
        ++on_the_tee;
        if (to_floor)
          EXPECT_EQ(ws.bottoms_W[i], grasping::HeightMap::kFree);
        else
          EXPECT_NEAR(ws.bottoms_W[i], points_W[i].z() - scene.shadow_depth, 1e-6);
      }
      EXPECT_GT(on_the_tee, 50);
    }
    request.options.unexplained_to_floor = false;
  }
  int true_hits = 0, planned = 0;
  for (size_t o = 0; o < without.objects.size(); ++o) {
    request.only_object = o;
    const grasping::PickResult r = grasping::Pick(request);
    for (size_t k = 0; k < r.all_candidates.size(); ++k) {
      const grasping::GraspCandidate& c = r.all_candidates[k];
      Eigen::Isometry3d backed_off = c.X_WG;
      backed_off.translation() -= request.options.max_grasp_retreat * c.X_WG.linear().col(2);
      const double approach = gripper.ApproachOpening(c.width);
      const bool near = (c.X_WG.translation() - all.objects[n].X_WO.translation()).norm() < 0.25;  // gripper + tee
      if (c.removed_by == grasping::PickStage::kFromBelow || !near || !meets_the_tee(approach, c.X_WG) ||
          !meets_the_tee(approach, backed_off))
        continue;
      ++true_hits;
      EXPECT_EQ(c.removed_by, grasping::PickStage::kHeightMap) << "object " << o << ": candidate " << k << " meets the tee";
    }
    // The first two plans whose grasp lies near the tee taken out (the
    // independent check takes seconds a plan).
    if (!r || planned >= 2 || (r.grasp.X_WG.translation() - all.objects[n].X_WO.translation()).norm() > 0.25) continue;
    ++planned;
    grasping::RobotModel arm = f->robot;
    arm.AttachGripper(gripper, r.grasp.opening);
    const int target = int(o < n ? o : o + 1);  // the truth is in scene order
    const sim::MotionCheckResult check = sim::CheckMotion(*f->scene, target, arm, request.world.X_WB, r.segments);
    EXPECT_FALSE(check.colliding) << "object " << o << ": " << check.contact;
  }
  EXPECT_GT(true_hits, 0) << "no candidate meets the tee taken out: the test tests nothing";
  EXPECT_GT(planned, 0);
}

// What raised a height-map cell is told apart by the recognition: the same
// candidate blocked by a recognised neighbour is blocked by unexplained
// points once that neighbour is not recognised.
TEST(PickDiagnosisTest, ANeighbourNotRecognisedBecomesUnexplainedPoints) {
  const auto f = MakeFixture(3, 10);
  const sim::Scan scan = sim::RenderScan(*f->scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), 3);
  const recognition::ScanCloud cloud = sim::ToScanCloud(scan);
  const recognition::RecognitionResult all = sim::TrueRecognition(scan);
  grasping::PickRequest request = Request(*f);
  request.scan = &cloud;
  request.recognition = &all;
  // Neighbours as map columns: with exact neighbours a neighbour's points
  // are not the map's, and taking it out of the recognition changes the map.
  request.options.exact_neighbours = false;
  bool found = false;
  for (size_t o = 0; o < all.objects.size() && !found; ++o) {
    request.only_object = o;
    const grasping::PickResult r = grasping::Pick(request);
    if (r) continue;
    const grasping::PickDiagnosis d = grasping::DiagnosePick(request, r);
    ASSERT_EQ(d.objects.size(), 1u);
    // The candidates (by their place among the object's) a neighbour blocks.
    std::vector<size_t> by_neighbour;
    for (size_t k = 0; k < d.objects[0].candidates.size(); ++k)
      for (const grasping::BlockerContact& b : d.objects[0].candidates[k].contacts)
        if (b.blocker == grasping::Blocker::kNeighbour) by_neighbour.push_back(k);
    if (by_neighbour.empty()) continue;
    found = true;
    // The same object alone in the recognition: its candidates are the same
    // (placed in the same order), and no neighbour is known any more.
    recognition::RecognitionResult alone;
    alone.objects = {all.objects[o]};
    grasping::PickRequest lone = request;
    lone.recognition = &alone;
    lone.only_object.reset();
    const grasping::PickResult r2 = grasping::Pick(lone);
    ASSERT_FALSE(r2) << "the map is the same, so no grasp is feasible either";
    const grasping::PickDiagnosis d2 = grasping::DiagnosePick(lone, r2);
    ASSERT_EQ(d2.objects.size(), 1u);
    ASSERT_EQ(d2.objects[0].candidates.size(), d.objects[0].candidates.size());
    for (const grasping::CandidateDiagnosis& c : d2.objects[0].candidates)
      for (const grasping::BlockerContact& b : c.contacts) EXPECT_NE(b.blocker, grasping::Blocker::kNeighbour);
    for (size_t k : by_neighbour) {
      const auto& contacts = d2.objects[0].candidates[k].contacts;
      EXPECT_TRUE(
          std::any_of(contacts.begin(), contacts.end(),
                      [](const grasping::BlockerContact& b) { return b.blocker == grasping::Blocker::kUnexplained; }))
          << "candidate " << k;
    }
  }
  EXPECT_TRUE(found) << "no object of the pile is blocked by a neighbour";
}

// Exact neighbours (issue 14): a recognised neighbour is its artifact's
// shape, not a column of its points down to the floor, so the gripper may
// go under it where the space is known to be its; a gripper in it is
// rejected either way.
TEST(PickDiagnosisTest, TheExactNeighbourKeepsAGraspUnderItAndRejectsOneInIt) {
  recognition::Database db;
  ASSERT_TRUE(recognition::Database::Load(kSource + "/databases/pipe_tee.graspdb", &db));
  const schema::ArtifactView& model = db.artifact();
  // The target on the floor; a neighbour 25 cm above it (resting on
  // something out of the map), seen from above.
  recognition::RecognitionResult recognition;
  recognition::RecognizedObject target, neighbour;
  target.model = neighbour.model = db.name();
  target.X_WO = Eigen::Translation3d(0.0, 0.0, 0.03) * Eigen::Isometry3d::Identity();
  neighbour.X_WO = Eigen::Translation3d(0.0, 0.0, 0.25) * Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3f> points_W;
  for (recognition::RecognizedObject* o : {&target, &neighbour})
    for (size_t i = 0; i < model.surface.size(); ++i)
      if (model.surface[i].normal.z() > 0.3f) {
        if (o == &target) o->support.push_back(int(points_W.size()));
        points_W.push_back((o->X_WO * model.surface[i].position.cast<double>()).cast<float>());
      }
  // The box's floor, seen wherever the objects do not hide it.
  for (double x = -0.3; x <= 0.3; x += 0.003)
    for (double y = -0.2; y <= 0.2; y += 0.003) {
      // Hidden where the target's middle (its axis' height) is above it.
      const Eigen::Vector3d p_O = target.X_WO.inverse() * Eigen::Vector3d(x, y, target.X_WO.translation().z());
      if (model.distance_grid.SignedDistance(p_O) > 0.0) points_W.emplace_back(float(x), float(y), 0.0f);
    }
  recognition.objects = {target, neighbour};
  grasping::RobotModel robot;
  std::string error;
  ASSERT_TRUE(grasping::RobotModel::LoadUrdf(kSource + "/models/robots/iiwa14_graspdb.urdf", {}, &robot, &error));
  robot.AttachGripper(model.gripper, model.gripper.max_opening);
  recognition::ScanCloud cloud;
  grasping::PickRequest request;
  request.databases = {&db};
  request.recognition = &recognition;
  request.scan = &cloud;
  request.robot = &robot;
  request.world = grasping::DefaultPickWorld(7);
  // The gripper approaching sideways at the target's height, under the
  // neighbour; and the same gripper raised into the neighbour.
  Eigen::Isometry3d X_WUnder = Eigen::Isometry3d::Identity();
  X_WUnder.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // approach +x
  X_WUnder.translation() = Eigen::Vector3d(0.0, 0.0, 0.07);
  const Eigen::Isometry3d X_WInside = Eigen::Translation3d(0, 0, 0.19) * X_WUnder;
  for (const bool exact : {false, true}) {
    request.options.exact_neighbours = exact;
    grasping::PickWorkspace workspace;
    const grasping::TargetScene scene = grasping::BuildTargetScene(points_W, request, 0, request.world, &workspace);
    const grasping::CollisionWorld check = scene.World(&robot, request.world, request.options.collision_margin);
    EXPECT_EQ(check.GripperCollides(X_WUnder, false), !exact)
        << (exact ? "the exact neighbour leaves the space under it free"
                  : "the neighbour's column reaches down to the floor");
    EXPECT_TRUE(check.GripperCollides(X_WInside, false))
        << "in the neighbour: rejected " << (exact ? "exactly" : "by the map");
    if (exact) {
      EXPECT_EQ(scene.neighbours.size(), 1u);
      EXPECT_GT(scene.shadow_depth, 0.01);
    }
  }
}

TEST(PickTest, BadRequestsAreRejected) {
  const auto f = MakeFixture(4, 1);
  grasping::PickRequest request = Request(*f);
  recognition::ScanCloud no_viewpoint = f->cloud;
  no_viewpoint.has_viewpoint = false;
  request.scan = &no_viewpoint;
  grasping::PickResult r = grasping::Pick(request);
  EXPECT_EQ(r.status, grasping::PickStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("VIEWPOINT"), std::string::npos) << r.message;
  request = Request(*f);
  request.world.q_start = grasping::JointVector::Constant(7, 10.0);
  EXPECT_EQ(grasping::Pick(request).status, grasping::PickStatus::kInvalidRequest);
  request = Request(*f);
  request.options.height_map.cells = 7;
  EXPECT_EQ(grasping::Pick(request).status, grasping::PickStatus::kInvalidRequest);
  request = Request(*f);
  request.robot = nullptr;
  EXPECT_EQ(grasping::Pick(request).status, grasping::PickStatus::kInvalidRequest);
}

// The default world in millimetres, without a units key: it was read as a
// box 600 m wide with the arm 620 m away ("no scan point lies in the
// workspace" or no feasible grasp, exit 0 or 1).
TEST(PickWorldTest, AWorldInMillimetresIsRefusedNamingTheKey) {
  grasping::PickWorld w;
  std::string error;
  const char* cases[][2] = {
      {R"({"format": "graspdb.world/1.0", "box": {"inner_size": [600, 400], "wall_height": 200}})",
       "box.inner_size[0] = 600 m is outside [0.05, 5] m: world files are in metres (is this one in millimetres?)"},
      {R"({"format": "graspdb.world/1.0", "robot_base": {"xyz": [0, -620, 0]}})", "robot_base.xyz[1] = -620 m"},
      {R"({"format": "graspdb.world/1.0", "place": {"xyz": [500, -350, -10]}})", "place.xyz[0] = 500 m"},
      {R"({"format": "graspdb.world/1.0", "over_box_height": 450})", "over_box_height = 450 m"},
      {R"({"format": "graspdb.world/1.0", "box": {"wall_thickness": 10}})", "box.wall_thickness = 10 m"},
  };
  for (const auto& c : cases) {
    error.clear();
    EXPECT_FALSE(io::ParsePickWorld(c[0], 7, &w, &error)) << c[0];
    EXPECT_NE(error.find(c[1]), std::string::npos) << error;
  }
  // The shipped worlds, in metres, still read.
  for (const char* name : {"box_side.json", "two_arms.json"})
    EXPECT_TRUE(io::ReadPickWorld(kSource + "/models/worlds/" + name, 7, &w, &error)) << error;
}

TEST(PickWorldTest, ParsesWorldFilesAndRejectsBadOnes) {
  grasping::PickWorld w;
  std::string error;
  ASSERT_TRUE(io::ParsePickWorld(
      R"({"format": "graspdb-world/1", "robot_base": {"xyz": [0.1, -0.7, 0.05]}, "q_start": [0,0,0,-1,0,1,0]})", 7, &w,
      &error))
      << error;
  EXPECT_DOUBLE_EQ(w.X_WB.translation().y(), -0.7);
  EXPECT_DOUBLE_EQ(w.q_start[3], -1.0);
  EXPECT_FALSE(io::ParsePickWorld(R"({"format": "graspdb-world/2"})", 7, &w, &error));
  EXPECT_FALSE(io::ParsePickWorld(R"({"format": "graspdb-world/1", "q_start": [0, 0]})", 7, &w, &error));
  EXPECT_NE(error.find("7 joint values"), std::string::npos) << error;
  EXPECT_FALSE(io::ParsePickWorld(R"({"format": "graspdb-world/1", "units": "mm"})", 7, &w, &error));
  EXPECT_FALSE(io::ParsePickWorld(R"({"format": "graspdb-world/1", "robot": 1})", 7, &w, &error));
  EXPECT_NE(error.find("unknown key"), std::string::npos) << error;
  EXPECT_FALSE(io::ParsePickWorld("{not json", 7, &w, &error));
  // A place and a second arm.
  ASSERT_TRUE(io::ParsePickWorld(
      R"({"format": "graspdb-world/1", "place": {"xyz": [-0.5, 0.3, -0.01]},
          "second_arm": {"robot_base": {"xyz": [0, 0.62, 0], "rpy": [0, 0, -1.5707963]}, "q_start": [0,0,0,-1,0,1,0]}})",
      7, &w, &error))
      << error;
  EXPECT_DOUBLE_EQ(w.place_W.x(), -0.5);
  ASSERT_TRUE(w.second_arm);
  EXPECT_DOUBLE_EQ(w.second_arm->X_WB.translation().y(), 0.62);
  EXPECT_FALSE(w.second_arm->place_W);
  // The shipped two-arm world: the second arm puts down on its own side.
  std::ifstream two(kSource + "/models/worlds/two_arms.json");
  ASSERT_TRUE(io::ParsePickWorld(std::string((std::istreambuf_iterator<char>(two)), std::istreambuf_iterator<char>()),
                                 7, &w, &error))
      << error;
  ASSERT_TRUE(w.second_arm && w.second_arm->place_W);
  EXPECT_DOUBLE_EQ(w.second_arm->place_W->y(), 0.35);
  EXPECT_FALSE(io::ParsePickWorld(R"({"format": "graspdb-world/1", "second_arm": {"q_start": [0,0,0,0,0,0,0]}})", 7, &w,
                                  &error));
  EXPECT_NE(error.find("robot_base"), std::string::npos) << error;
  // A place inside the box is refused when the world is checked.
  grasping::RobotModel robot;
  ASSERT_TRUE(grasping::RobotModel::LoadUrdf(kSource + "/models/robots/iiwa14_graspdb.urdf", {}, &robot, &error));
  grasping::PickWorld inside = grasping::DefaultPickWorld(7);
  inside.place_W = Eigen::Vector3d(0.1, 0.0, 0.0);
  EXPECT_FALSE(inside.IsValid(robot, &error));
  EXPECT_NE(error.find("outside the box"), std::string::npos) << error;
  // The shipped world file is the default world.
  std::ifstream in(kSource + "/models/worlds/box_side.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(io::ParsePickWorld(text, 7, &w, &error)) << error;
  const grasping::PickWorld d = grasping::DefaultPickWorld(7);
  EXPECT_TRUE(w.place_W.isApprox(d.place_W));
  EXPECT_FALSE(w.second_arm);
  EXPECT_TRUE(w.X_WB.isApprox(d.X_WB, 1e-12));
  EXPECT_TRUE(w.q_start.isApprox(d.q_start));
  EXPECT_DOUBLE_EQ(w.over_box_height, d.over_box_height);
}

// A world file's obstacles (since 1.1) are in the planning scene: a lid over
// the box leaves no feasible grasp, the same world without it a pick.
TEST(PickWorldTest, AWorldFilesObstaclesAreInThePlanningScene) {
  const auto f = MakeFixture(4, 3);
  grasping::PickRequest request = Request(*f);
  std::string error;
  ASSERT_TRUE(io::ParsePickWorld(R"({"format": "graspdb.world/1.1", "obstacles": [
      {"comment": "a lid", "xyz": [0, 0, 0.25], "rpy": [0, 0, 0.1], "size": [0.8, 0.6, 0.01]}]})",
                                 7, &request.world, &error))
      << error;
  request.options.max_seconds = 600;  // every candidate fails; under ASan that takes longer than the default
  ASSERT_EQ(request.world.obstacles_W.size(), 1u);
  EXPECT_TRUE(request.world.obstacles_W[0].half_extents.isApprox(Eigen::Vector3d(0.4, 0.3, 0.005)));
  EXPECT_NEAR(request.world.obstacles_W[0].X_WB.translation().z(), 0.25, 1e-12);
  EXPECT_EQ(grasping::Pick(request).status, grasping::PickStatus::kNoFeasibleGrasp);
  request.world.obstacles_W.clear();
  EXPECT_EQ(grasping::Pick(request).status, grasping::PickStatus::kOk);
}

}  // namespace
}  // namespace graspdb
