// Sub-graph matching and poses from correspondences (model_matching.h, white
// box): a scene that is a shipped model moved by a known pose is matched
// primitive for primitive, and the pose comes back.
#include <gtest/gtest.h>

#include "graspdb/primitives/primitive_graph.h"
#include "graspdb/recognition/database.h"
#include "model_matching.h"
#include "verification.h"

#include <random>

namespace graspdb::recognition::detail {
namespace {

Database Shipped(const std::string& name) {
  Database db;
  const auto r = Database::Load(std::string(GRASPDB_SOURCE_DIR) + "/databases/" + name + ".graspdb", &db);
  EXPECT_TRUE(r) << r.message;
  return db;
}

Primitive Moved(Primitive p, const Eigen::Isometry3d& X_WO) {
  p.position = X_WO * p.position;
  p.direction = X_WO.linear() * p.direction;
  p.reference = X_WO.linear() * p.reference;
  return p;
}

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.12, -0.05, 0.04);
  return X;
}

// Does X_WO put every model primitive onto its corresponding scene primitive?
bool MapsOnto(const Eigen::Isometry3d& X_WO, const std::vector<Primitive>& model, const std::vector<Primitive>& scene,
              const std::vector<Correspondence>& pairs) {
  for (const Correspondence& c : pairs) {
    const Primitive m = Moved(model[c.model], X_WO), &s = scene[c.scene];
    if (m.type == PrimitiveType::kPlane) {
      if (m.direction.dot(s.direction) < 1 - 1e-6 || std::abs((m.position - s.position).dot(s.direction)) > 1e-6)
        return false;
    } else if (m.type == PrimitiveType::kCylinder) {
      if (std::abs(m.direction.dot(s.direction)) < 1 - 1e-6 ||
          (m.position - s.position).cross(s.direction).norm() > 1e-6)
        return false;
    } else if ((m.position - s.position).norm() > 1e-6) {
      return false;
    }
  }
  return true;
}

void ExpectFoundAtItsPose(const std::string& name) {
  const Database db = Shipped(name);
  const schema::ArtifactView& model = db.artifact();
  const Eigen::Isometry3d X_WO = SomePose();
  std::vector<Primitive> scene;
  for (const Primitive& p : model.primitives) scene.push_back(Moved(p, X_WO));
  // Edge attributes are pose-invariant: the scene's graph is the model's.
  const std::vector<PrimitiveEdge> scene_edges = model.edges;
  const std::vector<MatchHypothesis> hyps =
      MatchModel(model.primitives, model.edges, scene, scene_edges, MatchOptions());
  ASSERT_FALSE(hyps.empty()) << name;
  // The best-scoring full match maps the model onto the scene.
  const MatchHypothesis* full = nullptr;
  for (const MatchHypothesis& h : hyps)
    if (h.pairs.size() == model.primitives.size() && (!full || h.score > full->score)) full = &h;
  ASSERT_NE(full, nullptr) << name << ": no hypothesis covers every primitive";
  const std::vector<Eigen::Isometry3d> poses =
      PosesFromCorrespondences(model.primitives, scene, full->pairs, model.symmetries);
  ASSERT_FALSE(poses.empty()) << name;
  bool found = false;
  for (const Eigen::Isometry3d& X : poses) found = found || MapsOnto(X, model.primitives, scene, full->pairs);
  EXPECT_TRUE(found) << name << ": no pose of " << poses.size() << " maps the model onto the scene";
}

TEST(MatchingTest, TheDumbbellMovedIsFoundAtItsPose) { ExpectFoundAtItsPose("dumbbell"); }
TEST(MatchingTest, ThePipeTeeMovedIsFoundAtItsPose) { ExpectFoundAtItsPose("pipe_tee"); }
TEST(MatchingTest, TheBoxMovedIsFoundAtItsPose) { ExpectFoundAtItsPose("box"); }

// The oracle: the share of the placed samples more than `slack` outside
// the box's sides and floor, each sample tested.
double OutsideSampleBySample(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                             const Eigen::AlignedBox3d& box, double slack) {
  const Eigen::Vector3d lo = box.min() - Eigen::Vector3d::Constant(slack),
                        hi = box.max() + Eigen::Vector3d::Constant(slack);
  size_t outside = 0;
  for (size_t i = 0; i < model.surface.size(); ++i) {
    const Eigen::Vector3d p = X_WO * model.surface[i].position.cast<double>();
    outside += p.x() < lo.x() || p.x() > hi.x() || p.y() < lo.y() || p.y() > hi.y() || p.z() < lo.z();
  }
  return double(outside) / double(model.surface.size());
}

// The share of samples through the box's sides counted cell by cell
// (the database's GroupSamples) is the share counted sample by sample,
// exactly, for poses all over a box and through its walls and floor.
TEST(MatchingTest, OutsideTheWorkspaceCellByCellIsTheSameShareAsSampleBySample) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.2, -0.15, 0.0), Eigen::Vector3d(0.2, 0.15, 0.3));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(-0.3, 0.3), y(-0.25, 0.25), z(-0.1, 0.2), turn(-M_PI, M_PI);
  for (const char* name : {"pipe_tee", "box", "dumbbell"}) {
    const Database db = Shipped(name);
    const SampleCells& cells = db.sample_cells();
    int partly = 0;
    for (int k = 0; k < 300; ++k) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = (Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      X.translation() = Eigen::Vector3d(x(rng), y(rng), z(rng));
      const double each = OutsideSampleBySample(db.artifact(), X, box, 0.005);
      ASSERT_EQ(OutsideWorkspace(db.artifact(), X, box, 0.005, cells), each) << name << " pose " << k;
      partly += each > 0 && each < 1;
    }
    EXPECT_GT(partly, 30) << name << ": too few poses straddle a side to test the cells that do";
  }
}

TEST(MatchingTest, APrimitiveOfAnotherRadiusIsNotMatched) {
  const Database db = Shipped("dumbbell");
  const schema::ArtifactView& model = db.artifact();
  std::vector<Primitive> scene;
  for (const Primitive& p : model.primitives) scene.push_back(Moved(p, SomePose()));
  std::vector<uint32_t> spheres;
  for (uint32_t i = 0; i < scene.size(); ++i)
    if (scene[i].type == PrimitiveType::kSphere) {
      scene[i].radius *= 1.6;  // not the dumbbell's head
      spheres.push_back(i);
    }
  ASSERT_FALSE(spheres.empty());
  for (const MatchHypothesis& h : MatchModel(model.primitives, model.edges, scene, model.edges, MatchOptions()))
    for (const Correspondence& c : h.pairs)
      for (uint32_t s : spheres) EXPECT_NE(c.scene, s) << "a sphere of another radius was matched";
}

// A lone dumbbell's scan (pick_physics_bench --lone dumbbell, seed 7013,
// with the pipes' radius in the catalogue): the bar took the points of one
// ball near the junction and looks 15.6 mm longer than the model's, 14.5 mm
// off centre, and that ball was fitted as another cylinder. The bar and the
// other ball are still a match of two primitives; a cylinder longer than
// the bar and a ball's radius besides is not the bar.
TEST(MatchingTest, ABarThatTookPointsOfItsBallIsStillMatchedWithTheOtherBall) {
  const Database db = Shipped("dumbbell");
  const schema::ArtifactView& model = db.artifact();
  const Eigen::Isometry3d X_WO = SomePose();
  uint32_t bar = 0, ball = 0;
  for (uint32_t i = 0; i < model.primitives.size(); ++i) {
    if (model.primitives[i].type == PrimitiveType::kCylinder) bar = i;
    if (model.primitives[i].type == PrimitiveType::kSphere && model.primitives[i].position.x() < 0) ball = i;
  }
  auto scene_with_bar_longer_by = [&](double extra) {
    std::vector<Primitive> scene = {Moved(model.primitives[bar], X_WO), Moved(model.primitives[ball], X_WO)};
    const double towards_ball = (scene[1].position - scene[0].position).dot(scene[0].direction);
    scene[0].half_length += extra;
    scene[0].position -= std::copysign(0.0145, towards_ball) * scene[0].direction;  // towards the other ball
    return scene;
  };
  auto matched_as_a_pair = [&](const std::vector<Primitive>& scene) {
    const std::vector<PrimitiveEdge> edges = {primitives::ComputeEdgeAttributes(scene, 0, 1, primitives::GraphOptions())};
    for (const MatchHypothesis& h : MatchModel(model.primitives, model.edges, scene, edges, MatchOptions()))
      if (h.pairs.size() == 2) return true;
    return false;
  };
  EXPECT_TRUE(matched_as_a_pair(scene_with_bar_longer_by(0.0156)));
  EXPECT_FALSE(matched_as_a_pair(scene_with_bar_longer_by(MatchOptions().length_slack + 0.025 + 0.005)));
}

TEST(MatchingTest, CompatibleNeedsTheSameTypeAndRadius) {
  Primitive a;
  a.type = PrimitiveType::kCylinder;
  a.radius = 0.02;
  a.half_length = 0.05;
  Primitive b = a;
  MatchOptions o;
  EXPECT_TRUE(Compatible(a, b, o));
  b.radius = 0.02 + 2 * o.radius_tolerance;
  EXPECT_FALSE(Compatible(a, b, o));
  b = a;
  b.type = PrimitiveType::kSphere;
  EXPECT_FALSE(Compatible(a, b, o));
}

}  // namespace
}  // namespace graspdb::recognition::detail
