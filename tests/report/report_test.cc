// The report library without a browser: the page's structure, escaping,
// base64 arrays, determinism, atomic writes, and the progress text.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "graspdb/recognition/database.h"
#include "graspdb/report/html_report.h"
#include "graspdb/report/model_report.h"
#include "graspdb/report/progress.h"

namespace graspdb::report {
namespace {

nlohmann::json PageData(const std::string& page) {
  const std::string open = "<script id=\"graspdb-data\" type=\"application/json\">";
  const std::size_t begin = page.find(open) + open.size();
  std::string text = page.substr(begin, page.find("</script>", begin) - begin);
  // The page escapes "</" as "<\/", which JSON reads back as "</".
  return nlohmann::json::parse(text);
}

std::vector<unsigned char> FromBase64(const std::string& text) {
  std::vector<unsigned char> out;
  uint32_t v = 0;
  int bits = 0;
  for (char c : text) {
    const char* p = std::strchr("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/", c);
    if (c == '=' || !p) break;
    v = (v << 6) | uint32_t(p - "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/");
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(uint8_t(v >> bits));
    }
  }
  return out;
}

Document OneView() {
  Document doc;
  doc.title = "a <test> & \"report\"";
  View& view = doc.views.emplace_back();
  view.name = "v";
  Layer& layer = view.AddLayer("points");
  layer.AddPoints({{0.5f, -1.25f, 3.0f}, {1e-3f, 2.0f, -0.0f}}, "#ff0000");
  view.AddLayer("labels").AddLabel({0, 0, 0}, "</script><b>not markup</b>");
  return doc;
}

TEST(HtmlReportTest, PageHasTheViewerTheDataAndNoEarlyScriptEnd) {
  const std::string page = RenderHtml(OneView());
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<title>a &lt;test&gt; &amp; &quot;report&quot;</title>"), std::string::npos);
  // Three scripts (error capture, data, viewer) and exactly three ends: the
  // label's "</script>" did not end one early.
  std::size_t ends = 0;
  for (std::size_t at = page.find("</script>"); at != std::string::npos; at = page.find("</script>", at + 1)) ++ends;
  EXPECT_EQ(ends, 3u);
  EXPECT_GT(page.size(), 300000u) << "the bundled three.js viewer is missing";
  EXPECT_EQ(page.find("<script src="), std::string::npos) << "a report must not load scripts at view time";
  const nlohmann::json data = PageData(page);
  EXPECT_EQ(data["views"][0]["layers"][1]["items"][0]["text"], "</script><b>not markup</b>");
  // Nor can "<!--" in the data change how the parser reads the script.
  Document odd = OneView();
  odd.subtitle = "<!--<script>";
  EXPECT_EQ(RenderHtml(odd).find("<!--"), std::string::npos);
}

TEST(HtmlReportTest, PointsTravelAsExactFloat32) {
  const nlohmann::json data = PageData(RenderHtml(OneView()));
  const std::vector<unsigned char> bytes = FromBase64(data["views"][0]["layers"][0]["items"][0]["p"]);
  ASSERT_EQ(bytes.size(), 6 * sizeof(float));
  float values[6];
  std::memcpy(values, bytes.data(), sizeof values);
  const float expected[6] = {0.5f, -1.25f, 3.0f, 1e-3f, 2.0f, -0.0f};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(values[i], expected[i]) << i;
}

TEST(HtmlReportTest, SameDocumentSameBytes) { EXPECT_EQ(RenderHtml(OneView()), RenderHtml(OneView())); }

TEST(HtmlReportTest, WriteIsAtomicAndFailsWithOneLine) {
  const std::string dir = std::string(GRASPDB_BINARY_DIR) + "/report_test_out";
  std::filesystem::remove_all(dir);
  std::string error;
  ASSERT_TRUE(WriteHtml(OneView(), dir + "/nested/r.html", &error)) << error;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/nested/r.html"));
  // No views: refused, and the old file stays.
  EXPECT_FALSE(WriteHtml(Document{}, dir + "/nested/r.html", &error));
  EXPECT_EQ(error.find('\n'), std::string::npos);
  EXPECT_NE(error.find("at least one view"), std::string::npos);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/nested/r.html") > 300000u);
  EXPECT_FALSE(WriteHtml(OneView(), "/proc/graspdb_no/r.html", &error));
  EXPECT_NE(error.find("/proc/graspdb_no"), std::string::npos);
  // A directory where the file should go: refused before writing, and nothing left behind.
  std::filesystem::create_directories(dir + "/nested/in_the_way/x");
  EXPECT_FALSE(WriteHtml(OneView(), dir + "/nested/in_the_way", &error));
  EXPECT_NE(error.find("is a directory"), std::string::npos) << error;
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/nested/in_the_way/x"));
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/nested"))
    EXPECT_TRUE(entry.path().filename() == "r.html" || entry.path().filename() == "in_the_way")
        << "left behind: " << entry.path();
}

TEST(HtmlReportTest, ColoursParseAndRamp) {
  const Rgb c = ParseColour("#1d2026");
  EXPECT_EQ(int(c.r), 0x1d);
  EXPECT_EQ(int(c.g), 0x20);
  EXPECT_EQ(int(c.b), 0x26);
  const Rgb bad = ParseColour("red");
  EXPECT_EQ(int(bad.r) + int(bad.g) + int(bad.b), 0);
  EXPECT_NE(HeightColour(0), HeightColour(1));
  EXPECT_EQ(HeightColour(-5), HeightColour(0));
  EXPECT_EQ(HeightColour(std::nan("")), HeightColour(0));
  EXPECT_EQ(Fixed(std::nan(""), 2), "-");
}

TEST(ModelReportTest, ShowsEveryPrimitiveEdgeSymmetryAndGrasp) {
  recognition::Database db;
  ASSERT_TRUE(recognition::Database::Load(std::string(GRASPDB_SOURCE_DIR) + "/databases/pipe_tee.graspdb", &db));
  const schema::ArtifactView& a = db.artifact();
  const nlohmann::json data = PageData(RenderHtml(ModelReport(a, "pipe_tee.graspdb")));
  std::map<std::string, int> counts;
  for (const auto& layer : data["views"][0]["layers"])
    if (layer.contains("count")) counts[layer["name"]] = layer["count"];
  EXPECT_EQ(counts["primitives"], int(a.primitives.size()));
  EXPECT_EQ(counts["graph edges"], int(a.edges.size()));
  EXPECT_EQ(counts["symmetry axes"], int(a.symmetries.size()));
  EXPECT_EQ(counts["grasps (coloured by score)"], int(a.grasps.size()));
  EXPECT_EQ(counts["surface samples"], int(a.surface.size()));
  ASSERT_GE(data["tables"].size(), 3u);
  EXPECT_EQ(data["tables"][0]["rows"].size(), a.primitives.size());
}

TEST(ProgressTest, SaysCountElapsedAndEstimate) {
  EXPECT_EQ(Progress::Format(0, 10, 0.4), "0/10  0 s elapsed");
  EXPECT_EQ(Progress::Format(3, 10, 12), "3/10  12 s elapsed, about 28 s left");
  EXPECT_EQ(Progress::Format(2.5, 10, 75), "2.5/10  1 min 15 s elapsed, about 3 min 45 s left");
  EXPECT_EQ(Progress::Format(10, 10, 30), "10/10  30 s elapsed");
}

// Whether a terminal shows it is tested under script(1) (report.progress_on_terminal_only).
TEST(ProgressTest, QuietIsSilent) {
  Progress silent("x", 3, /*quiet=*/true);
  EXPECT_FALSE(silent.enabled());
  EXPECT_FALSE(Progress::Wanted(true));
  silent.Update(1);  // draws nothing, and must not crash
}

}  // namespace
}  // namespace graspdb::report
