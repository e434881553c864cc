// The graph of neighbouring primitives and the pose-invariant attributes of
// its edges. One code path for model graphs (compiler) and scene graphs
// (runtime), so both measure the same quantities the same way.
#pragma once

#include <cstdint>
#include <vector>

#include "graspdb/primitives/point_set.h"
#include "graspdb/schema/types.h"

namespace graspdb::primitives {

struct GraphOptions {
  // Two primitives are neighbours when some support points of both lie
  // within this distance (m).
  double adjacency_distance = 0.005;
  // Directions closer than this to parallel or perpendicular count as such
  // when choosing which attributes are defined (rad).
  double parallel_angle = 0.035;
};

// Attributes of the edge between primitives `ia` and `ib`, ordered so that
// type(a) <= type(b). FORMAT.md "EDGE" defines them per type pair. `gap` is
// left 0; BuildPrimitiveGraph measures it.
PrimitiveEdge ComputeEdgeAttributes(const std::vector<Primitive>& primitives, uint32_t ia, uint32_t ib,
                                    const GraphOptions& options);

// Edges between all pairs of neighbouring primitives, sorted by (a, b).
std::vector<PrimitiveEdge> BuildPrimitiveGraph(const std::vector<Primitive>& primitives,
                                               const std::vector<std::vector<int>>& supports,
                                               const OrientedPoints& points, const GraphOptions& options);

}  // namespace graspdb::primitives
