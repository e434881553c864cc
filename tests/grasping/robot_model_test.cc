// The robot model (urdfdom), forward kinematics, the Jacobian and IK.
#include "graspdb/grasping/robot_model.h"
#include "graspdb/grasping/collision_world.h"
#include "graspdb/grasping/inverse_kinematics.h"
#include "graspdb/grasping/pick.h"
#include "graspdb/grasping/robot_collision_file.h"

#include <chrono>
#include <fstream>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "shipped_arm.h"

namespace graspdb::grasping {
namespace {

const std::string& kOwnArm = testing::kShippedArm;

RobotModel Load(const std::string& path) { return testing::LoadArm(path); }

JointVector RandomWithin(const RobotModel& robot, std::mt19937* rng, double shrink = 1.0) {
  JointVector q(robot.dof());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < robot.dof(); ++k) {
    const double mid = 0.5 * (robot.lower()[k] + robot.upper()[k]), half = 0.5 * (robot.upper()[k] - robot.lower()[k]);
    q[k] = mid + shrink * half * (2 * u(*rng) - 1);
  }
  return q;
}

TEST(RobotModelTest, OwnArmHasTheIiwa14sKinematicsAndLimits) {
  const RobotModel robot = Load(kOwnArm);
  ASSERT_EQ(robot.dof(), 7);
  EXPECT_TRUE(robot.warnings().empty());
  // Straight up at q = 0: 0.36 + 0.42 + 0.40 + 0.126 m to the flange.
  EXPECT_NEAR(robot.FlangePose(JointVector::Zero(7)).translation().z(), 1.306, 1e-9);
  const double deg = M_PI / 180;
  const double limits[7] = {170, 120, 170, 120, 170, 120, 175};
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(robot.upper()[k], limits[k] * deg, 1e-5);
    EXPECT_NEAR(robot.lower()[k], -limits[k] * deg, 1e-5);
  }
  EXPECT_NEAR(robot.max_velocity()[3], 75 * deg, 1e-5);
  for (const RobotBody& b : robot.bodies()) EXPECT_FALSE(b.spheres.empty()) << b.name;
  // The base and the shoulder sphere are 7 mm apart in every configuration:
  // the only pair left unchecked beyond the adjacent ones.
  ASSERT_EQ(robot.always_close_pairs().size(), 1u);
  EXPECT_EQ(robot.bodies()[robot.always_close_pairs()[0].first].name, "link_0");
  EXPECT_EQ(robot.bodies()[robot.always_close_pairs()[0].second].name, "link_2");
}

// A parallel-jaw gripper of the shipped one's size, for tests without an artifact.
Gripper TestGripper() {
  Gripper gripper;
  gripper.X_FG.translation() = Eigen::Vector3d(0, 0, 0.13);
  gripper.finger_size = Eigen::Vector3d(0.02, 0.01, 0.05);
  gripper.palm_size = Eigen::Vector3d(0.07, 0.12, 0.08);
  gripper.max_opening = 0.085;
  return gripper;
}

TEST(RobotModelTest, JacobianMatchesFiniteDifferences) {
  RobotModel robot = Load(kOwnArm);
  robot.AttachGripper(TestGripper(), 0.05);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const JointVector q = RandomWithin(robot, &rng, 0.8);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J = robot.TcpJacobian(q);
    const Eigen::Isometry3d X0 = robot.TcpPose(q);
    for (int k = 0; k < 7; ++k) {
      JointVector dq = q;
      dq[k] += 1e-7;
      const Eigen::Isometry3d X1 = robot.TcpPose(dq);
      const Eigen::Vector3d v = (X1.translation() - X0.translation()) / 1e-7;
      const Eigen::AngleAxisd w(X1.linear() * X0.linear().transpose());
      EXPECT_LT((v - J.block<3, 1>(0, k)).norm(), 1e-5);
      EXPECT_LT((w.angle() * w.axis() / 1e-7 - J.block<3, 1>(3, k)).norm(), 1e-5);
    }
  }
}

TEST(RobotModelTest, IkReachesPosesOfRandomConfigurationsWithinLimits) {
  const RobotModel robot = Load(kOwnArm);
  std::mt19937 rng(11);
  IkOptions options;
  int solved = 0;
  const int trials = 100;
  for (int t = 0; t < trials; ++t) {
    const Eigen::Isometry3d target = robot.TcpPose(RandomWithin(robot, &rng, 0.9));
    const IkResult r = SolveIkFromSeeds(robot, target, {JointVector::Zero(7)}, options, nullptr);
    if (!r) continue;
    ++solved;
    EXPECT_TRUE(robot.WithinLimits(r.q));
    EXPECT_LT((robot.TcpPose(r.q).translation() - target.translation()).norm(), 2e-4);
  }
  EXPECT_GE(solved, 97) << "of " << trials;
}

TEST(RobotModelTest, IkHonoursTheAcceptTest) {
  const RobotModel robot = Load(kOwnArm);
  JointVector q(7);
  q << 0.3, 0.5, 0.2, -1.2, 0.1, 0.9, 0.4;
  const Eigen::Isometry3d target = robot.TcpPose(q);
  // The redundant arm reaches the pose with the elbow either way; a test
  // that accepts only the other branch still finds one.
  int accepted = 0;
  const IkResult r = SolveIkFromSeeds(robot, target, {q}, IkOptions(), [&](const JointVector& s) {
    const bool other = s[3] * q[3] < 0 || std::abs(s[2] - q[2]) > 0.5;
    accepted += other;
    return other;
  });
  ASSERT_TRUE(r);
  EXPECT_GE(accepted, 1);
  EXPECT_GT(r.attempts, 1) << "the first seed is q itself, which the test rejects";
  EXPECT_LT((robot.TcpPose(r.q).translation() - target.translation()).norm(), 2e-4);
  const IkResult none = SolveIkFromSeeds(robot, target, {}, IkOptions(), [](const JointVector&) { return false; });
  EXPECT_FALSE(none);
  EXPECT_EQ(none.attempts, IkOptions().random_seeds);
}

#ifdef GRASPDB_HAVE_SHARED_DATA
TEST(RobotModelTest, LoadsTheSharedIiwaAndPandaDescriptions) {
  const std::string robots = std::string(GRASPDB_SHARED_DATA) + "/robots/";
  const RobotModel iiwa = Load(robots + "iiwa_description/urdf/iiwa14_spheres_collision.urdf");
  EXPECT_EQ(iiwa.dof(), 7);
  EXPECT_NEAR(iiwa.FlangePose(JointVector::Zero(7)).translation().z(), 1.306, 1e-6);
  const RobotModel panda = Load(robots + "franka_description/urdf/panda_arm.urdf");
  EXPECT_EQ(panda.dof(), 7);
  int spheres = 0;
  for (const RobotBody& b : panda.bodies()) spheres += int(b.spheres.size());
  EXPECT_EQ(spheres, 58);
  EXPECT_NEAR(panda.upper()[3], -0.0698, 1e-4);
  // Mesh collision geometry is refused, naming the link (it was skipped
  // with a warning, and motions were planned through it).
  RobotModel primitive;
  std::string error;
  EXPECT_FALSE(
      RobotModel::LoadUrdf(robots + "iiwa_description/urdf/iiwa14_primitive_collision.urdf", {}, &primitive, &error));
  EXPECT_NE(error.find(": link 'iiwa_link_6': mesh collision geometry has not been converted; convert the robot's "
                       "collision meshes with `graspc robot ARM.urdf`"),
            std::string::npos)
      << error;
}

// The runtime reads mesh collision geometry only as `graspc robot` converted
// it: here a converted file with a stand-in hull (a 6 x 8 x 10 cm box, the
// conversion itself is graspc's, tested in graspc_cli.robot_meshes) for each
// of the shared iiwa's two mesh links.
TEST(RobotModelTest, ConvertedMeshCollisionGeometryIsCheckedAndAStaleConversionRefused) {
  const std::string urdf =
      std::string(GRASPDB_SHARED_DATA) + "/robots/iiwa_description/urdf/iiwa14_primitive_collision.urdf";
  std::ifstream in(urdf);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<ConvertedMesh> meshes;
  std::string error;
  ASSERT_TRUE(ListMeshCollisions(xml, &meshes, &error)) << error;
  ASSERT_EQ(meshes.size(), 2u);
  EXPECT_EQ(meshes[0].link, "iiwa_link_6");
  EXPECT_EQ(meshes[1].link, "iiwa_link_7");
  for (ConvertedMesh& m : meshes) {
    for (int corner = 0; corner < 8; ++corner)
      m.hull.emplace_back(corner & 1 ? 0.03 : -0.03, corner & 2 ? 0.04 : -0.04, corner & 4 ? 0.1 : 0.0);
    m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
               {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  }
  const std::string file = ::testing::TempDir() + "/iiwa14.collision";
  std::ofstream(file, std::ios::binary) << RobotCollisionBytes(meshes);
  RobotModelOptions options;
  options.collision_file = file;
  RobotModel robot;
  ASSERT_TRUE(RobotModel::LoadUrdf(urdf, options, &robot, &error)) << error;
  int hulls = 0;
  for (const RobotBody& b : robot.bodies())
    for (const CollisionShape& s : b.shapes) {
      if (s.type != CollisionShape::Type::kConvex) continue;
      ++hulls;
      EXPECT_TRUE(s.size.isApprox(Eigen::Vector3d(0.06, 0.08, 0.1)));
      // Every hull vertex is inside one of the planner's spheres.
      for (const Eigen::Vector3d& v : s.hull_S) {
        bool covered = false;
        for (const CollisionSphere& c : b.spheres) covered |= (s.X_LS * v - c.center_L).norm() <= c.radius + 1e-12;
        EXPECT_TRUE(covered) << b.name;
      }
    }
  EXPECT_EQ(hulls, 2);
  // The hull is an obstacle of the planning scene: the box it encloses too.
  EXPECT_FALSE(ArmObstacles(robot, Eigen::Isometry3d::Identity(), JointVector::Zero(7)).empty());

  // A URDF whose mesh changed (its scale) after the conversion is refused.
  meshes[1].scale = Eigen::Vector3d::Constant(0.5);
  std::ofstream(file, std::ios::binary) << RobotCollisionBytes(meshes);
  EXPECT_FALSE(RobotModel::LoadUrdf(urdf, options, &robot, &error));
  EXPECT_NE(error.find("link 'iiwa_link_7': mesh collision geometry changed since"), std::string::npos) << error;
  // A damaged file is refused, not read.
  std::string bytes = RobotCollisionBytes(meshes);
  bytes[bytes.size() / 2] ^= 0x40;
  std::ofstream(file, std::ios::binary) << bytes;
  EXPECT_FALSE(RobotModel::LoadUrdf(urdf, options, &robot, &error));
  EXPECT_NE(error.find("checksum mismatch"), std::string::npos) << error;
  std::vector<ConvertedMesh> none;
  EXPECT_FALSE(ParseRobotCollision(bytes.substr(0, 40), &none, &error));
}
#endif

// A link that is drawn but has no collision geometry was left out of every
// check: grasprt pick planned through it and printed "pick: ok".
TEST(RobotModelTest, ALinkWithVisualButNoCollisionGeometryIsRefused) {
  const std::string chain =
      "<robot name='x'><link name='base'><collision><geometry><box size='0.1 0.1 0.1'/></geometry></collision></link>"
      "<link name='upper_arm'><visual><geometry><cylinder radius='0.05' length='0.4'/></geometry></visual>%s</link>"
      "<joint name='j' type='revolute'><parent link='base'/><child link='upper_arm'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' velocity='1' effort='1'/></joint></robot>";
  auto with = [&](const std::string& collision) {
    std::string urdf = chain;
    urdf.replace(urdf.find("%s"), 2, collision);
    return urdf;
  };
  RobotModel robot;
  std::string error;
  EXPECT_FALSE(RobotModel::ParseUrdf(with(""), {}, &robot, &error));
  EXPECT_EQ(error.find("link 'upper_arm' has visual geometry but no collision geometry"), 0u) << error;
  error.clear();
  EXPECT_TRUE(RobotModel::ParseUrdf(
      with("<collision><geometry><cylinder radius='0.05' length='0.4'/></geometry></collision>"), {}, &robot, &error))
      << error;
  EXPECT_EQ(robot.bodies().size(), 2u);
}

// Found by the URDF fuzzer: a 100 m box was covered by millions of spheres
// (seconds, gigabytes) before anything checked it. A shape or joint origin
// beyond a robot cell's size is refused.
TEST(RobotModelTest, ShapesAndOriginsBeyondACellAndInfiniteLimitsAreRefused) {
  const std::string chain =
      "<robot name='x'><link name='base'><collision><geometry>%s</geometry></collision></link>"
      "<link name='arm'><collision><geometry><box size='0.1 0.1 0.1'/></geometry></collision></link>"
      "<joint name='j' type='revolute'><parent link='base'/><child link='arm'/><origin xyz='%s'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' velocity='%s' effort='1'/></joint></robot>";
  auto with = [&](const std::string& geometry, const std::string& origin, const std::string& velocity) {
    std::string urdf = chain;
    for (const std::string& v : {geometry, origin, velocity}) urdf.replace(urdf.find("%s"), 2, v);
    return urdf;
  };
  RobotModel robot;
  std::string error;
  ASSERT_TRUE(RobotModel::ParseUrdf(with("<box size='0.2 0.2 0.1'/>", "0 0 0.1", "1"), {}, &robot, &error)) << error;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(RobotModel::ParseUrdf(with("<box size='100 100 100'/>", "0 0 0.1", "1"), {}, &robot, &error));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_NE(error.find("link 'base': collision geometry larger or farther than 5 m"), std::string::npos) << error;
  EXPECT_FALSE(RobotModel::ParseUrdf(with("<box size='0.2 0.2 0.1'/>", "0 0 600", "1"), {}, &robot, &error));
  EXPECT_NE(error.find("joint 'j' has an origin that is not finite or farther than 5 m"), std::string::npos) << error;
  // (urdfdom itself refuses "inf" and "nan" as numbers.)
  EXPECT_FALSE(RobotModel::ParseUrdf(with("<box size='0.2 0.2 0.1'/>", "0 0 0.1", "inf"), {}, &robot, &error));
}

TEST(RobotModelTest, BadDescriptionsFailWithAReason) {
  RobotModel robot;
  std::string error;
  EXPECT_FALSE(RobotModel::LoadUrdf("/nonexistent/arm.urdf", {}, &robot, &error));
  EXPECT_NE(error.find("cannot read"), std::string::npos) << error;
  EXPECT_FALSE(RobotModel::ParseUrdf("<robot name='x'><link name='a'/>", {}, &robot, &error));
  EXPECT_NE(error.find("not a valid URDF"), std::string::npos) << error;
  EXPECT_FALSE(RobotModel::ParseUrdf("<robot name='x'><link name='a'/></robot>", {}, &robot, &error));
  EXPECT_NE(error.find("no actuated joint"), std::string::npos) << error;
  const char* no_limits =
      "<robot name='x'><link name='a'/><link name='b'/>"
      "<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/></joint></robot>";
  error.clear();
  EXPECT_FALSE(RobotModel::ParseUrdf(no_limits, {}, &robot, &error));
  EXPECT_FALSE(error.empty()) << "urdfdom or our loader must say why";
  RobotModelOptions bad_spacing;
  bad_spacing.sphere_spacing = 0.0;
  EXPECT_FALSE(RobotModel::LoadUrdf(kOwnArm, bad_spacing, &robot, &error));
  EXPECT_NE(error.find("sphere_spacing"), std::string::npos) << error;
  const char* prismatic =
      "<robot name='x'><link name='a'/><link name='b'/>"
      "<joint name='j' type='prismatic'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/>"
      "<limit lower='0' upper='1' velocity='1' effort='1'/></joint></robot>";
  EXPECT_FALSE(RobotModel::ParseUrdf(prismatic, {}, &robot, &error));
  EXPECT_NE(error.find("not revolute or fixed"), std::string::npos) << error;
}

TEST(RobotModelTest, SelfCollisionIsDecidedOnTheShapesNotTheirBoundingSpheres) {
  // The wrist bent 100 degrees keeps link 7's cylinder 1 cm or more from
  // link 5's (their bounding spheres overlap from 90 degrees on); bent to
  // the joint limit the shapes themselves come within the margin.
  const RobotModel robot = Load(kOwnArm);
  const CollisionWorld world(&robot, Eigen::Isometry3d::Identity(), nullptr, {}, 0.005);
  JointVector q = JointVector::Zero(7);
  q[3] = -1.0;
  q[5] = 100.0 * M_PI / 180.0;
  EXPECT_FALSE(world.RobotCollides(q, false));
  q[5] = robot.upper()[5];
  EXPECT_TRUE(world.RobotCollides(q, false));
  q[5] = 0.0;
  EXPECT_FALSE(world.RobotCollides(q, false));
}

// From the grasp on the held object is in the planning scene: lifted off
// its rest it may touch what it rested on (a solid it touched as grasped),
// never another solid (a wall, the table, the other arm, an obstacle).
TEST(CollisionWorldTest, TheHeldObjectMayLeaveItsRestButTouchNothingElse) {
  RobotModel robot = Load(kOwnArm);
  const Gripper gripper = TestGripper();
  // A 30 cm bar held in the jaws (in G, beyond the TCP).
  GripperBox bar;
  bar.center_G = Eigen::Vector3d(0, 0, 0.02);
  bar.half_extents = Eigen::Vector3d(0.15, 0.02, 0.02);
  robot.AttachGripper(gripper, 0.04, {bar});
  JointVector q(7);
  q << 0, 0.6, 0, -1.2, 0, 1.0, 0;
  const Eigen::Isometry3d X_WG = robot.TcpPose(q);
  // A slab under the bar's far end (what it rests on) and a post beside its
  // other end, neither touching the gripper or the arm.
  auto box_at = [&](const Eigen::Vector3d& p_G, const Eigen::Vector3d& half) {
    primitives::OrientedBox b;
    b.X_WB = X_WG * Eigen::Translation3d(p_G);
    b.half_extents = half;
    return b;
  };
  const primitives::OrientedBox rest = box_at({0.13, 0, 0.042}, {0.015, 0.03, 0.004});
  const primitives::OrientedBox post = box_at({-0.13, 0.0, 0.0}, {0.01, 0.01, 0.01});
  const primitives::OrientedBox far_away = box_at({0, 0, 1.0}, {0.01, 0.01, 0.01});
  {
    CollisionWorld world(&robot, Eigen::Isometry3d::Identity(), nullptr, {far_away}, 0.0);
    EXPECT_FALSE(world.RobotCollides(q, false)) << "the scene itself is free";
  }
  CollisionWorld resting(&robot, Eigen::Isometry3d::Identity(), nullptr, {rest}, 0.0);
  EXPECT_TRUE(resting.RobotCollides(q, false)) << "carried, the held bar may touch nothing";
  resting.LetHeldObjectLeaveItsRest(q);
  EXPECT_FALSE(resting.RobotCollides(q, false)) << "lifted off it, the bar may touch what it rests on";
  CollisionWorld beside(&robot, Eigen::Isometry3d::Identity(), nullptr, {rest, post}, 0.0);
  beside.LetHeldObjectLeaveItsRest(q);
  EXPECT_FALSE(beside.RobotCollides(q, false)) << "the post touches the bar as grasped: it is rested on too";
  JointVector q_turned = q;
  q_turned[6] += 0.5;  // the bar's end swings into the slab's neighbour
  CollisionWorld swing(&robot, Eigen::Isometry3d::Identity(), nullptr, {box_at({0.1, 0.08, 0.025}, {0.03, 0.03, 0.02})},
                       0.0);
  swing.LetHeldObjectLeaveItsRest(q);
  EXPECT_FALSE(swing.RobotCollides(q, false)) << "not touched as grasped";
  EXPECT_TRUE(swing.RobotCollides(q_turned, false)) << "swung into a solid it did not rest on";
}

// A held object touches the jaws that hold it and nothing else of the
// robot: an object reaching back past the palm meets link 7, which the
// check skipped as the gripper's neighbour (issue 14: a held tee met it in
// physics); held in the jaws only, it meets nothing.
TEST(CollisionWorldTest, TheHeldObjectIsCheckedAgainstTheLastLinksToo) {
  RobotModel robot = Load(kOwnArm);
  JointVector q(7);
  q << 0, 0.6, 0, -1.2, 0, 1.0, 0;
  GripperBox in_the_jaws;
  in_the_jaws.center_G = Eigen::Vector3d(0, 0, 0.0);
  in_the_jaws.half_extents = Eigen::Vector3d(0.02, 0.02, 0.03);
  robot.AttachGripper(TestGripper(), 0.04, {in_the_jaws});
  const CollisionWorld world(&robot, Eigen::Isometry3d::Identity(), nullptr, {}, 0.0);
  EXPECT_FALSE(world.RobotCollides(q, false));

  GripperBox reaching_back = in_the_jaws;  // from the jaws back along the palm to the flange
  reaching_back.center_G = Eigen::Vector3d(0.06, 0, -0.1);
  reaching_back.half_extents = Eigen::Vector3d(0.02, 0.02, 0.1);
  robot.AttachGripper(TestGripper(), 0.04, {reaching_back});
  const CollisionWorld reaching(&robot, Eigen::Isometry3d::Identity(), nullptr, {}, 0.0);
  EXPECT_TRUE(reaching.RobotCollides(q, false));
  bool meets_a_link = false;
  for (const Contact& c : reaching.RobotContacts(q, false)) {
    const std::string& a = robot.bodies()[size_t(c.body)].name;
    if (c.obstacle != Contact::Obstacle::kSelf) continue;
    const std::string& b = robot.bodies()[size_t(c.index)].name;
    EXPECT_TRUE(a == "held_object" || b == "held_object") << a << " meets " << b;
    meets_a_link |= (a == "held_object" ? b : a).rfind("gripper", 0) != 0;
  }
  EXPECT_TRUE(meets_a_link);
}

// The diagnosis asks what a body meets: the same tests as the boolean
// checks, so a configuration has contacts exactly when it collides, and
// each names a body and an obstacle that really are in the scene.
TEST(CollisionWorldTest, ContactsAreFoundExactlyWhereTheRobotCollidesAndNameWhatIsMet) {
  RobotModel robot = Load(kOwnArm);
  robot.AttachGripper(TestGripper(), 0.06);
  // The box in front of the arm's base, so that many random poses reach it.
  primitives::TransportBox box;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, -0.62, 0);
  X_WB.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<primitives::OrientedBox> solids = box.Solids();
  const CollisionWorld world(&robot, X_WB, nullptr, solids, 0.005);
  std::mt19937 rng(14);
  int colliding = 0, free = 0;
  for (int k = 0; k < 400; ++k) {
    JointVector q(7);
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(robot.lower()[j], robot.upper()[j])(rng);
    const bool collides = world.RobotCollides(q, false);
    const std::vector<Contact> contacts = world.RobotContacts(q, false);
    ASSERT_EQ(collides, !contacts.empty()) << "configuration " << k;
    (collides ? colliding : free) += 1;
    for (const Contact& c : contacts) {
      ASSERT_GE(c.body, 0);
      ASSERT_LT(size_t(c.body), robot.bodies().size());
      if (c.obstacle == Contact::Obstacle::kSolid) {
        ASSERT_GE(c.index, 0);
        ASSERT_LT(size_t(c.index), solids.size());
      }
      if (c.obstacle == Contact::Obstacle::kSelf) {
        EXPECT_FALSE(robot.SkipPair(c.body, c.index));
      }
    }
  }
  EXPECT_GT(colliding, 20);
  EXPECT_GT(free, 20);

  // The gripper pushed 2 cm into the floor, pointing down: the fingers
  // meet the floor (solid 0), the palm above it meets nothing.
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_WG.translation() = Eigen::Vector3d(0, 0, -0.02);
  const std::vector<Contact> down = world.GripperContacts(X_WG, false);
  EXPECT_TRUE(world.GripperCollides(X_WG, false));
  bool finger_on_floor = false;
  for (const Contact& c : down) {
    const std::string& name = robot.bodies()[size_t(c.body)].name;
    EXPECT_NE(name, "gripper_palm") << "the palm is above the floor";
    if (name.rfind("gripper_finger", 0) == 0 && c.obstacle == Contact::Obstacle::kSolid && c.index == 0)
      finger_on_floor = true;
  }
  EXPECT_TRUE(finger_on_floor);
  X_WG.translation().z() = 0.5;
  EXPECT_TRUE(world.GripperContacts(X_WG, false).empty());
}

TEST(CoverWithSpheresTest, EveryPointOfTheShapeIsCovered) {
  CollisionShape cyl;
  cyl.type = CollisionShape::Type::kCylinder;
  cyl.size = Eigen::Vector3d(0.05, 0.3, 0);
  CollisionShape box;
  box.type = CollisionShape::Type::kBox;
  box.size = Eigen::Vector3d(0.07, 0.125, 0.08);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const CollisionShape& s : {cyl, box}) {
    const std::vector<CollisionSphere> spheres = CoverWithSpheres(s, 0.04);
    for (int i = 0; i < 2000; ++i) {
      Eigen::Vector3d p;
      if (s.type == CollisionShape::Type::kBox) {
        p = 0.5 * s.size.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      } else {
        const double a = M_PI * u(rng);
        p = Eigen::Vector3d(s.size.x() * std::cos(a), s.size.x() * std::sin(a), 0.5 * s.size.y() * u(rng));
      }
      bool covered = false;
      for (const CollisionSphere& c : spheres) covered = covered || (p - c.center_L).norm() <= c.radius + 1e-12;
      EXPECT_TRUE(covered) << p.transpose();
    }
  }
}

}  // namespace
}  // namespace graspdb::grasping
