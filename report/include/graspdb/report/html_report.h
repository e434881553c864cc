// A self-contained HTML report: one file that opens offline in a browser and
// shows 3D views (three.js, bundled into the page at build time, with orbit
// controls), layers that can be switched on and off, a legend per layer and
// tables. The pick, box-clearing and model reports are built from these parts.
//
// Everything drawn is in the world frame W (z up, metres); a view of a model
// uses the object frame O as its W. Colours are "#rrggbb".
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspdb::report {

using Colour = std::string;

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};
Rgb ParseColour(const Colour& colour);  // "#rrggbb"; black if malformed

// A shape of a body, in the body's frame S (cylinders along its z).
struct BodyShape {
  enum class Type { kBox, kCylinder, kSphere };
  Type type = Type::kBox;
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full x y z; cylinder: r, length; sphere: r
};

// Bodies moving over time: the arm's planned motion. Frame f shows body b at
// poses_W[f][b]; a body with `only_in_state` >= 0 shows only in frames whose
// state is that (0 gripper open, 1 closed: the held object).
struct Animation {
  struct Body {
    std::vector<BodyShape> shapes;
    Colour colour = "#b0b4bc";
    double opacity = 1.0;
    int only_in_state = -1;
  };
  struct Segment {
    std::string name;
    double start = 0, end = 0;  // s
  };
  std::vector<Body> bodies;
  std::vector<double> times;                            // s, ascending
  std::vector<std::vector<Eigen::Isometry3d>> poses_W;  // per frame, per body
  std::vector<int> states;                              // per frame
  std::vector<Segment> segments;
  double start = 0;  // s shown when the page opens
};

// A named group of items, toggled together, with an optional legend.
class Layer {
 public:
  explicit Layer(std::string name, bool visible = true);

  // `points_W` with one colour each (`colours` the same size) or all in `colour`.
  void AddPoints(const std::vector<Eigen::Vector3f>& points_W, const std::vector<Rgb>& colours, double size = 0.004);
  void AddPoints(const std::vector<Eigen::Vector3f>& points_W, const Colour& colour, double size = 0.004);
  // Line segments: endpoints in pairs; `colours` per endpoint or empty for `colour`.
  void AddLines(const std::vector<Eigen::Vector3f>& endpoints_W, const std::vector<Rgb>& colours,
                const Colour& colour = "#ffffff");
  // A triangle mesh; `colours` per vertex or empty for `colour`.
  void AddMesh(const std::vector<Eigen::Vector3f>& vertices_W, const std::vector<uint32_t>& triangles,
               const std::vector<Rgb>& colours, const Colour& colour = "#cccccc", double opacity = 1.0);
  void AddBox(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& size, const Colour& colour, double opacity = 1.0,
              bool wireframe = false);
  void AddCylinder(const Eigen::Isometry3d& X_WC, double radius, double length, const Colour& colour,
                   double opacity = 1.0);
  void AddSphere(const Eigen::Vector3d& p_W, double radius, const Colour& colour, double opacity = 1.0);
  void AddShape(const Eigen::Isometry3d& X_WB, const BodyShape& shape, const Colour& colour, double opacity = 1.0);
  // A flat polygon with vertices (u, v) in the xy plane of frame P.
  void AddPolygon(const Eigen::Isometry3d& X_WP, const std::vector<Eigen::Vector2d>& vertices_P, const Colour& colour,
                  double opacity = 1.0);
  void AddAxes(const Eigen::Isometry3d& X_WF, double size = 0.05);
  void AddLabel(const Eigen::Vector3d& p_W, const std::string& text, const Colour& colour = "#ffffff");
  void SetAnimation(const Animation& animation);

  void AddLegend(const std::string& label, const Colour& colour);
  void set_count(int count) { count_ = count; }  // shown beside the name
  const std::string& name() const { return name_; }
  bool empty() const { return items_.empty() && animation_.empty(); }

  std::string ToJson() const;  // for RenderHtml

 private:
  std::string name_;
  bool visible_ = true;
  int count_ = -1;
  std::vector<std::string> items_;  // each already JSON
  std::vector<std::pair<std::string, Colour>> legend_;
  std::string animation_;  // JSON, or empty
};

struct Table {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

struct View {
  std::string name;
  std::string description;
  Eigen::Vector3d camera_position_W = Eigen::Vector3d(1.0, -1.0, 1.0);
  Eigen::Vector3d camera_target_W = Eigen::Vector3d::Zero();
  std::deque<Layer> layers;  // a deque: AddLayer's references stay valid
  std::vector<Table> tables;  // shown under the report's own while this view is open

  Layer& AddLayer(const std::string& name, bool visible = true);
  // Looks at `target_W` from a distance `distance` along `direction` (from the target).
  void LookAt(const Eigen::Vector3d& target_W, const Eigen::Vector3d& direction, double distance);
};

struct Document {
  std::string title;
  std::string subtitle;
  std::vector<Table> tables;
  std::vector<View> views;  // the first opens; more give a view selector
};

// The page: stylesheet, the bundled viewer and the document as JSON.
// Deterministic: the same document gives the same bytes.
std::string RenderHtml(const Document& document);

// Writes RenderHtml(document) to `path` atomically (temporary file + rename),
// creating missing parent directories. On failure, one line in `error`.
[[nodiscard]] bool WriteHtml(const Document& document, const std::string& path, std::string* error);

// Creates the missing parent directories of `path`, so a tool can find a bad
// report path before its work rather than after. On failure, one line in `error`.
[[nodiscard]] bool PrepareOutputPath(const std::string& path, std::string* error);

// A formatted number for tables: `digits` after the point.
std::string Fixed(double value, int digits);

// Colours used across the reports, so the same thing looks the same in each.
Colour ModelColour(std::size_t index);  // a distinct colour per model (by database index)
Colour HeightColour(double fraction);   // 0 low (blue) .. 1 high (red)

}  // namespace graspdb::report
