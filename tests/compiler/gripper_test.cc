// Gripper description files.
#include <gtest/gtest.h>

#include "graspdb/compiler/error.h"
#include "graspdb/compiler/gripper_file.h"
#include "test_meshes.h"

namespace graspdb::compiler {
namespace {

const char kValid[] = R"({
  "format": "graspdb-gripper/1", "name": "g", "units": "mm",
  "max_opening": 85, "clearance": 10, "pre_grasp_standoff": 100,
  "finger": {"width": 22, "thickness": 10, "length": 50, "pad_length": 35},
  "palm": {"size": [70, 125, 80]}
})";

std::string ParseError(const std::string& text) {
  try {
    ParseGripper(text, "test.json");
  } catch (const CompileError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}

TEST(GripperTest, ShippedGripperLoads) {
  const Gripper g = LoadGripper(testing::SourcePath("models/grippers/parallel_jaw.json"));
  EXPECT_EQ(g.name, "parallel_jaw_85");
  EXPECT_DOUBLE_EQ(g.max_opening, 0.085);
  EXPECT_DOUBLE_EQ(g.pre_grasp_standoff, 0.10);
  EXPECT_DOUBLE_EQ(g.X_FG.translation().z(), 0.13);
}

TEST(GripperTest, UnitsConvertToMetres) {
  const Gripper g = ParseGripper(kValid, "test.json");
  EXPECT_DOUBLE_EQ(g.max_opening, 0.085);
  EXPECT_DOUBLE_EQ(g.palm_size.y(), 0.125);
  // Without tcp_in_flange the TCP sits straight out past palm and fingers.
  EXPECT_NEAR(g.X_FG.translation().z(), 0.13, 1e-12);
}

TEST(GripperTest, CollisionBoxesFollowTheOpening) {
  const Gripper g = ParseGripper(kValid, "test.json");
  const auto boxes = g.CollisionBoxes(0.05);
  ASSERT_EQ(boxes.size(), 3u);
  EXPECT_NEAR(boxes[1].center_G.y() + boxes[1].half_extents.y(), -0.025, 1e-12);  // inner face of the left finger
  EXPECT_NEAR(boxes[2].center_G.y() - boxes[2].half_extents.y(), 0.025, 1e-12);
  EXPECT_NEAR(boxes[1].center_G.z() + boxes[1].half_extents.z(), 0.0, 1e-12);  // fingertips at z = 0
}

TEST(GripperTest, MalformedJsonNamesTheFileAndPosition) {
  const std::string e = ParseError("{\"format\": \"graspdb-gripper/1\", \"name\": ");
  EXPECT_EQ(e.rfind("test.json: malformed gripper file", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(GripperTest, UnknownKeyIsAnError) {
  EXPECT_NE(ParseError(Replace(kValid, "\"clearance\"", "\"clearence\"")).find("'clearence': unknown key"),
            std::string::npos);
}

TEST(GripperTest, BadValuesNameTheField) {
  EXPECT_NE(ParseError(Replace(kValid, "\"max_opening\": 85", "\"max_opening\": -85")).find("'max_opening'"),
            std::string::npos);
  EXPECT_NE(
      ParseError(Replace(kValid, "\"length\": 50", "\"length\": \"long\"")).find("'finger.length': expected a number"),
      std::string::npos);
  EXPECT_NE(ParseError(Replace(kValid, "\"units\": \"mm\"", "\"units\": \"furlong\"")).find("'units'"),
            std::string::npos);
  EXPECT_NE(ParseError(Replace(kValid, "[70, 125, 80]", "[70, 60, 80]")).find("'palm.size'"), std::string::npos);
  EXPECT_NE(ParseError(Replace(kValid, "\"pad_length\": 35", "\"pad_length\": 60")).find("longer than the finger"),
            std::string::npos);
  EXPECT_NE(ParseError(Replace(kValid, "graspdb-gripper/1", "graspdb-gripper/7")).find("'format'"), std::string::npos);
}

TEST(GripperTest, MissingFieldIsNamed) {
  EXPECT_NE(ParseError(Replace(kValid, "\"clearance\": 10,", "")).find("'clearance': missing"), std::string::npos);
}

TEST(GripperTest, MissingAndEmptyFiles) {
  EXPECT_THROW(LoadGripper("/nonexistent/gripper.json"), CompileError);
  EXPECT_THROW(LoadGripper(testing::WriteTempText("", "g.json")), CompileError);
}

}  // namespace
}  // namespace graspdb::compiler
