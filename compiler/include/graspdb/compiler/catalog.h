// A catalogue of models to compile together with one gripper
// (models/objects/catalog.json is the shipped one).
#pragma once

#include <string>
#include <vector>

#include "graspdb/schema/file_format.h"

namespace graspdb::compiler {

// The catalogue file this graspdb reads (docs/FILES.md).
inline const schema::FileFormat kCatalogFormat{"catalog", 1, 0};

struct CatalogEntry {
  std::string name;
  std::string mesh_path;  // resolved against the catalogue's directory
  std::string units = "m";
  bool scanned = false;  // "kind": "scan" (default "cad"), see MeshKind
};

struct Catalog {
  std::string gripper_path;  // resolved against the catalogue's directory
  std::vector<CatalogEntry> models;
};

// Throws CompileError naming the file and the offending entry.
Catalog LoadCatalog(const std::string& path);

}  // namespace graspdb::compiler
