#pragma once
// The solar field: rows of tilted panels in a local ENU frame, where drones may fly, and
// the geometry of every panel.
//
// Frame: x east, y north, z up, metres, origin at the field origin; the ground is z = 0.
//
// A row is a straight line of identical panels mounted side by side on one tilted rack:
//   - `origin` is the ground position (x, y) of the first panel's lower-left corner: the
//     corner on the low edge at the start of the row. Its height is `height`.
//   - `direction` is the angle of the row axis (first panel → last), rad, counter-clockwise
//     from east: 0 runs east, π/2 north.
//   - Panels tilt up towards the left of the row axis, by `tilt` about that axis, so they
//     face its right: a row running east (direction 0) faces south, one running west (π)
//     faces north. Tilt 0 is flat.
// Panel coordinates (u, v), m: u along the row axis from the panel's start edge
// (0 ≤ u ≤ panel_width), v up the slope from its low edge (0 ≤ v ≤ panel_length).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <compare>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sunfleet/field/polygon.hpp"

namespace sunfleet::field {

/// A panel's stable name: row and index within the row, both 1-based. Written "R03-P17":
/// each number zero-padded to 2 digits and written in full beyond 99 ("R104-P07"), so an id
/// never changes when a field grows.
struct PanelId {
  int row = 0;
  int index = 0;
  auto operator<=>(const PanelId&) const = default;
};

std::string to_string(PanelId id);
/// The row part of the ids of row `row_number` (1-based): "R03".
std::string row_name(int row_number);
/// The id written in `text`, only in the canonical form to_string() writes; nullopt otherwise.
std::optional<PanelId> parse_panel_id(std::string_view text);

struct Row {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< first panel's lower-left corner, m
  double direction = 0.0;                            ///< row axis, rad CCW from east
  int panels = 1;                                    ///< panel count
  double panel_width = 1.0;                          ///< along the row, m
  double panel_length = 2.0;                         ///< up the slope, m
  double tilt = 0.0;                                 ///< about the row axis, rad
  double gap = 0.0;                                  ///< between neighbouring panels, m
  double height = 0.0;                               ///< of the panels' low edge above ground, m
};

struct Plane {
  Eigen::Vector3d point;   ///< m
  Eigen::Vector3d normal;  ///< unit, pointing to the side the panel faces (up for tilt < π/2)
};

/// One panel as a rectangle in the field frame.
struct Panel {
  PanelId id;
  Eigen::Vector3d origin;  ///< corner (u, v) = (0, 0), m
  Eigen::Vector3d u_axis;  ///< unit, along the row
  Eigen::Vector3d v_axis;  ///< unit, up the slope
  double width = 0.0;      ///< m
  double length = 0.0;     ///< m

  /// Corners at (u, v) = (0, 0), (width, 0), (width, length), (0, length), m;
  /// counter-clockwise seen from the side the panel faces.
  std::array<Eigen::Vector3d, 4> corners() const;
  Plane plane() const;
  /// The corners projected on the ground, m.
  Polygon footprint() const;
  /// The field point at panel coordinates uv (m), m.
  Eigen::Vector3d point(const Eigen::Vector2d& uv) const;
  /// Panel coordinates (m) of the orthogonal projection of `p` (m) on the panel's plane.
  Eigen::Vector2d uv(const Eigen::Vector3d& p) const;
  /// Whether uv (m) lies on the panel, edges included.
  bool contains(const Eigen::Vector2d& uv) const;
};

struct Wgs84Origin {
  double lat = 0.0;  ///< deg
  double lon = 0.0;  ///< deg
  double alt = 0.0;  ///< ellipsoidal height of the field origin, m
};

/// Heights above the ground drones may fly at, m. The defaults are the vehicle's.
struct AltitudeLimits {
  double min = 0.5;
  double max = 60.0;
};

struct Field {
  std::string name;
  std::optional<Wgs84Origin> wgs84_origin;
  /// Where drones take off and land, m; z is the height of the pad above the ground.
  Eigen::Vector3d home = Eigen::Vector3d::Zero();
  Polygon geofence;
  std::vector<Polygon> no_fly_zones;
  AltitudeLimits altitude_limits;
  std::vector<Row> rows;  ///< rows[i] is row i + 1 of the panel ids
};

/// Unit vector along the row, first panel → last.
Eigen::Vector3d row_axis(const Row& row);
/// Unit vector up the panels' slope, perpendicular to the row axis.
Eigen::Vector3d slope_axis(const Row& row);
/// Distance from one panel's start edge to the next one's, m.
double panel_pitch(const Row& row);
/// From the first panel's start edge to the last panel's end edge, m.
double row_length(const Row& row);
/// The plane every panel of the row lies in.
Plane row_plane(const Row& row);
/// Ground outline of the whole row, gaps included, counter-clockwise, m.
Polygon row_footprint(const Row& row);
/// Box around every panel of the row, m.
Eigen::AlignedBox3d row_bounds(const Row& row);

/// Panel `index` (1-based) of `row`, labelled as row number `row_number`. Throws
/// std::out_of_range when the row has no such panel.
Panel make_panel(const Row& row, int row_number, int index);
bool has_panel(const Field& field, PanelId id);
/// Throws std::out_of_range naming the id and the field's extent when there is no such panel.
Panel panel(const Field& field, PanelId id);
std::size_t panel_count(const Field& field);

/// Every problem of the field, each a sentence naming the key, row, panel or zone involved
/// ("rows[2].tilt (row R03) must be in [0, 1.2] rad, got 3", "rows R01 and R04 overlap at
/// (12.00, 30.50)", "panel R03-P17 lies outside the geofence"); empty for a field fit to fly.
/// Checks the numbers of every row, the WGS84 origin and the altitude limits; the shapes of
/// the geofence and the no-fly zones; that rows do not overlap, every panel lies inside the
/// geofence and outside every no-fly zone; that home lies inside the geofence, outside the
/// no-fly zones and under no row; that the highest panel is below the altitude ceiling.
/// Runs of neighbouring panels with the same problem are named as one range.
std::vector<std::string> validate(const Field& field);

}  // namespace sunfleet::field
