// Text dump, JSON dump and semantic diff.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "graspdb/schema/dump.h"
#include "test_artifacts.h"

namespace graspdb::schema {
namespace {

using testing::MakeMinimalArtifact;

TEST(DumpTextTest, OneFactPerLineInCanonicalOrder) {
  const std::string text = DumpText(MakeMinimalArtifact());
  EXPECT_EQ(text.rfind("graspdb 1.2\n", 0), 0u);
  EXPECT_NE(text.find("\nmeta name test_object\n"), std::string::npos);
  EXPECT_NE(text.find("\nprimitive p1 cylinder radius=0.020000 "), std::string::npos);
  EXPECT_NE(text.find("\nedge p0-p1 plane-cylinder "), std::string::npos);
  EXPECT_NE(text.find("\nsymmetry s0 continuous "), std::string::npos);
  EXPECT_NE(text.find("\ngrasp cylinder_side/p1/t=+0.0000/phi=0.0 "), std::string::npos);
  EXPECT_NE(text.find("\ngrasp cylinder_side/p1/t=+0.0000/phi=90.0 "), std::string::npos);
  EXPECT_EQ(text.find("-0.000000"), std::string::npos) << "negative zero printed";
}

TEST(DumpTextTest, GraspOrderDoesNotDependOnStorageOrder) {
  Artifact a = MakeMinimalArtifact();
  Artifact b = a;
  std::swap(b.grasps[0], b.grasps[1]);
  EXPECT_EQ(DumpText(a), DumpText(b));
}

TEST(DumpTextTest, FullDumpListsEverySample) {
  const std::string text = DumpText(MakeMinimalArtifact(), DumpOptions{true});
  EXPECT_NE(text.find("\nsurface s3 "), std::string::npos);
  EXPECT_NE(text.find("\ndistance_grid v11 "), std::string::npos);
}

TEST(DumpJsonTest, FollowsTheContract) {
  const nlohmann::json j = nlohmann::json::parse(DumpJson(MakeMinimalArtifact()));
  EXPECT_EQ(j["meta"]["name"], "test_object");
  ASSERT_EQ(j["primitives"].size(), 2u);
  EXPECT_EQ(j["primitives"][0]["type"], "plane");
  EXPECT_EQ(j["primitives"][1]["type"], "cylinder");
  EXPECT_DOUBLE_EQ(j["primitives"][1]["radius"].get<double>(), 0.02);
  EXPECT_EQ(j["edges"].size(), 1u);
  EXPECT_EQ(j["symmetries"].size(), 1u);
  ASSERT_EQ(j["grasps"].size(), 2u);
  const auto& X = j["grasps"][0]["X_OG"];
  ASSERT_EQ(X.size(), 4u);
  for (const auto& row : X) EXPECT_EQ(row.size(), 4u);
  EXPECT_EQ(X[3], nlohmann::json::array({0.0, 0.0, 0.0, 1.0}));
  EXPECT_DOUBLE_EQ(X[2][3].get<double>(), 0.025);
  EXPECT_TRUE(j["grasps"][0].contains("score"));
  EXPECT_TRUE(j["grasps"][0].contains("width"));
}

TEST(DiffTest, IdenticalArtifactsHaveNoDifferences) {
  EXPECT_TRUE(Diff(MakeMinimalArtifact(), MakeMinimalArtifact()).same());
}

TEST(DiffTest, ReportsAChangedRadius) {
  Artifact b = MakeMinimalArtifact();
  b.primitives[1].radius = 0.021;
  const DiffResult d = Diff(MakeMinimalArtifact(), b);
  ASSERT_FALSE(d.same());
  bool found = false;
  for (const auto& l : d.lines)
    found = found || (l.rfind("~ primitive p1 cylinder: radius 0.02000000 -> 0.02100000", 0) == 0);
  EXPECT_TRUE(found) << ::testing::PrintToString(d.lines);
}

TEST(DiffTest, IgnoresChangesBelowTheTolerance) {
  Artifact b = MakeMinimalArtifact();
  b.primitives[1].radius += 1e-9;
  b.grasps[0].X_OG.translation().x() += 1e-9;
  EXPECT_TRUE(Diff(MakeMinimalArtifact(), b).same());
  DiffOptions strict;
  strict.tolerance = 1e-12;
  EXPECT_FALSE(Diff(MakeMinimalArtifact(), b, strict).same());
}

TEST(DiffTest, ReportsAddedAndRemovedGrasps) {
  Artifact b = MakeMinimalArtifact();
  b.grasps.pop_back();
  Grasp g = b.grasps[0];
  g.parameters.x() = 0.01;
  b.grasps.push_back(g);
  const DiffResult d = Diff(MakeMinimalArtifact(), b);
  std::string all;
  for (const auto& l : d.lines) all += l + "\n";
  EXPECT_NE(all.find("- grasp cylinder_side/p1/t=+0.0000/phi=90.0"), std::string::npos) << all;
  EXPECT_NE(all.find("+ grasp cylinder_side/p1/t=+0.0100/phi=0.0"), std::string::npos) << all;
}

TEST(DiffTest, RenumberedPrimitivesAreNotAChange) {
  Artifact b = MakeMinimalArtifact();
  std::swap(b.primitives[0], b.primitives[1]);
  for (auto& e : b.edges) std::swap(e.a, e.b);
  for (auto& g : b.grasps) g.primitive = 0;
  EXPECT_TRUE(Diff(MakeMinimalArtifact(), b).same()) << ::testing::PrintToString(Diff(MakeMinimalArtifact(), b).lines);
}

TEST(DiffTest, ReportsMetaAndSymmetryChanges) {
  Artifact b = MakeMinimalArtifact();
  b.meta.emplace_back("input.model.sha256", "abc");
  b.symmetries.clear();
  const DiffResult d = Diff(MakeMinimalArtifact(), b);
  std::string all;
  for (const auto& l : d.lines) all += l + "\n";
  EXPECT_NE(all.find("+ meta input.model.sha256 abc"), std::string::npos) << all;
  EXPECT_NE(all.find("- symmetry s0 continuous"), std::string::npos) << all;
}

}  // namespace
}  // namespace graspdb::schema
