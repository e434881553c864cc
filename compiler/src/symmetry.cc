// Candidate rotations from primitive features, confirmed on the surface.
#include "graspdb/compiler/symmetry.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>

namespace graspdb::compiler {
namespace {

// A direction feature of the model, labelled so that only features that
// could map onto each other are paired (the surface check decides).
struct Feature {
  Eigen::Vector3d direction;
  int label;
};

struct Line {
  Eigen::Vector3d point;
  Eigen::Vector3d direction;
};

// Orthonormal frame with x along a and y in the plane of a and b.
Eigen::Matrix3d Frame(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Matrix3d m;
  m.col(0) = a.normalized();
  m.col(1) = (b - b.dot(m.col(0)) * m.col(0)).normalized();
  m.col(2) = m.col(0).cross(m.col(1));
  return m;
}

bool Parallel(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double cos_tol) {
  return std::abs(a.dot(b)) > cos_tol;
}

int RoundedLabel(int kind, double size) { return kind * 100000 + int(std::lround(size * 2000)); }  // 0.5 mm bins

// Largest axis component positive; for a half turn the sign is free, for
// other angles flipping the axis turns theta into 2 pi - theta.
void CanonicalizeAxis(Symmetry* s) {
  int k = 0;
  s->axis.cwiseAbs().maxCoeff(&k);
  if (s->axis[k] < 0) {
    s->axis = -s->axis;
    if (s->kind == SymmetryKind::kDiscreteRotation && std::abs(s->angle - M_PI) > 1e-12) s->angle = 2 * M_PI - s->angle;
  }
  s->point = s->point - s->point.dot(s->axis) * s->axis;  // foot of the origin on the axis
}

// Aligns the candidate rotation R about c to the surface (point-to-point
// Umeyama on closest points), then writes it as a rotation of finite order
// about a line. False if it is not near a symmetry at all.
bool RefineRotation(const MeshQuery& surface, const primitives::OrientedPoints& samples, const Eigen::Vector3d& c,
                    const Eigen::Matrix3d& R, const SymmetryOptions& o, Symmetry* out) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = c - R * c;
  SymmetryOptions loose = o;
  loose.distance_tolerance = 30 * o.distance_tolerance;
  loose.normal_tolerance = 3 * o.normal_tolerance;
  loose.min_inlier_fraction = 0.9;
  if (ConfirmSymmetry(surface, samples, X, loose) < 0) return false;
  const size_t n = std::min(o.check_samples, samples.size());
  const size_t stride = samples.size() / n;
  Eigen::Matrix3Xd from(3, long(n)), to(3, long(n));
  for (int iteration = 0; iteration < 5; ++iteration) {
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d p = samples.positions[k * stride].cast<double>();
      from.col(long(k)) = p;
      to.col(long(k)) = surface.ClosestPoint(X * p);
    }
    X.matrix() = Eigen::umeyama(from, to, false);
  }
  Eigen::AngleAxisd aa(X.linear());
  const double order = std::round(2 * M_PI / aa.angle());
  // Orders above 12 are not told apart from a continuous symmetry by a
  // measured surface; near-identity transforms are no symmetry at all.
  if (!(order >= 2 && order <= 12) || std::abs(2 * M_PI / order - aa.angle()) > 0.02) return false;
  out->kind = SymmetryKind::kDiscreteRotation;
  out->order = uint32_t(order);
  out->angle = 2 * M_PI / order;
  out->axis = aa.axis().normalized();
  // A point on the rotation axis: (I - R) p = t with p . axis = 0.
  const Eigen::Matrix3d Rs = Eigen::AngleAxisd(out->angle, out->axis).toRotationMatrix();
  Eigen::Matrix<double, 4, 3> A;
  A.topRows<3>() = Eigen::Matrix3d::Identity() - Rs;
  A.row(3) = out->axis.transpose();
  Eigen::Vector4d b;
  b.head<3>() = X.translation();
  b[3] = 0;
  out->point = A.colPivHouseholderQr().solve(b);
  return true;
}

}  // namespace

double ConfirmSymmetry(const MeshQuery& surface, const primitives::OrientedPoints& samples, const Eigen::Isometry3d& X,
                       const SymmetryOptions& o) {
  const size_t n = std::min(o.check_samples, samples.size());
  if (n == 0) return -1.0;
  const size_t stride = samples.size() / n;
  const size_t allowed_failures = size_t((1.0 - o.min_inlier_fraction) * double(n));
  const double cos_tol = std::cos(o.normal_tolerance);
  size_t failures = 0;
  double sum_sq = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const size_t i = k * stride;
    const Eigen::Vector3d q = X * samples.positions[i].cast<double>();
    const Eigen::Vector3d m = X.linear() * samples.normals[i].cast<double>();
    size_t face = 0;
    const Eigen::Vector3d c = surface.ClosestPoint(q, &face);
    const double d = (c - q).norm();
    const bool ok = d <= o.distance_tolerance && surface.mesh().FaceNormal(face).dot(m) >= cos_tol;
    if (!ok && ++failures > allowed_failures) return -1.0;
    sum_sq += d * d;
  }
  return std::sqrt(sum_sq / double(n));
}

std::vector<Symmetry> FindSymmetries(const MeshQuery& surface, const primitives::OrientedPoints& samples,
                                     const std::vector<Primitive>& primitives, const SymmetryOptions& o) {
  std::vector<Symmetry> result;
  if (samples.empty()) return result;
  // Every symmetry fixes the surface centroid and permutes its principal
  // axes. The centroid comes from the triangles, exactly: one from random
  // samples is off by ~0.3 mm, enough to fail every discrete candidate.
  const TriangleMesh& mesh = surface.mesh();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double total_area = 0.0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const double a = mesh.FaceArea(f);
    const Eigen::Vector3i& t = mesh.faces[f];
    c += a * (mesh.vertices[size_t(t[0])] + mesh.vertices[size_t(t[1])] + mesh.vertices[size_t(t[2])]) / 3.0;
    total_area += a;
  }
  c /= total_area;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : samples.positions) cov += (p.cast<double>() - c) * (p.cast<double>() - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / double(samples.size()));
  const double line_tol = std::max(10 * o.distance_tolerance, 1e-3);
  const double cos_par = std::cos(2.0 * M_PI / 180.0);

  // Continuous axes: lines through the centroid along cylinder axes, plane
  // normals, sphere-centre lines and principal axes.
  std::vector<Line> lines;
  auto add_line = [&](const Eigen::Vector3d& point, const Eigen::Vector3d& dir) {
    if (dir.norm() < 1e-9) return;
    const Eigen::Vector3d d = dir.normalized();
    const Eigen::Vector3d off = c - point;
    if ((off - off.dot(d) * d).norm() > line_tol) return;  // misses the centroid
    for (const Line& l : lines)
      if (Parallel(l.direction, d, cos_par)) return;
    lines.push_back({point + off.dot(d) * d, d});
  };
  for (const Primitive& p : primitives)
    if (p.type == PrimitiveType::kCylinder) add_line(p.position, p.direction);
  for (size_t i = 0; i < primitives.size(); ++i)
    for (size_t j = i + 1; j < primitives.size(); ++j)
      if (primitives[i].type == PrimitiveType::kSphere && primitives[j].type == PrimitiveType::kSphere)
        add_line(primitives[i].position, primitives[j].position - primitives[i].position);
  for (const Primitive& p : primitives)
    if (p.type == PrimitiveType::kPlane) add_line(c, p.direction);
  for (int k = 2; k >= 0; --k) add_line(c, eig.eigenvectors().col(k));

  // Angles with no small rational relation to 2 pi.
  const double kProbeAngles[] = {0.83, 1.97, 3.47, 4.96};
  for (const Line& l : lines) {
    Symmetry s;
    s.kind = SymmetryKind::kContinuousRotation;
    s.point = l.point;
    s.axis = l.direction;
    double worst = 0.0;
    bool ok = true;
    for (double angle : kProbeAngles) {
      const double r = ConfirmSymmetry(surface, samples, s.Transform(angle), o);
      if (r < 0) {
        ok = false;
        break;
      }
      worst = std::max(worst, r);
    }
    if (!ok) continue;
    s.residual = worst;
    CanonicalizeAxis(&s);
    result.push_back(s);
  }
  const std::vector<Symmetry> continuous = result;
  // Two continuous axes generate every rotation about the centroid (a lone
  // sphere): nothing discrete is left to find.
  if (continuous.size() >= 2) return result;

  // Discrete candidates: rotations about the centroid that map one pair of
  // non-parallel features onto another pair with equal labels and angle.
  // Precise features (fitted axes and normals) first, so the anchor pair is
  // taken from them when they span two directions; centre directions and
  // principal axes only where they do not.
  std::vector<Feature> features;
  for (const Primitive& p : primitives) {
    if (p.type == PrimitiveType::kCylinder) {
      features.push_back({p.direction, RoundedLabel(1, p.radius)});
      features.push_back({-p.direction, RoundedLabel(1, p.radius)});
    } else if (p.type == PrimitiveType::kPlane) {
      features.push_back({p.direction, RoundedLabel(3, 0)});
    }
  }
  for (const Primitive& p : primitives) {
    const int kind = p.type == PrimitiveType::kCylinder ? 2 : p.type == PrimitiveType::kPlane ? 4 : 5;
    features.push_back({p.position - c, RoundedLabel(kind, p.radius)});
  }
  for (int k = 0; k < 3; ++k) {
    features.push_back({eig.eigenvectors().col(k), 6});
    features.push_back({-eig.eigenvectors().col(k), 6});
  }
  features.erase(
      std::remove_if(features.begin(), features.end(), [&](const Feature& f) { return f.direction.norm() < line_tol; }),
      features.end());
  for (Feature& f : features) f.direction.normalize();

  // Anchor pair: the first two non-parallel features.
  int f1 = -1, f2 = -1;
  for (size_t i = 0; i < features.size() && f2 < 0; ++i)
    for (size_t j = i + 1; j < features.size(); ++j)
      if (!Parallel(features[i].direction, features[j].direction, cos_par)) {
        f1 = int(i);
        f2 = int(j);
        break;
      }
  if (f1 < 0) return result;
  const Feature& a1 = features[size_t(f1)];
  const Feature& a2 = features[size_t(f2)];
  const double anchor_angle = std::acos(std::clamp(a1.direction.dot(a2.direction), -1.0, 1.0));
  const Eigen::Matrix3d anchor = Frame(a1.direction, a2.direction);

  std::vector<Eigen::Matrix3d> tried;
  auto implied_by_continuous = [&](const Eigen::Matrix3d& R) {
    for (const Symmetry& s : continuous)
      if ((R * s.axis - s.axis).norm() < 1e-3) return true;  // a rotation about that axis
    return false;
  };
  auto same_modulo_continuous = [&](const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) {
    if ((R1 - R2).norm() < 1e-3) return true;
    for (const Symmetry& s : continuous)
      if (((R1.transpose() * R2) * s.axis - s.axis).norm() < 1e-3) return true;
    return false;
  };
  for (const Feature& g1 : features) {
    if (g1.label != a1.label) continue;
    for (const Feature& g2 : features) {
      if (g2.label != a2.label) continue;
      const double angle = std::acos(std::clamp(g1.direction.dot(g2.direction), -1.0, 1.0));
      if (std::abs(angle - anchor_angle) > 2.0 * o.normal_tolerance) continue;
      const Eigen::Matrix3d R = Frame(g1.direction, g2.direction) * anchor.transpose();
      if ((R - Eigen::Matrix3d::Identity()).norm() < 1e-3) continue;
      if (implied_by_continuous(R)) continue;
      bool seen = false;
      for (const Eigen::Matrix3d& T : tried) seen = seen || same_modulo_continuous(T, R);
      if (seen) continue;
      tried.push_back(R);
      // The features are measured, the symmetry is exact: refine the
      // candidate on the surface, then snap its angle to 2 pi / n.
      Symmetry s;
      if (!RefineRotation(surface, samples, c, R, o, &s)) continue;
      // A flip perpendicular to a continuous axis may use any perpendicular
      // axis through it: take the canonical one, so dumps stay stable.
      for (const Symmetry& axis : continuous) {
        if (s.order == 2 && std::abs(s.axis.dot(axis.axis)) < 1e-3) {
          const Eigen::Vector3d m = axis.axis.cwiseAbs();
          int k = 0;
          while (m[k] > m.minCoeff() + 0.1) ++k;
          const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
          s.axis = (e - e.dot(axis.axis) * axis.axis).normalized();
          const Eigen::Vector3d off = s.point - axis.point;
          s.point = axis.point + off.dot(axis.axis) * axis.axis;  // where the flip axis crosses it
        }
      }
      const double residual = ConfirmSymmetry(surface, samples, s.Transform(), o);
      if (residual < 0) continue;
      s.residual = residual;
      CanonicalizeAxis(&s);
      result.push_back(s);
    }
  }
  // Canonical order of the discrete ones, by angle then axis.
  std::stable_sort(result.begin() + std::ptrdiff_t(continuous.size()), result.end(),
                   [](const Symmetry& x, const Symmetry& y) {
                     auto key = [](const Symmetry& s) {
                       return std::make_tuple(std::lround(s.angle * 1e4), std::lround(s.axis.x() * 1e4),
                                              std::lround(s.axis.y() * 1e4), std::lround(s.axis.z() * 1e4));
                     };
                     return key(x) < key(y);
                   });
  // What is stored goes through sin, cos and sums whose last bits depend on
  // the machine's libm (glibc picks FMA code paths by CPU): rounded to a
  // grid far below any tolerance (1e-9 m, 1e-12 per axis component), then
  // renormalised with IEEE-exact operations, the artifact is byte-identical
  // on every machine.
  auto round = [](double v, double step) { return std::round(v / step) * step; };
  for (Symmetry& s : result) {
    for (int k = 0; k < 3; ++k) {
      s.point[k] = round(s.point[k], 1e-9);
      s.axis[k] = round(s.axis[k], 1e-12);
    }
    s.axis.normalize();
    s.residual = round(s.residual, 1e-9);
  }
  return result;
}

}  // namespace graspdb::compiler
