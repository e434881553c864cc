#include "drawing.h"

namespace graspdb::report::detail {

Eigen::Isometry3d FrameAlong(const Eigen::Vector3d& p_W, const Eigen::Vector3d& axis_W) {
  const Eigen::Vector3d z = axis_W.norm() > 0 ? axis_W.normalized() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d seed = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (seed - seed.dot(z) * z).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, z.cross(x), z;
  X.translation() = p_W;
  return X;
}

void AddPrimitives(Layer* layer, const Eigen::Isometry3d& X_WO, const std::vector<Primitive>& primitives,
                   const Colour& colour, double opacity) {
  for (const Primitive& p : primitives) {
    switch (p.type) {
      case PrimitiveType::kPlane: {
        Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();
        X_OP.linear() << p.reference.normalized(), p.PlaneV().normalized(), p.direction.normalized();
        X_OP.translation() = p.position;
        layer->AddPolygon(X_WO * X_OP, p.polygon, colour, opacity);
        break;
      }
      case PrimitiveType::kCylinder:
        layer->AddCylinder(X_WO * FrameAlong(p.position, p.direction), p.radius, 2 * p.half_length, colour, opacity);
        break;
      case PrimitiveType::kSphere:
        layer->AddSphere(X_WO * p.position, p.radius, colour, opacity);
        break;
    }
  }
}

void AddGripperOutline(const Gripper& gripper, const Eigen::Isometry3d& X_WG, double opening,
                       std::vector<Eigen::Vector3f>* endpoints_W) {
  const double w = opening / 2, L = gripper.finger_size.z();
  const Eigen::Vector3d points_G[] = {
      {0, -w, 0},  {0, -w, -L}, {0, w, 0},  {0, w, -L},                          // fingers
      {0, -w, -L}, {0, w, -L},  {0, 0, -L}, {0, 0, -L - 0.25 * gripper.palm_size.z()},  // palm edge, stem
  };
  for (const Eigen::Vector3d& p_G : points_G) endpoints_W->push_back((X_WG * p_G).cast<float>());
}

void AddGripperBoxes(Layer* layer, const Gripper& gripper, const Eigen::Isometry3d& X_WG, double opening,
                     const Colour& colour, double opacity) {
  for (const GripperBox& box : gripper.CollisionBoxes(opening))
    layer->AddBox(X_WG * Eigen::Translation3d(box.center_G), 2 * box.half_extents, colour, opacity);
}

}  // namespace graspdb::report::detail
