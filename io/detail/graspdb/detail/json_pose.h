// Build-only helpers shared by the libraries that write graspdb's JSON files
// with nlohmann (io, sim): one 4 x 4 pose layout and one header for every
// file. Not installed: nlohmann stays a private dependency.
#pragma once

#include <initializer_list>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspdb/io/json_output.h"
#include "graspdb/schema/file_format.h"

namespace graspdb::detail {

using OrderedJson = nlohmann::ordered_json;  // keys in insertion order: "format" first

// A pose as four rows of four numbers (docs/FILES.md "Conventions").
inline OrderedJson JsonMatrix4(const Eigen::Isometry3d& X) {
  OrderedJson rows = OrderedJson::array();
  for (int r = 0; r < 4; ++r) rows.push_back({X.matrix()(r, 0), X.matrix()(r, 1), X.matrix()(r, 2), X.matrix()(r, 3)});
  return rows;
}

// {"format": ..., "frames": {id: meaning}}: how every JSON file starts.
inline OrderedJson JsonHeader(const schema::FileFormat& format, std::initializer_list<const char*> frames) {
  OrderedJson described = OrderedJson::object();
  for (const auto& [id, meaning] : io::FrameDescriptions(frames)) described[id] = meaning;
  return {{"format", format.ToString()}, {"frames", described}};
}

}  // namespace graspdb::detail
