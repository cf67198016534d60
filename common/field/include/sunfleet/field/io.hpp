#pragma once
// The field file (JSON). Every length is in metres, every angle in radians except the WGS84
// origin's degrees:
//   {
//     "name": "demo",                                         optional
//     "wgs84_origin": {"lat": 31.95, "lon": 5.33, "alt": 140}, optional, deg, deg, m
//     "home": [x, y] or [x, y, z],                            required
//     "geofence": [[x, y], ...],                              required, may be concave
//     "no_fly_zones": [[[x, y], ...], ...],                   optional
//     "altitude_limits": {"min": 0.5, "max": 60},             optional (these defaults)
//     "rows": [{"origin": [x, y], "direction": 0, "panels": 12, "panel_width": 1,
//               "panel_length": 2, "tilt": 0.436, "gap": 0.02, "height": 0.6}, ...]
//   }
// Row keys "direction", "gap" and "height" default to 0; the others are required. Unknown
// keys are errors. field.hpp gives the meaning of every row key.

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "sunfleet/field/field.hpp"

namespace sunfleet::field {

/// Reads a field object. Throws std::invalid_argument listing every problem found, one a line,
/// each starting with `source` in the words of every sunfleet file ("field.json: key
/// \"rows[1].tlit\" is not a known key (...)", bounded_json/message.hpp): those of
/// the file's structure (missing or unknown keys, wrong types) and, when the structure is
/// complete, those of validate().
Field field_from_json(const nlohmann::json& j, const std::string& source);
nlohmann::json to_json(const Field& field);

/// Every problem of a field file (unreadable, not JSON or truncated, then as field_from_json),
/// each starting with the file's path; empty when the file loads. Throws nothing for bad input:
/// what `validate FILE` prints.
std::vector<std::string> check_field_file(const std::filesystem::path& file);
/// Throws std::runtime_error when the file cannot be read, std::invalid_argument listing every
/// problem of its content.
Field load_field(const std::filesystem::path& file);
/// Writes the field as indented JSON; throws std::runtime_error naming the file on failure.
void save_field(const std::filesystem::path& file, const Field& field);

}  // namespace sunfleet::field
