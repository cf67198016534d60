#pragma once
// A uniform grid over axis-aligned boxes: which boxes are near a point, along a segment, or
// overlap each other, without looking at every box. Sized so a cell holds about one box.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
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
  /// Calls `visit(i, j)` for the pairs overlapping_pairs() lists, in the same order, until it
  /// returns false: a check that lists only its first findings stops early, which keeps it
  /// linear even when every box overlaps every other.
  template <typename Visit>
  void for_each_overlapping_pair(Visit&& visit) const {
    for (int cy = 0; cy < dims_.y(); ++cy) {
      for (int cx = 0; cx < dims_.x(); ++cx) {
        const auto items = cell(cx, cy);
        for (std::size_t k = 0; k < items.size(); ++k) {
          for (std::size_t l = k + 1; l < items.size(); ++l) {
            const auto [i, j] = std::minmax(items[k], items[l]);
            const Eigen::AlignedBox2d common = boxes_[i].intersection(boxes_[j]);
            // A pair shares several cells; only the one holding the corner of their common box
            // reports it.
            if (!common.isEmpty() && cell_of(common.min()) == Eigen::Vector2i(cx, cy) && !visit(i, j)) return;
          }
        }
      }
    }
  }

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
