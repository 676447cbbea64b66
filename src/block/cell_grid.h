#pragma once
// The grid of cells that finds a block's region in a file (file_blocks.h) and a rank's share
// of it (rank_share.h): cells of one size over the box of the code ranges, each cell a key of
// 21 bits per axis. A vertex within `reach` cells' widths of a point (in every axis) lies in a
// cell at most `reach` cells away from the point's: both users widen a set of cells by
// `reach` each way and take the vertices in the widened set.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mrfmesh/mesh.h"

namespace mrfmesh::block {

class CellGrid {
 public:
  static constexpr int kAxisBits = 21;
  static constexpr std::int64_t kAxisCells = std::int64_t{1} << kAxisBits;

  /// Cells of `cell` over the box starting at lo; `cell` no finer than the grid's 2^21 cells
  /// a side allow over `extent` (a larger cell only widens what a set of cells holds).
  CellGrid(const Vec3& lo, double extent, double cell)
      : lo_(lo), cell_(std::max({cell, extent / static_cast<double>(kAxisCells - 2), 1e-300})) {}

  double cell() const { return cell_; }
  /// The same grid with cells `factor` times as large.
  CellGrid scaled(double factor) const {
    CellGrid g = *this;
    g.cell_ *= factor;
    return g;
  }

  std::uint64_t key(const Vec3& p) const {
    std::int64_t c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<std::int64_t>(std::floor((p[k] - lo_[k]) / cell_)), std::int64_t{0}, kAxisCells - 1);
    return pack(c[0], c[1], c[2]);
  }

  /// visit(key) for every cell within `reach` cells of `key` in each axis (itself included).
  template <class Visit>
  static void around(std::uint64_t key, int reach, Visit&& visit) {
    constexpr std::uint64_t mask = kAxisCells - 1;
    const std::int64_t x = static_cast<std::int64_t>(key >> (2 * kAxisBits)),
                       y = static_cast<std::int64_t>((key >> kAxisBits) & mask), z = static_cast<std::int64_t>(key & mask);
    for (std::int64_t i = std::max<std::int64_t>(0, x - reach); i <= std::min(kAxisCells - 1, x + reach); ++i)
      for (std::int64_t j = std::max<std::int64_t>(0, y - reach); j <= std::min(kAxisCells - 1, y + reach); ++j)
        for (std::int64_t k = std::max<std::int64_t>(0, z - reach); k <= std::min(kAxisCells - 1, z + reach); ++k)
          visit(pack(i, j, k));
  }

 private:
  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>(x) << (2 * kAxisBits) | static_cast<std::uint64_t>(y) << kAxisBits |
           static_cast<std::uint64_t>(z);
  }
  Vec3 lo_;
  double cell_;
};

}  // namespace mrfmesh::block
