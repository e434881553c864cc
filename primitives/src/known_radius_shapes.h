// Efficient RANSAC shapes with predetermined radii (the paper's extension):
// a cylinder or sphere built from two oriented samples takes the nearest
// radius of the loaded models instead of estimating its own. CGAL creates
// shapes with `new ShapeT` and no arguments, so the radii come in through
// thread-local state, set for the duration of one detection by RadiiScope.
// Internal to graspdb::runtime.
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <CGAL/Shape_detection/Efficient_RANSAC/Shape_base.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspdb::primitives::detail {

struct PredeterminedRadii {
  std::vector<double> cylinder, sphere;
  double tolerance = 0.004;
};

inline thread_local const PredeterminedRadii* tls_radii = nullptr;

// Sets the radii for the shapes created on this thread while in scope.
class RadiiScope {
 public:
  explicit RadiiScope(const PredeterminedRadii* radii) : previous_(tls_radii) { tls_radii = radii; }
  ~RadiiScope() { tls_radii = previous_; }
  RadiiScope(const RadiiScope&) = delete;
  RadiiScope& operator=(const RadiiScope&) = delete;

 private:
  const PredeterminedRadii* previous_;
};

// What both known-radius shapes share: point access, the sample size, and
// the distance CGAL asks for, through Derived::Distance and Derived::kKind
// (static dispatch: squared_distance runs for every point RANSAC scores).
template <class Traits, class Derived>
class KnownRadiusShape : public CGAL::Shape_detection::Shape_base<Traits> {
 protected:
  using Base = CGAL::Shape_detection::Shape_base<Traits>;
  using FT = typename Traits::FT;
  Eigen::Vector3d P(std::size_t i) const {
    const auto& p = this->point(i);
    return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  }
  Eigen::Vector3d N(std::size_t i) const {
    const auto& n = this->normal(i);
    return Eigen::Vector3d(CGAL::to_double(n.x()), CGAL::to_double(n.y()), CGAL::to_double(n.z())).normalized();
  }
  Eigen::Vector3d P(const typename Traits::Point_3& p) const {
    return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  }
  std::size_t minimum_sample_size() const override { return 2; }

 public:
  double radius() const { return radius_; }
  // The squared distance of p from the surface, whose signed distance
  // Distance gives.
  FT squared_distance(const typename Traits::Point_3& p) const override {
    const double d = static_cast<const Derived*>(this)->Distance(P(p));
    return FT(d * d);
  }
  std::string info() const override {
    std::ostringstream s;
    s << "known-radius " << Derived::kKind << " r=" << radius_ << " #pts " << this->m_indices.size();
    return s.str();
  }

 protected:
  double radius_ = 0.0;
};

template <class Traits>
class KnownRadiusCylinder : public KnownRadiusShape<Traits, KnownRadiusCylinder<Traits>> {
 public:
  using FT = typename Traits::FT;
  const Eigen::Vector3d& point_on_axis() const { return center_; }
  const Eigen::Vector3d& axis() const { return axis_; }

 protected:
  friend class KnownRadiusShape<Traits, KnownRadiusCylinder<Traits>>;
  static constexpr const char* kKind = "cylinder";
  double Distance(const Eigen::Vector3d& p) const { return (p - center_).cross(axis_).norm() - this->radius_; }
  void create_shape(const std::vector<std::size_t>& indices) override {
    if (tls_radii == nullptr || tls_radii->cylinder.empty()) return;
    const Eigen::Vector3d p1 = this->P(indices[0]), p2 = this->P(indices[1]);
    const Eigen::Vector3d n1 = this->N(indices[0]), n2 = this->N(indices[1]);
    Eigen::Vector3d a = n1.cross(n2);
    if (a.norm() < 1e-3) return;  // parallel normals fix no axis
    a.normalize();
    // Outward normals: each sample's axis point is r behind it.
    double best = std::numeric_limits<double>::infinity();
    for (double r : tls_radii->cylinder) {
      const Eigen::Vector3d c1 = p1 - r * n1, c2 = p2 - r * n2;
      const Eigen::Vector3d off = (c2 - c1) - (c2 - c1).dot(a) * a;
      if (off.norm() < best) {
        best = off.norm();
        this->radius_ = r;
        center_ = 0.5 * (c1 + c2);
      }
    }
    axis_ = a;
    if (!(best <= tls_radii->tolerance)) return;
    if (std::abs(Distance(p1)) > double(this->m_epsilon) || CosToNormal(p1, n1) < double(this->m_normal_threshold))
      return;
    this->m_is_valid = true;
  }
  double CosToNormal(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
    Eigen::Vector3d radial = (p - center_) - (p - center_).dot(axis_) * axis_;
    const double len = radial.norm();
    return len > 0 ? radial.dot(n) / len : -1.0;
  }
  void squared_distance(const std::vector<std::size_t>& indices, std::vector<FT>& dists) const override {
    for (std::size_t i = 0; i < indices.size(); ++i) {
      const double d = Distance(this->P(indices[i]));
      dists[i] = FT(d * d);
    }
  }
  void cos_to_normal(const std::vector<std::size_t>& indices, std::vector<FT>& angles) const override {
    for (std::size_t i = 0; i < indices.size(); ++i)
      angles[i] = FT(CosToNormal(this->P(indices[i]), this->N(indices[i])));
  }

 private:
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
};

template <class Traits>
class KnownRadiusSphere : public KnownRadiusShape<Traits, KnownRadiusSphere<Traits>> {
 public:
  using FT = typename Traits::FT;
  const Eigen::Vector3d& center() const { return center_; }

 protected:
  friend class KnownRadiusShape<Traits, KnownRadiusSphere<Traits>>;
  static constexpr const char* kKind = "sphere";
  double Distance(const Eigen::Vector3d& p) const { return (p - center_).norm() - this->radius_; }
  void create_shape(const std::vector<std::size_t>& indices) override {
    if (tls_radii == nullptr || tls_radii->sphere.empty()) return;
    const Eigen::Vector3d p1 = this->P(indices[0]), p2 = this->P(indices[1]);
    const Eigen::Vector3d n1 = this->N(indices[0]), n2 = this->N(indices[1]);
    double best = std::numeric_limits<double>::infinity();
    for (double r : tls_radii->sphere) {
      const Eigen::Vector3d c1 = p1 - r * n1, c2 = p2 - r * n2;
      if ((c1 - c2).norm() < best) {
        best = (c1 - c2).norm();
        this->radius_ = r;
        center_ = 0.5 * (c1 + c2);
      }
    }
    if (!(best <= tls_radii->tolerance)) return;
    const double d = (p1 - center_).norm() - this->radius_;
    if (std::abs(d) > double(this->m_epsilon) || (p1 - center_).normalized().dot(n1) < double(this->m_normal_threshold))
      return;
    this->m_is_valid = true;
  }
  void squared_distance(const std::vector<std::size_t>& indices, std::vector<FT>& dists) const override {
    for (std::size_t i = 0; i < indices.size(); ++i) {
      const double d = (this->P(indices[i]) - center_).norm() - this->radius_;
      dists[i] = FT(d * d);
    }
  }
  void cos_to_normal(const std::vector<std::size_t>& indices, std::vector<FT>& angles) const override {
    for (std::size_t i = 0; i < indices.size(); ++i)
      angles[i] = FT((this->P(indices[i]) - center_).normalized().dot(this->N(indices[i])));
  }

 private:
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
};

}  // namespace graspdb::primitives::detail
