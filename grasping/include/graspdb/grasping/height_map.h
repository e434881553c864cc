// The paper's multi-resolution height map (DESIGN.md §1 Grasping): nested
// M x M grids centred on the target object. Grid k+1 has cells twice as
// wide (an inner cell is a quarter of an outer cell's area) and holds grid k
// in its inner part [M/4, 3M/4)^2; each cell holds the largest height
// measured inside it. Fine near the object, coarse (so a larger margin) far
// from it. Everything outside the mapped region (the box walls, the table,
// the robot's own surroundings) is checked as exact geometry elsewhere.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspdb/primitives/transport_box.h"

namespace graspdb::grasping {

struct HeightMapOptions {
  int cells = 64;              // M, a multiple of 4 and >= 8
  int levels = 4;              // grids; the coarsest covers cells * finest_cell * 2^(levels-1)
  double finest_cell = 0.004;  // cell width of grid 0 (m)
  double quantum = 0.001;      // heights are rounded up to a multiple of this (m)
  // An unknown cell takes the highest obstacle within this many cells of it.
  int unknown_neighbourhood = 2;
  // false: a cell no point fell in stays free, so the map holds only what
  // was measured (the pick diagnosis tells measured obstacles from unseen
  // space with it). Never for planning.
  bool fill_unknown = true;

  [[nodiscard]] bool IsValid(std::string* error) const;
};

class HeightMap {
 public:
  static constexpr float kFree = -std::numeric_limits<float>::infinity();  // nothing measured, or not mapped

  // Bins the world points (m, frame W) into the grids centred on centre_W
  // (x, y). `include_xy` limits the mapped region (e.g. the box's inside):
  // cells that do not overlap it stay free and are left to exact geometry. A mapped cell
  // that got no point is unknown (a Kinect shadow, or behind something) and
  // is occupied up to the highest obstacle within
  // options.unknown_neighbourhood cells; free when only the target's own
  // (known) cells are around it; as high as anything seen when nothing
  // around it is known.
  // The target's own points (is_target) make a cell known without raising
  // it: the space the target hides is the target's.
  // With `bottoms_W` (one per point, m; non-finite: the floor), a point
  // occupies its column only from its bottom up (the unseen space behind a
  // surface, to a stated depth), and a cell the band from the lowest of its
  // points' bottoms to its top; without, every point occupies its column
  // down to the floor (the paper's map). With `tops_W` (non-finite: the
  // point's z) a point's band ends there instead of at the point. Unseen
  // cells are filled from what was measured (the points' z), whatever band
  // a point claims.
  static HeightMap Build(const std::vector<Eigen::Vector3f>& points_W, const std::vector<char>& is_target,
                         const Eigen::Vector2d& centre_W, const Eigen::AlignedBox2d& include_xy,
                         const HeightMapOptions& options, const std::vector<float>* bottoms_W = nullptr,
                         const std::vector<float>* tops_W = nullptr);
  // The same with the target's points apart.
  static HeightMap Build(const std::vector<Eigen::Vector3f>& obstacle_points_W,
                         const std::vector<Eigen::Vector3f>& known_points_W, const Eigen::Vector2d& centre_W,
                         const Eigen::AlignedBox2d& include_xy, const HeightMapOptions& options);

  const HeightMapOptions& options() const { return options_; }
  const Eigen::Vector2d& centre() const { return centre_; }
  double CellWidth(int level) const { return options_.finest_cell * double(1 << level); }
  // The height of cell (i, j) of grid `level` (kFree where nothing is known to be).
  float Height(int level, int i, int j) const { return heights_[Index(level, i, j)]; }
  // Where the occupied band of cell (i, j) begins (kFree: at the floor).
  float Bottom(int level, int i, int j) const { return bottoms_[Index(level, i, j)]; }
  // The finest grid that covers (x, y), or -1 outside the coarsest.
  int LevelAt(const Eigen::Vector2d& p_W) const;
  // The height at (x, y) from the finest grid that covers it (kFree outside).
  float HeightAt(const Eigen::Vector2d& p_W) const;
  double max_height() const { return max_height_; }

  // Does anything mapped reach into the box (grown by `margin`)? Each column
  // is tested at its cell centre with the box grown by half the cell's
  // diagonal, so the margin grows with the level's cell size.
  bool Collides(const primitives::OrientedBox& box_W, double margin) const;
  // Does anything mapped reach into the sphere (grown by `margin`)? Exact for
  // the map's cells: a cell's height is compared with the sphere's lowest
  // point over that cell.
  bool CollidesSphere(const Eigen::Vector3d& center_W, double radius, double margin) const;

 private:
  size_t Index(int level, int i, int j) const {
    return (size_t(level) * options_.cells + size_t(j)) * options_.cells + size_t(i);
  }
  Eigen::Vector2d Origin(int level) const;  // the corner of cell (0, 0) of `level`
  // Visits the cells of the finest grid covering each part of the xy rectangle.
  template <typename F>
  bool AnyCell(const Eigen::AlignedBox2d& region, F&& f) const;

  HeightMapOptions options_;
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();
  std::vector<float> heights_;
  std::vector<float> bottoms_;  // per cell, the band's lower end (kFree: the floor)
  double max_height_ = kFree;
};

}  // namespace graspdb::grasping
