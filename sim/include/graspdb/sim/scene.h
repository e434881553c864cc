// Scenes of objects piled in the transport box, settled by MuJoCo: the API
// the box-clearing experiment drives (create, render, remove, re-settle).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "graspdb/grasping/robot_model.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/recognition/scan_cloud.h"
#include "graspdb/sim/depth_render.h"
#include "graspdb/sim/kinect_noise.h"
#include "graspdb/sim/object_model.h"
#include "graspdb/sim/world.h"

namespace graspdb::sim {

namespace detail {
class Physics;
}

struct SceneRequest {
  // (model, count): model is a catalogue name or a mesh path (see LoadObjectModel).
  std::vector<std::pair<std::string, int>> objects;
  uint64_t seed = 1;
  double scale = 1.0;               // metres per unit of mesh paths
  std::string catalog;              // the model catalogue (models/objects/catalog.json)
  ModelLibrary* library = nullptr;  // optional: reuse models loaded for earlier scenes
  primitives::TransportBox box;
  int max_objects = 60;
  // Objects are dropped over this share of the box's floor (centred); a
  // smaller area piles them onto each other.
  double drop_area = 1.0;
  // With a gripper, the world also holds it as a physical body (parked far
  // above the box) that pick execution drives; `finger_force` limits each
  // finger's force (N).
  std::optional<Gripper> gripper;
  double finger_force = 40.0;
  // With a gripper and an arm, the gripper rides on the arm's flange and
  // the arm is simulated: its links from the URDF (shapes, masses, joint
  // limits, efforts), at rest at q_start, each joint driven by a
  // position-velocity servo (issue 16, item 6). Without, the gripper is a
  // body moved along the commanded TCP path and the arm is only checked
  // kinematically (docs/SIMULATOR.md).
  struct Arm {
    const grasping::RobotModel* robot = nullptr;  // must outlive the scene's creation only
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    grasping::JointVector q_start;
  };
  std::optional<Arm> arm;

  [[nodiscard]] bool IsValid(std::string* error) const;
};

// Parses "dumbbell:6,pipe_tee:4"; throws SimError on a malformed item.
std::vector<std::pair<std::string, int>> ParseObjectList(const std::string& text);

struct SceneObject {
  std::shared_ptr<const ObjectModel> model;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  bool present = true;  // false once removed
};

struct SettleReport {
  double simulated_seconds = 0.0;
  double wall_seconds = 0.0;
  bool at_rest = false;
};

class Scene {
 public:
  // Drops the objects from random poses above the box (deterministic in the
  // seed) and settles them. Throws SimError: unknown models, unreadable
  // meshes, counts out of range, more objects than fit in the box.
  static std::unique_ptr<Scene> Create(const SceneRequest& request);
  ~Scene();

  const std::vector<SceneObject>& objects() const { return objects_; }
  const primitives::TransportBox& box() const { return box_; }
  const SettleReport& last_settle() const { return last_settle_; }

  // Takes object i out of the box; call Settle() to let the rest move.
  void Remove(size_t i);
  const SettleReport& Settle();

  // The physical gripper (only with SceneRequest::gripper). Its TCP frame G
  // is commanded to X_WG (in W), and the gripper follows as a stiff arm
  // would carry it, or is put there at rest (`teleport`); the jaws head for
  // `opening` (m) at the gripper's speed, or are put there (`snap`).
  bool has_gripper() const;
  void MoveGripper(const Eigen::Isometry3d& X_WG, bool teleport = false);
  void CommandGripper(double opening, bool snap = false);
  void ParkGripper();  // also ends a force limit
  // newtons > 0: the gripper follows its commands as a compliant arm under
  // a force limit would carry it (a spring-damper toward the commanded pose,
  // its force beyond the gripper's weight at most `newtons`), not through
  // the stiff weld; 0: the weld again.
  void LimitGripperForce(double newtons);
  Eigen::Isometry3d GripperPose() const;  // where the TCP is (W), not where it was commanded
  double GripperOpening() const;
  // The last gripper command is done: the jaws stand still at it, or on
  // what stopped them (a real gripper's "motion complete").
  bool GripperAtRest() const;
  // Whether the left (-y) and right (+y) fingers touch object i.
  std::pair<bool, bool> FingerContacts(size_t i) const;
  // The contact forces on the gripper from anything else, their magnitudes
  // summed (N): what a wrist force sensor would bound.
  double GripperContactForce() const;
  // Their vector sum on the gripper in W (N): what a wrist force-torque
  // sensor reads, its weight aside.
  Eigen::Vector3d GripperContactForceW() const;
  // The simulated arm (only with SceneRequest::arm; then MoveGripper is
  // refused). CommandArm sets the joint servo's reference for the next
  // step: joints (rad), their velocities and accelerations. PutArm puts the
  // arm at q at rest (ParkGripper: at its start).
  bool has_arm() const;
  void CommandArm(const grasping::JointVector& q, const grasping::JointVector& qd, const grasping::JointVector& qdd);
  void PutArm(const grasping::JointVector& q);
  grasping::JointVector ArmJoints() const;  // where the joints are now
  // The first contact of an arm link (not the gripper) with the box, the
  // table or an object, as "link_3 on the box's +x wall"; "" if none.
  std::string ArmLinkContact() const;
  // The same for the gripper on the arm: "the palm on the box's -x wall",
  // its contacts with object `except_object` (e.g. what it holds) aside.
  std::string GripperContact(int except_object = -1) const;
  // The largest share of its effort limit a joint's torque reached since the last call.
  double TakeArmTorqueShare();
  // Advances the physics by `seconds` and updates the objects' poses.
  void Step(double seconds);
  double timestep() const;

  // Meshes to render: the box (label 0) and every present object (label i + 1).
  std::vector<RenderInstance> RenderInstances() const;
  // Largest depth (m) by which any two present objects' meshes overlap, or
  // an object's mesh pokes through the floor or walls.
  double MaxInterpenetration() const;

 private:
  Scene() = default;
  primitives::TransportBox box_;
  compiler::TriangleMesh box_mesh_;
  std::vector<SceneObject> objects_;
  std::unique_ptr<detail::Physics> physics_;
  SettleReport last_settle_;
};

// What the sensor saw, with ground truth per object.
struct Scan {
  PlacedCamera camera;
  DepthImage clean;          // noise-free render with labels
  std::vector<float> depth;  // the sensor's reading (NaN: no return)
  struct Truth {
    std::string model;
    Eigen::Isometry3d X_WO;
    double visible_fraction = 0.0;  // visible pixels / pixels when rendered alone at the same pose
    int visible_points = 0;         // valid scan points on the object
    size_t index = 0;               // in Scene::objects()
  };
  std::vector<Truth> truth;     // present objects only
  double render_seconds = 0.0;  // the z-buffer pass
  double noise_seconds = 0.0;   // the sensor model
  double truth_seconds = 0.0;   // visibility ground truth (one render per object)
};

Scan RenderScan(const Scene& scene, const PlacedCamera& camera, const KinectNoise& noise, uint64_t seed);

// The rendered scan as the runtime's cloud (organized, in C, X_WC known).
recognition::ScanCloud ToScanCloud(const Scan& scan);

// Every object the scan saw, at its true pose with its own pixels as
// support (score 1, rank 1): a recognition that explains the whole pile,
// for tests and benchmarks of what comes after recognition. `database_of`
// gives a model's index among the request's databases (default: 0).
recognition::RecognitionResult TrueRecognition(const Scan& scan,
                                               const std::function<size_t(const std::string&)>& database_of = {});

}  // namespace graspdb::sim
