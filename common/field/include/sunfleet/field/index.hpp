#pragma once
// Which panel is at a ground point, at a 3-D point, or first along a ray, in time that does
// not grow with the field: a grid over the rows' bounding boxes finds the few candidate rows,
// index arithmetic along each row finds the panel.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/field/grid.hpp"

namespace sunfleet::field {

struct PanelHit {
  PanelId id;
  Eigen::Vector2d uv;     ///< position on the panel, m
  Eigen::Vector3d point;  ///< the same position in the field frame, m
};

struct RayHit {
  PanelHit panel;
  double distance = 0.0;  ///< from the ray origin, m
};

class FieldIndex {
 public:
  /// Largest tolerance locate() accepts, m.
  static constexpr double kMaxTolerance = 0.1;

  /// Indexes the rows of `field` (copied). Throws std::invalid_argument naming the first row
  /// whose numbers validate() rejects; overlaps and geofence are not its concern.
  explicit FieldIndex(const Field& field);

  /// The panel whose ground footprint contains xy (m), edges included; nullopt in gaps,
  /// aisles and outside the rows.
  std::optional<PanelHit> at(const Eigen::Vector2d& xy) const;
  /// The panel whose surface is within `tolerance` (m, ≤ kMaxTolerance) of p (m), with the
  /// position of p projected on it.
  std::optional<PanelHit> locate(const Eigen::Vector3d& p, double tolerance = 1e-3) const;
  /// The first panel the ray from `origin` (m) along `direction` (any length > 0) hits.
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

 private:
  /// A row with what every query needs precomputed.
  struct IndexedRow {
    Row row;
    Eigen::Vector3d corner, axis, slope, normal;  ///< m; unit vectors
    Eigen::Vector2d axis_xy, across_xy;           ///< ground directions along and across (left)
    double pitch = 0.0, cos_tilt = 1.0;
  };
  /// The hit at row-plane coordinates s (along the row from the corner) and v (up the slope),
  /// m, if they fall on a panel.
  std::optional<PanelHit> on_row(std::size_t row, double s, double v) const;

  std::vector<IndexedRow> rows_;
  BoxGrid grid_;
  Eigen::AlignedBox3d bounds_;  ///< around every panel, m
};

}  // namespace sunfleet::field
