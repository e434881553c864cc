// Surface sampling and mesh-derived tolerances.
#include "graspdb/compiler/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace graspdb::compiler {
namespace {

// A double in [0, 1) from the top 53 bits: identical on every platform.
double Uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

}  // namespace

primitives::OrientedPoints SampleSurface(const TriangleMesh& mesh, size_t count, uint64_t seed) {
  std::vector<double> cdf(mesh.faces.size());
  double total = 0.0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) cdf[f] = (total += mesh.FaceArea(f));
  primitives::OrientedPoints out;
  out.positions.reserve(count);
  out.normals.reserve(count);
  std::mt19937_64 rng(seed);
  for (size_t i = 0; i < count; ++i) {
    const double pick = Uniform(rng) * total;
    const size_t f = std::min(size_t(std::upper_bound(cdf.begin(), cdf.end(), pick) - cdf.begin()), cdf.size() - 1);
    // Uniform barycentric coordinates (square-root method).
    const double r1 = std::sqrt(Uniform(rng)), r2 = Uniform(rng);
    const Eigen::Vector3i& t = mesh.faces[f];
    const Eigen::Vector3d p = (1 - r1) * mesh.vertices[size_t(t[0])] + r1 * (1 - r2) * mesh.vertices[size_t(t[1])] +
                              r1 * r2 * mesh.vertices[size_t(t[2])];
    out.positions.push_back(p.cast<float>());
    out.normals.push_back(mesh.FaceNormal(f).cast<float>());
  }
  return out;
}

std::vector<SurfaceSample> EvenSubset(const primitives::OrientedPoints& points, double surface_area, size_t count) {
  std::vector<SurfaceSample> out;
  if (points.empty() || count == 0) return out;
  // A surface of area A crosses about A / h^2 cells of size h.
  const double h = std::sqrt(surface_area / double(count));
  std::map<std::tuple<long, long, long>, std::pair<double, size_t>> best;  // cell -> (distance to centre, point)
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = points.positions[i].cast<double>() / h;
    const Eigen::Vector3d cell = p.array().floor();
    const double d = (p - cell - Eigen::Vector3d::Constant(0.5)).squaredNorm();
    const auto key = std::make_tuple(long(cell.x()), long(cell.y()), long(cell.z()));
    auto it = best.find(key);
    if (it == best.end() || d < it->second.first) best[key] = {d, i};
  }
  out.reserve(best.size());
  for (const auto& [cell, entry] : best) {
    SurfaceSample s;
    s.position = points.positions[entry.second];
    s.normal = points.normals[entry.second].normalized();
    out.push_back(s);
  }
  return out;
}

double EstimateRoughness(const primitives::OrientedPoints& points, size_t k, size_t probes) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Traits = CGAL::Search_traits_3<Kernel>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  if (points.size() < k + 1 || probes == 0) return 0.0;
  std::vector<Kernel::Point_3> pts;
  pts.reserve(points.size());
  for (const auto& p : points.positions) pts.emplace_back(p.x(), p.y(), p.z());
  const Search::Tree tree(pts.begin(), pts.end());
  const size_t stride = std::max<size_t>(1, points.size() / probes);
  std::vector<double> residuals;
  for (size_t i = 0; i < points.size(); i += stride) {
    const Search search(tree, pts[i], unsigned(k));
    std::vector<Eigen::Vector3d> nb;
    for (const auto& hit : search) nb.emplace_back(hit.first.x(), hit.first.y(), hit.first.z());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& q : nb) mean += q;
    mean /= double(nb.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& q : nb) cov += (q - mean) * (q - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d n = eig.eigenvectors().col(0), u = eig.eigenvectors().col(2), v = eig.eigenvectors().col(1);
    // Height over the local tangent plane as a quadric in (u, v).
    Eigen::MatrixXd A(long(nb.size()), 6);
    Eigen::VectorXd h(long(nb.size()));
    for (size_t j = 0; j < nb.size(); ++j) {
      const Eigen::Vector3d d = nb[j] - mean;
      const double x = d.dot(u), y = d.dot(v);
      A.row(long(j)) << x * x, x * y, y * y, x, y, 1.0;
      h[long(j)] = d.dot(n);
    }
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(h);
    const double ss = (A * c - h).squaredNorm();
    residuals.push_back(std::sqrt(ss / double(nb.size() - 6)));
  }
  return Percentile(residuals, 0.5);
}

MeshTolerances EstimateTolerances(const TriangleMesh& mesh, double crease_angle) {
  // Each undirected edge with its (up to two) faces.
  std::map<std::pair<int, int>, std::vector<size_t>> edge_faces;
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  MeshTolerances t;
  std::vector<double> sags, angles;
  for (const auto& [edge, faces] : edge_faces) {
    if (faces.size() != 2) continue;
    const double theta = std::acos(std::clamp(mesh.FaceNormal(faces[0]).dot(mesh.FaceNormal(faces[1])), -1.0, 1.0));
    if (theta >= crease_angle) {
      ++t.crease_edges;
      continue;
    }
    ++t.smooth_edges;
    if (theta < 1e-6) continue;  // coplanar triangles of one flat face
    const double length = (mesh.vertices[size_t(edge.second)] - mesh.vertices[size_t(edge.first)]).norm();
    // Chord across the edge: the larger face's height over the edge.
    const double chord = 2.0 * std::max(mesh.FaceArea(faces[0]), mesh.FaceArea(faces[1])) / length;
    sags.push_back(0.5 * chord * std::tan(theta / 4));
    angles.push_back(theta);
  }
  t.facet_sag = Percentile(sags, 0.99);
  t.normal_spread = Percentile(angles, 0.99);
  return t;
}

}  // namespace graspdb::compiler
