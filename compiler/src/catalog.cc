// Catalogue files (JSON).
#include "graspdb/compiler/catalog.h"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "graspdb/compiler/error.h"
#include "graspdb/compiler/mesh.h"

namespace graspdb::compiler {

Catalog LoadCatalog(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CompileError(path + ": cannot open the catalogue");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw CompileError(path + ": malformed catalogue: " + e.what());
  }
  auto fail = [&path](const std::string& m) { throw CompileError(path + ": " + m); };
  if (!j.is_object()) fail("a catalogue is a JSON object");
  std::string error;
  if (!schema::CheckFileFormat(j.value("format", ""), kCatalogFormat, &error)) fail(error);
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  auto resolve = [&dir](const std::string& p) { return !p.empty() && p[0] == '/' ? p : dir + p; };
  Catalog c;
  if (!j.contains("gripper") || !j["gripper"].is_string()) fail("\"gripper\" must name a gripper file");
  c.gripper_path = resolve(j["gripper"].get<std::string>());
  if (!j.contains("models") || !j["models"].is_array() || j["models"].empty())
    fail("\"models\" must be a non-empty array");
  std::set<std::string> names;
  for (const auto& m : j["models"]) {
    CatalogEntry e;
    if (!m.is_object() || !m.contains("name") || !m.contains("mesh") || !m["name"].is_string() ||
        !m["mesh"].is_string())
      fail("every model needs \"name\" and \"mesh\" strings, got " + m.dump());
    e.name = m["name"].get<std::string>();
    e.mesh_path = resolve(m["mesh"].get<std::string>());
    e.units = m.value("units", "m");
    double scale;
    if (!UnitScale(e.units, &scale))
      fail("model '" + e.name + "': units must be m, cm, mm or in, got '" + e.units + "'");
    const std::string kind = m.value("kind", "cad");
    if (kind != "cad" && kind != "scan") fail("model '" + e.name + "': kind must be cad or scan, got '" + kind + "'");
    e.scanned = kind == "scan";
    if (!names.insert(e.name).second) fail("model name '" + e.name + "' appears twice");
    c.models.push_back(e);
  }
  return c;
}

}  // namespace graspdb::compiler
