#pragma once
// How numbers, points and ids appear in the library's messages.

#include <Eigen/Core>
#include <iomanip>
#include <sstream>
#include <string>

#include "sunfleet/field/field.hpp"

namespace sunfleet::field::text {

/// Shortest readable form: 3, 0.25, 1e+12, nan.
inline std::string num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

/// "(12.00, 30.50)": a position, to the centimetre.
inline std::string point(const Eigen::Vector2d& p) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << '(' << p.x() << ", " << p.y() << ')';
  return out.str();
}

/// Why `field` has no panel `id`: "the field has 8 rows", "row R03 has 12 panels".
inline std::string why_missing(const Field& field, PanelId id) {
  if (id.row < 1 || static_cast<std::size_t>(id.row) > field.rows.size()) {
    return "the field has " + std::to_string(field.rows.size()) + " rows";
  }
  return "row " + row_name(id.row) + " has " + std::to_string(field.rows[id.row - 1].panels) +
         " panels";
}

}  // namespace sunfleet::field::text
