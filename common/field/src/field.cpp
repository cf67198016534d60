#include "sunfleet/field/field.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "text.hpp"

namespace sunfleet::field {

namespace {

/// Appends n zero-padded to 2 digits. Appending, not "R" + string: GCC 12 warns falsely
/// (-Wrestrict) on prepending to a temporary string.
void append_padded(std::string& out, int n) {
  if (n >= 0 && n < 10) out += '0';
  out += std::to_string(n);
}

Eigen::Vector3d corner(const Row& row) { return {row.origin.x(), row.origin.y(), row.height}; }

}  // namespace

std::string row_name(int row_number) {
  std::string name = "R";
  append_padded(name, row_number);
  return name;
}

std::string to_string(PanelId id) {
  std::string name = row_name(id.row);
  name += "-P";
  append_padded(name, id.index);
  return name;
}

std::optional<PanelId> parse_panel_id(std::string_view text) {
  const auto number = [&](std::string_view part, char letter) -> std::optional<int> {
    if (part.size() < 2 || part.front() != letter) return std::nullopt;
    int n = 0;
    const char* end = part.data() + part.size();
    const auto [ptr, ec] = std::from_chars(part.data() + 1, end, n);
    if (ec != std::errc{} || ptr != end || n < 1) return std::nullopt;
    return n;
  };
  const auto dash = text.find('-');
  if (dash == std::string_view::npos) return std::nullopt;
  const auto row = number(text.substr(0, dash), 'R');
  const auto index = number(text.substr(dash + 1), 'P');
  if (!row || !index) return std::nullopt;
  const PanelId id{*row, *index};
  // One spelling per panel, so ids compare as strings too.
  if (to_string(id) != text) return std::nullopt;
  return id;
}

std::array<Eigen::Vector3d, 4> Panel::corners() const {
  return {origin, origin + width * u_axis, origin + width * u_axis + length * v_axis,
          origin + length * v_axis};
}

Plane Panel::plane() const { return {origin, u_axis.cross(v_axis).normalized()}; }

Polygon Panel::footprint() const {
  Polygon ground;
  for (const Eigen::Vector3d& c : corners()) ground.push_back(c.head<2>());
  return ground;
}

Eigen::Vector3d Panel::point(const Eigen::Vector2d& uv) const {
  return origin + uv.x() * u_axis + uv.y() * v_axis;
}

Eigen::Vector2d Panel::uv(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - origin;
  return {d.dot(u_axis), d.dot(v_axis)};
}

bool Panel::contains(const Eigen::Vector2d& uv) const {
  return uv.x() >= 0.0 && uv.x() <= width && uv.y() >= 0.0 && uv.y() <= length;
}

Eigen::Vector3d row_axis(const Row& row) {
  return {std::cos(row.direction), std::sin(row.direction), 0.0};
}

Eigen::Vector3d slope_axis(const Row& row) {
  const Eigen::Vector3d left(-std::sin(row.direction), std::cos(row.direction), 0.0);
  return std::cos(row.tilt) * left + std::sin(row.tilt) * Eigen::Vector3d::UnitZ();
}

double panel_pitch(const Row& row) { return row.panel_width + row.gap; }

double row_length(const Row& row) {
  return row.panels * row.panel_width + (row.panels - 1) * row.gap;
}

Plane row_plane(const Row& row) {
  return {corner(row), row_axis(row).cross(slope_axis(row)).normalized()};
}

Polygon row_footprint(const Row& row) {
  const Eigen::Vector2d along = row_length(row) * row_axis(row).head<2>();
  const Eigen::Vector2d up = row.panel_length * slope_axis(row).head<2>();
  return {row.origin, row.origin + along, row.origin + along + up, row.origin + up};
}

Eigen::AlignedBox3d row_bounds(const Row& row) {
  const Eigen::Vector3d along = row_length(row) * row_axis(row);
  const Eigen::Vector3d up = row.panel_length * slope_axis(row);
  Eigen::AlignedBox3d box(corner(row));
  box.extend(corner(row) + along);
  box.extend(corner(row) + up);
  box.extend(corner(row) + along + up);
  return box;
}

Panel make_panel(const Row& row, int row_number, int index) {
  const PanelId id{row_number, index};
  if (index < 1 || index > row.panels) {
    throw std::out_of_range("panel " + to_string(id) + " does not exist (row " +
                            row_name(row_number) + " has " + std::to_string(row.panels) +
                            " panels)");
  }
  const Eigen::Vector3d axis = row_axis(row);
  return {.id = id,
          .origin = corner(row) + (index - 1) * panel_pitch(row) * axis,
          .u_axis = axis,
          .v_axis = slope_axis(row),
          .width = row.panel_width,
          .length = row.panel_length};
}

bool has_panel(const Field& field, PanelId id) {
  return id.row >= 1 && static_cast<std::size_t>(id.row) <= field.rows.size() && id.index >= 1 &&
         id.index <= field.rows[id.row - 1].panels;
}

Panel panel(const Field& field, PanelId id) {
  if (!has_panel(field, id)) {
    throw std::out_of_range("panel " + to_string(id) + " does not exist (" +
                            text::why_missing(field, id) + ")");
  }
  return make_panel(field.rows[id.row - 1], id.row, id.index);
}

std::size_t panel_count(const Field& field) {
  std::size_t n = 0;
  for (const Row& row : field.rows) n += static_cast<std::size_t>(std::max(row.panels, 0));
  return n;
}

}  // namespace sunfleet::field
