// Geometric least-squares fits with Eigen's Levenberg-Marquardt solver.
#include "graspdb/primitives/primitive_fit.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/NonLinearOptimization>

namespace graspdb::primitives {
namespace {

// Shape of the functor Eigen's solver expects.
struct ResidualFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
};

// Any unit vector perpendicular to `a`.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d e = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(e).normalized();
}

// Cylinder with a local parametrization around the initial axis, so the
// solver never meets the direction's sign or norm ambiguity:
// axis = normalize(a0 + x0 u + x1 v), point = p0 + x2 u + x3 v, radius = x4.
struct CylinderResidual : ResidualFunctor {
  const std::vector<Eigen::Vector3d>& pts;
  Eigen::Vector3d p0, a0, u, v;
  double fixed_radius;

  CylinderResidual(const std::vector<Eigen::Vector3d>& points, const CylinderFit& init, double fixed)
      : pts(points), p0(init.point), a0(init.axis.normalized()), fixed_radius(fixed) {
    u = Perpendicular(a0);
    v = a0.cross(u);
  }
  int inputs() const { return fixed_radius > 0 ? 4 : 5; }
  int values() const { return int(pts.size()); }
  void Unpack(const Eigen::VectorXd& x, Eigen::Vector3d* c, Eigen::Vector3d* a, double* r) const {
    *a = (a0 + x[0] * u + x[1] * v).normalized();
    *c = p0 + x[2] * u + x[3] * v;
    *r = fixed_radius > 0 ? fixed_radius : x[4];
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    Eigen::Vector3d c, a;
    double r;
    Unpack(x, &c, &a, &r);
    for (size_t i = 0; i < pts.size(); ++i) f[Eigen::Index(i)] = (pts[i] - c).cross(a).norm() - r;
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const {
    // Forward differences: five parameters, cheap residuals.
    Eigen::VectorXd f0(values()), f1(values());
    (*this)(x, f0);
    for (int k = 0; k < inputs(); ++k) {
      Eigen::VectorXd xk = x;
      const double h = 1e-7 * std::max(1.0, std::abs(x[k]));
      xk[k] += h;
      (*this)(xk, f1);
      J.col(k) = (f1 - f0) / h;
    }
    return 0;
  }
};

struct SphereResidual : ResidualFunctor {
  const std::vector<Eigen::Vector3d>& pts;
  double fixed_radius;
  SphereResidual(const std::vector<Eigen::Vector3d>& points, double fixed) : pts(points), fixed_radius(fixed) {}
  int inputs() const { return fixed_radius > 0 ? 3 : 4; }
  int values() const { return int(pts.size()); }
  double Radius(const Eigen::VectorXd& x) const { return fixed_radius > 0 ? fixed_radius : x[3]; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const Eigen::Vector3d c = x.head<3>();
    for (size_t i = 0; i < pts.size(); ++i) f[Eigen::Index(i)] = (pts[i] - c).norm() - Radius(x);
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const {
    const Eigen::Vector3d c = x.head<3>();
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d d = pts[i] - c;
      const double n = std::max(d.norm(), 1e-12);
      J.row(Eigen::Index(i)).head<3>() = -d.transpose() / n;
      if (fixed_radius <= 0) J(Eigen::Index(i), 3) = -1.0;
    }
    return 0;
  }
};

template <typename Functor>
bool Minimize(Functor functor, Eigen::VectorXd* x) {
  Eigen::LevenbergMarquardt<Functor> lm(functor);
  lm.parameters.maxfev = 200;
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-12;
  const auto status = lm.minimize(*x);
  return status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters && x->allFinite();
}

double Rms(const Eigen::VectorXd& f) { return f.size() ? std::sqrt(f.squaredNorm() / double(f.size())) : 0.0; }

}  // namespace

PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points) {
  PlaneFit fit;
  if (points.size() < 3) return fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  fit.point = mean;
  fit.normal = eig.eigenvectors().col(0).normalized();
  fit.rms = std::sqrt(std::max(0.0, eig.eigenvalues()[0]) / double(points.size()));
  return fit;
}

// Both fits report the RMS of the parameters they return, converged or not,
// so a caller that filters on fit quality never sees a flattering zero.
CylinderFit FitCylinder(const std::vector<Eigen::Vector3d>& points, const CylinderFit& initial, double fixed_radius) {
  CylinderFit fit = initial;
  fit.axis = initial.axis.normalized();
  fit.converged = false;
  if (points.empty()) return fit;
  CylinderResidual functor(points, fit, fixed_radius);
  const Eigen::VectorXd x0 = [&] {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(functor.inputs());
    if (fixed_radius <= 0) x[4] = initial.radius;
    return x;
  }();
  Eigen::VectorXd x = x0;
  if (points.size() >= 6) fit.converged = Minimize(functor, &x);
  if (!fit.converged) x = x0;
  functor.Unpack(x, &fit.point, &fit.axis, &fit.radius);
  Eigen::VectorXd f(functor.values());
  functor(x, f);
  fit.rms = Rms(f);
  return fit;
}

SphereFit FitSphere(const std::vector<Eigen::Vector3d>& points, const SphereFit& initial, double fixed_radius) {
  SphereFit fit = initial;
  fit.converged = false;
  if (points.empty()) return fit;
  SphereResidual functor(points, fixed_radius);
  Eigen::VectorXd x0(functor.inputs());
  x0.head<3>() = initial.center;
  if (fixed_radius <= 0) x0[3] = initial.radius;
  Eigen::VectorXd x = x0;
  if (points.size() >= 4) fit.converged = Minimize(functor, &x);
  if (!fit.converged) x = x0;
  fit.center = x.head<3>();
  fit.radius = functor.Radius(x);
  Eigen::VectorXd f(functor.values());
  functor(x, f);
  fit.rms = Rms(f);
  return fit;
}

}  // namespace graspdb::primitives
