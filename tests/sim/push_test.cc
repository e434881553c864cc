// Pushes (issue 14): planned on a pile like a reach, checked against the
// truth, executed in physics as a guarded move.
#include "graspdb/grasping/push.h"

#include <optional>

#include <gtest/gtest.h>

#include "graspdb/sim/motion_check.h"
#include "graspdb/sim/push_execution.h"

namespace graspdb {
namespace {

const std::string kSource = GRASPDB_SOURCE_DIR;

// A pile of one model with a physical gripper, its scan, and every object
// at its true pose as the recognition (the test is of the push, not of
// recognition).
struct Pile {
  recognition::Database db;
  grasping::RobotModel robot, closed;  // the arm; with the gripper's jaws closed
  std::unique_ptr<sim::Scene> scene;
  recognition::ScanCloud cloud;
  recognition::RecognitionResult truth;
  grasping::PickRequest Request() const {
    grasping::PickRequest request;
    request.databases = {&db};
    request.scan = &cloud;
    request.recognition = &truth;
    request.robot = &robot;
    request.world = grasping::DefaultPickWorld(7);
    return request;
  }
  // A new scan of the scene as it is now, with its truth.
  void Rescan(uint64_t noise_seed) {
    const sim::Scan scan =
        sim::RenderScan(*scene, sim::PlacedCamera::KinectLookingDown(1.0), sim::KinectNoise(), noise_seed);
    cloud = sim::ToScanCloud(scan);
    truth = sim::TrueRecognition(scan);
  }
};

// `count` objects of `model` dropped with scene seed `seed`, scanned with
// noise seed `noise_seed` (by default the scene's).
std::unique_ptr<Pile> MakePile(uint64_t seed, int count, const std::string& model = "pipe_tee",
                               std::optional<uint64_t> noise_seed = std::nullopt, bool simulate_arm = false) {
  auto p = std::make_unique<Pile>();
  EXPECT_TRUE(recognition::Database::Load(kSource + "/databases/" + model + ".graspdb", &p->db));
  std::string error;
  EXPECT_TRUE(grasping::RobotModel::LoadUrdf(kSource + "/models/robots/iiwa14_graspdb.urdf", {}, &p->robot, &error));
  p->closed = p->robot;
  p->closed.AttachGripper(p->db.artifact().gripper, 0.0);
  sim::SceneRequest r;
  r.objects = {{model, count}};
  r.seed = seed;
  r.catalog = kSource + "/models/objects/catalog.json";
  r.gripper = p->db.artifact().gripper;
  const grasping::PickWorld world = grasping::DefaultPickWorld(7);
  if (simulate_arm) r.arm = sim::SceneRequest::Arm{&p->robot, world.X_WB, world.q_start};
  p->scene = sim::Scene::Create(r);
  p->Rescan(noise_seed.value_or(seed));
  return p;
}

// Executes `push` of the pile's object in physics and expects it to slide
// at least 1 cm the way it was pushed, the arm touching nothing and the
// stroke's force under the limit (one time step's rise past it at most, the
// force held over 10 ms under it).
sim::PushExecution ExpectSlidUnderTheLimit(Pile* p, const grasping::PushResult& push) {
  const Eigen::Isometry3d X_WB = grasping::DefaultPickWorld(7).X_WB;
  const int target = push.object;  // the truth is the recognition, in scene order
  const Eigen::Vector3d before = p->scene->objects()[size_t(target)].X_WO.translation();
  const sim::PushExecution done = sim::ExecutePush(p->scene.get(), target, p->closed, X_WB, push);
  EXPECT_TRUE(done) << done.message;
  EXPECT_TRUE(done.arm_contact.empty()) << done.arm_contact;
  EXPECT_GE(done.moved, 0.01);
  EXPECT_LE(done.stroke_peak_force, push.max_contact_force + 2.0);
  EXPECT_LE(done.stroke_sustained_force, push.max_contact_force);
  const Eigen::Vector3d after = p->scene->objects()[size_t(target)].X_WO.translation();
  EXPECT_GT((after - before).head<2>().dot(push.direction_W.head<2>()), 0.5 * done.moved);
  return done;
}

// Planned on a pile of three tees: the fingers' sweep holds part of the
// target, the plan's five segments pass the independent check (the fingers touch the target only on the stroke and
// the withdrawal), and in physics the target slides along the push while
// the stroke's force stays under the limit (one time step's rise past it
// at most).
TEST(PushTest, APlannedPushPassesTheCheckAndSlidesTheObjectUnderTheForceLimit) {
  const auto p = MakePile(4, 3);
  const grasping::PushResult push = grasping::PlanPush(p->Request());
  ASSERT_TRUE(push) << push.message;
  ASSERT_EQ(push.segments.size(), 5u);
  EXPECT_EQ(push.segments[3].segment, grasping::Segment::kPush);
  EXPECT_NEAR(push.direction_W.norm(), 1.0, 1e-9);
  EXPECT_NEAR(push.direction_W.z(), 0.0, 1e-9);
  EXPECT_GE(push.distance, grasping::PushOptions().min_distance);
  // The fingers' sweep (their footprint from the start to the end, from
  // their tips up by their length) holds some of the target: the push
  // cannot pass it by.
  {
    const Gripper& g = p->db.artifact().gripper;
    const Eigen::Vector3d a = push.X_WStart.translation(), b = push.X_WEnd.translation();
    const Eigen::Vector3d d = push.direction_W, across = Eigen::Vector3d::UnitZ().cross(d);
    const double half_lane = std::max(g.finger_size.y(), 0.5 * g.finger_size.x());
    const Eigen::Isometry3d& X_WO = p->truth.objects[size_t(push.object)].X_WO;
    int inside = 0;
    for (size_t i = 0; i < p->db.artifact().surface.size(); ++i) {
      const Eigen::Vector3d q = X_WO * p->db.artifact().surface[i].position.cast<double>();
      const double along = (q - a).dot(d);
      inside += along >= 0 && along <= (b - a).dot(d) && std::abs((q - a).dot(across)) <= half_lane &&
                q.z() >= a.z() && q.z() <= a.z() + g.finger_size.z();
    }
    EXPECT_GT(inside, 0);
  }
  const Eigen::Isometry3d X_WB = grasping::DefaultPickWorld(7).X_WB;
  const int target = push.object;  // the truth is the recognition, in scene order
  const sim::MotionCheckResult check = sim::CheckMotion(*p->scene, target, p->closed, X_WB, push.segments);
  EXPECT_FALSE(check.colliding) << check.contact;
  const sim::PushExecution done = ExpectSlidUnderTheLimit(p.get(), push);
  EXPECT_TRUE(done.removed.empty());
  // Had it moved nothing, the caller's memory keeps the same push from
  // being planned again.
  grasping::PushOptions options;
  options.failed.push_back({push.centre_W, push.direction_W});
  const grasping::PushResult again = grasping::PlanPush(p->Request(), options);
  if (again && again.object == push.object) {
    EXPECT_LT(again.direction_W.dot(push.direction_W), std::cos(M_PI / 6));
  }
}

// The same push with the arm simulated (issue 16, item 6): its joints'
// servos follow the plan down, then its TCP is driven under the force
// limit through its Jacobian; the stroke stays under the limit and slides
// the tee as with the gripper alone.
TEST(PushTest, WithTheArmSimulatedThePushSlidesTheObjectUnderTheForceLimit) {
  const auto p = MakePile(4, 3, "pipe_tee", std::nullopt, /*simulate_arm=*/true);
  const grasping::PushResult push = grasping::PlanPush(p->Request());
  ASSERT_TRUE(push) << push.message;
  ExpectSlidUnderTheLimit(p.get(), push);
}

// The same push with a limit the object's friction alone exceeds: the
// stroke stops at first contact and backs out, and the object moves less
// than half the planned distance.
TEST(PushTest, TheStrokeStopsWhereTheContactForceReachesItsLimit) {
  const auto p = MakePile(4, 3);
  grasping::PushResult push = grasping::PlanPush(p->Request());
  ASSERT_TRUE(push) << push.message;
  push.max_contact_force = 0.3;  // N: a 0.1 kg tee needs about 0.7 N to slide
  const Eigen::Isometry3d X_WB = grasping::DefaultPickWorld(7).X_WB;
  const sim::PushExecution done = sim::ExecutePush(p->scene.get(), push.object, p->closed, X_WB, push);
  EXPECT_TRUE(done.force_limited);
  EXPECT_GE(done.stopped_at_s, push.segments[3].start);
  EXPECT_LT(done.stopped_at_s, push.segments[3].start + push.segments[3].duration());
  // What the drive cannot cap: the gripper's momentum at contact (0.6 kg
  // at the stroke's few cm/s, stopped within milliseconds).
  EXPECT_LE(done.stroke_peak_force, 5.0);
  EXPECT_LT(done.moved, 0.5 * push.distance);
  EXPECT_TRUE(done.arm_contact.empty()) << done.arm_contact;
}

// A can lying against a wall (a single can, scene seed 7173): no
// grasp (the near finger has no room, the palm meets the wall) and no slide
// (no free start between it and the wall), but a roll: the fingertips press
// its top and travel away from the wall. The plan passes the independent
// check, the can rolls at least 1 cm the planned way under the force
// limit, and the next scan has a feasible grasp on it.
TEST(PushTest, ACanAlongAWallIsRolledFreeAndThenHasAGrasp) {
  const auto p = MakePile(7173, 1, "can", 113);
  const grasping::PickRequest request = p->Request();
  ASSERT_EQ(p->truth.objects.size(), 1u);
  ASSERT_EQ(grasping::Pick(request).status, grasping::PickStatus::kNoFeasibleGrasp) << "the scene is not the one meant";
  grasping::PushOptions slide_only;
  slide_only.roll = false;
  EXPECT_FALSE(grasping::PlanPush(request, slide_only));
  const grasping::PushResult roll = grasping::PlanPush(request);
  ASSERT_TRUE(roll) << roll.message;
  EXPECT_EQ(roll.kind, grasping::PushKind::kRoll);
  const Eigen::Isometry3d X_WB = request.world.X_WB;
  const sim::MotionCheckResult check = sim::CheckMotion(*p->scene, 0, p->closed, X_WB, roll.segments);
  EXPECT_FALSE(check.colliding) << check.contact;
  const Eigen::Vector3d before = p->scene->objects()[0].X_WO.translation();
  const sim::PushExecution done = sim::ExecutePush(p->scene.get(), 0, p->closed, X_WB, roll);
  EXPECT_TRUE(done) << done.message;
  EXPECT_GE(done.moved, 0.01);
  EXPECT_LE(done.stroke_peak_force, roll.max_contact_force + 2.0);
  EXPECT_LE(done.stroke_sustained_force, done.stroke_peak_force);
  EXPECT_GT(done.stroke_sustained_force, 0.5 * roll.max_contact_force);  // it pressed
  const Eigen::Vector3d after = p->scene->objects()[0].X_WO.translation();
  EXPECT_GT((after - before).head<2>().dot(roll.direction_W.head<2>()), 0.5 * done.moved);
  EXPECT_TRUE(done.removed.empty());
  p->Rescan(213);
  const grasping::PickResult again = grasping::Pick(p->Request());
  EXPECT_TRUE(again) << again.message;
}

TEST(PushTest, BadRequestsAreRefusedWithAReason) {
  const auto p = MakePile(4, 1);
  grasping::PickRequest request = p->Request();
  request.recognition = nullptr;
  grasping::PushResult r = grasping::PlanPush(request);
  EXPECT_EQ(r.status, grasping::PushStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("recognition"), std::string::npos) << r.message;
  grasping::PushOptions options;
  options.min_distance = 2 * options.distance;
  r = grasping::PlanPush(p->Request(), options);
  EXPECT_EQ(r.status, grasping::PushStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("min_distance"), std::string::npos) << r.message;
  request = p->Request();
  request.only_object = 5;
  EXPECT_EQ(grasping::PlanPush(request).status, grasping::PushStatus::kInvalidRequest);
  // Room to slide further than any box allows: nothing to push, and why.
  options = grasping::PushOptions();
  options.distance = options.min_distance = 1.0;
  r = grasping::PlanPush(p->Request(), options);
  EXPECT_EQ(r.status, grasping::PushStatus::kNoPush);
  EXPECT_NE(r.message.find("of 0 pushes with room to slide"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace graspdb
