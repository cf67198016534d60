#pragma once
// How numbers, points and ids appear in the library's messages.

#include <Eigen/Core>
#include <iomanip>
#include <sstream>
#include <string>

#include <sunfleet/bounded_json/message.hpp>

#include "sunfleet/field/field.hpp"

namespace sunfleet::field::text {

using bounded_json::num;

/// "[12, 30.5]": a pair of numbers as a file writes it.
inline std::string pair(const Eigen::Vector2d& p) {
  // Appended: GCC 12 at -O3 warns falsely (-Wrestrict) on a literal + a temporary string.
  std::string out = "[";
  return out.append(num(p.x())).append(", ").append(num(p.y())).append("]");
}

/// What is wrong with `key`, `which` naming the row or anomaly it belongs to when not empty:
/// "key \"rows[1].tilt\" (row R02) must be in [0, 1.2] rad, got 3".
inline std::string about(const std::string& key, const std::string& which, const std::string& what) {
  return bounded_json::key_problem(key, which.empty() ? what : which + " " + what);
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
