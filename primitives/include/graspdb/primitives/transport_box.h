// The one box type of graspdb: the transport box the objects lie in
// (DESIGN.md §3), with its floor top at z = 0 in the world frame W and
// centred on the origin, standing on a table; and the oriented box, the
// solid that the box's parts, gripper parts and link bounds are made of.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspdb::primitives {

// A box in the world frame: its centre and axes X_WB, and half its sizes.
struct OrientedBox {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // box centre and axes in W
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // m
};

// An open box: floor top at z = 0, walls from z = 0 up to `wall_height`.
struct TransportBox {
  Eigen::Vector2d inner_size = Eigen::Vector2d(0.6, 0.4);  // x, y (m)
  double wall_height = 0.2;                                // m
  double wall_thickness = 0.01;                            // m
  double floor_thickness = 0.01;                           // m

  // Floor, four walls and the table top below them (3 x 3 m, 5 cm thick),
  // as boxes in W.
  std::vector<OrientedBox> Solids() const;
  // The inner floor, [-x/2, x/2] x [-y/2, y/2] in W.
  Eigen::AlignedBox2d InnerXY() const;
  // Inside the box's inner volume (with `margin` of slack, m)?
  bool Contains(const Eigen::Vector3d& p_W, double margin) const;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

}  // namespace graspdb::primitives
