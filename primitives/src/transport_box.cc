// The transport box's solids.
#include "graspdb/primitives/transport_box.h"

#include <cmath>

namespace graspdb::primitives {
namespace {

OrientedBox MakeBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  OrientedBox b;
  b.X_WB.translation() = centre;
  b.half_extents = 0.5 * size;
  return b;
}

}  // namespace

std::vector<OrientedBox> TransportBox::Solids() const {
  const double x = 0.5 * inner_size.x(), y = 0.5 * inner_size.y(), t = wall_thickness, h = wall_height;
  const double f = floor_thickness;
  return {
      MakeBox({0, 0, -0.5 * f}, {2 * (x + t), 2 * (y + t), f}),
      MakeBox({-(x + 0.5 * t), 0, 0.5 * h}, {t, 2 * (y + t), h}),
      MakeBox({+(x + 0.5 * t), 0, 0.5 * h}, {t, 2 * (y + t), h}),
      MakeBox({0, -(y + 0.5 * t), 0.5 * h}, {2 * x, t, h}),
      MakeBox({0, +(y + 0.5 * t), 0.5 * h}, {2 * x, t, h}),
      // The table the box stands on: 3 x 3 m, 5 cm thick.
      MakeBox({0, 0, -f - 0.025}, {3.0, 3.0, 0.05}),
  };
}

Eigen::AlignedBox2d TransportBox::InnerXY() const { return {-0.5 * inner_size, 0.5 * inner_size}; }

bool TransportBox::Contains(const Eigen::Vector3d& p, double margin) const {
  return std::abs(p.x()) <= inner_size.x() / 2 + margin && std::abs(p.y()) <= inner_size.y() / 2 + margin &&
         p.z() >= -margin;
}

bool TransportBox::IsValid(std::string* error) const {
  if (!(inner_size.minCoeff() > 0.05 && inner_size.maxCoeff() < 5.0 && wall_height > 0.01 && wall_height < 2.0 &&
        wall_thickness > 0 && floor_thickness > 0)) {
    *error = "transport box: inner size must be in (0.05, 5) m, walls in (0.01, 2) m high, thicknesses > 0";
    return false;
  }
  return true;
}

}  // namespace graspdb::primitives
