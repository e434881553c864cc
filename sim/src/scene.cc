// Scene creation (drop and settle), removal, rendering with ground truth.
#include "graspdb/sim/scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include "graspdb/schema/stopwatch.h"
#include "physics.h"

namespace graspdb::sim {
namespace {

// Platform-independent uniform draws (see kinect_noise.cc).
double Uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

// A uniformly random rotation (Shoemake's method).
Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  const double u1 = Uniform(rng), u2 = Uniform(rng), u3 = Uniform(rng);
  const Eigen::Quaterniond q(std::sqrt(u1) * std::cos(2 * M_PI * u3), std::sqrt(1 - u1) * std::sin(2 * M_PI * u2),
                             std::sqrt(1 - u1) * std::cos(2 * M_PI * u2), std::sqrt(u1) * std::sin(2 * M_PI * u3));
  return q.normalized().toRotationMatrix();
}

}  // namespace

std::vector<std::pair<std::string, int>> ParseObjectList(const std::string& text) {
  std::vector<std::pair<std::string, int>> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const size_t colon = item.find_last_of(':');
    if (item.empty() || colon == std::string::npos || colon == 0 || colon + 1 == item.size())
      throw SimError("--objects: expected MODEL:COUNT items separated by commas, got '" + item + "'");
    const std::string count = item.substr(colon + 1);
    if (count.find_first_not_of("0123456789") != std::string::npos || count.size() > 6)
      throw SimError("--objects: the count of '" + item.substr(0, colon) + "' must be a whole number, got '" + count +
                     "'");
    out.emplace_back(item.substr(0, colon), std::stoi(count));
  }
  if (out.empty()) throw SimError("--objects: no objects given");
  return out;
}

bool SceneRequest::IsValid(std::string* error) const {
  int total = 0;
  for (const auto& [model, count] : objects) {
    if (count < 1 || count > max_objects) {
      *error = "object count of '" + model + "' must be in [1, " + std::to_string(max_objects) + "], got " +
               std::to_string(count);
      return false;
    }
    total += count;
  }
  if (objects.empty()) {
    *error = "no objects requested";
    return false;
  }
  if (total > max_objects) {
    *error = std::to_string(total) + " objects requested; at most " + std::to_string(max_objects) + " fit a scene";
    return false;
  }
  if (!(drop_area > 0.05 && drop_area <= 1.0)) {
    *error = "drop_area must be in (0.05, 1]";
    return false;
  }
  if (gripper && !(finger_force > 0 && finger_force <= 1000 && gripper->max_opening > 0)) {
    *error = "the gripper needs a finger force in (0, 1000] N and a positive opening";
    return false;
  }
  if (arm && (!gripper || !arm->robot)) {
    *error = "a simulated arm needs its robot model and the gripper it carries";
    return false;
  }
  if (!(scale > 0 && std::isfinite(scale))) {
    *error = "scale must be a positive number";
    return false;
  }
  return box.IsValid(error);
}

Scene::~Scene() = default;

std::unique_ptr<Scene> Scene::Create(const SceneRequest& request) {
  std::string error;
  if (!request.IsValid(&error)) throw SimError(error);
  std::unique_ptr<Scene> scene(new Scene());
  scene->box_ = request.box;
  scene->box_mesh_ = BoxMesh(request.box);

  std::map<std::string, std::shared_ptr<const ObjectModel>> models;
  std::vector<std::shared_ptr<const ObjectModel>> list;
  for (const auto& [spec, count] : request.objects) {
    auto& m = models[spec];
    if (!m)
      m = request.library ? request.library->Get(spec, request.scale)
                          : LoadObjectModel(spec, request.scale, request.catalog);
    for (int k = 0; k < count; ++k) list.push_back(m);
  }
  // Does it fit? Each object through the box's opening, and all of them
  // within half the inner volume (random piles do not pack densely).
  const primitives::TransportBox& box = request.box;
  const double inner_volume = box.inner_size.x() * box.inner_size.y() * box.wall_height;
  double bounding_volume = 0.0, largest = 0.0;
  for (const auto& m : list) {
    const Eigen::Vector3d size = m->mesh.Bounds().sizes();
    bounding_volume += size.prod();
    largest = std::max(largest, 2 * m->bounding_radius);
  }
  if (largest > box.inner_size.minCoeff())
    throw SimError("an object " + std::to_string(largest) + " m across does not fit between the walls (" +
                   std::to_string(box.inner_size.minCoeff()) + " m)");
  if (bounding_volume > 0.5 * inner_volume)
    throw SimError(std::to_string(list.size()) + " objects need " + std::to_string(bounding_volume * 1000) +
                   " L of bounding boxes; the box holds " + std::to_string(inner_volume * 1000) +
                   " L, and a random pile fills at most half of it: request fewer objects");

  std::mt19937_64 rng(request.seed);
  for (size_t i = list.size(); i > 1; --i) std::swap(list[i - 1], list[size_t(rng() % i)]);  // drop order
  // Spawn in layers of grid cells above the walls, so no two overlap.
  const double cell = largest + 0.01;
  const double side = std::sqrt(request.drop_area);
  const int nx = std::max(1, int(side * box.inner_size.x() / cell)),
            ny = std::max(1, int(side * box.inner_size.y() / cell));
  std::vector<Eigen::Isometry3d> X_WO;
  for (size_t i = 0; i < list.size(); ++i) {
    const int layer = int(i) / (nx * ny), slot = int(i) % (nx * ny);
    const double slack = (cell - 2 * list[i]->bounding_radius) / 2;
    const Eigen::Vector3d centre((slot % nx + 0.5) * cell - nx * cell / 2 + slack * (2 * Uniform(rng) - 1),
                                 (slot / nx + 0.5) * cell - ny * cell / 2 + slack * (2 * Uniform(rng) - 1),
                                 box.wall_height + 0.02 + (layer + 0.5) * cell);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = RandomRotation(rng);
    X.translation() = centre - X.linear() * list[i]->center_O;  // the bounding-box centre at `centre`
    X_WO.push_back(X);
  }
  std::vector<const ObjectModel*> raw;
  for (const auto& m : list) raw.push_back(m.get());
  std::optional<detail::PhysicsGripper> gripper;
  if (request.gripper) {
    gripper.emplace();
    gripper->gripper = *request.gripper;
    gripper->finger_force = request.finger_force;
  }
  std::optional<detail::PhysicsArm> arm;
  if (request.arm) {
    arm.emplace();
    arm->robot = request.arm->robot;
    arm->X_WB = request.arm->X_WB;
    arm->q_start = request.arm->q_start;
  }
  scene->physics_ = std::make_unique<detail::Physics>(box, raw, X_WO, detail::PhysicsOptions{},
                                                      gripper ? &*gripper : nullptr, arm ? &*arm : nullptr);
  for (size_t i = 0; i < list.size(); ++i) scene->objects_.push_back(SceneObject{list[i], X_WO[i], true});
  scene->Settle();
  for (size_t i = 0; i < scene->objects_.size(); ++i) {
    const SceneObject& o = scene->objects_[i];
    double top = -INFINITY;
    bool inside = true;
    for (const auto& v : o.model->mesh.vertices) {
      const Eigen::Vector3d p = o.X_WO * v;
      top = std::max(top, p.z());
      inside = inside && box.Contains(p, 0.002);
    }
    if (!inside)
      throw SimError("object " + std::to_string(i) + " (" + o.model->name +
                     ") left the box while settling; try another seed");
    if (top > box.wall_height + 0.05)
      throw SimError("the pile rises " + std::to_string(top - box.wall_height) + " m above the walls (object " +
                     std::to_string(i) + ", " + o.model->name + ", at z = " +
                     std::to_string(o.X_WO.translation().z()).substr(0, 5) + " m" +
                     (scene->last_settle_.at_rest ? "" : ", not at rest") + "): request fewer objects");
  }
  return scene;
}

const SettleReport& Scene::Settle() {
  const auto start = std::chrono::steady_clock::now();
  last_settle_.simulated_seconds = physics_->Settle(&last_settle_.at_rest);
  for (size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].present) objects_[i].X_WO = physics_->Pose(i);
  last_settle_.wall_seconds = SecondsSince(start);
  return last_settle_;
}

bool Scene::has_gripper() const { return physics_->has_gripper(); }

void Scene::MoveGripper(const Eigen::Isometry3d& X_WG, bool teleport) {
  if (!has_gripper()) throw SimError("this scene has no gripper");
  physics_->SetGripperPose(X_WG, teleport);
}

void Scene::CommandGripper(double opening, bool snap) {
  if (!has_gripper()) throw SimError("this scene has no gripper");
  physics_->SetGripperOpening(opening, snap);
}

void Scene::LimitGripperForce(double newtons) {
  if (has_gripper()) physics_->LimitGripperForce(newtons);
}

Eigen::Isometry3d Scene::GripperPose() const {
  return has_gripper() ? physics_->GripperPose() : Eigen::Isometry3d::Identity();
}

void Scene::ParkGripper() {
  if (has_gripper()) physics_->ParkGripper();
}

double Scene::GripperOpening() const { return has_gripper() ? physics_->GripperOpening() : 0.0; }

bool Scene::GripperAtRest() const { return !has_gripper() || physics_->GripperAtRest(); }

std::pair<bool, bool> Scene::FingerContacts(size_t i) const {
  return has_gripper() ? physics_->FingerContacts(i) : std::make_pair(false, false);
}

bool Scene::has_arm() const { return physics_->has_arm(); }

void Scene::CommandArm(const grasping::JointVector& q, const grasping::JointVector& qd,
                       const grasping::JointVector& qdd) {
  physics_->CommandArm(q, qd, qdd);
}

void Scene::PutArm(const grasping::JointVector& q) { physics_->PutArm(q); }

grasping::JointVector Scene::ArmJoints() const {
  if (!has_arm()) throw SimError("this scene has no arm");
  return physics_->ArmJoints();
}

std::string Scene::ArmLinkContact() const { return has_arm() ? physics_->ArmLinkContact() : std::string(); }

std::string Scene::GripperContact(int except_object) const {
  return has_arm() ? physics_->GripperContact(except_object) : std::string();
}

double Scene::TakeArmTorqueShare() { return has_arm() ? physics_->TakeArmTorqueShare() : 0.0; }

double Scene::GripperContactForce() const { return has_gripper() ? physics_->GripperContactForce() : 0.0; }
Eigen::Vector3d Scene::GripperContactForceW() const {
  return has_gripper() ? physics_->GripperContactForceW() : Eigen::Vector3d::Zero();
}

void Scene::Step(double seconds) {
  physics_->Step(seconds);
  for (size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].present) objects_[i].X_WO = physics_->Pose(i);
}

double Scene::timestep() const { return physics_->timestep(); }

void Scene::Remove(size_t i) {
  if (i >= objects_.size() || !objects_[i].present) throw SimError("no object " + std::to_string(i) + " to remove");
  physics_->Remove(i);
  objects_[i].present = false;
}

std::vector<RenderInstance> Scene::RenderInstances() const {
  std::vector<RenderInstance> out = {RenderInstance{&box_mesh_, Eigen::Isometry3d::Identity(), 0}};
  for (size_t i = 0; i < objects_.size(); ++i)
    if (objects_[i].present) out.push_back(RenderInstance{&objects_[i].model->mesh, objects_[i].X_WO, uint16_t(i + 1)});
  return out;
}

double Scene::MaxInterpenetration() const {
  double worst = 0.0;
  const double hx = box_.inner_size.x() / 2, hy = box_.inner_size.y() / 2;
  for (size_t a = 0; a < objects_.size(); ++a) {
    const SceneObject& A = objects_[a];
    if (!A.present) continue;
    for (const auto& v : A.model->mesh.vertices) {  // floor and walls
      const Eigen::Vector3d p = A.X_WO * v;
      worst = std::max({worst, -p.z(), std::abs(p.x()) - hx, std::abs(p.y()) - hy});
    }
    for (size_t b = 0; b < objects_.size(); ++b) {
      const SceneObject& B = objects_[b];
      if (a == b || !B.present) continue;
      const Eigen::Vector3d cA = A.X_WO * A.model->center_O, cB = B.X_WO * B.model->center_O;
      if ((cA - cB).norm() > A.model->bounding_radius + B.model->bounding_radius) continue;
      const Eigen::Isometry3d X_BA = B.X_WO.inverse() * A.X_WO;
      for (const SurfaceSample& s : A.model->surface) {
        const Eigen::Vector3d p_B = X_BA * s.position.cast<double>();
        if ((p_B - B.model->center_O).norm() > B.model->bounding_radius) continue;
        worst = std::max(worst, -B.model->SignedDistance(p_B));
      }
    }
  }
  return worst;
}

Scan RenderScan(const Scene& scene, const PlacedCamera& camera, const KinectNoise& noise, uint64_t seed) {
  const auto start = std::chrono::steady_clock::now();
  Scan scan;
  scan.camera = camera;
  const std::vector<RenderInstance> instances = scene.RenderInstances();
  RenderDepth(camera, instances, &scan.clean);
  scan.render_seconds = SecondsSince(start);
  const auto noise_start = std::chrono::steady_clock::now();
  scan.depth = ApplyKinectNoise(scan.clean, camera.camera, noise, seed);
  scan.noise_seconds = SecondsSince(noise_start);
  const auto truth_start = std::chrono::steady_clock::now();
  // Ground truth: visibility against the object rendered alone at its pose.
  DepthImage alone;
  for (size_t k = 1; k < instances.size(); ++k) {
    const RenderInstance& inst = instances[k];
    RenderDepth(camera, {inst}, &alone);
    const size_t full = size_t(std::count(alone.label.begin(), alone.label.end(), inst.label));
    const size_t seen = size_t(std::count(scan.clean.label.begin(), scan.clean.label.end(), inst.label));
    int points = 0;
    for (size_t i = 0; i < scan.depth.size(); ++i)
      if (scan.clean.label[i] == inst.label && std::isfinite(scan.depth[i])) ++points;
    Scan::Truth t;
    t.index = size_t(inst.label - 1);
    t.model = scene.objects()[t.index].model->name;
    t.X_WO = inst.X_WO;
    t.visible_fraction = full ? double(seen) / double(full) : 0.0;
    t.visible_points = points;
    scan.truth.push_back(t);
  }
  scan.truth_seconds = SecondsSince(truth_start);
  return scan;
}

recognition::RecognitionResult TrueRecognition(const Scan& scan,
                                               const std::function<size_t(const std::string&)>& database_of) {
  recognition::RecognitionResult all;
  for (const Scan::Truth& t : scan.truth) {
    recognition::RecognizedObject o;
    o.model = t.model;
    o.database = database_of ? database_of(t.model) : 0;
    o.X_WO = t.X_WO;
    o.score = 1.0;
    o.rank = 1;
    for (size_t px = 0; px < scan.clean.label.size(); ++px)
      if (scan.clean.label[px] == uint16_t(t.index + 1)) o.support.push_back(int(px));
    all.objects.push_back(o);
  }
  return all;
}

recognition::ScanCloud ToScanCloud(const Scan& scan) {
  const primitives::Camera& c = scan.camera.camera;
  recognition::ScanCloud cloud;
  cloud.width = c.width;
  cloud.height = c.height;
  cloud.X_WC = scan.camera.X_WC;
  cloud.has_viewpoint = true;
  cloud.points_C.resize(scan.depth.size());
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const size_t i = size_t(v) * c.width + u;
      const float z = scan.depth[i];
      cloud.points_C[i] = std::isfinite(z)
                              ? Eigen::Vector3f(float((u - c.cx) * z / c.fx), float((v - c.cy) * z / c.fy), z)
                              : Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    }
  return cloud;
}

}  // namespace graspdb::sim
