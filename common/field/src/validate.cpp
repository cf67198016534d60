// validate(Field): the rules a field must follow to be flown.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <tuple>

#include "checks.hpp"
#include "sunfleet/field/field.hpp"
#include "sunfleet/field/grid.hpp"
#include "sunfleet/field/polygon.hpp"
#include "text.hpp"

namespace sunfleet::field {

namespace {

/// Most panels a row may have.
constexpr int kMaxPanels = 100000;
/// Most rows a field may have: several times a gigawatt plant's. More are refused before any
/// geometric check, which would cost time in proportion to them.
constexpr std::size_t kMaxRows = 100000;
/// Smallest common area (m²) that counts as rows overlapping: less is rounding of touching rows.
constexpr double kMinOverlapArea = 1e-6;

using bounded_json::Range;

/// (0, hi]: a length that must not be zero.
Range up_to(double hi) { return {.lo = 0.0, .hi = hi, .lo_open = true}; }

/// Records `key` (of `which`, when not empty) when `value` lies outside `allowed`, in `unit`.
void check(std::vector<std::string>& out, const std::string& key, double value, const Range& allowed,
           std::string_view unit, const std::string& which = {}) {
  if (!allowed.contains(value)) {
    out.push_back(text::about(key, which, bounded_json::out_of(allowed, text::num(value), unit)));
  }
}

void append(std::vector<std::string>& out, std::vector<std::string> more) {
  out.insert(out.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
}

/// Reports each run of neighbouring panels of a row for which `bad(index)` holds, as
/// "panel R03-P17 lies <where>" or "panels R03-P17 to R03-P24 lie <where>".
template <typename Bad>
void report_runs(std::vector<std::string>& out, const Row& row, int row_number, Bad&& bad,
                 const std::string& where) {
  for (int k = 1; k <= row.panels; ++k) {
    if (!bad(k)) continue;
    int end = k;
    while (end < row.panels && bad(end + 1)) ++end;
    const std::string first = to_string(PanelId{row_number, k});
    out.push_back(end == k ? "panel " + first + " lies " + where
                           : "panels " + first + " to " + to_string(PanelId{row_number, end}) +
                                 " lie " + where);
    k = end;
  }
}

void check_overlaps(std::vector<std::string>& out, const Field& field,
                    const std::vector<std::size_t>& rows) {
  std::vector<Polygon> footprints;
  std::vector<Eigen::AlignedBox2d> boxes;
  for (const std::size_t i : rows) {
    footprints.push_back(row_footprint(field.rows[i]));
    Eigen::AlignedBox2d box;
    for (const auto& p : footprints.back()) box.extend(p);
    boxes.push_back(box);
  }
  // Found in the grid's order, listed in the rows' order.
  std::vector<std::tuple<std::uint32_t, std::uint32_t, Eigen::Vector2d>> found;
  BoxGrid(std::move(boxes)).for_each_overlapping_pair([&](std::uint32_t a, std::uint32_t b) {
    const Polygon common = intersect_convex(footprints[a], footprints[b]);
    if (common.empty() || std::abs(signed_area(common)) <= kMinOverlapArea) return true;
    found.emplace_back(a, b, centroid(common));
    return found.size() <= checks::kMaxListed;
  });
  const bool cut = found.size() > checks::kMaxListed;
  if (cut) found.pop_back();
  std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) {
    return std::pair(std::get<0>(x), std::get<1>(x)) < std::pair(std::get<0>(y), std::get<1>(y));
  });
  for (const auto& [a, b, where] : found) {
    out.push_back("rows " + row_name(static_cast<int>(rows[a]) + 1) + " and " +
                  row_name(static_cast<int>(rows[b]) + 1) + " overlap at " + text::point(where));
  }
  if (cut) out.push_back(checks::more_not_listed("rows"));
}

void check_home(std::vector<std::string>& out, const Field& field, bool fence_ok,
                const std::vector<bool>& zone_ok, const std::vector<std::size_t>& rows) {
  const Eigen::Vector3d& home = field.home;
  if (!home.allFinite()) {
    out.push_back(text::about("home", "", "must be finite, got [" + text::num(home.x()) + ", " + text::num(home.y()) +
                                              ", " + text::num(home.z()) + "]"));
    return;
  }
  check(out, "home[2]", home.z(), Range::between(0.0, 100.0), "m");
  const Eigen::Vector2d xy = home.head<2>();
  const std::string where = "home " + text::point(xy);
  if (fence_ok && !contains(field.geofence, xy))
    out.push_back(where + " lies outside the geofence");
  for (std::size_t z = 0; z < field.no_fly_zones.size(); ++z) {
    if (zone_ok[z] && contains_strictly(field.no_fly_zones[z], xy)) {
      out.push_back(where + " lies in no_fly_zones[" + std::to_string(z) + "]");
    }
  }
  for (const std::size_t i : rows) {
    if (contains_strictly(row_footprint(field.rows[i]), xy)) {
      out.push_back(where + " lies under row " + row_name(static_cast<int>(i) + 1));
    }
  }
}

/// Panels must lie inside the geofence. Panels under a no-fly zone are allowed: real sites have
/// power lines and substations over their rows, and the planner inspects such panels from
/// outside the zone or names them unreachable.
void check_panel_areas(std::vector<std::string>& out, const Field& field, bool fence_ok,
                       const std::vector<std::size_t>& rows) {
  for (const std::size_t i : rows) {
    const Row& row = field.rows[i];
    const int number = static_cast<int>(i) + 1;
    const Polygon whole = row_footprint(row);
    const auto footprint = [&](int k) { return make_panel(row, number, k).footprint(); };
    // Whole rows first: only a row that crosses a boundary needs its panels looked at.
    if (fence_ok && !lies_within(whole, field.geofence)) {
      report_runs(
          out, row, number, [&](int k) { return !lies_within(footprint(k), field.geofence); },
          "outside the geofence");
    }
  }
}

void check_altitudes(std::vector<std::string>& out, const Field& field,
                     const std::vector<std::size_t>& rows) {
  const AltitudeLimits& limits = field.altitude_limits;
  const std::size_t before = out.size();
  check(out, "altitude_limits.min", limits.min, Range::between(0.0, 1000.0), "m");
  check(out, "altitude_limits.max", limits.max, up_to(1000.0), "m");
  if (out.size() != before) return;
  const auto above = [&](const std::string& what) {
    out.push_back(text::about("altitude_limits.max", "", "must be above " + what + ", got " + text::num(limits.max)));
  };
  if (limits.max <= limits.min) above("altitude_limits.min (" + text::num(limits.min) + " m)");
  double top = -std::numeric_limits<double>::infinity();
  std::size_t highest = 0;
  for (const std::size_t i : rows) {
    if (const double z = row_bounds(field.rows[i]).max().z(); z > top) {
      top = z;
      highest = i;
    }
  }
  if (top >= limits.max) {
    above("the highest panel edge (" + text::num(top) + " m, row " + row_name(static_cast<int>(highest) + 1) + ")");
  }
}

}  // namespace

namespace checks {

std::vector<std::string> row_numbers(const Row& row, std::size_t i) {
  std::vector<std::string> out;
  const std::string row_key = "rows[" + std::to_string(i) + "].";
  const std::string which = "(row " + row_name(static_cast<int>(i) + 1) + ")";
  const auto key = [&](std::string_view name) { return row_key + std::string(name); };
  if (!row.origin.allFinite()) {
    out.push_back(text::about(key("origin"), which, "must be finite, got " + text::pair(row.origin)));
  }
  check(out, key("direction"), row.direction, Range::any(), "", which);
  const Range panels = Range::between(1, kMaxPanels);
  if (!panels.contains(row.panels)) {
    out.push_back(text::about(key("panels"), which, bounded_json::out_of(panels, std::to_string(row.panels))));
  }
  check(out, key("panel_width"), row.panel_width, up_to(10.0), "m", which);
  check(out, key("panel_length"), row.panel_length, up_to(10.0), "m", which);
  // Steeper than 1.2 rad (69°) the footprint thins to nothing and no camera above sees the face.
  check(out, key("tilt"), row.tilt, Range::between(0.0, 1.2), "rad", which);
  check(out, key("gap"), row.gap, Range::between(0.0, 10.0), "m", which);
  check(out, key("height"), row.height, Range::between(0.0, 20.0), "m", which);
  return out;
}

}  // namespace checks

std::vector<std::string> validate(const Field& field) {
  std::vector<std::string> out;
  if (field.wgs84_origin) {
    check(out, "wgs84_origin.lat", field.wgs84_origin->lat, Range::between(-90.0, 90.0), "deg");
    check(out, "wgs84_origin.lon", field.wgs84_origin->lon, Range::between(-180.0, 180.0), "deg");
    check(out, "wgs84_origin.alt", field.wgs84_origin->alt, Range::between(-500.0, 10000.0), "m");
  }

  auto fence_problems = shape_problems(field.geofence, "geofence");
  const bool fence_ok = fence_problems.empty();
  append(out, std::move(fence_problems));
  std::vector<bool> zone_ok;
  for (std::size_t z = 0; z < field.no_fly_zones.size(); ++z) {
    auto problems =
        shape_problems(field.no_fly_zones[z], "no_fly_zones[" + std::to_string(z) + "]");
    zone_ok.push_back(problems.empty());
    append(out, std::move(problems));
  }

  if (field.rows.empty()) out.push_back("the field has no rows");
  if (field.rows.size() > kMaxRows) {
    out.push_back("the field has " + std::to_string(field.rows.size()) + " rows, more than the limit of " +
                  std::to_string(kMaxRows));
    return out;
  }
  // Rows with bad numbers are reported once, here, and left out of the geometric checks.
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < field.rows.size(); ++i) {
    auto problems = checks::row_numbers(field.rows[i], i);
    if (problems.empty()) rows.push_back(i);
    append(out, std::move(problems));
  }

  check_home(out, field, fence_ok, zone_ok, rows);
  check_altitudes(out, field, rows);
  check_overlaps(out, field, rows);
  check_panel_areas(out, field, fence_ok, rows);
  return out;
}

}  // namespace sunfleet::field
