#pragma once
// Sweep lines over the panel rows: where the camera must pass, and how high, so that every
// panel appears whole in some frame at the required ground resolution.
//
// Rows of the same direction, panel geometry and extent along their axis form a block; each
// block is flown as parallel lines along its rows (a boustrophedon), one line covering as many
// neighbouring rows as one image takes in. Along a line the camera fires every
// capture_spacing_m and on arrival at each end, heading along the rows all the time (the drone
// flies the return lines backwards, so the image never turns and no yaw turn is flown).
//
// No-fly zones may lie over or beside the rows. A line is cut, at panel boundaries, where it
// would come within kZoneClearance of a zone; each panel it no longer shows gets a short line of
// its own from outside every zone (a standoff, seen obliquely by the level camera from the side
// or from along the row: the camera model has no gimbal pitch), or, when no such place shows it
// whole at the resolution, is listed as unreachable with the zone that keeps it from view.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/field/field.hpp"
#include "sunfleet/flight/trajectory.hpp"

namespace sunfleet::planner {

/// The operator's choices and the camera.
struct SweepRequest {
  camera::Intrinsics camera;
  camera::MountKind mount = camera::MountKind::fixed;
  /// Coarsest ground resolution allowed on any part of any panel, m/px; 3 cm/px is what
  /// thermographic inspection asks for (IEC TS 62446-3).
  double gsd_m_per_px = 0.03;
  /// Height of the camera above the panels' centres, m; empty: gsd_height_factor times the
  /// height at which the image centre reaches gsd_m_per_px, leaving the off-centre parts of the
  /// image within the resolution.
  std::optional<double> height_m;
  double gsd_height_factor = 0.8;
  /// Consecutive frames along a line overlap by at least this fraction of the footprint.
  double forward_overlap = 0.5;
  /// Fraction of the image width kept as a margin on the sides (half each side): neighbouring
  /// lines' frames overlap by at least that much.
  double side_overlap = 0.2;
  /// Every panel corner must be this far inside the image, px (tracking and navigation errors).
  double margin_px = 8.0;
  /// Cruise speed on capture legs, m/s.
  double speed_mps = 3.0;
  /// The vehicle's leg limits: its acceleration bounds the pitch a fixed camera sees.
  flight::MotionLimits limits{.max_speed = 5.0, .max_acceleration = 1.5, .max_yaw_rate = 1.0};
};

/// Panels index_first..index_last (1-based, inclusive) of row `row` (0-based in Field::rows).
struct RowSpan {
  std::size_t row = 0;
  int first = 1;
  int last = 1;
};

/// One line of a block, flown from `start` to `end` (m, world ENU), camera on.
struct SweepLine {
  std::size_t block = 0;
  std::vector<RowSpan> rows;  ///< the panels it shows
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::Zero();
  double yaw = 0.0;  ///< heading, rad: the rows' direction, whichever way the line is flown
  /// A standoff: short, outside the no-fly zones, showing its panels from the side in each of its
  /// frames rather than passing over them; never cut.
  bool standoff = false;
  std::size_t panels() const;
};

/// How close to a no-fly zone (and to the geofence) a camera line may pass, m: the tracking and
/// navigation errors, and the room the vehicle's rest-to-rest legs overshoot by, with margin.
inline constexpr double kZoneClearance = 1.0;

/// A panel no camera position outside the no-fly zones shows whole at the required resolution.
struct Unreachable {
  field::PanelId panel;
  std::size_t zone = 0;  ///< index into Field::no_fly_zones
  bool under = false;    ///< the zone lies over the panel (else beside it, too near for a line)
};

/// "under no-fly zone 0" or "beside no-fly zone 0".
std::string reason(const Unreachable& u);
/// "2 unreachable: under no-fly zone 0" or "3 unreachable: 2 under no-fly zone 0, 1 beside no-fly
/// zone 1", the reasons in zone order; empty for none.
std::string unreachable_summary(const std::vector<Unreachable>& unreachable);

struct Sweep {
  /// In flying order: lines of one block are consecutive, alternate in direction and are joined
  /// by a short leg across the rows; blocks are chained nearest first.
  std::vector<SweepLine> lines;
  double height_m = 0.0;             ///< camera above the panels' centres
  double capture_spacing_m = 0.0;    ///< along lines
  double speed_mps = 0.0;            ///< on capture legs
  double gsd_centre_m_per_px = 0.0;  ///< at the image centre on the panel plane, level
  /// Coarsest resolution on a panel corner over the positions and pitches the lines allow for:
  /// the guaranteed one, ≤ SweepRequest::gsd_m_per_px.
  double gsd_worst_m_per_px = 0.0;
  std::size_t blocks = 0;
  /// Panels of the field no line shows, by panel; every other panel is on exactly one line.
  std::vector<Unreachable> unreachable;
};

/// Plans the sweep lines of `field` (valid per field::validate). Throws std::invalid_argument
/// naming the option for bad request values, and naming the row when no line can show its
/// panels whole at the required resolution (camera too narrow, or height_m too high or too low),
/// or the altitude a line needs lies outside the field's altitude limits. No line comes within
/// kZoneClearance of a no-fly zone.
Sweep plan_sweep(const field::Field& field, const SweepRequest& request);

/// `sweep` with each line cut, at panel boundaries along its rows, into pieces of at most
/// `max_panels_along` panels along the rows (as equal as the panels allow), flown one after the
/// other in the line's direction: every panel stays on exactly one line. Each piece runs from
/// over its first panel's centre to over its last one's, which the line's frames showed, so the
/// pieces show what the line did. Standoff lines stay whole. Throws std::invalid_argument for 0.
Sweep split_lines(const Sweep& sweep, std::size_t max_panels_along);

/// Whether a camera at `pose` shows `panel` whole (every corner at least margin_x / margin_y px
/// inside the image) with every corner's resolution at or under `gsd` (m/px).
bool shows(const camera::Intrinsics& camera, const camera::Pose& pose, const field::Panel& panel, double gsd,
           double margin_x_px, double margin_y_px);

}  // namespace sunfleet::planner
