// The HTML page and the JSON the viewer (report/viewer/viewer.js) reads.
// Bulk arrays travel as base64 of little-endian float32 / uint8 / uint32,
// about a third of the size of JSON numbers and exact.
#include "graspdb/report/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "graspdb/schema/file_io.h"

namespace graspdb::report {
namespace detail {
extern const char kViewerBundle[];  // generated at build time (report/CMakeLists.txt)
}

namespace {

using nlohmann::json;

std::string Base64(const unsigned char* data, std::size_t size) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const uint32_t b0 = data[i], b1 = i + 1 < size ? data[i + 1] : 0, b2 = i + 2 < size ? data[i + 2] : 0;
    const uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[v & 63] : '=';
  }
  return out;
}

template <typename T>
std::string Base64Of(const std::vector<T>& values) {
  static_assert(std::is_trivially_copyable_v<T>);
  return Base64(reinterpret_cast<const unsigned char*>(values.data()), values.size() * sizeof(T));
}

std::string Floats(const std::vector<Eigen::Vector3f>& points) {
  std::vector<float> flat;
  flat.reserve(points.size() * 3);
  for (const Eigen::Vector3f& p : points) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
  return Base64Of(flat);
}

std::string Bytes(const std::vector<Rgb>& colours) {
  std::vector<uint8_t> flat;
  flat.reserve(colours.size() * 3);
  for (const Rgb& c : colours) flat.insert(flat.end(), {c.r, c.g, c.b});
  return Base64Of(flat);
}

// Rounded so the page does not carry float noise; 0.1 µm is far below what is drawn.
double Round(double v) { return std::round(v * 1e7) / 1e7; }

json Matrix(const Eigen::Isometry3d& X) {
  json m = json::array();
  const Eigen::Matrix4d M = X.matrix();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m.push_back(Round(M(r, c)));  // column-major, as three.js reads it
  return m;
}

json Vec(const Eigen::Vector3d& v) { return json::array({Round(v.x()), Round(v.y()), Round(v.z())}); }

json Styled(const char* type, const Colour& colour, double opacity) {
  json j{{"t", type}, {"color", colour}};
  if (opacity < 1.0) j["opacity"] = Round(opacity);
  return j;
}

json ShapeJson(const BodyShape& shape) {
  json j;
  switch (shape.type) {
    case BodyShape::Type::kBox:
      j = {{"t", "box"}, {"size", Vec(shape.size)}};
      break;
    case BodyShape::Type::kCylinder:
      j = {{"t", "cylinder"}, {"r", Round(shape.size.x())}, {"h", Round(shape.size.y())}};
      break;
    case BodyShape::Type::kSphere:
      j = {{"t", "sphere"}, {"r", Round(shape.size.x())}};
      break;
  }
  j["m"] = Matrix(shape.X_BS);
  return j;
}

// Nothing in the data may look like markup to the HTML parser ("</script",
// "<!--"): every '<' becomes \u003c, which JSON reads back as '<'. JSON has
// '<' only inside strings, so this is always valid.
std::string EscapeForScript(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

json TableJson(const Table& table) {
  return json{{"title", table.title}, {"columns", table.columns}, {"rows", table.rows}};
}

// Errors are recorded on <html> before anything else runs, so the browser
// test sees a failure of the bundle itself too.
constexpr const char* kErrorCapture =
    "window.__graspdbErrors=[];function __graspdbError(m){__graspdbErrors.push(String(m));"
    "document.documentElement.dataset.errors=__graspdbErrors.join(' | ');}"
    "addEventListener('error',function(e){__graspdbError(e.message||e);});"
    "addEventListener('unhandledrejection',function(e){__graspdbError(e.reason);});"
    "(function(){var ce=console.error;console.error=function(){__graspdbError(Array.prototype.join.call(arguments,' '));"
    "ce.apply(console,arguments);};})();";

constexpr const char* kStyle = R"css(
html,body{margin:0;height:100%;font:13px/1.4 system-ui,sans-serif;background:#15171b;color:#dde1e7}
body{display:flex}
#side{width:300px;min-width:300px;overflow-y:auto;padding:10px 14px;box-sizing:border-box;border-right:1px solid #333}
#right{flex:1;display:flex;flex-direction:column;min-width:0}
#main{flex:1;position:relative;min-height:200px}
#main canvas{display:block}
.labels{position:absolute;top:0;left:0;pointer-events:auto}
#tables{max-height:38%;overflow:auto;border-top:1px solid #333;padding:4px 10px}
h1{font-size:16px;margin:4px 0}h2{font-size:13px;margin:12px 0 4px;color:#9fb3c8}h3{font-size:12px;margin:8px 0 2px}
.subtitle,.description{color:#aab;margin:4px 0}
label.layer{display:block;cursor:pointer;margin:3px 0}
ul.legend{list-style:none;margin:0 0 4px 18px;padding:0;color:#bbc}
.swatch{display:inline-block;width:10px;height:10px;margin-right:6px;border-radius:2px;vertical-align:middle}
table{border-collapse:collapse;font-size:12px}td,th{border:1px solid #3a3f47;padding:2px 6px;text-align:right}
th{background:#23272e}td:first-child,th:first-child,td:only-child{text-align:left}
.label{font-size:11px;background:rgba(20,22,26,.75);border:1px solid #888;border-radius:3px;padding:0 4px;color:#fff;white-space:nowrap}
.animation input{width:100%}.readout{color:#aab}
select{width:100%;background:#23272e;color:#dde1e7;border:1px solid #444}
button{background:#2c333d;color:#dde1e7;border:1px solid #555;border-radius:3px;padding:2px 10px}
)css";

}  // namespace

Rgb ParseColour(const Colour& colour) {
  Rgb rgb;
  if (colour.size() != 7 || colour[0] != '#') return rgb;
  unsigned v = 0;
  if (std::sscanf(colour.c_str() + 1, "%6x", &v) != 1) return rgb;
  rgb.r = uint8_t(v >> 16);
  rgb.g = uint8_t(v >> 8);
  rgb.b = uint8_t(v);
  return rgb;
}

Layer::Layer(std::string name, bool visible) : name_(std::move(name)), visible_(visible) {}

void Layer::AddPoints(const std::vector<Eigen::Vector3f>& points_W, const std::vector<Rgb>& colours, double size) {
  if (points_W.empty()) return;
  json j{{"t", "points"}, {"p", Floats(points_W)}, {"size", Round(size)}};
  if (colours.size() == points_W.size()) j["c"] = Bytes(colours);
  items_.push_back(j.dump());
}

void Layer::AddPoints(const std::vector<Eigen::Vector3f>& points_W, const Colour& colour, double size) {
  if (points_W.empty()) return;
  items_.push_back(json{{"t", "points"}, {"p", Floats(points_W)}, {"size", Round(size)}, {"color", colour}}.dump());
}

void Layer::AddLines(const std::vector<Eigen::Vector3f>& endpoints_W, const std::vector<Rgb>& colours,
                     const Colour& colour) {
  if (endpoints_W.size() < 2) return;
  json j{{"t", "lines"}, {"p", Floats(endpoints_W)}, {"color", colour}};
  if (colours.size() == endpoints_W.size()) j["c"] = Bytes(colours);
  items_.push_back(j.dump());
}

void Layer::AddMesh(const std::vector<Eigen::Vector3f>& vertices_W, const std::vector<uint32_t>& triangles,
                    const std::vector<Rgb>& colours, const Colour& colour, double opacity) {
  if (triangles.empty()) return;
  json j = Styled("mesh", colour, opacity);
  j["p"] = Floats(vertices_W);
  j["i"] = Base64Of(triangles);
  if (colours.size() == vertices_W.size()) j["c"] = Bytes(colours);
  items_.push_back(j.dump());
}

void Layer::AddBox(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& size, const Colour& colour, double opacity,
                   bool wireframe) {
  json j = Styled("box", colour, opacity);
  j["m"] = Matrix(X_WB);
  j["size"] = Vec(size);
  if (wireframe) j["wire"] = true;
  items_.push_back(j.dump());
}

void Layer::AddCylinder(const Eigen::Isometry3d& X_WC, double radius, double length, const Colour& colour,
                        double opacity) {
  json j = Styled("cylinder", colour, opacity);
  j["m"] = Matrix(X_WC);
  j["r"] = Round(radius);
  j["h"] = Round(length);
  items_.push_back(j.dump());
}

void Layer::AddSphere(const Eigen::Vector3d& p_W, double radius, const Colour& colour, double opacity) {
  json j = Styled("sphere", colour, opacity);
  j["m"] = Matrix(Eigen::Isometry3d(Eigen::Translation3d(p_W)));
  j["r"] = Round(radius);
  items_.push_back(j.dump());
}

void Layer::AddShape(const Eigen::Isometry3d& X_WB, const BodyShape& shape, const Colour& colour, double opacity) {
  BodyShape placed = shape;
  placed.X_BS = X_WB * shape.X_BS;
  json j = ShapeJson(placed);
  j["color"] = colour;
  if (opacity < 1.0) j["opacity"] = Round(opacity);
  items_.push_back(j.dump());
}

void Layer::AddPolygon(const Eigen::Isometry3d& X_WP, const std::vector<Eigen::Vector2d>& vertices_P,
                       const Colour& colour, double opacity) {
  if (vertices_P.size() < 3) return;
  json j = Styled("polygon", colour, opacity);
  j["m"] = Matrix(X_WP);
  json pts = json::array();
  for (const Eigen::Vector2d& v : vertices_P) pts.push_back({Round(v.x()), Round(v.y())});
  j["pts"] = pts;
  items_.push_back(j.dump());
}

void Layer::AddAxes(const Eigen::Isometry3d& X_WF, double size) {
  items_.push_back(json{{"t", "axes"}, {"m", Matrix(X_WF)}, {"size", Round(size)}}.dump());
}

void Layer::AddLabel(const Eigen::Vector3d& p_W, const std::string& text, const Colour& colour) {
  items_.push_back(json{{"t", "label"}, {"pos", Vec(p_W)}, {"text", text}, {"color", colour}}.dump());
}

void Layer::SetAnimation(const Animation& animation) {
  json bodies = json::array();
  for (const Animation::Body& body : animation.bodies) {
    json shapes = json::array();
    for (const BodyShape& s : body.shapes) shapes.push_back(ShapeJson(s));
    json b{{"shapes", shapes}, {"color", body.colour}};
    if (body.opacity < 1.0) b["opacity"] = Round(body.opacity);
    if (body.only_in_state >= 0) b["set"] = body.only_in_state;
    bodies.push_back(b);
  }
  std::vector<float> times(animation.times.begin(), animation.times.end()), poses;
  for (const std::vector<Eigen::Isometry3d>& frame : animation.poses_W)
    for (const Eigen::Isometry3d& X : frame) {
      const Eigen::Quaterniond q(X.linear());
      const Eigen::Vector3d p = X.translation();
      poses.insert(poses.end(), {float(p.x()), float(p.y()), float(p.z()), float(q.x()), float(q.y()), float(q.z()),
                                 float(q.w())});
    }
  json segments = json::array();
  for (const Animation::Segment& s : animation.segments)
    segments.push_back({{"name", s.name}, {"start", Round(s.start)}, {"end", Round(s.end)}});
  animation_ = json{{"bodies", bodies},
                    {"times", Base64Of(times)},
                    {"poses", Base64Of(poses)},
                    {"frame_set", animation.states},
                    {"segments", segments},
                    {"start", Round(animation.start)}}
                   .dump();
}

void Layer::AddLegend(const std::string& label, const Colour& colour) { legend_.emplace_back(label, colour); }

std::string Layer::ToJson() const {
  json legend = json::array();
  for (const auto& [label, colour] : legend_) legend.push_back({{"label", label}, {"color", colour}});
  json head{{"name", name_}, {"visible", visible_}, {"legend", legend}};
  if (count_ >= 0) head["count"] = count_;
  // Items are spliced in as text: they were serialised once, when added.
  std::string out = head.dump();
  out.pop_back();
  out += ",\"items\":[";
  for (std::size_t i = 0; i < items_.size(); ++i) out += (i ? "," : "") + items_[i];
  out += "]";
  if (!animation_.empty()) out += ",\"animation\":" + animation_;
  out += "}";
  return out;
}

Layer& View::AddLayer(const std::string& name, bool visible) {
  layers.emplace_back(name, visible);
  return layers.back();
}

void View::LookAt(const Eigen::Vector3d& target_W, const Eigen::Vector3d& direction, double distance) {
  camera_target_W = target_W;
  camera_position_W = target_W + direction.normalized() * distance;
}

std::string RenderHtml(const Document& document) {
  std::string data = "{";
  data += "\"title\":" + json(document.title).dump() + ",\"subtitle\":" + json(document.subtitle).dump();
  json tables = json::array();
  for (const Table& t : document.tables) tables.push_back(TableJson(t));
  data += ",\"tables\":" + tables.dump() + ",\"views\":[";
  for (std::size_t v = 0; v < document.views.size(); ++v) {
    const View& view = document.views[v];
    json head{{"name", view.name},
              {"description", view.description},
              {"camera", {{"position", Vec(view.camera_position_W)}, {"target", Vec(view.camera_target_W)}}}};
    json view_tables = json::array();
    for (const Table& t : view.tables) view_tables.push_back(TableJson(t));
    head["tables"] = view_tables;
    std::string text = head.dump();
    text.pop_back();
    text += ",\"layers\":[";
    for (std::size_t l = 0; l < view.layers.size(); ++l) text += (l ? "," : "") + view.layers[l].ToJson();
    text += "]}";
    data += (v ? "," : "") + text;
  }
  data += "]}";

  std::string html;
  html.reserve(data.size() + std::strlen(detail::kViewerBundle) + 4096);
  html += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"graspdb\">\n";
  html += "<title>" + EscapeHtml(document.title) + "</title>\n";
  html += "<script>" + std::string(kErrorCapture) + "</script>\n";
  html += "<style>" + std::string(kStyle) + "</style>\n</head>\n<body>\n";
  html += "<div id=\"side\"></div><div id=\"right\"><div id=\"main\"></div><div id=\"tables\"></div></div>\n";
  html += "<script id=\"graspdb-data\" type=\"application/json\">" + EscapeForScript(data) + "</script>\n";
  html += "<script>" + std::string(detail::kViewerBundle) + "</script>\n";
  html += "</body></html>\n";
  return html;
}

bool PrepareOutputPath(const std::string& path, std::string* error) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec || (!parent.empty() && !std::filesystem::is_directory(parent))) {
    if (error) *error = path + ": cannot create " + parent.string() + ": " + (ec ? ec.message() : "not a directory");
    return false;
  }
  if (std::filesystem::is_directory(path)) {
    if (error) *error = path + ": is a directory";
    return false;
  }
  return true;
}

bool WriteHtml(const Document& document, const std::string& path, std::string* error) {
  if (document.views.empty()) {
    if (error) *error = path + ": a report needs at least one view";
    return false;
  }
  if (!PrepareOutputPath(path, error)) return false;
  return schema::WriteFileAtomically(path, RenderHtml(document), error);
}

std::string Fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

Colour ModelColour(std::size_t index) {
  static const char* kPalette[] = {"#4e9bf5", "#f5a142", "#5fd068", "#e85d75", "#b58cf0",
                                   "#42d6d0", "#f0e04e", "#c98a5a"};
  return kPalette[index % (sizeof kPalette / sizeof kPalette[0])];
}

Colour HeightColour(double fraction) {
  const double f = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
  // Blue -> cyan -> yellow -> red, a perceptually ordered ramp.
  const Eigen::Vector3d stops[4] = {{0.20, 0.30, 0.85}, {0.20, 0.80, 0.85}, {0.95, 0.90, 0.25}, {0.90, 0.25, 0.20}};
  const double x = f * 3.0;
  const int i = std::min(2, int(x));
  const Eigen::Vector3d c = stops[i] + (stops[i + 1] - stops[i]) * (x - i);
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", int(c.x() * 255), int(c.y() * 255), int(c.z() * 255));
  return buffer;
}

}  // namespace graspdb::report
