// Self-symmetries (FindSymmetries) and grasp sampling (SampleGrasps) on
// procedural shapes whose answers are known in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "graspdb/compiler/compile.h"
#include "graspdb/compiler/grasps.h"
#include "graspdb/compiler/gripper_file.h"
#include "graspdb/compiler/mesh_query.h"
#include "graspdb/compiler/symmetry.h"
#include "test_meshes.h"

namespace graspdb::compiler {
namespace {

struct Found {
  int continuous = 0;
  std::map<int, int> discrete_by_order;  // order -> how many axes
};

CompileOptions Named() {
  CompileOptions o;
  o.name = "test";
  return o;
}

Found SymmetriesOf(const TriangleMesh& mesh) {
  CompileReport report;
  const ModelPrimitives model = DetectModelPrimitives(mesh, Named(), &report);
  const MeshQuery query(mesh);
  SymmetryOptions options;
  options.distance_tolerance = std::max(2.0 * model.detection.epsilon, 2e-4 * model.diagonal);
  options.normal_tolerance = model.detection.normal_angle + 2.0 * M_PI / 180.0;
  Found f;
  for (const Symmetry& s : FindSymmetries(query, model.samples, model.primitives, options)) {
    EXPECT_NEAR(s.axis.norm(), 1.0, 1e-9);
    if (s.kind == SymmetryKind::kContinuousRotation)
      ++f.continuous;
    else
      ++f.discrete_by_order[int(s.order)];
  }
  return f;
}

// Every rotation of the group is listed once (a pick places a grasp at each).
TEST(SymmetryTest, AnOblongBoxHasThreeHalfTurns) {
  const Found f = SymmetriesOf(CheckMesh(testing::BoxMesh({0.03, 0.02, 0.01}), "box", {}));
  EXPECT_EQ(f.continuous, 0);
  EXPECT_EQ(f.discrete_by_order, (std::map<int, int>{{2, 3}}));
}

TEST(SymmetryTest, ASquareBoxHasTheSquaresWholeGroup) {
  // A quarter and three quarters turn about the square's axis (order 4), the
  // half turn about it, and half turns about both sides and both diagonals.
  const Found f = SymmetriesOf(CheckMesh(testing::BoxMesh({0.02, 0.02, 0.035}), "square", {}));
  EXPECT_EQ(f.continuous, 0);
  EXPECT_EQ(f.discrete_by_order, (std::map<int, int>{{2, 5}, {4, 2}}));
}

TEST(SymmetryTest, AShiftedBoxIsNotSymmetricAboutTheOrigin) {
  // The same box, its frame off centre: the symmetries hold about the box's
  // own centre, so their axes pass through it, not through O.
  TriangleMesh mesh = testing::BoxMesh({0.03, 0.02, 0.01});
  for (auto& v : mesh.vertices) v += Eigen::Vector3d(0.05, -0.02, 0.01);
  CompileReport report;
  const TriangleMesh checked = CheckMesh(mesh, "shifted", {});
  const ModelPrimitives model = DetectModelPrimitives(checked, Named(), &report);
  const MeshQuery query(checked);
  SymmetryOptions options;
  options.distance_tolerance = 2e-4 * model.diagonal;
  const std::vector<Symmetry> found = FindSymmetries(query, model.samples, model.primitives, options);
  ASSERT_EQ(found.size(), 3u);
  for (const Symmetry& s : found) {
    const Eigen::Vector3d centre(0.05, -0.02, 0.01);
    EXPECT_LT((s.Transform(s.angle) * centre - centre).norm(), 1e-6) << "the axis misses the box's centre";
  }
}

// The shipped gripper (models/grippers/parallel_jaw.json).
Gripper TestGripper() { return LoadGripper(testing::SourcePath("models/grippers/parallel_jaw.json")); }

Primitive Cylinder(double radius, double half_length) {
  Primitive p;
  p.type = PrimitiveType::kCylinder;
  p.direction = Eigen::Vector3d::UnitZ();
  p.reference = Eigen::Vector3d::UnitX();
  p.radius = radius;
  p.half_length = half_length;
  return p;
}

TEST(GraspSamplingTest, CylinderSidesAreEvenlySpacedAroundAndAlongTheAxis) {
  GraspSamplingOptions o;  // 1 cm along the axis, 15 degrees around it
  const Gripper g = TestGripper();
  const std::vector<Grasp> grasps = SampleGrasps({Cylinder(0.02, 0.05)}, g, o);
  // Along: the pads stay on the 10 cm cylinder, |t| <= 5 cm less half a
  // finger's width, every centimetre. Around: 24 angles, each untilted and at
  // every tilt. Ends: 12 rolls at either end, each untilted and at every tilt.
  const double reach = 0.05 - g.finger_size.x() / 2;
  const int along = 2 * int(std::floor(reach / o.cylinder_step + 1e-9)) + 1;
  std::map<double, int> sides_by_tilt, ends_by_tilt;
  for (const Grasp& gr : grasps) {
    EXPECT_DOUBLE_EQ(gr.width, 0.04);
    // The pre-grasp is the grasp moved back along the approach (+z of G) by the standoff.
    const Eigen::Isometry3d back = gr.X_OG * Eigen::Translation3d(0, 0, -o.pre_grasp_standoff);
    EXPECT_TRUE(back.isApprox(gr.X_OPre, 1e-12));
    const Eigen::Vector3d approach = gr.X_OG.linear().col(2), closing = gr.X_OG.linear().col(1);
    EXPECT_NEAR(approach.norm(), 1.0, 1e-12);
    if (gr.kind == GraspKind::kCylinderSide) {
      // An untilted approach is across the axis; a tilted one leans along it
      // by its tilt, and the jaws still close across the axis.
      const double tilt = gr.parameters.z();
      ++sides_by_tilt[tilt];
      EXPECT_NEAR(approach.dot(Eigen::Vector3d::UnitZ()), std::sin(tilt), 1e-12);
      EXPECT_NEAR(std::abs(closing.dot(Eigen::Vector3d::UnitZ())), 0.0, 1e-12) << "the jaws close across the axis";
      EXPECT_LE(std::abs(gr.parameters.x()), reach + 1e-12);
      // The TCP lies past the centre line, along the approach, by the depth
      // that centres the pads.
      const double depth = std::min(g.pad_length / 2, g.finger_size.z() - 0.02 - o.palm_margin);
      const Eigen::Vector3d on_axis(0, 0, gr.parameters.x());
      EXPECT_NEAR((gr.X_OG.translation() - on_axis - depth * approach).norm(), 0.0, 1e-12);
    } else if (gr.kind == GraspKind::kCylinderEnd) {
      // An untilted end approach is along the axis, onto the end named by
      // the first parameter; a tilted one leans off it by its tilt, about
      // the closing axis, which stays across the axis. The TCP stays on the
      // axis, a pad's length inside the end.
      const double tilt = gr.parameters.z();
      ++ends_by_tilt[tilt];
      const Eigen::Vector3d axial = -gr.parameters.x() * Eigen::Vector3d::UnitZ();
      EXPECT_NEAR(approach.dot(axial), std::cos(tilt), 1e-12);
      // A positive tilt turns the approach towards +x of the untilted frame (y x axial).
      EXPECT_NEAR(approach.dot(closing.cross(axial)), std::sin(tilt), 1e-12);
      EXPECT_NEAR(closing.z(), 0.0, 1e-12) << "the jaws close across the axis";
      const Eigen::Vector3d tip(0, 0, gr.parameters.x() * (0.05 - g.pad_length));
      EXPECT_NEAR((gr.X_OG.translation() - tip).norm(), 0.0, 1e-12);
    }
  }
  ASSERT_EQ(sides_by_tilt.size(), 1 + o.side_tilts.size());
  for (const double tilt : o.side_tilts) EXPECT_EQ(sides_by_tilt[tilt], along * 24) << tilt;
  EXPECT_EQ(sides_by_tilt[0.0], along * 24);
  ASSERT_EQ(ends_by_tilt.size(), 1 + o.end_tilts.size());
  for (const double tilt : o.end_tilts) EXPECT_EQ(ends_by_tilt[tilt], 2 * 12) << tilt;
  EXPECT_EQ(ends_by_tilt[0.0], 2 * 12);
}

TEST(GraspSamplingTest, CentralSideGraspsScoreHigherThanOuterOnes) {
  const std::vector<Grasp> grasps = SampleGrasps({Cylinder(0.02, 0.05)}, TestGripper(), GraspSamplingOptions());
  double centre = -1, outer = 2;
  for (const Grasp& g : grasps) {
    if (g.kind != GraspKind::kCylinderSide) continue;
    if (std::abs(g.parameters.x()) < 1e-9) centre = std::max(centre, g.score);
    if (std::abs(g.parameters.x()) > 0.02) outer = std::min(outer, g.score);
  }
  EXPECT_GT(centre, outer);
}

// The weight's lever is the centre of mass's distance from the closing
// line. Ranked by it, of two side grasps the primitive scores alike (2 cm
// either side of the middle), the one nearer a centre of mass 3 cm along
// the axis comes first, by the lever's share of the weight.
TEST(GraspSamplingTest, GraspsNearerTheCentreOfMassRankFirst) {
  Grasp g;  // TCP at the origin, closing along +y
  EXPECT_NEAR(WeightLever(g, Eigen::Vector3d(0, 0.05, 0)), 0.0, 1e-12);
  EXPECT_NEAR(WeightLever(g, Eigen::Vector3d(0.03, -0.01, 0.04)), 0.05, 1e-12);

  std::vector<Grasp> grasps = SampleGrasps({Cylinder(0.02, 0.05)}, TestGripper(), GraspSamplingOptions());
  const std::vector<Grasp> before = grasps;
  const Eigen::Vector3d com_O(0, 0, 0.03);
  RankByWeightTorque(com_O, 0.06, 0.25, &grasps);
  ASSERT_EQ(grasps.size(), before.size());
  double near = -1, far = -1;  // best untilted side grasp at t = +2 cm and at t = -2 cm
  for (size_t i = 0; i < grasps.size(); ++i) {
    const double lever = WeightLever(before[i], com_O);
    EXPECT_NEAR(grasps[i].score, std::clamp(before[i].score - 0.25 * std::min(1.0, lever / 0.06), 0.0, 1.0), 1e-12);
    const Grasp& k = grasps[i];
    if (k.kind != GraspKind::kCylinderSide || k.parameters.z() != 0) continue;
    if (std::abs(k.parameters.x() - 0.02) < 1e-9) near = std::max(near, k.score);
    if (std::abs(k.parameters.x() + 0.02) < 1e-9) far = std::max(far, k.score);
  }
  EXPECT_GT(near, far + 0.25 * 0.03 / 0.06);
  // Weight 0: the scores as sampled.
  std::vector<Grasp> unranked = before;
  RankByWeightTorque(com_O, 0.06, 0.0, &unranked);
  for (size_t i = 0; i < unranked.size(); ++i) EXPECT_EQ(unranked[i].score, before[i].score);
}

// The farthest any part of the open gripper reaches along +x of O.
double ReachAlongX(const Grasp& grasp, const Gripper& gripper) {
  double reach = -1e9;
  for (const GripperBox& b : gripper.CollisionBoxes(grasp.width + gripper.clearance))
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d sign(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
      reach = std::max(reach, (grasp.X_OG * (b.center_G + b.half_extents.cwiseProduct(sign))).x());
    }
  return reach;
}

// Issue 14: a pipe standing 1 cm from a wall, its end up. The palm is wider
// than the pipe, so every axial end grasp onto the top reaches into the
// wall; a tilted one swings the palm away and stays clear.
TEST(GraspSamplingTest, ATiltedEndGraspClearsAWallThatEveryAxialOneMeets) {
  const Gripper g = TestGripper();
  const double wall_x = 0.02 + 0.01;
  int axial = 0, tilted_clear = 0;
  double nearest = 1;  // the least reach towards the wall of any tilted grasp
  for (const Grasp& gr : SampleGrasps({Cylinder(0.02, 0.05)}, g, GraspSamplingOptions())) {
    if (gr.kind != GraspKind::kCylinderEnd || gr.parameters.x() != 1) continue;
    const double reach = ReachAlongX(gr, g);
    if (!gr.Tilted()) {
      ++axial;
      EXPECT_GT(reach, wall_x) << gr.Key();
      continue;
    }
    nearest = std::min(nearest, reach);
    if (reach < wall_x) {
      ++tilted_clear;
      EXPECT_LT(gr.score, 0.5) << "a tilted end grasp ranks below the axial ones";
    }
  }
  EXPECT_EQ(axial, 12);
  EXPECT_GT(tilted_clear, 0);
  // At 30 degrees the fingertips' outer corners reach furthest: 11 mm x cos 30.
  EXPECT_NEAR(nearest, 0.011 * std::cos(M_PI / 6), 1e-4);
}

TEST(GraspSamplingTest, ACylinderShorterThanAPadHasNoSideGrasps) {
  const std::vector<Grasp> grasps = SampleGrasps({Cylinder(0.02, 0.005)}, TestGripper(), GraspSamplingOptions());
  for (const Grasp& g : grasps) EXPECT_NE(g.kind, GraspKind::kCylinderSide);
}

TEST(GraspSamplingTest, SphereGraspsApproachTheCentreFromEveryDirection) {
  Primitive s;
  s.type = PrimitiveType::kSphere;
  s.position = Eigen::Vector3d(0.01, 0.0, 0.02);
  s.radius = 0.025;
  GraspSamplingOptions o;
  const std::vector<Grasp> grasps = SampleGrasps({s}, TestGripper(), o);
  ASSERT_EQ(grasps.size(), o.sphere_directions * o.sphere_rolls);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Grasp& g : grasps) {
    const Eigen::Vector3d to_centre = (s.position - g.X_OG.translation()).normalized();
    const Eigen::Vector3d approach = g.X_OG.linear().col(2);
    // The TCP sits on the line through the centre along the approach.
    EXPECT_GT(std::abs(to_centre.dot(approach)), 1 - 1e-9);
    mean += approach;
  }
  EXPECT_LT((mean / double(grasps.size())).norm(), 0.05) << "approach directions are not spread over the sphere";
}

}  // namespace
}  // namespace graspdb::compiler
