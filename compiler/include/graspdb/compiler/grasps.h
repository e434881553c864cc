// Grasp sampling on each primitive's parametric form and pruning against the
// object itself (FCL). The artifact keeps only grasps whose width fits the
// gripper and whose whole approach, pre-grasp to grasp, is free.
#pragma once

#include <string>
#include <vector>

#include "graspdb/compiler/mesh.h"
#include "graspdb/compiler/mesh_query.h"
#include "graspdb/schema/types.h"

namespace graspdb::compiler {

struct GraspSamplingOptions {
  double cylinder_step = 0.01;       // spacing of side grasps along an axis (m)
  double angle_step = M_PI / 12;     // around a cylinder axis, and roll steps (rad)
  // Extra cylinder-side grasps, each side grasp tilted about its closing axis
  // by these angles (rad, in (-90, 90) degrees, 0 excluded): the approach
  // leans along the cylinder's axis (issue 14: palms that met a wall or the
  // unseen space under a neighbour). Empty: the paper's side grasps only.
  std::vector<double> side_tilts = {-M_PI / 3, -M_PI / 6, M_PI / 6, M_PI / 3};
  // Extra cylinder-end grasps, each end grasp tilted about its closing axis
  // by these angles (rad, in (-90, 90) degrees, 0 excluded): the palm swings
  // off the axis (issue 14: a tee standing by a wall, its branch up, whose
  // end grasps all met the wall with the palm). Empty: axial end grasps only.
  // Not 45 degrees: there the pads touch the pipe over 16 mm, and in physics
  // the object turned out of them (docs/BENCHMARKS.md, fifth session).
  std::vector<double> end_tilts = {-M_PI / 6, M_PI / 6};
  size_t sphere_directions = 48;     // approach directions per sphere
  size_t sphere_rolls = 4;           // closing directions per sphere approach
  double plane_step = 0.01;          // grid spacing on plane pairs (m)
  size_t plane_directions = 8;       // approach directions per plane-pair point
  // Space kept between palm and object (m): more than the runtime's
  // collision margin (PickOptions::collision_margin, 5 mm), or every grasp
  // whose depth it bounds (a can's side grasps) sits on that margin and is
  // rejected at run time; 3 mm more leaves room for the distance grid's
  // bound past its padding.
  double palm_margin = 0.008;
  double face_margin = 0.005;        // plane-pair grasp point inside both faces by (m)
  double pre_grasp_standoff = 0.10;  // pre-grasp distance back along the approach (m)
  // How much the weight's lever lowers a grasp's score (RankByWeightTorque):
  // at most this much, for a centre of mass half the object's diagonal or
  // more off the closing line. 0: scores by primitive only (before issue 14).
  double weight_torque = 0.25;
};

// Every candidate from the primitives' parametric forms, before any check.
// Widths are the object's width across the jaws; scores rank cylinder sides
// (their central part first) over plane pairs and cylinder ends over spheres
// (docs/COMPILER.md).
std::vector<Grasp> SampleGrasps(const std::vector<Primitive>& primitives, const Gripper& gripper,
                                const GraspSamplingOptions& options);

// The lever of an object's weight about a grasp: the distance from the
// centre of mass (com_O, in O) to the closing line, through the TCP along
// G's +y. Two pads resist a turn about that line by friction alone, so a
// grasp far from the centre of mass lets the object swing and slip
// (issue 14: cans and tees held by one end dropped in the carry).
double WeightLever(const Grasp& grasp, const Eigen::Vector3d& com_O);

// Lowers each grasp's score by weight * min(1, lever / reference_length)
// and clamps it to [0, 1]: among grasps of one kind, those nearer the centre
// of mass first. The order of `grasps` is kept (the runtime ranks them).
void RankByWeightTorque(const Eigen::Vector3d& com_O, double reference_length, double weight,
                        std::vector<Grasp>* grasps);

struct PruneReport {
  size_t sampled = 0;
  size_t too_wide = 0;   // width + clearance above the gripper's opening
  size_t colliding = 0;  // the gripper meets the object between pre-grasp and grasp
  size_t kept = 0;
};

// Keeps grasps with width + clearance <= max_opening whose gripper, with the
// jaws at width + clearance, sweeps from pre-grasp to grasp without touching
// the object (the swept volume of each box is tested exactly with FCL, and a
// box entirely inside the solid counts as touching). Order is preserved.
std::vector<Grasp> PruneGrasps(const std::vector<Grasp>& candidates, const TriangleMesh& mesh, const MeshQuery& query,
                               const Gripper& gripper, PruneReport* report);

}  // namespace graspdb::compiler
