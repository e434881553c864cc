// Recognition end to end on simulated scans of the shipped models: poses,
// determinism, clouds that are not Kinect frames, and bad requests.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "graspdb/recognition/recognition.h"
#include "recognition_eval.h"  // bench/: scenes, symmetric ADD, scoring

namespace graspdb::recognition {
namespace {

class RecognitionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    library_ = new sim::ModelLibrary(std::string(GRASPDB_SOURCE_DIR) + "/models/objects/catalog.json");
    databases_ = new std::vector<Database>(bench::ModelNames().size());
    for (size_t i = 0; i < databases_->size(); ++i) {
      const auto r = Database::Load(
          std::string(GRASPDB_SOURCE_DIR) + "/databases/" + bench::ModelNames()[i] + ".graspdb", &(*databases_)[i]);
      ASSERT_TRUE(r) << r.message;
    }
  }
  static void TearDownTestSuite() {
    delete databases_;
    delete library_;
  }
  static std::vector<const Database*> All() {
    std::vector<const Database*> out;
    for (const Database& d : *databases_) out.push_back(&d);
    return out;
  }
  static RecognitionResult Run(const ScanCloud& cloud, RecognitionOptions options = {}) {
    RecognitionRequest req;
    req.databases = All();
    req.scan = &cloud;
    req.options = options;
    // What is found, not how fast: under the sanitizers on a loaded machine
    // the 5 s default budget ran out (PastDeadlineTimesOut sets its own).
    req.deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
    RecognitionWorkspace ws;
    return Recognize(req, &ws);
  }
  static bench::Score ScoreOf(const bench::EvalScene& e, const RecognitionResult& r) {
    std::vector<bench::Detection> detections;
    for (const auto& o : r.objects) detections.push_back({o.model, o.X_WO});
    bench::Score s;
    bench::ScoreScene(e, detections, All(), &s);
    return s;
  }
  static sim::ModelLibrary* library_;
  static std::vector<Database>* databases_;
};
sim::ModelLibrary* RecognitionTest::library_ = nullptr;
std::vector<Database>* RecognitionTest::databases_ = nullptr;

// Without sensor noise every clearly visible object is found, nothing else
// is, and ICP brings the pose to within a millimetre.
TEST_F(RecognitionTest, NoiseFreeScanGivesExactPoses) {
  const bench::EvalScene e = bench::MakeScene(3, library_, 0.2, /*noise=*/false);
  const RecognitionResult r = Run(e.cloud);
  ASSERT_TRUE(r) << r.message;
  const bench::Score s = ScoreOf(e, r);
  // Two of this scene's nine are missed today (docs/RECOGNITION.md, "Known
  // shortfalls": a dumbbell whose short bar strip fits a tilted axis, a
  // lying can seen as four facets).
  EXPECT_GE(s.found_visible, s.truth_visible - 2);
  EXPECT_EQ(s.correct, s.detections) << "a detection matches no object";
  std::vector<double> add = s.add, rot = s.rotation;
  ASSERT_FALSE(add.empty());
  std::sort(add.begin(), add.end());
  std::sort(rot.begin(), rot.end());
  EXPECT_LT(add[add.size() / 2], 0.0005);
  EXPECT_LT(rot[rot.size() / 2], 0.2 * M_PI / 180);
  EXPECT_LT(add.back(), 0.01);
  // Ranks follow visible points; supports are disjoint from the background.
  for (size_t i = 0; i < r.objects.size(); ++i) {
    EXPECT_EQ(r.objects[i].rank, int(i) + 1);
    if (i > 0) {
      EXPECT_GE(r.objects[i - 1].visible_points, r.objects[i].visible_points);
    }
  }
  std::vector<char> used(e.cloud.points_C.size(), 0);
  for (const auto& o : r.objects)
    for (int i : o.support) used[size_t(i)] = 1;
  for (int i : r.background) EXPECT_FALSE(used[size_t(i)]);
}

TEST_F(RecognitionTest, NoisyScanFindsTheVisibleObjects) {
  const bench::EvalScene e = bench::MakeScene(7, library_, 0.2, /*noise=*/true);
  const RecognitionResult r = Run(e.cloud);
  ASSERT_TRUE(r) << r.message;
  const bench::Score s = ScoreOf(e, r);
  ASSERT_GT(s.truth_visible, 3);
  EXPECT_GE(s.found_visible, s.truth_visible - 1);
  EXPECT_EQ(s.correct, s.detections);
  std::vector<double> add = s.add;
  std::sort(add.begin(), add.end());
  EXPECT_LT(add[add.size() / 2], 0.003);
}

// Bitwise the same on one thread and on three (more than the machine's two
// cores, so that the hypotheses' verification interleaves).
TEST_F(RecognitionTest, SameInputAndSeedGiveIdenticalResultsWhateverTheThreadCount) {
  const bench::EvalScene e = bench::MakeScene(11, library_, 0.2, true);
  RecognitionOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const RecognitionResult a = Run(e.cloud, one), b = Run(e.cloud, three);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a.hypotheses, b.hypotheses);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].model, b.objects[i].model);
    EXPECT_TRUE(a.objects[i].X_WO.matrix() == b.objects[i].X_WO.matrix());  // bitwise
    EXPECT_EQ(a.objects[i].support, b.objects[i].support);
  }
  EXPECT_EQ(a.background, b.background);
}

// The coarse look and the catalogue index (RecognitionOptions::
// coarse_poses_kept, models_per_primitive_set) only spare work: on a pile
// of the five shipped models they find the same objects at the same poses
// as every pose verified in full, with fewer full verifications. The
// catalogue at one model per primitive set verifies fewer still.
TEST_F(RecognitionTest, TheCoarseLookAndTheCatalogueIndexFindWhatFullVerificationFinds) {
  const bench::EvalScene e = bench::MakeScene(7, library_, 0.2, true);
  RecognitionOptions full, indexed, one_model;
  full.coarse_poses_kept = full.models_per_primitive_set = 0;
  one_model.models_per_primitive_set = 1;
  const RecognitionResult a = Run(e.cloud, full), b = Run(e.cloud, indexed), c = Run(e.cloud, one_model);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a.poses_looked_at, 0u);
  EXPECT_GT(b.poses_looked_at, 0u);
  EXPECT_LT(b.hypotheses, a.hypotheses / 2) << "the coarse look spared less than half the full verifications";
  EXPECT_LT(c.hypotheses, b.hypotheses);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (const RecognizedObject& o : a.objects) {
    const auto same = std::find_if(b.objects.begin(), b.objects.end(), [&](const RecognizedObject& q) {
      return q.model == o.model && (q.X_WO.translation() - o.X_WO.translation()).norm() < 0.002;
    });
    EXPECT_NE(same, b.objects.end()) << o.model << " found with every pose verified, not with the index";
  }
}

// The same scene as an unorganized cloud (valid points only, shuffled):
// normals by k-NN, verification against a z-buffer of the points.
TEST_F(RecognitionTest, UnorganizedCloudStillFindsObjects) {
  const bench::EvalScene e = bench::MakeScene(3, library_, 0.2, false);
  ScanCloud flat;
  flat.X_WC = e.cloud.X_WC;
  flat.has_viewpoint = true;
  for (const Eigen::Vector3f& p : e.cloud.points_C)
    if (p.allFinite()) flat.points_C.push_back(p);
  std::mt19937 rng(5);
  std::shuffle(flat.points_C.begin(), flat.points_C.end(), rng);
  flat.width = uint32_t(flat.points_C.size());
  flat.height = 1;
  const RecognitionResult r = Run(flat);
  ASSERT_TRUE(r) << r.message;
  std::vector<bench::Detection> detections;
  for (const auto& o : r.objects) detections.push_back({o.model, o.X_WO});
  bench::Score s;
  bench::ScoreScene(e, detections, All(), &s);
  EXPECT_GE(s.found_visible, s.truth_visible - 1);
  EXPECT_EQ(s.correct, s.detections);
}

TEST_F(RecognitionTest, EmptyAndAllNanCloudsAreStatuses) {
  ScanCloud empty;
  EXPECT_EQ(Run(empty).status, RecognitionStatus::kNoPoints);
  ScanCloud nan;
  nan.width = 64;
  nan.height = 48;
  nan.points_C.assign(64 * 48, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const RecognitionResult r = Run(nan);
  EXPECT_EQ(r.status, RecognitionStatus::kNoPoints);
  EXPECT_FALSE(r.message.empty());
}

TEST_F(RecognitionTest, BadRequestsAreRejected) {
  const bench::EvalScene e = bench::MakeScene(3, library_, 0.2, false);
  RecognitionWorkspace ws;
  RecognitionRequest no_models;
  no_models.scan = &e.cloud;
  EXPECT_EQ(Recognize(no_models, &ws).status, RecognitionStatus::kInvalidRequest);
  RecognitionOptions bad;
  bad.min_overlap = 1.5;
  const RecognitionResult r = Run(e.cloud, bad);
  EXPECT_EQ(r.status, RecognitionStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("min_overlap"), std::string::npos) << r.message;
}

TEST_F(RecognitionTest, PastDeadlineTimesOut) {
  const bench::EvalScene e = bench::MakeScene(3, library_, 0.2, false);
  RecognitionRequest req;
  req.databases = All();
  req.scan = &e.cloud;
  req.deadline = std::chrono::steady_clock::now();
  RecognitionWorkspace ws;
  EXPECT_EQ(Recognize(req, &ws).status, RecognitionStatus::kTimeout);
  // Without a deadline the finite default budget ends it: here 1 microsecond.
  req.deadline = std::chrono::steady_clock::time_point::max();
  req.options.max_seconds = 1e-6;
  const RecognitionResult r = Recognize(req, &ws);
  EXPECT_EQ(r.status, RecognitionStatus::kTimeout);
  EXPECT_GT(r.timings.preprocess_s, 0) << "what was done is reported";
  req.options.max_seconds = 0;
  EXPECT_EQ(Recognize(req, &ws).status, RecognitionStatus::kInvalidRequest);
}

}  // namespace
}  // namespace graspdb::recognition
