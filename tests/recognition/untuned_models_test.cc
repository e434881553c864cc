// Recognition of models the parameters were not tuned on (issue 17,
// models/test_objects/): a hex bar among cylinders of its size, found by its
// faces; a knob seen as one sphere, found with its stem's direction; plates
// side by side, found from the one plane they show. Each
// is checked against the same recognition with that change switched off,
// so the test fails if the change stops doing its job.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>

#include "graspdb/compiler/catalog.h"
#include "graspdb/compiler/compile.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/schema/writer.h"
#include "recognition_eval.h"  // bench/: scenes, symmetric ADD, scoring

namespace graspdb::recognition {
namespace {

const std::string kCatalog = std::string(GRASPDB_SOURCE_DIR) + "/models/test_objects/catalog.json";

class UntunedModelsTest : public ::testing::Test {
 protected:
  // The untuned models compiled as graspc compiles them, once.
  static void SetUpTestSuite() {
    char dir[] = "/tmp/graspdb_untuned_XXXXXX";
    ASSERT_NE(::mkdtemp(dir), nullptr);
    const compiler::Catalog catalog = compiler::LoadCatalog(kCatalog);
    databases_ = new std::vector<Database>(catalog.models.size());
    for (size_t i = 0; i < catalog.models.size(); ++i) {
      const compiler::CatalogEntry& m = catalog.models[i];
      compiler::CompileReport report;
      const Artifact a =
          compiler::CompileModel(m.mesh_path, catalog.gripper_path, compiler::CatalogEntryOptions(m), &report);
      const std::string path = std::string(dir) + "/" + m.name + ".graspdb";
      std::string error;
      ASSERT_TRUE(schema::WriteArtifactFile(path, a, &error)) << error;
      const auto r = Database::Load(path, &(*databases_)[i]);
      ASSERT_TRUE(r) << r.message;
      ::unlink(path.c_str());
    }
    ::rmdir(dir);
    library_ = new sim::ModelLibrary(kCatalog);
  }
  static void TearDownTestSuite() {
    delete databases_;
    delete library_;
  }
  static std::vector<const Database*> Named(const std::vector<std::string>& names) {
    std::vector<const Database*> out;
    for (const Database& d : *databases_)
      if (std::find(names.begin(), names.end(), d.name()) != names.end()) out.push_back(&d);
    return out;
  }
  // Over scene seeds 1..scenes of piles mixed from `names`, for each of
  // `options` (each scene generated once): the objects of `model` >= 50 %
  // visible, those found, and detections matching nothing.
  struct Found {
    int visible = 0, found = 0, false_detections = 0;
  };
  static std::vector<Found> Recall(const std::vector<std::string>& names, const std::string& model, int scenes,
                                   const std::vector<RecognitionOptions>& options) {
    std::vector<Found> found(options.size());
    const std::vector<const Database*> dbs = Named(names);
    for (int seed = 1; seed <= scenes; ++seed) {
      const bench::EvalScene e =
          bench::MakeScene(uint64_t(seed), library_, 0.2, true, primitives::TransportBox().inner_size, names);
      for (size_t k = 0; k < options.size(); ++k) {
        RecognitionRequest req;
        req.databases = dbs;
        req.scan = &e.cloud;
        req.options = options[k];
        // What is found, not how fast (sanitizer builds are slow).
        req.deadline = std::chrono::steady_clock::now() + std::chrono::minutes(10);
        RecognitionWorkspace ws;
        const RecognitionResult r = Recognize(req, &ws);
        EXPECT_TRUE(r) << r.message;
        std::vector<bench::Detection> detections;
        for (const auto& o : r.objects) detections.push_back({o.model, o.X_WO});
        bench::Score s;
        bench::ScoreScene(e, detections, dbs, &s);
        Found& f = found[k];
        const auto it = s.visible_by_model.find(model);
        if (it != s.visible_by_model.end()) f.visible += it->second.first, f.found += it->second.second;
        f.false_detections += s.detections - s.correct;
      }
    }
    return found;
  }
  static sim::ModelLibrary* library_;
  static std::vector<Database>* databases_;
};
sim::ModelLibrary* UntunedModelsTest::library_ = nullptr;
std::vector<Database>* UntunedModelsTest::databases_ = nullptr;

// Within the Kinect's noise a 30 mm hex bar passes for a 15 mm or 10 mm
// cylinder, and the round pass takes its points first. With the plane pass
// seeing those points too, its faces are found and it is recognised.
TEST_F(UntunedModelsTest, AHexBarAmongCylindersIsFoundByItsFaces) {
  const std::vector<std::string> names = {"hex_bar", "cross", "rod"};
  RecognitionOptions before;
  before.planes_see_round_points = false;
  const std::vector<Found> f = Recall(names, "hex_bar", 6, {RecognitionOptions{}, before});
  const Found &now = f[0], &without = f[1];
  ASSERT_GE(now.visible, 5);
  EXPECT_GE(now.found, (3 * now.visible + 3) / 4) << now.found << " of " << now.visible << " hex bars";
  EXPECT_GT(now.found, without.found);
}

// A knob's stem (radius 10 mm, 25 mm long) is rarely detected: the knob is
// seen as one sphere, whose position fixes everything but the stem's
// direction. Sampled directions, checked against the depth image, find it.
TEST_F(UntunedModelsTest, AKnobSeenAsOneSphereIsFoundWithItsStem) {
  const std::vector<std::string> names = {"knob"};
  RecognitionOptions before;
  before.sample_lone_sphere_rotations = false;
  const std::vector<Found> f = Recall(names, "knob", 4, {RecognitionOptions{}, before});
  const Found &now = f[0], &without = f[1];
  ASSERT_GE(now.visible, 5);
  EXPECT_GE(now.found, now.visible / 2) << now.found << " of " << now.visible << " knobs";
  EXPECT_GT(now.found, without.found);
}

// Plates lying flat side by side show one plane at their common height,
// larger than a plate's face. Taken as a plate face anyway, with the model
// face at either end of it, each plate is found.
TEST_F(UntunedModelsTest, PlatesSideBySideAreFoundFromTheirJointFace) {
  const std::vector<std::string> names = {"plate"};
  RecognitionOptions before;
  before.face_oversize = 1.0;
  const std::vector<Found> f = Recall(names, "plate", 8, {RecognitionOptions{}, before});
  const Found &now = f[0], &without = f[1];
  ASSERT_GE(now.visible, 5);
  // More plates found than false detections added.
  EXPECT_GT(now.found - without.found, now.false_detections - without.false_detections)
      << now.found << " and " << without.found << " of " << now.visible << " plates; false detections "
      << now.false_detections << " and " << without.false_detections;
}

}  // namespace
}  // namespace graspdb::recognition
