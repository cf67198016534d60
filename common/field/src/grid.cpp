#include "sunfleet/field/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sunfleet::field {

namespace {

/// At most this many cells along an axis, so a long thin field keeps a small grid.
constexpr int kMaxCellsPerAxis = 4096;

}  // namespace

BoxGrid::BoxGrid(std::vector<Eigen::AlignedBox2d> boxes) : boxes_(std::move(boxes)) {
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if (boxes_[i].isEmpty() || !boxes_[i].min().allFinite() || !boxes_[i].max().allFinite()) {
      throw std::invalid_argument("box grid: box " + std::to_string(i) + " is empty or not finite");
    }
    bounds_.extend(boxes_[i]);
  }
  if (boxes_.empty()) return;

  const Eigen::Vector2d extent = bounds_.sizes();
  const double n = static_cast<double>(boxes_.size());
  // About one box per cell; never so small a cell that an axis needs more than the cap.
  cell_size_ = std::max({std::sqrt(extent.prod() / n), extent.maxCoeff() / kMaxCellsPerAxis, 1e-6});
  const auto place = [&] {
    for (int axis = 0; axis < 2; ++axis) {
      dims_[axis] = std::min(static_cast<int>(extent[axis] / cell_size_) + 1, kMaxCellsPerAxis);
    }
  };
  // Boxes piled on each other, or many boxes much larger than the cell, would each be listed in
  // many cells (100 000 rows at one place: 10^10 entries). Coarser cells until the entries stay
  // within a few per box bound memory and time, whatever the layout.
  const double budget = 8.0 * n + 4096.0;
  for (place();; place()) {
    double entries = 0.0;
    for (const auto& box : boxes_) {
      const Eigen::Vector2i lo = cell_of(box.min()), hi = cell_of(box.max());
      entries += static_cast<double>(hi.x() - lo.x() + 1) * static_cast<double>(hi.y() - lo.y() + 1);
    }
    if (entries <= budget || dims_.prod() == 1) break;
    cell_size_ *= 2.0;
  }

  const auto cells = static_cast<std::size_t>(dims_.x()) * static_cast<std::size_t>(dims_.y());
  std::vector<std::uint32_t> count(cells + 1, 0);
  const auto for_cells = [&](const Eigen::AlignedBox2d& box, auto&& f) {
    const Eigen::Vector2i lo = cell_of(box.min());
    const Eigen::Vector2i hi = cell_of(box.max());
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) f(static_cast<std::size_t>(y) * dims_.x() + x);
    }
  };
  for (const auto& box : boxes_) for_cells(box, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  cell_start_ = count;
  items_.resize(cell_start_.back());
  for (std::uint32_t i = 0; i < boxes_.size(); ++i) {
    for_cells(boxes_[i], [&](std::size_t c) { items_[count[c]++] = i; });
  }
}

Eigen::Vector2i BoxGrid::cell_of(const Eigen::Vector2d& p) const {
  Eigen::Vector2i c;
  for (int axis = 0; axis < 2; ++axis) {
    const double rel = std::floor((p[axis] - bounds_.min()[axis]) / cell_size_);
    c[axis] = static_cast<int>(std::clamp(rel, 0.0, static_cast<double>(dims_[axis] - 1)));
  }
  return c;
}

std::span<const std::uint32_t> BoxGrid::cell(int cx, int cy) const {
  const std::size_t c = static_cast<std::size_t>(cy) * dims_.x() + cx;
  return {items_.data() + cell_start_[c], items_.data() + cell_start_[c + 1]};
}

std::span<const std::uint32_t> BoxGrid::near(const Eigen::Vector2d& p) const {
  if (boxes_.empty() || !bounds_.contains(p)) return {};
  const Eigen::Vector2i c = cell_of(p);
  return cell(c.x(), c.y());
}

std::vector<std::uint32_t> BoxGrid::along(const Eigen::Vector2d& a,
                                          const Eigen::Vector2d& b) const {
  std::vector<std::uint32_t> found;
  if (boxes_.empty() || !a.allFinite() || !b.allFinite()) return found;
  // Clip the segment to the bounds (Liang–Barsky), then visit each column of cells it crosses
  // and, in it, the cells between the segment's heights at the column's sides.
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0.0) {
      if (a[axis] < bounds_.min()[axis] || a[axis] > bounds_.max()[axis]) return found;
      continue;
    }
    double lo = (bounds_.min()[axis] - a[axis]) / d[axis];
    double hi = (bounds_.max()[axis] - a[axis]) / d[axis];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  if (t0 > t1) return found;
  Eigen::Vector2d p = a + t0 * d;
  Eigen::Vector2d q = a + t1 * d;
  if (p.x() > q.x()) std::swap(p, q);
  const int first = cell_of(p).x();
  const int last = cell_of(q).x();
  for (int cx = first; cx <= last; ++cx) {
    const double x_lo = std::max(p.x(), bounds_.min().x() + cx * cell_size_);
    const double x_hi = std::min(q.x(), bounds_.min().x() + (cx + 1) * cell_size_);
    // A vertical segment lies in one column and spans its full height there.
    double y0 = p.y(), y1 = q.y();
    if (q.x() > p.x()) {
      const double slope = (q.y() - p.y()) / (q.x() - p.x());
      y0 = p.y() + slope * (x_lo - p.x());
      y1 = p.y() + slope * (x_hi - p.x());
    }
    const int cy0 = cell_of({x_lo, std::min(y0, y1)}).y();
    const int cy1 = cell_of({x_lo, std::max(y0, y1)}).y();
    for (int cy = cy0; cy <= cy1; ++cy) {
      const auto items = cell(cx, cy);
      found.insert(found.end(), items.begin(), items.end());
    }
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> BoxGrid::overlapping_pairs() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for_each_overlapping_pair([&](std::uint32_t i, std::uint32_t j) {
    pairs.emplace_back(i, j);
    return true;
  });
  return pairs;
}

}  // namespace sunfleet::field
