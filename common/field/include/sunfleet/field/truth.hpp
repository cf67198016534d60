#pragma once
// Ground truth: the anomalies really on the panels. Only the simulator and the scorer read
// it; the station never does. The file (JSON):
//   {
//     "field": "demo",                                       optional: the field's name
//     "anomalies": [{"id": "a01", "class": "CRACK", "panel": "R02-P07",
//                    "position": [u, v], "size": [w, h], "severity": 0.7,
//                    "shape": "star", "angle": 0.4, "rise_c": 12,              optional
//                    "look": {"colour": [r, g, b], "opacity": 0.8,             optional
//                             "line_width_m": 0.01}}, ...]
//   }
// An anomaly is the rectangle of `size` (m, along u and v) centred at `position` (m, panel
// coordinates, see field.hpp). Classes are the IDL's AnomalyClass names.
//
// The rectangle may reach past its panel's start and end edges onto the neighbouring panels of
// the same row (a sand drift over two panels): it is one anomaly, on every panel it touches.
// Along v it stays on the panel. Anomalies of different classes may overlap (a hot spot under
// a crack); two of one class on one panel may not.
//
// `shape` is what kind of the class it is (shapes_of() lists them; left out, the renderer picks
// one from the anomaly's seed). `angle` (rad, from u towards v) is the direction of a line crack
// or a streak. `rise_c` (°C) is a hot spot's rise above its panel; left out, it follows the
// severity. `look` overrides the renderer's colour (0..255 each), opacity (0..1) and line width
// (m) for this anomaly.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sunfleet/field/field.hpp"

namespace sunfleet::field {

/// idl/sunfleet.idl AnomalyClass, in its order.
enum class AnomalyClass { soiling, crack, bird, hot_spot, other };

/// "SOILING", "CRACK", "BIRD", "HOT_SPOT", "OTHER".
std::string_view to_string(AnomalyClass c);
std::optional<AnomalyClass> parse_anomaly_class(std::string_view name);

/// What kind of its class an anomaly is.
enum class Shape {
  unspecified,
  line, branching, star, shattered,  // CRACK: one line, a tree, an impact star, a broken-glass patch
  dropping, nest,                    // BIRD
  blob, streak, drift,               // SOILING: a patch, a run-off streak, a drift against an edge
  cell, substring,                   // HOT_SPOT: one cell, a bypassed substring of cells
};

/// "line", "branching", ...; "" for unspecified.
std::string_view to_string(Shape s);
std::optional<Shape> parse_shape(std::string_view name);
/// The shapes an anomaly of class `c` may have.
std::vector<Shape> shapes_of(AnomalyClass c);

/// Appearance overrides; unset members take the renderer's look of the class.
struct Look {
  std::optional<Eigen::Vector3d> colour;  ///< RGB, 0..255 each
  double opacity = 0.0;                   ///< 0..1; 0: unset
  double line_width_m = 0.0;              ///< m; 0: unset
  bool operator==(const Look&) const = default;
};

struct Anomaly {
  std::string id;
  AnomalyClass anomaly_class = AnomalyClass::other;
  PanelId panel;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< centre (u, v) on the panel, m
  Eigen::Vector2d size = Eigen::Vector2d::Zero();      ///< extent along u and v, m
  double severity = 0.0;                               ///< 0 (cosmetic) .. 1 (module lost)
  Shape shape = Shape::unspecified;
  double angle = 0.0;   ///< rad, from u towards v: a line crack's or a streak's direction
  double rise_c = 0.0;  ///< °C above the panel, hot spots; 0: from the severity
  Look look;
};

/// A panel an anomaly touches and the anomaly's centre in that panel's coordinates, m.
struct AnomalyOnPanel {
  PanelId panel;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

/// The panels of the anomaly's row its rectangle overlaps (its own first, then by index), each
/// with the anomaly's centre on it. Only its own panel when the panel does not exist.
std::vector<AnomalyOnPanel> panels_touched(const Field& field, const Anomaly& anomaly);

struct Truth {
  std::string field;  ///< name of the field it belongs to; empty: not stated
  std::vector<Anomaly> anomalies;
};

/// Every problem of the truth against its field ("key \"anomalies[11].panel\" (anomaly a12)
/// refers to panel R09-P02 which does not exist (the field has 8 rows)"): empty or duplicate
/// ids, bad numbers, missing panels, anomalies reaching beyond their panel or overlapping
/// another on the same panel, a field name that is not the field's.
std::vector<std::string> validate(const Truth& truth, const Field& field);

/// Reads a truth object; throws std::invalid_argument listing every problem, each starting
/// with `source`: structural ones (keys, types, class names, panel id syntax) and, when the
/// structure is complete, validate(truth, field).
Truth truth_from_json(const nlohmann::json& j, const std::string& source, const Field& field);
nlohmann::json to_json(const Truth& truth);

/// As check_field_file(), for a truth file against `field`.
std::vector<std::string> check_truth_file(const std::filesystem::path& file, const Field& field);
/// Throws std::runtime_error when the file cannot be read, std::invalid_argument listing every
/// problem of its content.
Truth load_truth(const std::filesystem::path& file, const Field& field);
void save_truth(const std::filesystem::path& file, const Truth& truth);

}  // namespace sunfleet::field
