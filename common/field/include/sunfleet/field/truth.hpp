#pragma once
// Ground truth: the anomalies really on the panels. Only the simulator and the scorer read
// it; the station never does. The file (JSON):
//   {
//     "field": "demo",                                       optional: the field's name
//     "anomalies": [{"id": "a01", "class": "CRACK", "panel": "R02-P07",
//                    "position": [u, v], "size": [w, h], "severity": 0.7}, ...]
//   }
// An anomaly is the rectangle of `size` (m, along u and v) centred at `position` (m, panel
// coordinates, see field.hpp). Classes are the IDL's AnomalyClass names.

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

struct Anomaly {
  std::string id;
  AnomalyClass anomaly_class = AnomalyClass::other;
  PanelId panel;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< centre (u, v) on the panel, m
  Eigen::Vector2d size = Eigen::Vector2d::Zero();      ///< extent along u and v, m
  double severity = 0.0;                               ///< 0 (cosmetic) .. 1 (module lost)
};

struct Truth {
  std::string field;  ///< name of the field it belongs to; empty: not stated
  std::vector<Anomaly> anomalies;
};

/// Every problem of the truth against its field ("anomaly a12 refers to panel R09-P02 which
/// does not exist (the field has 8 rows)"): empty or duplicate ids, bad numbers, missing
/// panels, anomalies reaching beyond their panel or overlapping another on the same panel, a
/// field name that is not the field's.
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
