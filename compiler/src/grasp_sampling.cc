// Grasp candidates from the primitives' parametric forms. Gripper frame G:
// +z approach, +y closing, origin between the fingertips.
#include <algorithm>
#include <cmath>

#include "graspdb/compiler/grasps.h"

namespace graspdb::compiler {
namespace {

// Scores: cylinder sides (0.6-1.0) first, then plane pairs (0.45-0.55) and
// cylinder ends (0.43-0.5), then spheres (0.4) -- the paper prefers cylinders to
// spheres; on a cylinder, the central part first.
constexpr double kCylinderSideBase = 0.6, kCylinderSideCentral = 0.4;
// A tilted side or end grasp ranks below the untilted one at the same place:
// its pads touch the cylinder along a shorter, slanted line.
constexpr double kCylinderTiltPenalty = 0.2;  // per 90 degrees of tilt
constexpr double kCylinderEnd = 0.5;
constexpr double kPlanePairBase = 0.45, kPlanePairCentral = 0.1;
constexpr double kSphere = 0.4;

// X_OG from the approach (z) and closing (y) directions and the TCP position.
Eigen::Isometry3d GraspFrame(const Eigen::Vector3d& z, const Eigen::Vector3d& y, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d zn = z.normalized();
  const Eigen::Vector3d yn = (y - y.dot(zn) * zn).normalized();
  X.linear().col(0) = yn.cross(zn);
  X.linear().col(1) = yn;
  X.linear().col(2) = zn;
  X.translation() = p;
  return X;
}

Grasp Make(GraspKind kind, uint32_t prim, const Eigen::Isometry3d& X_OG, double width, double score,
           const Eigen::Vector3d& params, double standoff) {
  Grasp g;
  g.kind = kind;
  g.primitive = prim;
  g.parameters = params;
  g.X_OG = X_OG;
  g.X_OPre = X_OG * Eigen::Translation3d(0, 0, -standoff);
  g.width = width;
  g.score = std::clamp(score, 0.0, 1.0);
  return g;
}

// Depth of the TCP past a round primitive's centre line: pad centred on it,
// but the palm kept `margin` clear of the surface.
double RoundDepth(const Gripper& gripper, double radius, double margin) {
  return std::min(gripper.pad_length / 2, gripper.finger_size.z() - radius - margin);
}

// Evenly spread unit vectors (Fibonacci lattice), deterministic.
std::vector<Eigen::Vector3d> SphereDirections(size_t n) {
  std::vector<Eigen::Vector3d> dirs;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (size_t i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * double(i) + 1.0) / double(n);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * double(i);
    dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return dirs;
}

bool InsideConvex(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q, double margin) {
  if (poly.size() < 3) return false;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector2d& a = poly[k];
    const Eigen::Vector2d& b = poly[(k + 1) % poly.size()];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (len < 1e-12) continue;
    const double cross = (e.x() * (q - a).y() - e.y() * (q - a).x()) / len;  // > 0 left of a counter-clockwise edge
    if (cross < margin) return false;
  }
  return true;
}

void SampleCylinder(const Primitive& p, uint32_t index, const Gripper& gripper, const GraspSamplingOptions& o,
                    std::vector<Grasp>* out) {
  const Eigen::Vector3d a = p.direction;
  const Eigen::Vector3d r0 = p.reference;
  const Eigen::Vector3d r1 = a.cross(r0);
  const double width = 2 * p.radius;
  const double depth = RoundDepth(gripper, p.radius, o.palm_margin);
  const size_t n_phi = size_t(std::lround(2 * M_PI / o.angle_step));
  // Side grasps: the finger pads (width along the axis) stay on the cylinder.
  // Each is also tilted about its closing axis by every angle of
  // `side_tilts`: the approach leans along the axis, so the palm clears a
  // wall or an overhang beyond one end; the pads still close across the
  // diameter, on the same two lines along the axis.
  const double usable = p.half_length - gripper.finger_size.x() / 2;
  std::vector<double> tilts = {0.0};
  tilts.insert(tilts.end(), o.side_tilts.begin(), o.side_tilts.end());
  if (usable >= 0) {
    const int n_t = int(std::floor(usable / o.cylinder_step));
    for (const double tilt : tilts)
      for (int it = -n_t; it <= n_t; ++it) {
        const double t = it * o.cylinder_step;
        const double score = kCylinderSideBase +
                             kCylinderSideCentral * (1.0 - std::abs(t) / std::max(p.half_length, 1e-9)) -
                             kCylinderTiltPenalty * std::abs(tilt) / (M_PI / 2);
        for (size_t k = 0; k < n_phi; ++k) {
          const double phi = double(k) * 2 * M_PI / double(n_phi);
          const Eigen::Vector3d radial = std::cos(phi) * r0 + std::sin(phi) * r1;
          const Eigen::Vector3d closing = a.cross(-radial);
          // Rotating -radial about the closing axis by `tilt` leans it towards +a.
          const Eigen::Vector3d z = std::cos(tilt) * -radial + std::sin(tilt) * a;
          const Eigen::Vector3d tcp = p.position + t * a + depth * z;
          out->push_back(Make(GraspKind::kCylinderSide, index, GraspFrame(z, closing, tcp), width, score,
                              Eigen::Vector3d(t, phi, tilt), o.pre_grasp_standoff));
        }
      }
  }
  // End grasps: approach along the axis onto either end, pads on the side.
  // Each is also tilted about its closing axis by every angle of
  // `end_tilts`: the palm swings off the axis, to one side, so it clears a
  // wall or a neighbour beside the end; the pads stay in their planes and
  // still touch the same two lines along the axis, over a shorter stretch.
  const double end_depth = std::min(gripper.pad_length, p.half_length);
  const size_t n_roll = std::max<size_t>(1, n_phi / 2);  // the jaws are symmetric: rolls in [0, pi)
  std::vector<double> end_tilts = {0.0};
  end_tilts.insert(end_tilts.end(), o.end_tilts.begin(), o.end_tilts.end());
  for (int end = -1; end <= 1; end += 2) {
    const Eigen::Vector3d axial = -double(end) * a;
    const Eigen::Vector3d tcp = p.position + double(end) * (p.half_length - end_depth) * a;
    for (const double tilt : end_tilts)
      for (size_t k = 0; k < n_roll; ++k) {
        const double roll = double(k) * M_PI / double(n_roll);
        const Eigen::Vector3d y = std::cos(roll) * r0 + std::sin(roll) * r1;
        // Rotating the axial approach about the closing axis y by `tilt`.
        const Eigen::Vector3d z = std::cos(tilt) * axial + std::sin(tilt) * y.cross(axial);
        const double score = kCylinderEnd - kCylinderTiltPenalty * std::abs(tilt) / (M_PI / 2);
        out->push_back(Make(GraspKind::kCylinderEnd, index, GraspFrame(z, y, tcp), width, score,
                            Eigen::Vector3d(end, roll, tilt), o.pre_grasp_standoff));
      }
  }
}

void SampleSphere(const Primitive& p, uint32_t index, const Gripper& gripper, const GraspSamplingOptions& o,
                  std::vector<Grasp>* out) {
  const double depth = RoundDepth(gripper, p.radius, o.palm_margin);
  for (const Eigen::Vector3d& dir : SphereDirections(o.sphere_directions)) {
    const Eigen::Vector3d z = -dir;  // approach towards the centre from `dir`
    const Eigen::Vector3d e1 =
        (std::abs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX()).cross(z).normalized();
    const Eigen::Vector3d e2 = z.cross(e1);
    const double azimuth = std::atan2(dir.y(), dir.x());
    const double elevation = std::asin(std::clamp(dir.z(), -1.0, 1.0));
    for (size_t k = 0; k < o.sphere_rolls; ++k) {
      const double roll = double(k) * M_PI / double(o.sphere_rolls);
      const Eigen::Vector3d y = std::cos(roll) * e1 + std::sin(roll) * e2;
      out->push_back(Make(GraspKind::kSphere, index, GraspFrame(z, y, p.position + depth * z), 2 * p.radius, kSphere,
                          Eigen::Vector3d(azimuth < 0 ? azimuth + 2 * M_PI : azimuth, elevation, roll),
                          o.pre_grasp_standoff));
    }
  }
}

void SamplePlanePair(const std::vector<Primitive>& prims, uint32_t ia, uint32_t ib, const Gripper& gripper,
                     const GraspSamplingOptions& o, std::vector<Grasp>* out) {
  const Primitive& A = prims[ia];
  const Primitive& B = prims[ib];
  // Opposing faces of a solid: anti-parallel outward normals facing away.
  if (A.direction.dot(B.direction) > -std::cos(2.0 * M_PI / 180.0)) return;
  const double width = (A.position - B.position).dot(A.direction);
  if (width <= 0) return;
  const Eigen::Vector3d n = A.direction;
  const Eigen::Vector3d u = A.reference, v = A.PlaneV();
  const Eigen::Vector3d bu = B.reference, bv = B.PlaneV();
  const double extent = [&] {
    double e = 0;
    for (const auto& q : A.polygon) e = std::max(e, q.norm());
    return e;
  }();
  const int n_steps = int(std::floor(extent / o.plane_step));
  for (int iu = -n_steps; iu <= n_steps; ++iu) {
    for (int iv = -n_steps; iv <= n_steps; ++iv) {
      const Eigen::Vector2d q(iu * o.plane_step, iv * o.plane_step);
      if (!InsideConvex(A.polygon, q, o.face_margin)) continue;
      const Eigen::Vector3d on_a = A.position + q.x() * u + q.y() * v;
      const Eigen::Vector3d on_b = on_a - width * n;
      const Eigen::Vector3d rel_b = on_b - B.position;
      if (!InsideConvex(B.polygon, Eigen::Vector2d(rel_b.dot(bu), rel_b.dot(bv)), o.face_margin)) continue;
      const Eigen::Vector3d mid = on_a - 0.5 * width * n;
      const double centrality = 1.0 - std::min(1.0, q.norm() / std::max(extent, 1e-9));
      for (size_t k = 0; k < o.plane_directions; ++k) {
        const double alpha = double(k) * 2 * M_PI / double(o.plane_directions);
        const Eigen::Vector3d z = std::cos(alpha) * u + std::sin(alpha) * v;
        const Eigen::Vector3d tcp = mid + (gripper.pad_length / 2) * z;
        Grasp g = Make(GraspKind::kPlanePair, ia, GraspFrame(z, n, tcp), width,
                       kPlanePairBase + kPlanePairCentral * centrality, Eigen::Vector3d(q.x(), q.y(), alpha),
                       o.pre_grasp_standoff);
        g.secondary = ib;
        out->push_back(g);
      }
    }
  }
}

}  // namespace

std::vector<Grasp> SampleGrasps(const std::vector<Primitive>& primitives, const Gripper& gripper,
                                const GraspSamplingOptions& options) {
  std::vector<Grasp> out;
  for (uint32_t i = 0; i < primitives.size(); ++i) {
    const Primitive& p = primitives[i];
    if (p.type == PrimitiveType::kCylinder) SampleCylinder(p, i, gripper, options, &out);
    if (p.type == PrimitiveType::kSphere) SampleSphere(p, i, gripper, options, &out);
    if (p.type == PrimitiveType::kPlane)
      for (uint32_t j = i + 1; j < primitives.size(); ++j)
        if (primitives[j].type == PrimitiveType::kPlane) SamplePlanePair(primitives, i, j, gripper, options, &out);
  }
  return out;
}

double WeightLever(const Grasp& grasp, const Eigen::Vector3d& com_O) {
  const Eigen::Vector3d closing = grasp.X_OG.linear().col(1);
  const Eigen::Vector3d d = com_O - grasp.X_OG.translation();
  return (d - d.dot(closing) * closing).norm();
}

void RankByWeightTorque(const Eigen::Vector3d& com_O, double reference_length, double weight,
                        std::vector<Grasp>* grasps) {
  if (!(weight > 0) || !(reference_length > 0)) return;
  for (Grasp& g : *grasps)
    g.score = std::clamp(g.score - weight * std::min(1.0, WeightLever(g, com_O) / reference_length), 0.0, 1.0);
}

}  // namespace graspdb::compiler
