// Efficient RANSAC (CGAL) + least-squares refit + fragment merging + extents.
#include "graspdb/primitives/primitive_detection.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <tuple>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>
#include <CGAL/Shape_detection/Efficient_RANSAC.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/property_map.h>

#include "graspdb/primitives/primitive_fit.h"
#include "known_radius_shapes.h"
#include "point_index.h"

namespace graspdb::primitives {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// Each input point carries its index: Efficient RANSAC reorders its input, and
// supports must refer to the caller's points.
using PointNormalIndex = std::tuple<Kernel::Point_3, Kernel::Vector_3, int>;
using PointMap = CGAL::Nth_of_tuple_property_map<0, PointNormalIndex>;
using NormalMap = CGAL::Nth_of_tuple_property_map<1, PointNormalIndex>;
using Traits =
    CGAL::Shape_detection::Efficient_RANSAC_traits<Kernel, std::vector<PointNormalIndex>, PointMap, NormalMap>;
using Ransac = CGAL::Shape_detection::Efficient_RANSAC<Traits>;
// CGAL 5.5's stock cylinder and sphere cluster their inliers on a bitmap of
// their (u, v) parameters. A degenerate shape (a zero axis from three
// nearly coincident samples) gives NaN parameters; the bitmap size is then
// undefined and CGAL writes out of bounds (seen as a crash in
// Shape_base::connected_component on a dense simulated pile). Such shapes
// are clustered with CGAL's k-d tree instead. Costs one extra parameter
// pass per clustering, on the free-radius path only.
template <class Shape>
class FiniteParameterShape : public Shape {
 protected:
  std::size_t connected_component(std::vector<std::size_t>& indices, typename Shape::FT cluster_epsilon) override {
    if (indices.empty()) return 0;
    typename Shape::FT min[] = {0, 0}, max[] = {0, 0}, eps = cluster_epsilon;
    const std::vector<std::size_t>& assigned = this->indices_of_assigned_points();
    std::vector<std::pair<typename Shape::FT, typename Shape::FT>> uv(std::max(indices.size(), assigned.size()));
    this->parameters(assigned, uv, eps, min, max);
    const double cells =
        std::ceil((max[0] - min[0]) / cluster_epsilon) * std::ceil((max[1] - min[1]) / cluster_epsilon);
    if (!std::isfinite(cells) || cells > 1e8) return this->connected_component_kdTree(indices, cluster_epsilon);
    return Shape::connected_component(indices, cluster_epsilon);
  }
};
using RansacPlane = CGAL::Shape_detection::Plane<Traits>;
using RansacCylinder = FiniteParameterShape<CGAL::Shape_detection::Cylinder<Traits>>;
using RansacSphere = FiniteParameterShape<CGAL::Shape_detection::Sphere<Traits>>;
using KnownCylinder = detail::KnownRadiusCylinder<Traits>;
using KnownSphere = detail::KnownRadiusSphere<Traits>;

Eigen::Vector3d ToEigen(const Kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d ToEigen(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }

// Sign convention for undirected axes: the largest component is positive,
// where components within 1e-3 of the largest tie and go to the lower
// coordinate (refit noise is ~1e-5, so a refit never flips the sign).
Eigen::Vector3d CanonicalAxis(Eigen::Vector3d a) {
  a.normalize();
  const double largest = a.cwiseAbs().maxCoeff();
  for (int k = 0; k < 3; ++k)
    if (std::abs(a[k]) > largest - 1e-3) return a[k] < 0 ? Eigen::Vector3d(-a) : a;
  return a;
}

// A unit vector perpendicular to `d`, from the coordinate axis least aligned
// with it (near-ties to the lower axis), so it is stable under small changes.
Eigen::Vector3d CanonicalReference(const Eigen::Vector3d& d) {
  const Eigen::Vector3d m = d.cwiseAbs();
  const double smallest = m.minCoeff();
  int k = 0;
  while (m[k] > smallest + 0.1) ++k;
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
  return (e - e.dot(d) * d).normalized();
}

std::vector<Eigen::Vector3d> Gather(const OrientedPoints& points, const std::vector<int>& support) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(support.size());
  for (int i : support) out.push_back(points.positions[size_t(i)].cast<double>());
  return out;
}

Eigen::Vector3d MeanNormal(const OrientedPoints& points, const std::vector<int>& support) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (int i : support) n += points.normals[size_t(i)].cast<double>();
  return n;
}

// Least-squares refit of a primitive on its support, keeping its type (and
// its radius, when that was predetermined).
void Refit(const OrientedPoints& points, const std::vector<int>& support, bool fixed_radius, Primitive* p) {
  const std::vector<Eigen::Vector3d> pts = Gather(points, support);
  switch (p->type) {
    case PrimitiveType::kPlane: {
      const PlaneFit fit = FitPlane(pts);
      Eigen::Vector3d n = fit.normal;
      if (n.dot(MeanNormal(points, support)) < 0) n = -n;  // outward, as the input normals say
      p->position = fit.point;
      p->direction = n;
      p->fit_rms = fit.rms;
      break;
    }
    case PrimitiveType::kCylinder: {
      CylinderFit init;
      init.point = p->position;
      init.axis = p->direction;
      init.radius = p->radius;
      const CylinderFit fit = FitCylinder(pts, init, fixed_radius ? p->radius : 0.0);
      p->position = fit.point;
      p->direction = CanonicalAxis(fit.axis);
      p->radius = std::abs(fit.radius);
      p->fit_rms = fit.rms;
      break;
    }
    case PrimitiveType::kSphere: {
      SphereFit init;
      init.center = p->position;
      init.radius = p->radius;
      const SphereFit fit = FitSphere(pts, init, fixed_radius ? p->radius : 0.0);
      p->position = fit.center;
      p->radius = std::abs(fit.radius);
      p->fit_rms = fit.rms;
      break;
    }
  }
}

double LineDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& a) {
  return (p - c).cross(a).norm();
}

// Same primitive up to the merge tolerances (geometry only).
bool SameGeometry(const Primitive& a, const Primitive& b, double dist, double angle) {
  if (a.type != b.type) return false;
  const double cos_tol = std::cos(angle);
  switch (a.type) {
    case PrimitiveType::kPlane:
      return a.direction.dot(b.direction) > cos_tol && std::abs((b.position - a.position).dot(a.direction)) < dist &&
             std::abs((a.position - b.position).dot(b.direction)) < dist;
    case PrimitiveType::kCylinder:
      return std::abs(a.direction.dot(b.direction)) > cos_tol && std::abs(a.radius - b.radius) < dist &&
             LineDistance(b.position, a.position, a.direction) < dist &&
             LineDistance(a.position, b.position, b.direction) < dist;
    case PrimitiveType::kSphere:
      return (a.position - b.position).norm() < dist && std::abs(a.radius - b.radius) < dist;
  }
  return false;
}

// True when the support's normals turn with the surface: between their
// 10th and 90th percentile they span at least 30 degrees about the axis (a
// cylinder) or about their mean (a sphere). A strip of a flat face that a
// predetermined-radius cylinder happens to fit has one normal, up to noise.
bool NormalsTurn(const OrientedPoints& points, const std::vector<int>& support, const Primitive& p) {
  if (support.size() < 10) return false;
  std::vector<double> angles;
  angles.reserve(support.size());
  if (p.type == PrimitiveType::kCylinder) {
    const Eigen::Vector3d a = p.direction;
    const Eigen::Vector3d u = CanonicalReference(a), v = a.cross(u);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int i : support) {
      const Eigen::Vector3d n = points.normals[size_t(i)].cast<double>();
      mean += Eigen::Vector2d(n.dot(u), n.dot(v)).normalized();
    }
    const double m = std::atan2(mean.y(), mean.x());
    for (int i : support) {
      const Eigen::Vector3d n = points.normals[size_t(i)].cast<double>();
      angles.push_back(std::remainder(std::atan2(n.dot(v), n.dot(u)) - m, 2 * M_PI));
    }
    std::sort(angles.begin(), angles.end());
    const size_t lo = size_t(0.1 * double(angles.size() - 1)), hi = size_t(0.9 * double(angles.size() - 1));
    // Continuous, too: the two faces at a box's edge spread wide but leave
    // a gap between their normals.
    double gap = 0;
    for (size_t k = lo; k < hi; ++k) gap = std::max(gap, angles[k + 1] - angles[k]);
    return angles[hi] - angles[lo] >= 30.0 * M_PI / 180.0 && gap <= 20.0 * M_PI / 180.0;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : support) mean += points.normals[size_t(i)].cast<double>();
  if (mean.norm() < 1e-9) return true;
  mean.normalize();
  for (int i : support)
    angles.push_back(std::acos(std::clamp(points.normals[size_t(i)].cast<double>().dot(mean), -1.0, 1.0)));
  std::sort(angles.begin(), angles.end());
  return 2 * angles[size_t(0.8 * (angles.size() - 1))] >= 30.0 * M_PI / 180.0;
}

// Points near a RANSAC shape that could belong to the same surface: within
// twice epsilon of it, normals within twice the threshold. A wrong-radius
// shape keeps only a strip of the true surface as its support; this wider
// set still holds the flanks, where the radii part.
std::vector<int> Neighbourhood(const OrientedPoints& points, const detail::PointIndex& index,
                               const std::vector<int>& support, const Primitive& p, const DetectionOptions& o) {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  for (int i : support) centre += points.positions[size_t(i)];
  centre /= float(support.size());
  double reach = 0;
  for (int i : support) reach = std::max(reach, double((points.positions[size_t(i)] - centre).norm()));
  std::vector<int> near, out;
  index.RadiusSearch(centre, reach + 0.02, &near);
  const double cos_tol = std::cos(std::min(2 * o.normal_angle, 0.5 * M_PI));
  for (int i : near) {
    const Eigen::Vector3d x = points.positions[size_t(i)].cast<double>();
    if (SurfaceDistance(p, x) > 2 * o.epsilon) continue;
    Eigen::Vector3d radial = x - p.position;
    if (p.type == PrimitiveType::kCylinder) radial -= radial.dot(p.direction) * p.direction;
    if (radial.normalized().dot(points.normals[size_t(i)].cast<double>()) >= cos_tol) out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// How well `near` fits the shape refit with radius r: the sum of Tukey
// biweights of the residuals (scale 0.7 epsilon), over points whose normals
// agree. A count of inliers would favour the wrong radius: its compromise
// fit gathers points of the neighbouring surfaces loosely, while the right
// radius fits its own surface tightly.
double FitQualityWithRadius(const OrientedPoints& points, const std::vector<int>& near, Primitive p, double r,
                            const DetectionOptions& o, Primitive* fitted) {
  p.radius = r;
  Refit(points, near, true, &p);
  *fitted = p;
  const double cos_tol = std::cos(o.normal_angle);
  const double scale = 0.7 * o.epsilon;
  double quality = 0;
  for (int i : near) {
    const Eigen::Vector3d x = points.positions[size_t(i)].cast<double>();
    const double u = SurfaceDistance(p, x) / scale;
    if (u >= 1) continue;
    Eigen::Vector3d radial = x - p.position;
    if (p.type == PrimitiveType::kCylinder) radial -= radial.dot(p.direction) * p.direction;
    if (radial.normalized().dot(points.normals[size_t(i)].cast<double>()) < cos_tol) continue;
    const double w = 1 - u * u;
    quality += w * w * w;
  }
  return quality;
}

// The primitive refit with each other predetermined radius near its own
// that explains its neighbourhood nearly as well, best first.
std::vector<Primitive> AlternativeRadii(const OrientedPoints& points, const detail::PointIndex& index,
                                        const DetectedPrimitive& d, const DetectionOptions& o) {
  const Primitive& p = d.primitive;
  const std::vector<double>& radii = p.type == PrimitiveType::kCylinder ? o.cylinder_radii : o.sphere_radii;
  const std::vector<int> near = Neighbourhood(points, index, d.support, p, o);
  Primitive unused;
  const double own = FitQualityWithRadius(points, near, p, p.radius, o, &unused);
  std::vector<std::pair<double, Primitive>> found;
  for (double r : radii) {
    if (std::abs(r - p.radius) < 1e-4 || std::abs(r - p.radius) > 2 * o.radius_tolerance) continue;
    Primitive fitted;
    const double value = FitQualityWithRadius(points, near, p, r, o, &fitted);
    if (value < o.alternative_radius_share * own) continue;
    ComputeExtent(points, d.support, o.area_per_point, &fitted);
    found.emplace_back(value, fitted);
  }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Primitive> out;
  for (auto& [value, q] : found) out.push_back(q);
  return out;
}

struct Candidate {
  Primitive primitive;
  std::vector<int> support;
  bool fixed_radius = false;  // a predetermined radius: the refit keeps it
};

size_t MergeFragments(const OrientedPoints& points, const DetectionOptions& o, std::vector<Candidate>* candidates) {
  const double dist = o.merge_distance > 0 ? o.merge_distance : 3 * o.epsilon;
  size_t merged = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (size_t i = 0; i < candidates->size() && !changed; ++i) {
      for (size_t j = i + 1; j < candidates->size() && !changed; ++j) {
        Candidate& a = (*candidates)[i];
        Candidate& b = (*candidates)[j];
        if (!SameGeometry(a.primitive, b.primitive, dist, o.merge_angle)) continue;
        // Coplanar or coaxial but apart (two faces of an L-bracket) stay two.
        const detail::PointIndex index(points.positions, &a.support);
        if (index.MinDistance(points.positions, b.support) > 2 * o.cluster_epsilon) continue;
        a.support.insert(a.support.end(), b.support.begin(), b.support.end());
        std::sort(a.support.begin(), a.support.end());
        a.support.erase(std::unique(a.support.begin(), a.support.end()), a.support.end());
        Refit(points, a.support, a.fixed_radius, &a.primitive);
        candidates->erase(candidates->begin() + std::ptrdiff_t(j));
        ++merged;
        changed = true;
      }
    }
  }
  return merged;
}

}  // namespace

bool DetectionOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    *error = m;
    return false;
  };
  if (!(epsilon > 0 && std::isfinite(epsilon)))
    return fail("epsilon must be > 0 (derive it from the input), got " + std::to_string(epsilon));
  if (!(cluster_epsilon > 0 && std::isfinite(cluster_epsilon)))
    return fail("cluster_epsilon must be > 0, got " + std::to_string(cluster_epsilon));
  if (!(normal_angle > 0 && normal_angle < M_PI / 2))
    return fail("normal_angle must be in (0, pi/2), got " + std::to_string(normal_angle));
  if (!(probability > 0 && probability < 1))
    return fail("probability must be in (0, 1), got " + std::to_string(probability));
  if (min_points < 3) return fail("min_points must be >= 3");
  if (!(alternative_radius_share >= 0 && alternative_radius_share <= 1))
    return fail("alternative_radius_share must be in [0, 1]");
  if (!planes && !cylinders && !spheres) return fail("no primitive type enabled");
  if (!(min_radius >= 0 && max_radius > min_radius))
    return fail("radius range must satisfy 0 <= min_radius < max_radius");
  return true;
}

double SurfaceDistance(const Primitive& p, const Eigen::Vector3d& x) {
  switch (p.type) {
    case PrimitiveType::kPlane:
      return std::abs((x - p.position).dot(p.direction));
    case PrimitiveType::kCylinder:
      return std::abs(LineDistance(x, p.position, p.direction) - p.radius);
    case PrimitiveType::kSphere:
      return std::abs((x - p.position).norm() - p.radius);
  }
  return INFINITY;
}

void ComputeExtent(const OrientedPoints& points, const std::vector<int>& support, double area_per_point, Primitive* p) {
  p->area = double(support.size()) * area_per_point;
  p->polygon.clear();
  if (support.empty()) return;
  switch (p->type) {
    case PrimitiveType::kCylinder: {
      const Eigen::Vector3d a = p->direction;
      double lo = INFINITY, hi = -INFINITY;
      for (int i : support) {
        const double t = (points.positions[size_t(i)].cast<double>() - p->position).dot(a);
        lo = std::min(lo, t);
        hi = std::max(hi, t);
      }
      // The midpoint of the covered interval: independent of where on the
      // axis the fit put its point.
      p->position = p->position + a * (0.5 * (lo + hi));
      p->half_length = 0.5 * (hi - lo);
      p->reference = CanonicalReference(a);
      break;
    }
    case PrimitiveType::kPlane: {
      const Eigen::Vector3d n = p->direction;
      const Eigen::Vector3d u = CanonicalReference(n);
      const Eigen::Vector3d v = n.cross(u);
      std::vector<Kernel::Point_2> projected, hull;
      projected.reserve(support.size());
      for (int i : support) {
        const Eigen::Vector3d d = points.positions[size_t(i)].cast<double>() - p->position;
        projected.emplace_back(d.dot(u), d.dot(v));
      }
      CGAL::convex_hull_2(projected.begin(), projected.end(), std::back_inserter(hull));  // counter-clockwise
      // Area centroid of the hull becomes the plane's position.
      double area2 = 0.0;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (size_t k = 0; k < hull.size(); ++k) {
        const auto& q0 = hull[k];
        const auto& q1 = hull[(k + 1) % hull.size()];
        const double cross = q0.x() * q1.y() - q1.x() * q0.y();
        area2 += cross;
        c += cross * Eigen::Vector2d(q0.x() + q1.x(), q0.y() + q1.y());
      }
      if (std::abs(area2) > 1e-18) c /= 3.0 * area2;
      p->position = p->position + c.x() * u + c.y() * v;
      p->reference = u;
      for (const auto& q : hull) p->polygon.emplace_back(q.x() - c.x(), q.y() - c.y());
      break;
    }
    case PrimitiveType::kSphere:
      break;
  }
}

DetectionResult DetectPrimitives(const OrientedPoints& points, const DetectionOptions& o) {
  DetectionResult result;
  if (points.size() < o.min_points) {
    result.unassigned_points = points.size();
    return result;
  }
  std::vector<PointNormalIndex> input;
  input.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points.positions[i];
    const Eigen::Vector3f& n = points.normals[i];
    input.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()), int(i));
  }

  // Reseed CGAL's thread-local generator: it is seeded from the clock.
  CGAL::get_default_random() = CGAL::Random(o.seed);
  Ransac ransac;
  ransac.set_input(input);
  if (o.planes) ransac.add_shape_factory<RansacPlane>();
  // Predetermined radii replace the free-radius shapes of their type.
  detail::PredeterminedRadii radii{o.cylinder_radii, o.sphere_radii, o.radius_tolerance};
  const detail::RadiiScope scope(&radii);
  if (o.cylinders && radii.cylinder.empty()) ransac.add_shape_factory<RansacCylinder>();
  if (o.cylinders && !radii.cylinder.empty()) ransac.add_shape_factory<KnownCylinder>();
  if (o.spheres && radii.sphere.empty()) ransac.add_shape_factory<RansacSphere>();
  if (o.spheres && !radii.sphere.empty()) ransac.add_shape_factory<KnownSphere>();
  ransac.preprocess();
  Ransac::Parameters params;
  params.probability = o.probability;
  params.min_points = o.min_points;
  params.epsilon = o.epsilon;
  params.cluster_epsilon = o.cluster_epsilon;
  params.normal_threshold = std::cos(o.normal_angle);
  ransac.detect(params);

  std::vector<Candidate> candidates;
  std::unique_ptr<detail::PointIndex> index;  // built when a radius has to be chosen
  for (const auto& shape : ransac.shapes()) {
    Candidate c;
    for (std::size_t k : shape->indices_of_assigned_points()) c.support.push_back(std::get<2>(input[k]));
    std::sort(c.support.begin(), c.support.end());
    Primitive& p = c.primitive;
    if (const auto* plane = dynamic_cast<const RansacPlane*>(shape.get())) {
      p.type = PrimitiveType::kPlane;
      p.direction = ToEigen(plane->plane_normal()).normalized();
    } else if (const auto* cyl = dynamic_cast<const RansacCylinder*>(shape.get())) {
      p.type = PrimitiveType::kCylinder;
      p.position = ToEigen(cyl->axis().point());
      p.direction = ToEigen(cyl->axis().to_vector()).normalized();
      p.radius = cyl->radius();
    } else if (const auto* sph = dynamic_cast<const RansacSphere*>(shape.get())) {
      p.type = PrimitiveType::kSphere;
      p.position = ToEigen(sph->center());
      p.radius = sph->radius();
    } else if (const auto* kc = dynamic_cast<const KnownCylinder*>(shape.get())) {
      p.type = PrimitiveType::kCylinder;
      p.position = kc->point_on_axis();
      p.direction = kc->axis();
      p.radius = kc->radius();
      c.fixed_radius = true;
    } else if (const auto* ks = dynamic_cast<const KnownSphere*>(shape.get())) {
      p.type = PrimitiveType::kSphere;
      p.position = ks->center();
      p.radius = ks->radius();
      c.fixed_radius = true;
    } else {
      continue;
    }
    if (c.fixed_radius) {
      // The sample pair chose its radius from two noisy normals; the
      // neighbourhood chooses better: the predetermined radius (near the
      // pair's) whose fixed fit explains it best.
      const std::vector<double>& radii = p.type == PrimitiveType::kCylinder ? o.cylinder_radii : o.sphere_radii;
      if (!index) index = std::make_unique<detail::PointIndex>(points.positions);
      Primitive best = p;
      double best_value = 0;
      const std::vector<int> near = Neighbourhood(points, *index, c.support, p, o);
      for (double r : radii) {
        if (std::abs(r - p.radius) > 2 * o.radius_tolerance) continue;
        Primitive fitted;
        const double value = FitQualityWithRadius(points, near, p, r, o, &fitted);
        if (value > best_value) {
          best_value = value;
          best = fitted;
        }
      }
      p = best;
      // A round shape's normals turn with its surface: two clusters (the
      // edge of a box) or one (a strip of a face) are not a cylinder.
      if (!NormalsTurn(points, c.support, p)) {
        ++result.dropped_small;
        continue;
      }
    } else {
      Refit(points, c.support, c.fixed_radius, &p);
    }
    candidates.push_back(std::move(c));
  }

  result.merged_fragments = MergeFragments(points, o, &candidates);
  size_t assigned = 0;
  for (Candidate& c : candidates) {
    const bool round = c.primitive.type != PrimitiveType::kPlane;
    if (round && (c.primitive.radius < o.min_radius || c.primitive.radius > o.max_radius)) continue;
    if (c.support.size() < o.min_points) {
      ++result.dropped_small;
      continue;
    }
    ComputeExtent(points, c.support, o.area_per_point, &c.primitive);
    assigned += c.support.size();
    DetectedPrimitive d{std::move(c.primitive), std::move(c.support), {}};
    if (c.fixed_radius) d.alternatives = AlternativeRadii(points, *index, d, o);
    result.primitives.push_back(std::move(d));
  }
  result.unassigned_points = points.size() - assigned;

  // Canonical order: type, then radius, then position (rounded to 0.1 mm so
  // float noise cannot swap two primitives that are really distinct).
  auto key = [](const DetectedPrimitive& d) {
    const Primitive& p = d.primitive;
    auto r = [](double v) { return std::llround(v * 1e4); };
    return std::make_tuple(int(p.type), -r(p.radius), r(p.position.x()), r(p.position.y()), r(p.position.z()),
                           d.support.empty() ? 0 : d.support.front());
  };
  std::stable_sort(result.primitives.begin(), result.primitives.end(),
                   [&](const DetectedPrimitive& a, const DetectedPrimitive& b) { return key(a) < key(b); });
  return result;
}

}  // namespace graspdb::primitives
