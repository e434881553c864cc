// What the arm must not touch while it reaches for one target object: the
// height map of everything else in the box, the box and table as exact
// solids, the target itself (its artifact's signed-distance grid), and the
// arm's own links. All poses are in the world frame W unless named otherwise.
#pragma once

#include <vector>

#include "graspdb/grasping/height_map.h"
#include "graspdb/grasping/robot_model.h"
#include "graspdb/schema/types.h"

namespace graspdb::grasping {

// Exact tests between oriented boxes and spheres (grown by `margin`).
bool BoxesOverlap(const primitives::OrientedBox& a, const primitives::OrientedBox& b, double margin);
bool SphereOverlapsBox(const Eigen::Vector3d& center, double radius, const primitives::OrientedBox& box, double margin);

// What one robot body meets (CollisionWorld::GripperContacts and
// RobotContacts, for diagnosis: the boolean tests stop at the first).
struct Contact {
  enum class Obstacle { kHeightMap, kSolid, kTarget, kSelf, kNeighbour };
  int body = -1;  // index into robot().bodies()
  Obstacle obstacle = Obstacle::kHeightMap;
  int index = -1;  // the solid (kSolid: into the solids given), the other body (kSelf) or the neighbour (kNeighbour)
  // The body's shape that meets it, in W: a box, or (sphere_radius > 0) a
  // sphere of that radius about box_W's centre.
  primitives::OrientedBox box_W;
  double sphere_radius = 0;
};

// An object's signed-distance grid placed in W (X_OW: W seen from O), with
// the grid's box in W (nothing of the object lies outside it).
struct PlacedGrid {
  DistanceGridView grid;
  Eigen::Isometry3d X_OW = Eigen::Isometry3d::Identity();
  primitives::OrientedBox bounds_W;
  static PlacedGrid At(const DistanceGridView& grid, const Eigen::Isometry3d& X_WO);
};
// A lower bound on the distance from p_W to the object's surface (negative
// inside), valid outside its grid too.
double DistanceLowerBound(const PlacedGrid& placed, const Eigen::Vector3d& p_W);
// Does the box (grown by `margin`) meet the object? Its faces are tested in
// cells against the grid's distance, cells near the margin split down to
// 0.5 mm, so the test is conservative by at most 0.35 mm against the grid
// where it reaches (its padding past the object's bounding box), and by
// the weaker outside bound beyond it. The grid's trilinear distance itself
// may exceed the true one near a convex edge (about 0.3 mm at 5 mm from it
// with 2.5 mm voxels), which the 5 mm sampling's 3.5 mm slack used to hide:
// the margin is that much smaller there.
bool BoxMeetsGrid(const PlacedGrid& placed, const primitives::OrientedBox& box_W, double margin);

struct CollisionCounters {
  long robot_checks = 0, gripper_checks = 0;
};

class CollisionWorld {
 public:
  // `robot` has its gripper attached; `X_WB` is its base in W. The map, the
  // target's grid and the robot must outlive this object.
  CollisionWorld(const RobotModel* robot, const Eigen::Isometry3d& X_WB, const HeightMap* map,
                 std::vector<primitives::OrientedBox> solids_W, double margin);
  // The target: its signed-distance grid at X_WO.
  void SetTarget(const DistanceGridView& grid, const Eigen::Isometry3d& X_WO);
  // A recognised neighbour: its artifact's distance grid at its pose X_WO,
  // an exact obstacle for every body (the held object may brush it while
  // it leaves its rest, as it may the height map).
  void AddNeighbour(const DistanceGridView& grid, const Eigen::Isometry3d& X_WO);
  void AddNeighbours(const std::vector<PlacedGrid>& neighbours) {
    neighbours_.insert(neighbours_.end(), neighbours.begin(), neighbours.end());
  }
  // While it is lifted off the pile, the held object (the robot's
  // "held_object" bodies) may touch the height map (the pile it rests among)
  // and the solids it touches as grasped at q (what it rests on); every
  // other solid it must not. Without this call it must touch nothing.
  void LetHeldObjectLeaveItsRest(const JointVector& q_grasp);

  // The whole arm at q: links and gripper against the map, the solids and
  // the target, and links against each other. With `allow_gripper_target`
  // the fingers may touch the target (the last, straight segment: its
  // grasps were checked against the object offline); the palm never may.
  bool RobotCollides(const JointVector& q, bool allow_gripper_target) const;
  // The robot's mounted gripper alone at X_WG, jaws as attached.
  bool GripperCollides(const Eigen::Isometry3d& X_WG, bool check_target) const;

  // Every body of the mounted gripper at X_WG, or of the whole arm at q,
  // that meets something, once per body and obstacle (empty: free). The
  // same tests as GripperCollides and RobotCollides, which stop at the first.
  std::vector<Contact> GripperContacts(const Eigen::Isometry3d& X_WG, bool check_target) const;
  std::vector<Contact> RobotContacts(const JointVector& q, bool allow_gripper_target) const;

  const RobotModel& robot() const { return *robot_; }
  const std::vector<primitives::OrientedBox>& solids() const { return solids_W_; }
  const Eigen::Isometry3d& X_WB() const { return X_WB_; }
  double margin() const { return margin_; }
  const CollisionCounters& counters() const { return counters_; }

 private:
  // Where a test's hits go for the diagnosis: every obstacle a shape meets,
  // as `base` (its body and shape) with that obstacle, into `contacts`.
  struct HitSink {
    Contact base;
    std::vector<Contact>* contacts = nullptr;
    bool any = false;
    bool Add(Contact::Obstacle obstacle, int index);  // records; false: go on testing
  };
  // Whether a test stops at this hit: always without a sink (the boolean
  // tests); never with one, which records it.
  static bool Hit(HitSink* sink, Contact::Obstacle obstacle, int index);
  // Each test returns whether the shape meets anything; without a sink it
  // stops at the first obstacle, with one it tests them all.
  bool BoxHitsEnvironment(const primitives::OrientedBox& box_W, bool check_target, HitSink* sink = nullptr) const;
  // The held object's box: the solids it may touch are skipped, and the
  // height map too while it leaves its rest.
  bool HeldBoxHitsEnvironment(const primitives::OrientedBox& box_W, HitSink* sink = nullptr) const;
  std::vector<primitives::OrientedBox> HeldBoxes(const JointVector& q) const;
  bool SphereHitsEnvironment(const Eigen::Vector3d& c_W, double r, bool check_target, HitSink* sink = nullptr) const;
  // The arm at q: with `contacts` null, true at the first contact; else
  // every contact (once per body and obstacle) into it.
  bool RobotContactsImpl(const JointVector& q, bool allow_gripper_target, std::vector<Contact>* contacts) const;

  const RobotModel* robot_;
  Eigen::Isometry3d X_WB_;
  const HeightMap* map_;
  std::vector<primitives::OrientedBox> solids_W_;
  double margin_;
  bool held_leaves_rest_ = false;
  std::vector<bool> held_rests_on_;  // per solid
  bool has_target_ = false;
  PlacedGrid target_;
  std::vector<PlacedGrid> neighbours_;
  mutable CollisionCounters counters_;
  mutable std::vector<Eigen::Isometry3d> X_BL_;  // scratch
};

}  // namespace graspdb::grasping
