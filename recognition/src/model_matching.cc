// Sub-graph matching and poses from primitive correspondences.
#include "model_matching.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace graspdb::recognition::detail {
namespace {

using T = PrimitiveType;

std::pair<uint32_t, uint32_t> Key(uint32_t a, uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

// Similarity of two edges' pose-invariant attributes in (0, 1], or 0 when
// they differ by more than three sigmas. Positions along axes are left out:
// in a scan they depend on how much of each cylinder is visible.
double EdgeScore(const PrimitiveEdge& m, const PrimitiveEdge& s, const MatchOptions& o) {
  const double da = std::abs(m.angle - s.angle) / o.angle_sigma;
  const double dd = std::abs(m.distance - s.distance) / o.distance_sigma;
  if (da > 3 || dd > 3) return 0.0;
  return std::exp(-0.5 * (da * da + dd * dd));
}

struct Graph {
  std::map<std::pair<uint32_t, uint32_t>, const PrimitiveEdge*> edges;
  std::vector<std::vector<uint32_t>> neighbours;
  Graph(size_t n, const std::vector<PrimitiveEdge>& list) : neighbours(n) {
    for (const PrimitiveEdge& e : list) {
      edges[Key(e.a, e.b)] = &e;
      neighbours[e.a].push_back(e.b);
      neighbours[e.b].push_back(e.a);
    }
  }
  const PrimitiveEdge* Find(uint32_t a, uint32_t b) const {
    auto it = edges.find(Key(a, b));
    return it == edges.end() ? nullptr : it->second;
  }
};

// Grows a match along adjacent edges of both graphs, best option first.
void Expand(const std::vector<Primitive>& model, const Graph& mg, const std::vector<Primitive>& scene, const Graph& sg,
            const MatchOptions& o, std::map<uint32_t, uint32_t>* match, double* score) {
  std::set<uint32_t> used;
  for (const auto& [m, s] : *match) used.insert(s);
  while (true) {
    double best = 0.0;
    uint32_t best_m = 0, best_s = 0;
    for (const auto& [a, s] : *match) {
      for (uint32_t b : mg.neighbours[a]) {
        if (match->count(b)) continue;
        const PrimitiveEdge* em = mg.Find(a, b);
        for (uint32_t t : sg.neighbours[s]) {
          if (used.count(t) || !Compatible(model[b], scene[t], o)) continue;
          double gain = EdgeScore(*em, *sg.Find(s, t), o);
          if (gain <= 0) continue;
          // Every other matched neighbour of b must agree where the scene
          // has the edge too (an occluded edge is no evidence against).
          bool consistent = true;
          for (uint32_t c : mg.neighbours[b]) {
            if (c == a || !match->count(c)) continue;
            const PrimitiveEdge* es = sg.Find(t, match->at(c));
            if (!es) continue;
            const double g = EdgeScore(*mg.Find(b, c), *es, o);
            if (g <= 0) consistent = false;
            gain += g;
          }
          if (consistent && gain > best) {
            best = gain;
            best_m = b;
            best_s = t;
          }
        }
      }
    }
    if (best <= 0) return;
    (*match)[best_m] = best_s;
    used.insert(best_s);
    *score += best;
  }
}

// The rotation that best maps the model directions onto the scene's (Kabsch).
Eigen::Matrix3d Kabsch(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) H += to[i] * from[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Eigen::Matrix3d RotationTaking(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

bool HasContinuousSymmetryAbout(const std::vector<Symmetry>& symmetries, const Eigen::Vector3d& axis_O) {
  int continuous = 0;
  bool about = false;
  for (const Symmetry& s : symmetries)
    if (s.kind == SymmetryKind::kContinuousRotation) {
      ++continuous;
      about = about || std::abs(s.axis.dot(axis_O)) > 0.999;
    }
  return about || continuous >= 2;
}

// Principal direction of a plane's polygon in its (u, v) frame, in 3-D.
Eigen::Vector3d PolygonAxis(const Primitive& p) {
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& q : p.polygon) c += q * q.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(c);
  const Eigen::Vector2d d = eig.eigenvectors().col(1);
  return (d.x() * p.reference + d.y() * p.PlaneV()).normalized();
}

// A plane polygon's extent along its principal axis and across it (m),
// and the interval [lo, hi] along each of the two, in the polygon frame
// rotated onto those axes.
struct FaceExtent {
  Eigen::Vector3d axis_major = Eigen::Vector3d::Zero(), axis_minor = Eigen::Vector3d::Zero();
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  double Size(int k) const { return hi[k] - lo[k]; }
};

FaceExtent ExtentOf(const Primitive& p, const Eigen::Vector3d& major) {
  FaceExtent e;
  e.axis_major = major;
  e.axis_minor = p.direction.cross(major).normalized();
  bool first = true;
  for (const Eigen::Vector2d& q : p.polygon) {
    const Eigen::Vector3d x = q.x() * p.reference + q.y() * p.PlaneV();  // relative to the centroid
    const double c[2] = {x.dot(e.axis_major), x.dot(e.axis_minor)};
    for (int k = 0; k < 2; ++k) {
      e.lo[k] = first ? c[k] : std::min(e.lo[k], c[k]);
      e.hi[k] = first ? c[k] : std::max(e.hi[k], c[k]);
    }
    first = false;
  }
  return e;
}

// Poses that put model face `pm` on scene face `ps`: the polygons'
// principal axes aligned, both ways. Along each axis in turn, the centroids
// together, and where the scene face is shorter or longer than the model's
// by 1 cm or more, its lo (hi) edge on the model face's: a partly hidden
// face's visible edge, or the outer edge of one run into a coplanar
// neighbour's (MatchOptions::face_oversize).
std::vector<Eigen::Isometry3d> SingleFacePoses(const Primitive& pm, const Primitive& ps) {
  std::vector<Eigen::Isometry3d> poses;
  const FaceExtent es = ExtentOf(ps, PolygonAxis(ps));
  const Eigen::Vector3d axes[2] = {es.axis_major, es.axis_minor};
  const Eigen::Vector3d am = PolygonAxis(pm);
  for (int flip = 0; flip < 2; ++flip) {
    const Eigen::Vector3d as = (flip ? -1.0 : 1.0) * es.axis_major;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Kabsch({pm.direction, am}, {ps.direction, as});
    X.translation() = ps.position - X.linear() * pm.position;  // centroids together
    poses.push_back(X);
    // The model face's extent along the scene face's axes.
    Primitive placed = pm;
    placed.direction = X.linear() * pm.direction;
    placed.reference = X.linear() * pm.reference;
    const FaceExtent em = ExtentOf(placed, es.axis_major);
    for (int k = 0; k < 2; ++k) {
      if (std::abs(em.Size(k) - es.Size(k)) < 0.01) continue;
      for (int end = 0; end < 2; ++end) {
        // Shift so the scene's lo (hi) edge meets the model's lo (hi) edge.
        const double shift = end == 0 ? es.lo[k] - em.lo[k] : es.hi[k] - em.hi[k];
        Eigen::Isometry3d Y = X;
        Y.translation() += axes[k] * shift;
        poses.push_back(Y);
      }
    }
  }
  return poses;
}

// Is the model one sphere (or spheres about one centre): no rotation to find?
bool SphereAlone(const std::vector<Primitive>& model) {
  for (const Primitive& p : model)
    if (p.type != T::kSphere || (p.position - model[0].position).norm() > 1e-3) return false;
  return true;
}

// Rotations for a model seen only as one sphere centred at c_O (model
// frame), when a continuous symmetry axis passes through c_O: two degrees
// of freedom are left, and that axis is sent to each of kSphereDirections
// directions spread evenly over the sphere (a Fibonacci lattice, ~18
// degrees apart, within ICP's reach). Empty without such an axis: three
// free degrees would take ~1500 poses per sphere (an elbow's corner).
std::vector<Eigen::Matrix3d> SampledRotations(const Eigen::Vector3d& c_O, const std::vector<Symmetry>& symmetries) {
  constexpr int kSphereDirections = 128;
  std::vector<Eigen::Matrix3d> rotations;
  for (const Symmetry& s : symmetries) {
    if (s.kind != SymmetryKind::kContinuousRotation) continue;
    const Eigen::Vector3d axis = s.axis.normalized();
    const Eigen::Vector3d off = (c_O - s.point) - (c_O - s.point).dot(axis) * axis;
    if (off.norm() > 2e-3) continue;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < kSphereDirections; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / kSphereDirections, rho = std::sqrt(1.0 - z * z);
      rotations.push_back(
          RotationTaking(axis, Eigen::Vector3d(rho * std::cos(golden * k), rho * std::sin(golden * k), z)));
    }
    break;
  }
  return rotations;
}

}  // namespace

bool Compatible(const Primitive& m, const Primitive& s, const MatchOptions& o, bool alone) {
  if (m.type != s.type) return false;
  if (m.type != T::kPlane && std::abs(m.radius - s.radius) > o.radius_tolerance) return false;
  if (m.type == T::kCylinder && s.half_length > m.half_length + o.length_slack) return false;
  // A face seen larger than the model's face (either way round), plus
  // length_slack, is another face; face_oversize times it when the face is
  // the whole match.
  if (m.type == T::kPlane && m.polygon.size() >= 3 && s.polygon.size() >= 3) {
    const FaceExtent em = ExtentOf(m, PolygonAxis(m)), es = ExtentOf(s, PolygonAxis(s));
    const double m_long = std::max(em.Size(0), em.Size(1)), m_short = std::min(em.Size(0), em.Size(1));
    const double s_long = std::max(es.Size(0), es.Size(1)), s_short = std::min(es.Size(0), es.Size(1));
    const double k = alone ? o.face_oversize : 1.0;
    if (s_long > k * m_long + o.length_slack || s_short > k * m_short + o.length_slack) return false;
  }
  return true;
}

namespace {

// The model as the node test sees it: a cylinder that runs into a sphere
// (the dumbbell's bar into its balls) may look longer in a scan by up to
// that sphere's radius, since the scene's cylinder takes the sphere's
// points near the junction. Measured on a lone dumbbell with the pipes'
// 20 mm radius in the catalogue: its bar 15.6 mm longer than the model's
// (past length_slack by 0.6 mm), its second ball left with 36 points and
// fitted as a 20 mm cylinder, so no match of two primitives was left.
std::vector<Primitive> NodeGates(const std::vector<Primitive>& model) {
  std::vector<Primitive> gates = model;
  for (Primitive& c : gates) {
    if (c.type != T::kCylinder) continue;
    double extra = 0;
    for (const Primitive& ball : model) {
      if (ball.type != T::kSphere) continue;
      const Eigen::Vector3d r = ball.position - c.position;
      const double along = std::abs(r.dot(c.direction)), off = (r - r.dot(c.direction) * c.direction).norm();
      if (off < 0.5 * ball.radius && along - c.half_length < ball.radius) extra = std::max(extra, ball.radius);
    }
    c.half_length += extra;
  }
  return gates;
}

}  // namespace

std::vector<MatchHypothesis> MatchModel(const std::vector<Primitive>& model_primitives,
                                        const std::vector<PrimitiveEdge>& model_edges,
                                        const std::vector<Primitive>& scene,
                                        const std::vector<PrimitiveEdge>& scene_edges, const MatchOptions& o) {
  const std::vector<Primitive> model = NodeGates(model_primitives);  // only Compatible reads the lengths
  const Graph mg(model.size(), model_edges), sg(scene.size(), scene_edges);
  struct Seed {
    double score;
    uint32_t a, s, b, t;
  };
  std::vector<Seed> seeds;
  for (const PrimitiveEdge& em : model_edges)
    for (const PrimitiveEdge& es : scene_edges) {
      const double score = EdgeScore(em, es, o);
      if (score <= 0) continue;
      for (int flip = 0; flip < 2; ++flip) {
        const uint32_t s = flip ? es.b : es.a, t = flip ? es.a : es.b;
        if (Compatible(model[em.a], scene[s], o) && Compatible(model[em.b], scene[t], o))
          seeds.push_back({score, em.a, s, em.b, t});
      }
    }
  // Two spheres of one model are rarely neighbours (the dumbbell's are
  // joined by its bar), so no edge links them; when the bar is missed or
  // misfitted, a scene sphere pair at the model's centre distance still is
  // a seed.
  for (uint32_t i = 0; i < model.size(); ++i)
    for (uint32_t j = i + 1; j < model.size(); ++j) {
      if (model[i].type != T::kSphere || model[j].type != T::kSphere || mg.Find(i, j)) continue;
      const double dm = (model[i].position - model[j].position).norm();
      for (uint32_t s = 0; s < scene.size(); ++s)
        for (uint32_t t = 0; t < scene.size(); ++t) {
          if (s == t || !Compatible(model[i], scene[s], o) || !Compatible(model[j], scene[t], o)) continue;
          const double dd = std::abs((scene[s].position - scene[t].position).norm() - dm) / o.distance_sigma;
          if (dd <= 3) seeds.push_back({std::exp(-0.5 * dd * dd), i, s, j, t});
        }
    }
  std::stable_sort(seeds.begin(), seeds.end(), [](const Seed& x, const Seed& y) { return x.score > y.score; });
  std::map<std::vector<std::pair<uint32_t, uint32_t>>, double> found;
  for (const Seed& seed : seeds) {
    if (std::chrono::steady_clock::now() > o.deadline) break;
    std::map<uint32_t, uint32_t> match = {{seed.a, seed.s}, {seed.b, seed.t}};
    double score = seed.score;
    Expand(model, mg, scene, sg, o, &match, &score);
    std::vector<std::pair<uint32_t, uint32_t>> key(match.begin(), match.end());
    double& best = found[key];
    best = std::max(best, score);
  }
  // Single primitives: an object seen as one cylinder, sphere or face. A
  // lone sphere's rotation is sampled (PosesFromCorrespondences), 128
  // poses: not for a sphere already matched with its neighbours.
  std::vector<bool> in_larger_match(scene.size(), false);
  for (const auto& [pairs, score] : found)
    if (pairs.size() >= 2)
      for (const auto& [m, s] : pairs) in_larger_match[s] = true;
  for (uint32_t j = 0; j < scene.size(); ++j)
    for (uint32_t i = 0; i < model.size(); ++i)
      if (Compatible(model[i], scene[j], o, /*alone=*/true) &&
          !(o.sample_lone_sphere_rotations && scene[j].type == T::kSphere && in_larger_match[j])) {
        double& best = found[{{i, j}}];
        best = std::max(best, 0.25);
      }
  std::vector<MatchHypothesis> out;
  for (const auto& [pairs, score] : found) {
    MatchHypothesis h;
    for (const auto& [m, s] : pairs) h.pairs.push_back({m, s});
    h.score = score;
    out.push_back(std::move(h));
  }
  std::stable_sort(out.begin(), out.end(), [](const MatchHypothesis& x, const MatchHypothesis& y) {
    return x.score > y.score || (x.score == y.score && x.pairs.size() > y.pairs.size());
  });
  return out;
}

std::vector<Eigen::Isometry3d> PosesFromCorrespondences(const std::vector<Primitive>& model,
                                                        const std::vector<Primitive>& scene,
                                                        const std::vector<Correspondence>& pairs,
                                                        const std::vector<Symmetry>& symmetries,
                                                        bool sample_lone_sphere) {
  // A single face: its polygon's axes, not a sampled rotation.
  if (pairs.size() == 1 && model[pairs[0].model].type == T::kPlane)
    return SingleFacePoses(model[pairs[0].model], scene[pairs[0].scene]);
  // Direction correspondences: normals are signed (outward), cylinder axes
  // are not; sphere pairs give the direction between their centres.
  struct Dir {
    Eigen::Vector3d m, s;
    bool signed_;
  };
  std::vector<Dir> dirs;
  std::vector<const Correspondence*> spheres;
  for (const Correspondence& c : pairs) {
    const Primitive &pm = model[c.model], &ps = scene[c.scene];
    if (pm.type == T::kPlane) dirs.push_back({pm.direction, ps.direction, true});
    if (pm.type == T::kCylinder) dirs.push_back({pm.direction, ps.direction, false});
    if (pm.type == T::kSphere) spheres.push_back(&c);
  }
  for (size_t i = 0; i < spheres.size(); ++i)
    for (size_t j = i + 1; j < spheres.size(); ++j) {
      const Eigen::Vector3d dm = model[spheres[j]->model].position - model[spheres[i]->model].position;
      const Eigen::Vector3d ds = scene[spheres[j]->scene].position - scene[spheres[i]->scene].position;
      if (dm.norm() > 0.01 && ds.norm() > 0.01) dirs.push_back({dm.normalized(), ds.normalized(), true});
    }
  // A sphere off a cylinder's axis fixes the rotation about that axis.
  for (const Correspondence* sc : spheres)
    for (const Correspondence& c : pairs) {
      if (model[c.model].type != T::kCylinder) continue;
      auto perpendicular = [](const Primitive& cyl, const Eigen::Vector3d& p) {
        const Eigen::Vector3d d = p - cyl.position;
        return Eigen::Vector3d(d - d.dot(cyl.direction) * cyl.direction);
      };
      const Eigen::Vector3d dm = perpendicular(model[c.model], model[sc->model].position);
      const Eigen::Vector3d ds = perpendicular(scene[c.scene], scene[sc->scene].position);
      if (dm.norm() > 0.005 && ds.norm() > 0.005) dirs.push_back({dm.normalized(), ds.normalized(), true});
    }

  // Signed directions first: a single-direction solve then takes its sign
  // from a face normal rather than sampling both signs of an axis.
  std::stable_sort(dirs.begin(), dirs.end(), [](const Dir& x, const Dir& y) { return x.signed_ && !y.signed_; });
  // Candidate rotations.
  std::vector<Eigen::Matrix3d> rotations;
  size_t independent = 0;
  for (size_t i = 1; i < dirs.size(); ++i)
    if (std::abs(dirs[i].m.dot(dirs[0].m)) < 0.97) independent = 1;
  if (!dirs.empty() && independent) {
    std::vector<size_t> free;
    for (size_t i = 0; i < dirs.size(); ++i)
      if (!dirs[i].signed_) free.push_back(i);
    const size_t combos = size_t(1) << std::min<size_t>(free.size(), 4);
    for (size_t mask = 0; mask < combos; ++mask) {
      std::vector<Eigen::Vector3d> from, to;
      for (size_t i = 0; i < dirs.size(); ++i) {
        double sign = 1;
        for (size_t k = 0; k < free.size() && k < 4; ++k)
          if (free[k] == i && (mask >> k) & 1) sign = -1;
        from.push_back(dirs[i].m);
        to.push_back(sign * dirs[i].s);
      }
      const Eigen::Matrix3d R = Kabsch(from, to);
      bool agree = true;  // every direction within 10 degrees
      for (size_t i = 0; i < from.size(); ++i) agree = agree && (R * from[i]).dot(to[i]) > std::cos(10 * M_PI / 180);
      if (agree) rotations.push_back(R);
    }
  } else if (!dirs.empty()) {
    // One direction (or parallel ones): sample the rotation about it unless
    // the model is symmetric about it.
    const bool symmetric = HasContinuousSymmetryAbout(symmetries, dirs[0].m);
    const int steps = symmetric ? 1 : 12;
    for (int sign = 1; sign >= (dirs[0].signed_ ? 1 : -1); sign -= 2) {
      const Eigen::Matrix3d R0 = RotationTaking(dirs[0].m, sign * dirs[0].s);
      for (int k = 0; k < steps; ++k)
        rotations.push_back(Eigen::AngleAxisd(2 * M_PI * k / steps, sign * dirs[0].s).toRotationMatrix() * R0);
    }
  } else if (sample_lone_sphere && pairs.size() == 1 && !SphereAlone(model)) {
    // A lone sphere of a model that is more than the sphere (a knob's head,
    // a dumbbell's end) fixes only the position: the rotation is sampled,
    // and verification against free space picks it.
    rotations = SampledRotations(model[pairs[0].model].position, symmetries);
    if (rotations.empty()) rotations.push_back(Eigen::Matrix3d::Identity());
  } else {
    // Spheres only, about one centre: the rotation is free.
    rotations.push_back(Eigen::Matrix3d::Identity());
  }

  std::vector<Eigen::Isometry3d> poses;
  for (const Eigen::Matrix3d& R : rotations) {
    // Translation by least squares: sphere centres coincide (3 rows), a
    // cylinder's axis point lies on the scene axis (2), a plane's point on
    // the scene plane (1).
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const Correspondence& c : pairs) {
      const Primitive &pm = model[c.model], &ps = scene[c.scene];
      Eigen::Matrix3d P;
      if (pm.type == T::kSphere)
        P = Eigen::Matrix3d::Identity();
      else if (pm.type == T::kCylinder)
        P = Eigen::Matrix3d::Identity() - ps.direction * ps.direction.transpose();
      else
        P = ps.direction * ps.direction.transpose();
      H += P;
      g += P * (ps.position - R * pm.position);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(H);
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> null_space;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = eig.eigenvectors().col(k);
      if (eig.eigenvalues()[k] > 1e-6)
        t += e * (e.dot(g) / eig.eigenvalues()[k]);
      else
        null_space.push_back(e);
    }
    // Free translation: from the primitives' extents. Along a cylinder axis,
    // the visible segment's middle, start or end may be the model's.
    std::vector<Eigen::Vector3d> offsets = {Eigen::Vector3d::Zero()};
    if (!null_space.empty()) {
      offsets.clear();
      for (const Correspondence& c : pairs) {
        const Primitive &pm = model[c.model], &ps = scene[c.scene];
        const Eigen::Vector3d placed = R * pm.position + t;
        Eigen::Vector3d delta = ps.position - placed;
        if (pm.type == T::kCylinder) {
          const double along = delta.dot(ps.direction);
          const double slack = pm.half_length - ps.half_length;
          for (double shift : {0.0, slack, -slack}) {
            Eigen::Vector3d d = (along + shift) * ps.direction;
            Eigen::Vector3d projected = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3d& e : null_space) projected += e * e.dot(d);
            offsets.push_back(projected);
            if (slack <= 0.002) break;
          }
        } else {
          Eigen::Vector3d projected = Eigen::Vector3d::Zero();
          for (const Eigen::Vector3d& e : null_space) projected += e * e.dot(delta);
          offsets.push_back(projected);
        }
        break;  // the first correspondence anchors the free part
      }
    }
    for (const Eigen::Vector3d& off : offsets) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R;
      X.translation() = t + off;
      poses.push_back(X);
    }
  }
  return poses;
}

}  // namespace graspdb::recognition::detail
