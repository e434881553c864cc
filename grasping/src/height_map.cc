#include "graspdb/grasping/height_map.h"

#include <algorithm>
#include <cmath>

namespace graspdb::grasping {

using primitives::OrientedBox;

bool HeightMapOptions::IsValid(std::string* error) const {
  if (cells < 8 || cells % 4 != 0 || cells > 4096) {
    *error = "height map cells must be a multiple of 4 in [8, 4096], got " + std::to_string(cells);
    return false;
  }
  if (levels < 1 || levels > 12) {
    *error = "height map levels must be in [1, 12], got " + std::to_string(levels);
    return false;
  }
  if (!(finest_cell > 1e-4 && finest_cell < 1.0)) {
    *error = "height map finest_cell must be in (0.0001, 1) m, got " + std::to_string(finest_cell);
    return false;
  }
  if (unknown_neighbourhood < 0 || unknown_neighbourhood > cells / 2) {
    *error = "height map unknown_neighbourhood must be in [0, cells / 2], got " + std::to_string(unknown_neighbourhood);
    return false;
  }
  if (!(quantum > 0 && quantum <= finest_cell)) {
    *error = "height map quantum must be in (0, finest_cell], got " + std::to_string(quantum);
    return false;
  }
  return true;
}

Eigen::Vector2d HeightMap::Origin(int level) const {
  return centre_ - Eigen::Vector2d::Constant(0.5 * options_.cells * CellWidth(level));
}

HeightMap HeightMap::Build(const std::vector<Eigen::Vector3f>& obstacle_points_W,
                           const std::vector<Eigen::Vector3f>& known_points_W, const Eigen::Vector2d& centre_W,
                           const Eigen::AlignedBox2d& include_xy, const HeightMapOptions& options) {
  std::vector<Eigen::Vector3f> points = obstacle_points_W;
  points.insert(points.end(), known_points_W.begin(), known_points_W.end());
  std::vector<char> is_target(points.size(), 0);
  std::fill(is_target.begin() + obstacle_points_W.size(), is_target.end(), 1);
  return Build(points, is_target, centre_W, include_xy, options);
}

HeightMap HeightMap::Build(const std::vector<Eigen::Vector3f>& points_W, const std::vector<char>& is_target,
                           const Eigen::Vector2d& centre_W, const Eigen::AlignedBox2d& include_xy,
                           const HeightMapOptions& options, const std::vector<float>* bottoms_W,
                           const std::vector<float>* tops_W) {
  HeightMap map;
  map.options_ = options;
  map.centre_ = centre_W;
  const int M = options.cells;
  const float kUnknown = std::numeric_limits<float>::quiet_NaN();
  // A cell with only the target's points is known but holds no obstacle: it
  // is marked with the lowest float so that an obstacle can still raise it,
  // and becomes free at the end.
  const float kKnownFree = std::numeric_limits<float>::lowest();
  map.heights_.assign(size_t(options.levels) * M * M, kFree);
  for (int l = 0; l < options.levels; ++l) {
    const Eigen::Vector2d origin = map.Origin(l);
    const double w = map.CellWidth(l);
    for (int j = 0; j < M; ++j)
      for (int i = 0; i < M; ++i)
        // Every cell that overlaps the region: a cell on its border still
        // holds points inside it.
        if (include_xy.intersects(
                Eigen::AlignedBox2d(origin + w * Eigen::Vector2d(i, j), origin + w * Eigen::Vector2d(i + 1, j + 1))))
          map.heights_[map.Index(l, i, j)] = kUnknown;
  }
  auto merge = [&](float& h, float value) {
    if (value == kKnownFree) {
      if (std::isnan(h)) h = kKnownFree;
    } else if (std::isfinite(value)) {
      h = std::isnan(h) || h == kKnownFree ? value : std::max(h, value);
    }
  };
  // Each point goes into the finest mapped cell that holds it; coarser
  // cells then take the maximum of the four finer cells they cover.
  std::vector<Eigen::Vector2d> origins(options.levels);
  std::vector<double> inverse_width(options.levels);
  for (int l = 0; l < options.levels; ++l) origins[l] = map.Origin(l), inverse_width[l] = 1.0 / map.CellWidth(l);
  // A cell's occupied band begins at the lowest of its points' bottoms
  // (-inf, the floor, for a point without one).
  map.bottoms_.assign(map.heights_.size(), kUnknown);
  // What was measured in each cell, whatever band a point claims: the fill
  // of unseen cells takes its heights from these.
  std::vector<float> measured = map.heights_;
  auto lower_bottom = [](float& b, float bottom) { b = std::isnan(b) ? bottom : std::min(b, bottom); };
  for (size_t p = 0; p < points_W.size(); ++p) {
    const Eigen::Vector3f& point = points_W[p];
    if (!point.allFinite()) continue;
    const bool known_free = p < is_target.size() && is_target[p];
    const float value = known_free ? kKnownFree : point.z();
    const float bottom = bottoms_W && p < bottoms_W->size() && std::isfinite((*bottoms_W)[p]) ? (*bottoms_W)[p] : kFree;
    const float top = !known_free && tops_W && p < tops_W->size() && std::isfinite((*tops_W)[p]) ? (*tops_W)[p] : value;
    const Eigen::Vector2d xy = point.head<2>().cast<double>();
    for (int l = 0; l < options.levels; ++l) {
      const Eigen::Vector2d local = (xy - origins[l]) * inverse_width[l];
      if (!(local.x() >= 0 && local.y() >= 0 && local.x() < M && local.y() < M)) continue;
      const size_t index = map.Index(l, int(local.x()), int(local.y()));
      float& h = map.heights_[index];
      if (h == kFree) continue;  // not mapped here; perhaps in a coarser grid
      merge(h, top);
      merge(measured[index], value);
      if (!known_free) lower_bottom(map.bottoms_[index], bottom);
      break;
    }
  }
  for (int l = 0; l + 1 < options.levels; ++l)
    for (int j = 0; j < M; ++j)
      for (int i = 0; i < M; ++i) {
        const size_t parent_index = map.Index(l + 1, M / 4 + i / 2, M / 4 + j / 2);
        float& parent = map.heights_[parent_index];
        if (parent == kFree) continue;
        merge(parent, map.heights_[map.Index(l, i, j)]);
        merge(measured[parent_index], measured[map.Index(l, i, j)]);
        const float child_bottom = map.bottoms_[map.Index(l, i, j)];
        if (!std::isnan(child_bottom)) lower_bottom(map.bottoms_[parent_index], child_bottom);
      }
  double highest = kFree;
  for (float h : measured)
    if (std::isfinite(h) && h != kKnownFree) highest = std::max(highest, double(h));
  // An unmapped return (a Kinect shadow at a depth edge) is cast by a
  // neighbouring surface, so what hides in it is no higher than the highest
  // obstacle around it; with no obstacle around, it is as high as anything seen.
  const std::vector<float>& binned = measured;
  const int k = options.unknown_neighbourhood;
  for (int l = 0; l < options.levels; ++l)
    for (int j = 0; j < M; ++j)
      for (int i = 0; i < M; ++i) {
        float& h = map.heights_[map.Index(l, i, j)];
        if (!std::isnan(h)) continue;
        if (!options.fill_unknown) {
          h = kKnownFree;
          continue;
        }
        double around = kFree;
        bool known_around = false;
        for (int dj = -k; dj <= k; ++dj)
          for (int di = -k; di <= k; ++di) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= M || b >= M) continue;
            const float n = binned[map.Index(l, a, b)];
            if (n == kKnownFree) known_around = true;
            if (std::isfinite(n) && n != kKnownFree) around = std::max(around, double(n)), known_around = true;
          }
        map.bottoms_[map.Index(l, i, j)] = kFree;  // unseen: to the floor
        if (std::isfinite(around))
          h = float(around);
        else if (known_around)
          h = kKnownFree;  // only the target's or the box's surfaces around it
        else
          h = float(std::isfinite(highest) ? highest : 0.0);
      }
  const double q = options.quantum;
  for (float& h : map.heights_) {
    if (h == kKnownFree)
      h = kFree;
    else if (std::isfinite(h))
      // Rounded up, so a cell never claims to be lower than what was measured
      // (with slack for the float's own rounding).
      h = float(std::ceil(double(h) / q - 1e-4) * q);
  }
  // Cells filled as unseen, and every cell without a band, reach the floor.
  for (size_t i = 0; i < map.bottoms_.size(); ++i) {
    float& b = map.bottoms_[i];
    if (std::isnan(b) || map.heights_[i] == kFree)
      b = kFree;
    else if (std::isfinite(b))
      b = float(std::floor(double(b) / q + 1e-4) * q);  // rounded down: never higher than measured
  }
  map.max_height_ = kFree;
  for (float h : map.heights_) map.max_height_ = std::max(map.max_height_, double(h));
  return map;
}

int HeightMap::LevelAt(const Eigen::Vector2d& p_W) const {
  for (int l = 0; l < options_.levels; ++l) {
    const Eigen::Vector2d local = (p_W - Origin(l)) / CellWidth(l);
    if (local.minCoeff() >= 0 && local.maxCoeff() < options_.cells) return l;
  }
  return -1;
}

float HeightMap::HeightAt(const Eigen::Vector2d& p_W) const {
  const int l = LevelAt(p_W);
  if (l < 0) return kFree;
  const Eigen::Vector2d local = (p_W - Origin(l)) / CellWidth(l);
  return Height(l, int(std::floor(local.x())), int(std::floor(local.y())));
}

template <typename F>
bool HeightMap::AnyCell(const Eigen::AlignedBox2d& region, F&& f) const {
  const int M = options_.cells, inner_lo = M / 4, inner_hi = 3 * M / 4;
  for (int l = 0; l < options_.levels; ++l) {
    const double w = CellWidth(l);
    const Eigen::Vector2d origin = Origin(l);
    const Eigen::Vector2d lo = (region.min() - origin) / w, hi = (region.max() - origin) / w;
    const int i0 = std::max(0, int(std::floor(lo.x()))), i1 = std::min(M - 1, int(std::floor(hi.x())));
    const int j0 = std::max(0, int(std::floor(lo.y()))), j1 = std::min(M - 1, int(std::floor(hi.y())));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        // The inner part of a coarser grid is the finer grid's, already visited.
        if (l > 0 && i >= inner_lo && i < inner_hi && j >= inner_lo && j < inner_hi) continue;
        const float h = heights_[Index(l, i, j)];
        if (h == kFree) continue;
        const Eigen::Vector2d cell_min = origin + w * Eigen::Vector2d(i, j);
        if (f(l, h, bottoms_[Index(l, i, j)], Eigen::AlignedBox2d(cell_min, cell_min + Eigen::Vector2d::Constant(w))))
          return true;
      }
    // Stop once the region lies inside this grid's covered part.
    if (lo.minCoeff() >= 0 && hi.maxCoeff() < M) break;
  }
  return false;
}

bool HeightMap::Collides(const OrientedBox& box_W, double margin) const {
  const Eigen::Matrix3d& R = box_W.X_WB.linear();
  const Eigen::Vector3d& c = box_W.X_WB.translation();
  const Eigen::Vector3d reach = R.cwiseAbs() * box_W.half_extents;  // half extents of the box's AABB in W
  const double coarsest_growth = margin + 0.5 * std::sqrt(2.0) * CellWidth(options_.levels - 1);
  if (c.z() - reach.z() - coarsest_growth > max_height_) return false;
  const Eigen::Vector2d grow = Eigen::Vector2d::Constant(coarsest_growth);
  const Eigen::AlignedBox2d region(c.head<2>() - reach.head<2>() - grow, c.head<2>() + reach.head<2>() + grow);
  const Eigen::Vector3d d = R.transpose().col(2);  // the vertical in the box frame
  return AnyCell(region, [&](int level, float h, float bottom, const Eigen::AlignedBox2d& cell) {
    const double e = margin + 0.5 * std::sqrt(2.0) * CellWidth(level);
    const Eigen::Vector2d centre = cell.center();
    const Eigen::Vector3d a = R.transpose() * (Eigen::Vector3d(centre.x(), centre.y(), 0.0) - c);
    double t_lo = -std::numeric_limits<double>::infinity(), t_hi = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const double half = box_W.half_extents[k] + e;
      if (std::abs(d[k]) < 1e-12) {
        if (std::abs(a[k]) > half) return false;
        continue;
      }
      double t0 = (-half - a[k]) / d[k], t1 = (half - a[k]) / d[k];
      if (t0 > t1) std::swap(t0, t1);
      t_lo = std::max(t_lo, t0);
      t_hi = std::min(t_hi, t1);
      if (t_lo > t_hi) return false;
    }
    // The box's part over the cell, [t_lo, t_hi], meets the cell's occupied
    // band [bottom, top] (grown by e).
    return double(h) >= t_lo && double(bottom) - e <= t_hi;
  });
}

bool HeightMap::CollidesSphere(const Eigen::Vector3d& center_W, double radius, double margin) const {
  const double r = radius + margin;
  if (center_W.z() - r > max_height_) return false;
  const Eigen::AlignedBox2d region(center_W.head<2>() - Eigen::Vector2d::Constant(r),
                                   center_W.head<2>() + Eigen::Vector2d::Constant(r));
  return AnyCell(region, [&](int, float h, float bottom, const Eigen::AlignedBox2d& cell) {
    const double d2 = cell.squaredExteriorDistance(Eigen::Vector2d(center_W.head<2>()));
    if (d2 > r * r) return false;
    const double half_chord = std::sqrt(r * r - d2);
    return double(h) >= center_W.z() - half_chord && double(bottom) <= center_W.z() + half_chord;
  });
}

}  // namespace graspdb::grasping
