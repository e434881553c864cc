#include "graspdb/grasping/collision_world.h"

#include <memory>

#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <array>
#include <cmath>

namespace graspdb::grasping {

using primitives::OrientedBox;

namespace {

std::shared_ptr<fcl::CollisionGeometryd> FclShape(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::kSphere:
      return std::make_shared<fcl::Sphered>(s.size.x());
    case CollisionShape::Type::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
    case CollisionShape::Type::kBox:
      return std::make_shared<fcl::Boxd>(s.size);
    case CollisionShape::Type::kConvex: {
      // FCL's face list: per face its vertex count, then its vertices.
      auto faces = std::make_shared<std::vector<int>>();
      for (const Eigen::Vector3i& f : s.hull_faces) faces->insert(faces->end(), {3, f[0], f[1], f[2]});
      return std::make_shared<fcl::Convexd>(std::make_shared<const std::vector<fcl::Vector3d>>(s.hull_S),
                                            int(s.hull_faces.size()), faces);
    }
  }
  return nullptr;
}

// Are two bodies' primitive shapes (FCL, exact) closer than `distance`?
bool ShapesWithin(const RobotBody& a, const Eigen::Isometry3d& X_Ba, const RobotBody& b, const Eigen::Isometry3d& X_Bb,
                  double distance) {
  for (const CollisionShape& sa : a.shapes)
    for (const CollisionShape& sb : b.shapes) {
      const fcl::CollisionObjectd oa(FclShape(sa), X_Ba * sa.X_LS), ob(FclShape(sb), X_Bb * sb.X_LS);
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      if (fcl::distance(&oa, &ob, request, result) < distance) return true;
    }
  return false;
}

}  // namespace

bool BoxesOverlap(const OrientedBox& a, const OrientedBox& b, double margin) {
  // Separating-axis test: 3 + 3 face normals and 9 edge cross products.
  const Eigen::Matrix3d& A = a.X_WB.linear();
  const Eigen::Matrix3d& B = b.X_WB.linear();
  const Eigen::Vector3d ha = a.half_extents + Eigen::Vector3d::Constant(margin), hb = b.half_extents;
  const Eigen::Matrix3d R = A.transpose() * B;
  const Eigen::Matrix3d absR = R.cwiseAbs() + Eigen::Matrix3d::Constant(1e-9);
  const Eigen::Vector3d t = A.transpose() * (b.X_WB.translation() - a.X_WB.translation());
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ha[i] + absR.row(i).dot(hb)) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) > absR.col(j).dot(ha) + hb[j]) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * absR(i2, j) + ha[i2] * absR(i1, j);
      const double rb = hb[j1] * absR(i, j2) + hb[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return false;
    }
  return true;
}

bool SphereOverlapsBox(const Eigen::Vector3d& center, double radius, const OrientedBox& box, double margin) {
  const Eigen::Vector3d p = box.X_WB.inverse() * center;
  const Eigen::Vector3d closest = p.cwiseMax(-box.half_extents).cwiseMin(box.half_extents);
  const double r = radius + margin;
  return (p - closest).squaredNorm() <= r * r;
}

CollisionWorld::CollisionWorld(const RobotModel* robot, const Eigen::Isometry3d& X_WB, const HeightMap* map,
                               std::vector<OrientedBox> solids_W, double margin)
    : robot_(robot), X_WB_(X_WB), map_(map), solids_W_(std::move(solids_W)), margin_(margin) {}

PlacedGrid PlacedGrid::At(const DistanceGridView& grid, const Eigen::Isometry3d& X_WO) {
  PlacedGrid placed;
  placed.grid = grid;
  placed.X_OW = X_WO.inverse();
  const Eigen::Vector3d extent = grid.voxel * (grid.dims - Eigen::Vector3i::Ones()).cast<double>();
  placed.bounds_W.X_WB = X_WO * Eigen::Translation3d(grid.origin + 0.5 * extent);
  placed.bounds_W.half_extents = 0.5 * extent;
  return placed;
}

void CollisionWorld::SetTarget(const DistanceGridView& grid, const Eigen::Isometry3d& X_WO) {
  has_target_ = grid.values != nullptr && grid.dims.minCoeff() > 0;
  target_ = PlacedGrid::At(grid, X_WO);
}

void CollisionWorld::AddNeighbour(const DistanceGridView& grid, const Eigen::Isometry3d& X_WO) {
  if (grid.values != nullptr && grid.dims.minCoeff() > 0) neighbours_.push_back(PlacedGrid::At(grid, X_WO));
}

std::vector<OrientedBox> CollisionWorld::HeldBoxes(const JointVector& q) const {
  std::vector<OrientedBox> boxes;
  robot_->BodyPoses(q, &X_BL_);
  const std::vector<RobotBody>& bodies = robot_->bodies();
  for (size_t i = size_t(robot_->gripper_body_begin()); i < bodies.size(); ++i)
    if (bodies[i].name == "held_object")
      for (const CollisionShape& s : bodies[i].shapes) {
        OrientedBox b;
        b.X_WB = X_WB_ * X_BL_[i] * s.X_LS;
        b.half_extents = 0.5 * s.size;
        boxes.push_back(b);
      }
  return boxes;
}

void CollisionWorld::LetHeldObjectLeaveItsRest(const JointVector& q_grasp) {
  held_leaves_rest_ = true;
  held_rests_on_.assign(solids_W_.size(), false);
  for (const OrientedBox& held : HeldBoxes(q_grasp))
    for (size_t k = 0; k < solids_W_.size(); ++k)
      if (BoxesOverlap(held, solids_W_[k], margin_)) held_rests_on_[k] = true;
}

namespace {
// Adds `c` unless its body already met the same obstacle.
void AddContact(const Contact& c, std::vector<Contact>* contacts) {
  for (const Contact& k : *contacts)
    if (k.body == c.body && k.obstacle == c.obstacle && k.index == c.index) return;
  contacts->push_back(c);
}
}  // namespace

bool CollisionWorld::HitSink::Add(Contact::Obstacle obstacle, int index) {
  Contact c = base;
  c.obstacle = obstacle;
  c.index = index;
  AddContact(c, contacts);
  any = true;
  return false;  // go on: every obstacle the shape meets is wanted
}

bool CollisionWorld::Hit(HitSink* sink, Contact::Obstacle obstacle, int index) {
  return !sink || sink->Add(obstacle, index);
}

bool CollisionWorld::HeldBoxHitsEnvironment(const OrientedBox& box_W, HitSink* sink) const {
  using O = Contact::Obstacle;
  if (!held_leaves_rest_ && map_ && map_->Collides(box_W, margin_) && Hit(sink, O::kHeightMap, -1)) return true;
  for (size_t k = 0; k < solids_W_.size(); ++k)
    if (!(held_leaves_rest_ && held_rests_on_[k]) && BoxesOverlap(box_W, solids_W_[k], margin_) &&
        Hit(sink, O::kSolid, int(k)))
      return true;
  // The recognised neighbours are the pile, which it may brush leaving it.
  if (!held_leaves_rest_)
    for (size_t k = 0; k < neighbours_.size(); ++k)
      if (BoxMeetsGrid(neighbours_[k], box_W, margin_) && Hit(sink, O::kNeighbour, int(k))) return true;
  return sink && sink->any;
}

bool CollisionWorld::SphereHitsEnvironment(const Eigen::Vector3d& c_W, double r, bool check_target,
                                           HitSink* sink) const {
  using O = Contact::Obstacle;
  if (map_ && map_->CollidesSphere(c_W, r, margin_) && Hit(sink, O::kHeightMap, -1)) return true;
  for (size_t k = 0; k < solids_W_.size(); ++k)
    if (SphereOverlapsBox(c_W, r, solids_W_[k], margin_) && Hit(sink, O::kSolid, int(k))) return true;
  for (size_t k = 0; k < neighbours_.size(); ++k)
    if (SphereOverlapsBox(c_W, r, neighbours_[k].bounds_W, margin_) &&
        DistanceLowerBound(neighbours_[k], c_W) < r + margin_ && Hit(sink, O::kNeighbour, int(k)))
      return true;
  if (check_target && has_target_ && DistanceLowerBound(target_, c_W) < r + margin_ && Hit(sink, O::kTarget, -1))
    return true;
  return sink && sink->any;
}

double DistanceLowerBound(const PlacedGrid& placed, const Eigen::Vector3d& p_W) {
  // Inside the grid: its interpolated distance. Outside it, with b the
  // nearest point of the grid's box: the object lies inside the box, behind
  // the face through b, so for every object point o, |p - o|^2 >=
  // |p - b|^2 + |b - o|^2, and the distance is at least
  // sqrt(|p - b|^2 + d(b)^2). (The grid's own extrapolation, d(b) + |p - b|,
  // is an upper bound, not a lower one.)
  const DistanceGridView& g = placed.grid;
  const Eigen::Vector3d p_O = placed.X_OW * p_W;
  const Eigen::Vector3d lo = g.origin, hi = g.origin + g.voxel * (g.dims - Eigen::Vector3i::Ones()).cast<double>();
  const Eigen::Vector3d b = p_O.cwiseMax(lo).cwiseMin(hi);
  const double outside = (p_O - b).norm();
  if (outside == 0.0) return g.SignedDistance(p_O);
  const double border = g.SignedDistance(b);
  return border >= 0 ? std::hypot(outside, border) : outside;
}

bool BoxMeetsGrid(const PlacedGrid& placed, const OrientedBox& box_W, double margin) {
  // The object lies inside its grid's box: a box clear of that is clear.
  if (!BoxesOverlap(box_W, placed.bounds_W, margin)) return false;
  // The grid's distance is a lower bound outside it, so a box whose centre
  // is farther than its half diagonal cannot touch the object.
  if (DistanceLowerBound(placed, box_W.X_WB.translation()) > box_W.half_extents.norm() + margin) return false;
  // Otherwise test the box's faces cell by cell: a cell's centre farther
  // than margin plus the cell's half diagonal clears the whole cell (the
  // distance is 1-Lipschitz); one nearer than the margin meets the object;
  // one in between is split in four, down to cells of kFinest, where the
  // half diagonal is added. The test is conservative by at most that (0.35
  // mm) instead of the 3.5 mm a fixed 5 mm sampling would add, which
  // rejected a palm the compiler had kept 8 mm clear of a can's side.
  constexpr double kStart = 0.005, kFinest = 0.0005;
  const Eigen::Vector3d& h = box_W.half_extents;
  struct Cell {
    Eigen::Vector3d centre_B;
    double half_u, half_v;
  };
  // Depth first: a 5 mm cell splits at most 4 times before 0.5 mm, each
  // split leaving 3 siblings waiting, so 13 cells at most wait at once (a
  // fixed stack: this runs for every gripper box near an object).
  std::array<Cell, 16> cells;
  size_t waiting = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = std::max(1, int(std::ceil(2 * h[u] / kStart))),
              nv = std::max(1, int(std::ceil(2 * h[v] / kStart)));
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
          Cell c;
          c.centre_B[axis] = side * h[axis];
          c.centre_B[u] = -h[u] + h[u] * (2 * i + 1) / nu;
          c.centre_B[v] = -h[v] + h[v] * (2 * j + 1) / nv;
          c.half_u = h[u] / nu;
          c.half_v = h[v] / nv;
          cells[0] = c;
          waiting = 1;
          while (waiting > 0) {
            const Cell cell = cells[--waiting];
            const double d = DistanceLowerBound(placed, box_W.X_WB * cell.centre_B);
            const double half_diagonal = std::hypot(cell.half_u, cell.half_v);
            if (d >= margin + half_diagonal) continue;
            if (d < margin || 2 * std::max(cell.half_u, cell.half_v) <= kFinest) return true;
            for (int a = -1; a <= 1; a += 2)
              for (int b = -1; b <= 1; b += 2) {
                Cell child = cell;
                child.half_u = cell.half_u / 2;
                child.half_v = cell.half_v / 2;
                child.centre_B[u] += a * child.half_u;
                child.centre_B[v] += b * child.half_v;
                cells[waiting++] = child;
              }
          }
        }
  }
  // An object swallowed whole (its grid's centre, inside it, within the
  // box) meets it though no face does.
  const Eigen::Vector3d centre_B =
      box_W.X_WB.linear().transpose() * (placed.bounds_W.X_WB.translation() - box_W.X_WB.translation());
  return (centre_B.cwiseAbs() - box_W.half_extents).maxCoeff() <= 0 &&
         DistanceLowerBound(placed, placed.bounds_W.X_WB.translation()) < 0;
}

bool CollisionWorld::BoxHitsEnvironment(const OrientedBox& box_W, bool check_target, HitSink* sink) const {
  using O = Contact::Obstacle;
  if (map_ && map_->Collides(box_W, margin_) && Hit(sink, O::kHeightMap, -1)) return true;
  for (size_t k = 0; k < solids_W_.size(); ++k)
    if (BoxesOverlap(box_W, solids_W_[k], margin_) && Hit(sink, O::kSolid, int(k))) return true;
  for (size_t k = 0; k < neighbours_.size(); ++k)
    if (BoxMeetsGrid(neighbours_[k], box_W, margin_) && Hit(sink, O::kNeighbour, int(k))) return true;
  if (check_target && has_target_ && BoxMeetsGrid(target_, box_W, margin_) && Hit(sink, O::kTarget, -1)) return true;
  return sink && sink->any;
}

bool CollisionWorld::GripperCollides(const Eigen::Isometry3d& X_WG, bool check_target) const {
  ++counters_.gripper_checks;
  // The mounted gripper's bodies are in the TCP frame G, jaws as attached.
  const std::vector<RobotBody>& bodies = robot_->bodies();
  for (size_t i = robot_->gripper_body_begin(); i < bodies.size(); ++i)
    for (const CollisionShape& s : bodies[i].shapes) {
      OrientedBox b;
      b.X_WB = X_WG * s.X_LS;
      b.half_extents = 0.5 * s.size;
      if (BoxHitsEnvironment(b, check_target)) return true;
    }
  return false;
}

std::vector<Contact> CollisionWorld::GripperContacts(const Eigen::Isometry3d& X_WG, bool check_target) const {
  std::vector<Contact> contacts;
  const std::vector<RobotBody>& bodies = robot_->bodies();
  for (size_t i = robot_->gripper_body_begin(); i < bodies.size(); ++i)
    for (const CollisionShape& s : bodies[i].shapes) {
      HitSink sink{Contact{}, &contacts};
      sink.base.body = int(i);
      sink.base.box_W.X_WB = X_WG * s.X_LS;
      sink.base.box_W.half_extents = 0.5 * s.size;
      BoxHitsEnvironment(sink.base.box_W, check_target, &sink);
    }
  return contacts;
}

std::vector<Contact> CollisionWorld::RobotContacts(const JointVector& q, bool allow_gripper_target) const {
  std::vector<Contact> contacts;
  RobotContactsImpl(q, allow_gripper_target, &contacts);
  return contacts;
}

bool CollisionWorld::RobotCollides(const JointVector& q, bool allow_gripper_target) const {
  ++counters_.robot_checks;
  return RobotContactsImpl(q, allow_gripper_target, nullptr);
}

bool CollisionWorld::RobotContactsImpl(const JointVector& q, bool allow_gripper_target,
                                       std::vector<Contact>* contacts) const {
  robot_->BodyPoses(q, &X_BL_);
  const std::vector<RobotBody>& bodies = robot_->bodies();
  const int gripper_begin = robot_->gripper_body_begin();
  HitSink collect{Contact{}, contacts};
  HitSink* sink = contacts ? &collect : nullptr;
  Contact& c = collect.base;
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Isometry3d X_WL = X_WB_ * X_BL_[i];
    c.body = int(i);
    c.sphere_radius = 0;
    if (int(i) >= gripper_begin) {
      // Only the fingers may touch the target, and only when allowed: the
      // palm never (as the independent check demands).
      const bool finger = bodies[i].name.rfind("gripper_finger", 0) == 0;
      const bool held = bodies[i].name == "held_object";
      for (const CollisionShape& s : bodies[i].shapes) {
        c.box_W.X_WB = X_WL * s.X_LS;
        c.box_W.half_extents = 0.5 * s.size;
        const bool collides = held ? HeldBoxHitsEnvironment(c.box_W, sink)
                                   : BoxHitsEnvironment(c.box_W, !(allow_gripper_target && finger), sink);
        if (collides && !contacts) return true;
      }
      continue;
    }
    if (bodies[i].joint < 0) continue;  // the base stands where it stands
    for (const CollisionSphere& s : bodies[i].spheres) {
      const Eigen::Vector3d c_W = X_WL * s.center_L;
      if (contacts) {
        c.box_W.X_WB = Eigen::Isometry3d(Eigen::Translation3d(c_W));
        c.box_W.half_extents = Eigen::Vector3d::Constant(s.radius);
        c.sphere_radius = s.radius;
      }
      if (SphereHitsEnvironment(c_W, s.radius, true, sink) && !contacts) return true;
    }
  }
  // Self-collision between the spheres of non-adjacent bodies. Both bodies
  // move, so they close by up to twice what one moves between two checked
  // states: twice the margin.
  // The spheres only bound the shapes (a fat cylinder's end spheres bulge
  // past its cap by centimetres, which blocked the iiwa's wrist beyond 90
  // degrees): a pair whose spheres meet is confirmed on its exact shapes.
  auto spheres_meet = [&](size_t i, size_t j) {
    for (const CollisionSphere& a : bodies[i].spheres) {
      const Eigen::Vector3d pa = X_BL_[i] * a.center_L;
      for (const CollisionSphere& b : bodies[j].spheres) {
        const double r = a.radius + b.radius + 2 * margin_;
        if ((pa - X_BL_[j] * b.center_L).squaredNorm() < r * r) return true;
      }
    }
    return false;
  };
  for (size_t i = 0; i < bodies.size(); ++i)
    for (size_t j = i + 1; j < bodies.size(); ++j) {
      if (robot_->SkipPair(int(i), int(j))) continue;
      if (spheres_meet(i, j) && ShapesWithin(bodies[i], X_BL_[i], bodies[j], X_BL_[j], 2 * margin_)) {
        if (!contacts) return true;
        c.body = int(i);
        c.sphere_radius = 0;
        c.box_W.X_WB = X_WB_ * X_BL_[i];
        c.box_W.half_extents.setZero();
        collect.Add(Contact::Obstacle::kSelf, int(j));
      }
    }
  return contacts && !contacts->empty();
}

}  // namespace graspdb::grasping
