#pragma once
// A uniform grid over axis-aligned boxes: which boxes are near a point, along a segment, or
// overlap each other, without looking at every box. Sized so a cell holds about one box.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace sunfleet::field {

class BoxGrid {
 public:
  BoxGrid() = default;
  /// Boxes in the field frame, m; each must be non-empty with finite corners (throws
  /// std::invalid_argument naming the box otherwise).
  explicit BoxGrid(std::vector<Eigen::AlignedBox2d> boxes);

  /// Indices of a superset of the boxes containing `p`: those sharing its cell.
  std::span<const std::uint32_t> near(const Eigen::Vector2d& p) const;
  /// Indices (sorted, each once) of a superset of the boxes the segment a–b meets; none for a
  /// non-finite end.
  std::vector<std::uint32_t> along(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  /// Every pair (i < j) of boxes that intersect, boundaries included; each pair once.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_pairs() const;

  const std::vector<Eigen::AlignedBox2d>& boxes() const { return boxes_; }
  /// Box around all boxes; empty when there are none.
  const Eigen::AlignedBox2d& bounds() const { return bounds_; }

 private:
  Eigen::Vector2i cell_of(const Eigen::Vector2d& p) const;
  std::span<const std::uint32_t> cell(int cx, int cy) const;

  std::vector<Eigen::AlignedBox2d> boxes_;
  Eigen::AlignedBox2d bounds_;
  double cell_size_ = 1.0;  ///< m
  Eigen::Vector2i dims_ = Eigen::Vector2i::Zero();
  std::vector<std::uint32_t> cell_start_;  ///< cell c holds items_[start[c], start[c+1])
  std::vector<std::uint32_t> items_;
};

}  // namespace sunfleet::field
