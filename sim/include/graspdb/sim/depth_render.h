// The project's own CPU z-buffer: MuJoCo renders only with a GL context,
// and CI has none. Triangles are rasterized with perspective-correct depth
// in double precision, so a plane renders at its exact depth.
#pragma once

#include <cstdint>
#include <vector>

#include "graspdb/compiler/mesh.h"
#include "graspdb/sim/world.h"

namespace graspdb::sim {

// A mesh placed in the world for rendering; label 0 is the background (box).
struct RenderInstance {
  const compiler::TriangleMesh* mesh = nullptr;  // in its own frame O
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  uint16_t label = 0;
};

// Per pixel, row-major (index v * width + u).
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth;      // z in C (m); NaN where nothing was hit
  std::vector<uint16_t> label;   // the RenderInstance label hit; 0xFFFF where nothing was hit
  std::vector<float> incidence;  // cosine of the angle between the ray and the surface normal

  float Depth(int u, int v) const { return depth[size_t(v) * size_t(width) + size_t(u)]; }
};

inline constexpr uint16_t kNoLabel = 0xFFFF;

// Renders the instances from `camera`. A reusable `image` avoids allocation.
void RenderDepth(const PlacedCamera& camera, const std::vector<RenderInstance>& instances, DepthImage* image);

}  // namespace graspdb::sim
