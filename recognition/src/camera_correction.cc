// The camera's pose fitted to the transport box the scan sees.
//
// Written here rather than with PCL's ICP: the box is six exact solids, so
// each point's closest surface point and normal are computed, not searched
// in a sampled model cloud, and the fit must report how well the points
// constrain each direction (the normal equations' spectrum), which PCL's
// registration does not expose. Eigen solves the 6 x 6 systems.
#include "graspdb/recognition/camera_correction.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

namespace graspdb::recognition {
namespace {

using primitives::OrientedBox;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Rotations are weighed as the displacement they cause this far from the
// origin of W (m): about the box's half size, where most box points lie.
constexpr double kLeverArm = 0.3;

struct SurfacePoint {
  Eigen::Vector3d point_W;
  Eigen::Vector3d normal_W;  // outward, unit
  double distance = std::numeric_limits<double>::infinity();
};

// A solid with its inverse pose, for the many closest-point queries.
struct Solid {
  Eigen::Isometry3d X_BW, X_WB;
  Eigen::Vector3d half_extents;
};

std::vector<Solid> MakeSolids(const std::vector<OrientedBox>& boxes) {
  std::vector<Solid> out;
  for (const OrientedBox& b : boxes) out.push_back({b.X_WB.inverse(), b.X_WB, b.half_extents});
  return out;
}

// The closest point on the surface of `box` to p_W, with the outward normal
// there (of the face for a point inside or straight over a face; along
// p - c over an edge or corner).
SurfacePoint ClosestOnBox(const Solid& box, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_B = box.X_BW * p_W;
  const Eigen::Vector3d& h = box.half_extents;
  SurfacePoint s;
  const Eigen::Vector3d clamped = p_B.cwiseMax(-h).cwiseMin(h);
  Eigen::Vector3d c_B, n_B;
  if (clamped != p_B) {  // outside
    c_B = clamped;
    n_B = (p_B - c_B).normalized();
  } else {  // inside: the nearest face
    int axis = 0;
    double depth = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
      if (h[i] - std::abs(p_B[i]) < depth) {
        depth = h[i] - std::abs(p_B[i]);
        axis = i;
      }
    const double sign = p_B[axis] >= 0 ? 1.0 : -1.0;
    c_B = p_B;
    c_B[axis] = sign * h[axis];
    n_B = Eigen::Vector3d::Unit(axis) * sign;
  }
  s.point_W = box.X_WB * c_B;
  s.normal_W = box.X_WB.linear() * n_B;
  s.distance = (p_B - c_B).norm();
  return s;
}

SurfacePoint ClosestOnSolids(const std::vector<Solid>& solids, const Eigen::Vector3d& p_W) {
  SurfacePoint best;
  for (const Solid& b : solids) {
    const SurfacePoint s = ClosestOnBox(b, p_W);
    if (s.distance < best.distance) best = s;
  }
  return best;
}

// The normal equations of one Gauss-Newton step over the correction
// (theta = kLeverArm omega, t), p' = p + omega x p + t: about W's origin,
// the box's centre.
struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  int points = 0;
  double squared_residuals = 0;
};

// With `kept`, the points within the gate are moved to its front and
// *kept is their count: the gate only narrows, so the next iteration looks
// at those alone.
NormalEquations Accumulate(std::vector<Eigen::Vector3d>* points_W, size_t count, const Eigen::Isometry3d& X_WWp,
                           const std::vector<Solid>& solids, double gate, double huber, size_t* kept = nullptr) {
  NormalEquations ne;
  size_t front = 0;
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d p = X_WWp * (*points_W)[i];
    const SurfacePoint s = ClosestOnSolids(solids, p);
    if (s.distance > gate) continue;
    if (kept) std::swap((*points_W)[front++], (*points_W)[i]);
    const double r = s.normal_W.dot(p - s.point_W);
    const double w = std::abs(r) <= huber ? 1.0 : huber / std::abs(r);
    Vector6d J;
    J.head<3>() = p.cross(s.normal_W) / kLeverArm;
    J.tail<3>() = s.normal_W;
    ne.H += w * J * J.transpose();
    ne.g += w * J * r;
    ++ne.points;
    ne.squared_residuals += r * r;
  }
  if (kept) *kept = front;
  return ne;
}

Eigen::Isometry3d StepTransform(const Vector6d& delta) {
  const Eigen::Vector3d omega = delta.head<3>() / kLeverArm;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (omega.norm() > 0) T.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  T.translation() = delta.tail<3>();
  return T;
}

std::vector<Eigen::Vector3d> SamplePoints(const ScanCloud& scan, int stride) {
  std::vector<Eigen::Vector3d> out;
  auto add = [&](size_t i) {
    const Eigen::Vector3f& p = scan.points_C[i];
    if (p.allFinite()) out.push_back(scan.X_WC * p.cast<double>());
  };
  if (scan.organized()) {
    for (int v = 0; v < scan.height; v += stride)
      for (int u = 0; u < scan.width; u += stride) add(size_t(v) * size_t(scan.width) + size_t(u));
  } else {
    for (size_t i = 0; i < scan.size(); i += size_t(stride) * size_t(stride)) add(i);
  }
  return out;
}

double RotationAngle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

// The smallest eigenvalue of the symmetric H, to 1e-12 of its trace: by
// bisection on where H - lambda I stops being positive definite (the signs
// of an LDLT's D are the matrix's inertia). Eigen's eigensolver doubled
// this file's build time, for one number compared with a threshold.
double SmallestEigenvalue(const Matrix6d& H) {
  auto positive_definite = [&](double lambda) {
    const Eigen::LDLT<Matrix6d> ldlt(H - lambda * Matrix6d::Identity());
    return ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all();
  };
  if (!positive_definite(0)) return 0;
  double lo = 0, hi = H.trace();
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (positive_definite(mid) ? lo : hi) = mid;
  }
  return lo;
}

// The most X_WWp moves a corner of the box's inner volume, floor to rim.
double MaxCornerDisplacement(const primitives::TransportBox& box, const Eigen::Isometry3d& X_WWp) {
  double most = 0;
  for (const double x : {-0.5, 0.5})
    for (const double y : {-0.5, 0.5})
      for (const double z : {0.0, box.wall_height}) {
        const Eigen::Vector3d p(x * box.inner_size.x(), y * box.inner_size.y(), z);
        most = std::max(most, (X_WWp * p - p).norm());
      }
  return most;
}

// The box's surfaces the camera should see (W), sampled `step` apart and
// inset by a step from their edges, with their normals: each wall's inner
// face and its rim, and the floor. Walls show an error across them; a
// vertical one shifts no depth on a vertical face, only on the rims and
// the floor.
struct SurfaceSample {
  Eigen::Vector3d point_W, normal_W;
};
struct SurfaceSamples {
  std::string name;
  std::vector<SurfaceSample> samples;
  double width = 0;  // m across a rim (its samples lie on its centre line); 0 for a face
};
std::vector<SurfaceSamples> BoxSurfaceSamples(const primitives::TransportBox& box, double step) {
  std::vector<SurfaceSamples> surfaces;
  const std::vector<OrientedBox> solids = box.Solids();
  const char* names[] = {"-x", "+x", "-y", "+y"};
  for (size_t k = 1; k <= 4; ++k) {
    const OrientedBox& w = solids[k];
    const Eigen::Vector3d c = w.X_WB.translation(), h = w.half_extents;
    const int thin = k <= 2 ? 0 : 1, along = 1 - thin;  // the x walls are thin in x
    Eigen::Vector3d inward = Eigen::Vector3d::Zero();
    inward[thin] = c[thin] > 0 ? -1.0 : 1.0;
    const double half_along = 0.5 * box.inner_size[along] - step;  // the inner face's extent
    SurfaceSamples face{std::string("the ") + names[k - 1] + " wall", {}, 0.0};
    SurfaceSamples rim{std::string("the ") + names[k - 1] + " wall's rim", {}, 2 * h[thin]};
    for (double a = -half_along; a <= half_along + 1e-9; a += step) {
      for (double z = step; z <= box.wall_height - step + 1e-9; z += step) {
        Eigen::Vector3d p = c;
        p[thin] += inward[thin] * h[thin];
        p[along] = a;
        p.z() = z;
        face.samples.push_back({p, inward});
      }
      Eigen::Vector3d top = c;
      top[along] = a;
      top.z() = box.wall_height;
      rim.samples.push_back({top, Eigen::Vector3d::UnitZ()});
    }
    surfaces.push_back(std::move(face));
    surfaces.push_back(std::move(rim));
  }
  SurfaceSamples floor{"the floor", {}, 0.0};
  for (double x = -0.5 * box.inner_size.x() + step; x <= 0.5 * box.inner_size.x() - step + 1e-9; x += 2 * step)
    for (double y = -0.5 * box.inner_size.y() + step; y <= 0.5 * box.inner_size.y() - step + 1e-9; y += 2 * step)
      floor.samples.push_back({Eigen::Vector3d(x, y, 0), Eigen::Vector3d::UnitZ()});
  surfaces.push_back(std::move(floor));
  return surfaces;
}

constexpr double kMinRimPixels = 4.0;

// The box surface the scan sees through most at X_WC (see
// CameraCorrectionOptions::max_see_through): its name, share and samples
// in view; no name if the scan has no intrinsics or no surface enough
// samples in view.
struct SeeThrough {
  std::string surface;
  double share = -1;
  int samples = 0;
};
SeeThrough WorstSeenThroughSurface(const ScanCloud& scan, const primitives::TransportBox& box,
                                   const Eigen::Isometry3d& X_WC, const CameraCorrectionOptions& options) {
  SeeThrough worst;
  primitives::Camera camera;
  if (!EstimateIntrinsics(scan, &camera)) return worst;
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  for (const SurfaceSamples& surface : BoxSurfaceSamples(box, 0.01)) {
    int in_view = 0, seen_through = 0;
    for (const SurfaceSample& s : surface.samples) {
      if (s.normal_W.dot(X_WC.translation() - s.point_W) <= 0) continue;  // faces away
      const Eigen::Vector3d p_C = X_CW * s.point_W;
      int u = 0, v = 0;
      if (!camera.Project(p_C, &u, &v)) continue;
      // A rim narrower than a few pixels has the drop beside it in its
      // pixels (and a real sensor's mixed pixels at that edge).
      if (surface.width > 0 && camera.fx * surface.width / p_C.z() < kMinRimPixels) continue;
      const Eigen::Vector3f& m = scan.points_C[size_t(v) * size_t(scan.width) + size_t(u)];
      if (!m.allFinite()) continue;
      // Along the surface's normal, not the depth: a wall seen at a grazing
      // angle turns a millimetre of error across it into several of depth.
      const double ahead = s.normal_W.dot(X_WC * m.cast<double>() - s.point_W);
      if (ahead > options.see_through_depth) continue;  // something in front of it
      ++in_view;
      seen_through += ahead < -options.see_through_depth;
    }
    if (in_view < options.min_wall_samples) continue;
    const double share = double(seen_through) / in_view;
    if (share > worst.share) worst = {surface.name, share, in_view};
  }
  return worst;
}

std::string Describe(const CameraCorrectionResult& r) {
  char line[256];
  std::snprintf(line, sizeof line,
                "by the box it sees, the camera is %.1f mm / %.2f deg off, which moves the box by up to %.1f mm (%d "
                "box points, rms %.1f -> %.1f mm)",
                r.translation * 1000, r.rotation * 180 / M_PI, r.box_displacement * 1000, r.box_points,
                r.rms_before * 1000, r.rms_after * 1000);
  return line;
}

// The outcome of the fit (without the see-through check): status, message
// and the pose to return, in `result`.
void DecideOutcome(const NormalEquations& ne, const Eigen::Isometry3d& X_WC_fitted,
                   const CameraCorrectionOptions& options, CameraCorrectionResult* r) {
  CameraCorrectionResult& result = *r;
  if (ne.points < 6) {
    result.status = CameraCorrectionStatus::kTooFewBoxPoints;
    result.message = "the scan sees " + std::to_string(ne.points) + " points of the box: camera pose kept";
    return;
  }
  result.weakest_information = SmallestEigenvalue(ne.H);
  if (result.weakest_information < options.min_information) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "the box points leave the camera pose unconstrained in one direction "
                  "(information %.0f < %.0f): camera pose kept",
                  result.weakest_information, options.min_information);
    result.status = CameraCorrectionStatus::kUnobservable;
    result.message = line;
    return;
  }
  if (result.translation > options.max_translation || result.rotation > options.max_rotation) {
    char bound[96];
    std::snprintf(bound, sizeof bound, "; beyond the %.0f mm / %.1f deg bound: recalibrate the camera",
                  options.max_translation * 1000, options.max_rotation * 180 / M_PI);
    result.status = CameraCorrectionStatus::kBeyondBound;
    result.message = Describe(result) + bound;
    return;
  }
  if (result.box_displacement <= options.min_displacement) {
    result.status = CameraCorrectionStatus::kWithinTolerance;
    result.message = Describe(result) + ": within tolerance, camera pose kept";
    return;
  }
  result.status = CameraCorrectionStatus::kCorrected;
  result.X_WC = X_WC_fitted;
  result.message = Describe(result) + ": camera pose corrected";
}


}  // namespace

bool CameraCorrectionOptions::IsValid(std::string* error) const {
  const bool ok = stride >= 1 && stride <= 64 && iterations >= 1 && iterations <= 100 && final_gate > 0 &&
                  initial_gate >= final_gate && initial_gate <= 0.5 && huber > 0 && min_information > 0 &&
                  max_translation > 0 && max_rotation > 0 && min_displacement >= 0 &&
                  min_displacement < max_translation && see_through_depth > 0 && max_see_through > 0 &&
                  max_see_through <= 1 && min_wall_samples >= 1;
  if (!ok)
    *error =
        "camera correction: stride in [1, 64], iterations in [1, 100], 0 < final_gate <= initial_gate <= 0.5 m, "
        "huber > 0, min_information > 0, max_rotation > 0, 0 <= min_displacement < max_translation, "
        "see_through_depth > 0, max_see_through in (0, 1], min_wall_samples >= 1";
  return ok;
}

CameraCorrectionResult CorrectCameraPose(const ScanCloud& scan, const primitives::TransportBox& box,
                                         const CameraCorrectionOptions& options,
                                         std::chrono::steady_clock::time_point deadline) {
  CameraCorrectionResult result;
  result.X_WC = scan.X_WC;
  std::string error;
  if (!options.IsValid(&error) || !box.IsValid(&error)) {
    result.message = error;
    return result;
  }
  if (!scan.has_viewpoint) {
    result.message = "the scan has no camera pose to correct";
    return result;
  }
  const std::vector<Solid> solids = MakeSolids(box.Solids());
  std::vector<Eigen::Vector3d> points_W = SamplePoints(scan, options.stride);
  const NormalEquations given =
      Accumulate(&points_W, points_W.size(), Eigen::Isometry3d::Identity(), solids, options.final_gate, options.huber);

  // Coarse to fine: the gate halves each iteration down to final_gate.
  Eigen::Isometry3d X_WWp = Eigen::Isometry3d::Identity();
  double gate = options.initial_gate;
  size_t candidates = points_W.size();
  NormalEquations ne;
  for (int k = 0; k < options.iterations; ++k) {
    if (std::chrono::steady_clock::now() > deadline) {
      result.status = CameraCorrectionStatus::kTimeout;
      result.message = "the deadline passed while fitting the camera's pose to the box: camera pose kept";
      return result;
    }
    // The points beyond the previous, wider gate are left out: the last
    // step moved them by far less than the gate narrowed.
    ne = Accumulate(&points_W, candidates, X_WWp, solids, gate, options.huber, &candidates);
    if (ne.points < 6) break;
    const Vector6d delta = -ne.H.ldlt().solve(ne.g);
    if (!delta.allFinite()) break;
    X_WWp = StepTransform(delta) * X_WWp;
    const bool at_final_gate = gate <= options.final_gate;
    gate = std::max(options.final_gate, 0.5 * gate);
    if (at_final_gate && delta.tail<3>().norm() < 1e-6 && delta.head<3>().norm() / kLeverArm < 1e-6) break;
  }
  // The residuals and the spectrum where the fit ended, at the final gate.
  ne = Accumulate(&points_W, points_W.size(), X_WWp, solids, options.final_gate, options.huber);
  result.box_points = ne.points;
  result.rms_after = ne.points ? std::sqrt(ne.squared_residuals / ne.points) : 0.0;
  result.rms_before = given.points ? std::sqrt(given.squared_residuals / given.points) : 0.0;
  result.X_WWp = X_WWp;
  const Eigen::Isometry3d X_WC = X_WWp * scan.X_WC;
  result.translation = (X_WC.translation() - scan.X_WC.translation()).norm();
  result.rotation = RotationAngle(X_WWp.linear());
  result.box_displacement = MaxCornerDisplacement(box, X_WWp);
  DecideOutcome(ne, X_WC, options, &result);
  if (!result || result.status == CameraCorrectionStatus::kTimeout) return result;
  // Gross errors: the pose to be used, the corrected one or the one kept,
  // must put the box where the scan sees it.
  const SeeThrough see_through = WorstSeenThroughSurface(scan, box, result.X_WC, options);
  result.worst_see_through = see_through.share;
  result.worst_surface = see_through.surface;
  result.worst_surface_samples = see_through.samples;
  if (!see_through.surface.empty() && see_through.share > options.max_see_through) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "the box is not where the camera pose puts it: the scan sees through %.0f %% of %s (%d points in "
                  "view); the camera is far off or the box moved: recalibrate",
                  100 * see_through.share, see_through.surface.c_str(), see_through.samples);
    result.status = CameraCorrectionStatus::kBoxNotFound;
    result.X_WC = scan.X_WC;
    result.message = line;
  }
  return result;
}

}  // namespace graspdb::recognition
