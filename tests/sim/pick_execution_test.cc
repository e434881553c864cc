// Picks executed in physics: the gripper body closes on the object with a
// force limit, lifts and carries it out; the truth judges the result.
#include "graspdb/sim/pick_execution.h"

#include <gtest/gtest.h>

#include "graspdb/grasping/pick.h"

namespace graspdb {
namespace {

const std::string kSource = GRASPDB_SOURCE_DIR;

struct PhysicalPick {
  recognition::Database db;
  grasping::RobotModel robot;  // with the gripper at the pick's approach opening
  std::unique_ptr<sim::Scene> scene;
  grasping::PickResult pick;
  int target = -1;
};

// A pile of pipe tees with a physical gripper of `finger_force` (on the
// simulated arm with `simulate_arm`), and the runtime's pick of it
// (recognised on a rendered scan).
std::unique_ptr<PhysicalPick> Plan(uint64_t seed, int count, double finger_force, bool simulate_arm = false) {
  auto p = std::make_unique<PhysicalPick>();
  EXPECT_TRUE(recognition::Database::Load(kSource + "/databases/pipe_tee.graspdb", &p->db));
  std::string error;
  EXPECT_TRUE(grasping::RobotModel::LoadUrdf(kSource + "/models/robots/iiwa14_graspdb.urdf", {}, &p->robot, &error));
  sim::SceneRequest r;
  r.objects = {{"pipe_tee", count}};
  r.seed = seed;
  r.catalog = kSource + "/models/objects/catalog.json";
  r.gripper = p->db.artifact().gripper;
  r.finger_force = finger_force;
  const grasping::PickWorld world = grasping::DefaultPickWorld(7);
  if (simulate_arm) r.arm = sim::SceneRequest::Arm{&p->robot, world.X_WB, world.q_start};
  p->scene = sim::Scene::Create(r);
  const recognition::ScanCloud cloud =
      sim::ToScanCloud(sim::RenderScan(*p->scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), seed));
  grasping::PickRequest request;
  request.databases = {&p->db};
  request.scan = &cloud;
  request.robot = &p->robot;
  request.world = grasping::DefaultPickWorld(7);
  p->pick = grasping::Pick(request);
  EXPECT_TRUE(p->pick) << p->pick.message;
  if (!p->pick) return p;
  const Gripper& gripper = p->db.artifact().gripper;
  p->robot.AttachGripper(gripper, p->pick.grasp.opening);
  const Eigen::Isometry3d& X_WO = p->pick.recognition.objects[size_t(p->pick.object)].X_WO;
  for (size_t i = 0; i < p->scene->objects().size(); ++i)
    if ((p->scene->objects()[i].X_WO.translation() - X_WO.translation()).norm() < 0.02) p->target = int(i);
  EXPECT_GE(p->target, 0);
  return p;
}

TEST(PickExecutionTest, ThePlannedGraspLiftsHoldsAndCarriesTheObjectOut) {
  const auto p = Plan(4, 3, 40.0);
  ASSERT_GE(p->target, 0);
  const Eigen::Isometry3d X_WB = grasping::DefaultPickWorld(7).X_WB;
  const sim::ExecutionResult r = sim::ExecutePick(p->scene.get(), p->target, p->robot, X_WB, p->pick);
  EXPECT_TRUE(r) << r.message;
  EXPECT_GE(r.lifted, 0.10 - 1e-3);
  EXPECT_GE(r.held_s, 2.0 - 0.01);
  EXPECT_TRUE(r.carried_out);
  EXPECT_TRUE(r.arm_contact.empty()) << r.arm_contact;
  // Only the target left the box.
  EXPECT_FALSE(p->scene->objects()[size_t(p->target)].present);
  int present = 0;
  for (const sim::SceneObject& o : p->scene->objects()) present += o.present;
  EXPECT_EQ(present, 2);
  EXPECT_EQ(r.removed, std::vector<size_t>{size_t(p->target)});
  // The jaws reported the hold when the lift started, and never its loss.
  EXPECT_TRUE(r.hold_confirmed);
  EXPECT_LT(r.drop_reported_s, 0) << r.drop_reported_in;
}

// The jaws close where the object was, but it is gone (taken out of the
// scene after planning): they close to their command and report no hold.
// Confirming, the gripper opens and backs out along the approach without
// lifting; not confirming (as before issue 14), it lifts nothing.
TEST(PickExecutionTest, JawsThatCloseOnNothingAreNotConfirmedAndBackOut) {
  for (const bool confirm : {true, false}) {
    const auto p = Plan(4, 3, 40.0);
    ASSERT_GE(p->target, 0);
    // Nothing may slide in where it lay: every pipe near it goes too, and
    // the execution is judged on one far from it.
    const Eigen::Vector3d where = p->scene->objects()[size_t(p->target)].X_WO.translation();
    int other = -1;
    for (size_t i = 0; i < p->scene->objects().size(); ++i) {
      if ((p->scene->objects()[i].X_WO.translation() - where).norm() < 0.15)
        p->scene->Remove(i);
      else
        other = int(i);
    }
    ASSERT_GE(other, 0) << "every pipe lies near the target";
    p->scene->Settle();
    sim::ExecutionOptions options;
    options.confirm_hold = confirm;
    const sim::ExecutionResult r =
        sim::ExecutePick(p->scene.get(), other, p->robot, grasping::DefaultPickWorld(7).X_WB, p->pick, options);
    EXPECT_FALSE(r.hold_confirmed) << confirm;
    EXPECT_EQ(r.status, confirm ? sim::ExecutionStatus::kNotConfirmed : sim::ExecutionStatus::kNotLifted)
        << r.message;
    EXPECT_TRUE(r.arm_contact.empty()) << r.arm_contact;
    // Backing out takes the approach's time, not the lift's, hold's and carry's.
    const double release = p->pick.gripper.back().t;
    if (confirm) {
      EXPECT_LT(r.simulated_s, release) << r.message;
    }
  }
}

TEST(PickExecutionTest, FingersTooWeakToHoldTheObjectFailTheGrasp) {
  // The same plan, but the fingers press with 0.2 N: friction cannot carry
  // the pipe's weight, so it stays behind (and in the box).
  const auto p = Plan(4, 3, 0.2);
  ASSERT_GE(p->target, 0);
  const Eigen::Isometry3d X_WB = grasping::DefaultPickWorld(7).X_WB;
  const sim::ExecutionResult r = sim::ExecutePick(p->scene.get(), p->target, p->robot, X_WB, p->pick);
  EXPECT_FALSE(r);
  EXPECT_LT(r.lifted, 0.10);
  EXPECT_FALSE(r.carried_out);
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(p->scene->objects()[size_t(p->target)].present);
  // The jaws stopped on the pipe (a hold), and reported it slipping out.
  EXPECT_TRUE(r.hold_confirmed);
  EXPECT_GE(r.drop_reported_s, p->pick.segments[0].start) << r.message;
  EXPECT_FALSE(r.drop_reported_in.empty());
}

// The arm in physics (issue 16, item 6): its joints' servos follow the
// plan, the gripper rides on the flange, and the pick is judged as before.
TEST(SimulatedArmTest, TheArmFollowsThePlanAndItsGripperCarriesTheObjectOut) {
  const auto p = Plan(4, 3, 40.0, /*simulate_arm=*/true);
  ASSERT_GE(p->target, 0);
  ASSERT_TRUE(p->scene->has_arm());
  // The gripper is where the arm's joints put it, not a body of its own.
  EXPECT_THROW(p->scene->MoveGripper(Eigen::Isometry3d::Identity()), sim::SimError);
  const grasping::PickWorld world = grasping::DefaultPickWorld(7);
  const sim::ExecutionResult r = sim::ExecutePick(p->scene.get(), p->target, p->robot, world.X_WB, p->pick);
  EXPECT_TRUE(r) << r.message;
  EXPECT_TRUE(r.arm_simulated);
  EXPECT_TRUE(r.carried_out);
  EXPECT_TRUE(r.arm_contact.empty()) << r.arm_contact;
  // Followed within 2 mm at the TCP all along (what a pad's contact
  // tolerates), without a joint torque at its limit.
  EXPECT_GT(r.tracking_tcp_max, 0.0);
  EXPECT_LT(r.tracking_tcp_max, 0.002);
  EXPECT_LE(r.tracking_tcp_rms, r.tracking_tcp_max);
  EXPECT_LT(r.arm_torque_share, 1.0);
  EXPECT_GT(r.arm_torque_share, 0.01);  // it carries its own weight
  // Parked: back at its start, at rest.
  EXPECT_LT((p->scene->ArmJoints() - world.q_start).cwiseAbs().maxCoeff(), 1e-9);
}

// A link driven into the box is a contact in physics, named, and an arm
// standing still holds its joints against gravity.
TEST(SimulatedArmTest, ALinkDrivenIntoTheBoxIsAContactAndAnArmAtRestHoldsItsJoints) {
  grasping::RobotModel robot;
  std::string error;
  ASSERT_TRUE(grasping::RobotModel::LoadUrdf(kSource + "/models/robots/iiwa14_graspdb.urdf", {}, &robot, &error));
  recognition::Database db;
  ASSERT_TRUE(recognition::Database::Load(kSource + "/databases/pipe_tee.graspdb", &db));
  const grasping::PickWorld world = grasping::DefaultPickWorld(7);
  sim::SceneRequest r;
  r.objects = {{"pipe_tee", 1}};
  r.catalog = kSource + "/models/objects/catalog.json";
  r.gripper = db.artifact().gripper;
  r.arm = sim::SceneRequest::Arm{&robot, world.X_WB, world.q_start};
  const auto scene = sim::Scene::Create(r);
  scene->TakeArmTorqueShare();
  scene->Step(1.0);  // held where it was put, commanded to stay
  EXPECT_LT((scene->ArmJoints() - world.q_start).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(scene->ArmLinkContact(), "");
  EXPECT_GT(scene->TakeArmTorqueShare(), 0.01);
  // The shoulder (joint 2) leaning the arm over the box at 0.5 rad/s: some
  // link meets the box, the table or the tee before it reaches its limit.
  grasping::JointVector q = world.q_start, qd = grasping::JointVector::Zero(robot.dof());
  const Eigen::Vector3d base_to_box = world.X_WB.inverse() * Eigen::Vector3d::Zero();
  const double toward = std::atan2(base_to_box.y(), base_to_box.x());
  q[0] = toward;
  scene->PutArm(q);
  std::string contact;
  for (double t = 0; t < 6.0 && contact.empty(); t += scene->timestep()) {
    qd.setZero();
    qd[1] = 0.5;
    q += qd * scene->timestep();
    if (!robot.WithinLimits(q)) break;
    scene->CommandArm(q, qd, grasping::JointVector::Zero(robot.dof()));
    scene->Step(scene->timestep());
    contact = scene->ArmLinkContact();
  }
  EXPECT_NE(contact.find("link_"), std::string::npos) << contact;
  EXPECT_TRUE(contact.find("box") != std::string::npos || contact.find("table") != std::string::npos ||
              contact.find("object") != std::string::npos)
      << contact;
}

// An arm without masses or effort limits cannot be simulated: refused,
// naming the joint.
TEST(SimulatedArmTest, AnArmWithoutInertialsIsRefusedNamingTheJoint) {
  const std::string urdf =
      "<robot name=\"bare\"><link name=\"base\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry>"
      "</collision></link><joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>"
      "<origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" "
      "effort=\"10\"/></joint><link name=\"l1\"><collision><geometry><cylinder radius=\"0.03\" length=\"0.2\"/>"
      "</geometry></collision></link></robot>";
  grasping::RobotModel robot;
  std::string error;
  ASSERT_TRUE(grasping::RobotModel::ParseUrdf(urdf, {}, &robot, &error)) << error;
  recognition::Database db;
  ASSERT_TRUE(recognition::Database::Load(kSource + "/databases/pipe_tee.graspdb", &db));
  sim::SceneRequest r;
  r.objects = {{"pipe_tee", 1}};
  r.catalog = kSource + "/models/objects/catalog.json";
  r.gripper = db.artifact().gripper;
  grasping::JointVector q0 = grasping::JointVector::Zero(1);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.8, 0, 0);
  r.arm = sim::SceneRequest::Arm{&robot, X_WB, q0};
  try {
    sim::Scene::Create(r);
    ADD_FAILURE() << "an arm without masses was simulated";
  } catch (const sim::SimError& e) {
    EXPECT_NE(std::string(e.what()).find("'j1'"), std::string::npos) << e.what();
  }
  r.arm->q_start = grasping::JointVector::Constant(1, 2.0);  // outside its limits
  EXPECT_THROW(sim::Scene::Create(r), sim::SimError);
}

TEST(PickExecutionTest, APlanWithoutLiftOrGripperCommandsIsRefused) {
  const auto p = Plan(4, 1, 40.0);
  ASSERT_GE(p->target, 0);
  grasping::PickResult partial = p->pick;
  partial.segments.resize(3);  // no lift, no retreat
  EXPECT_THROW(sim::ExecutePick(p->scene.get(), p->target, p->robot, grasping::DefaultPickWorld(7).X_WB, partial),
               sim::SimError);
  partial = p->pick;
  partial.gripper.clear();
  EXPECT_THROW(sim::ExecutePick(p->scene.get(), p->target, p->robot, grasping::DefaultPickWorld(7).X_WB, partial),
               sim::SimError);
  // A scene without a gripper cannot execute anything.
  sim::SceneRequest r;
  r.objects = {{"pipe_tee", 1}};
  r.catalog = kSource + "/models/objects/catalog.json";
  const auto bare = sim::Scene::Create(r);
  EXPECT_THROW(sim::ExecutePick(bare.get(), 0, p->robot, grasping::DefaultPickWorld(7).X_WB, p->pick), sim::SimError);
}

}  // namespace
}  // namespace graspdb
