#pragma once
// A mission's findings for people and GIS tools: CSV, GeoJSON in WGS84, and a one-page HTML
// summary that needs nothing but itself (no external URL: it opens offline, in the field).

#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::report_store {

/// A panel the mission could not inspect, and why ("under no-fly zone 0"): the planner's word,
/// which the store does not keep.
struct UnreachablePanel {
  PanelId panel;
  std::string reason;
};

/// The panels as JSON, [{"panel": "R03-P04", "reason": "under no-fly zone 1"}, ...]: how a
/// recording keeps its plan's unreachable panels (metadata key kUnreachableKey).
nlohmann::json unreachable_to_json(std::span<const UnreachablePanel> unreachable);
/// unreachable_to_json() read back; throws std::invalid_argument starting with `source` and
/// naming the entry that is not a panel id and a reason.
std::vector<UnreachablePanel> unreachable_from_json(const nlohmann::json& j, const std::string& source);
inline constexpr std::string_view kUnreachableKey = "unreachable";

/// `text` as one RFC 4180 field: quoted, quotes doubled, when it holds a comma, a quote or a
/// line break; as it is otherwise.
std::string csv_field(std::string_view text);

struct MissionSummary {
  Mission mission;
  std::vector<Report> reports;
  std::vector<PanelSeen> panels_seen;
  std::vector<UnreachablePanel> unreachable{};
};

/// The mission's record, reports and coverage; throws std::invalid_argument naming the
/// mission and the file when the store has no such mission.
MissionSummary summarize(const ReportStore& store, std::string_view mission_id);

/// How urgently a finding needs someone on site, after the classes of abnormality of
/// IEC TS 62446-3: major is its CoA 3 (safety relevant), moderate its CoA 2 (an abnormality
/// that costs output and wants investigating), minor a maintenance item with no thermal
/// abnormality expected.
enum class Severity { minor, moderate, major };

/// "minor", "moderate", "major".
std::string_view to_string(Severity severity);

/// A hot spot's ΔT against its panel's median, °C, from which it is moderate, and above which
/// major. IEC TS 62446-3 (2017, annex on the classes of abnormality) leaves the limits to the
/// inspection's contract; these are the ones common in its practice for a hot cell under at least
/// 600 W/m²: below 10 K no thermal abnormality to act on (minor), 10 to 20 K a thermal abnormality
/// (CoA 2, moderate), above 20 K safety relevant (CoA 3, major). The hot spots, 3 to
/// 40 °C, span all three.
inline constexpr double kModerateDeltaTC = 10.0;
inline constexpr double kMajorDeltaTC = 20.0;

/// A hot spot's severity by its ΔT, °C (see kModerateDeltaTC).
Severity severity(double delta_t_c);

/// Hot spots by their ΔT (severity(double)); one whose ΔT was not measured (a store from before
/// schema 5, a report from the AnomalyReport topic without it) is moderate. The other classes by
/// class: cracked glass is major (IEC counts broken front glass as safety relevant: the cells'
/// voltage is exposed to water); bird droppings (shading a cell, which then heats) and
/// unclassified findings are moderate; soiling is minor.
Severity severity(const Report& report);

/// What the asset owner should do about the finding, one sentence.
std::string_view recommended_action(const Report& report);

/// The cells the power estimate takes a panel to have: the common 60-cell module, 6 cells across
/// its short side and 10 along its long one, wired in 3 substrings of 2 cell columns each, one
/// bypass diode per substring (the field format has no cell layout).
inline constexpr int kCellsAcross = 6;
inline constexpr int kCellsAlong = 10;
inline constexpr int kSubstrings = 3;

/// How a finding's footprint on its panel is estimated: a Report keeps the longest side of its
/// largest sighting (extent_m) and the detector's box in the thumbnail, not the outline. The
/// footprint is a rectangle centred on the finding (panel_uv), extent_m long along the panel's
/// long side and as wide as the box's aspect makes it (square without a box), clipped to the
/// panel; a finding of unknown extent (extent_m 0: older stores, the AnomalyReport topic) is
/// taken to be one cell, the least it can cost.
inline constexpr std::string_view kAffectedMethod =
    "Each finding's footprint on its panel is a rectangle of the size measured (its longest side and the "
    "detector box's aspect; one cell when unmeasured) on a 60-cell panel of 3 bypass-diode substrings: a hot spot "
    "takes the substrings its footprint spans, a crack the cells it covers, soiling and bird droppings the share "
    "of the panel's area they shade, an unclassified finding nothing; each panel's shares add up to at most the "
    "whole panel.";

/// The share of its panel's output the finding is estimated to take, 0..1, by kAffectedMethod:
/// a hot spot the substrings (of kSubstrings) its footprint reaches more than a quarter cell into,
/// at least one (a hot cell or a hot substring: one; larger: more); a crack the cells (of
/// kCellsAcross × kCellsAlong) its footprint reaches more than a quarter cell into in both
/// directions; soiling and droppings the footprint's area over the panel's; an unclassified
/// finding 0. Throws std::invalid_argument naming the report when its panel is not in `field`.
double affected_share(const Report& report, const field::Field& field);

/// The share of each panel of `field` the findings on it take: their affected_share() summed, at
/// most 1. Findings on panels the field does not have are not counted (the page says how many).
std::map<PanelId, double> affected_shares(std::span<const Report> reports, const field::Field& field);

/// The report's position in WGS84, deg: (lat, lon).
Eigen::Vector2d lat_lon(const Report& report, const field::Wgs84Origin& origin);

/// RFC 4180: a header line, then one line per report, CRLF line ends, fields holding a comma,
/// a quote or a line break quoted with quotes doubled. Columns: report_id, mission_id, class,
/// panel_id, x_m, y_m, z_m (field frame), u_m, v_m (on the panel), confidence, observations,
/// first_seen_s, last_seen_s (sim time), first_vehicle, thumbnail_confidence (empty without a
/// thumbnail), latitude_deg, longitude_deg (WGS84, empty without an origin), severity (see
/// severity()), delta_t_c (°C, hot spots; empty when not measured). Numbers in the shortest form
/// that reads back to the same double.
std::string to_csv(std::span<const Report> reports, const std::optional<field::Wgs84Origin>& origin);

/// A GeoJSON (RFC 7946) FeatureCollection with one Point per report at [lon, lat, height]
/// (deg, deg, ellipsoidal m), mapped from the field frame (local ENU at the field's WGS84
/// origin) by GeographicLib's LocalCartesian; the report's other columns, the CSV's
/// latitude_deg, longitude_deg, severity and delta_t_c (null when not measured) included, are its
/// properties.
/// Throws std::invalid_argument when the field has no WGS84 origin.
nlohmann::json to_geojson(std::span<const Report> reports, const field::Field& field);

/// Rated power of a panel when the field says none (the field format has no rating), W: a
/// common crystalline module of today.
inline constexpr double kDefaultPanelRatingW = 400.0;

/// A thermal crop in false colour (an "iron" palette, as thermography reports use, whose
/// brightness rises steadily so that it also reads in grey print), stretched over the
/// temperatures the crop holds: what the summary page and the GUI show beside a visible crop.
struct FalseColour {
  std::vector<std::uint8_t> png;  ///< a complete PNG file, RGB
  double low_c = 0.0;             ///< temperature of the palette's cold end, °C
  double high_c = 0.0;            ///< and of its hot end
};
/// Empty when the stored crop does not decode.
std::optional<FalseColour> false_colour(const ThermalCrop& crop);

/// One self-contained HTML page: the mission, counts per class and severity, the power the
/// findings are estimated to take (kDefaultPanelRatingW × affected_shares() of each panel, with
/// kAffectedMethod, the method in one sentence), a table of findings (severity, a hot spot's ΔT,
/// place on the panel, WGS84, recommended action), an inline SVG map of the field with a legend (geofence, no-fly zones, every panel with
/// the ones seen shaded and the unreachable ones hatched with their reason, one marker per report
/// coloured by class), the coverage ("87 of 89 panels seen, 2 unreachable: under no-fly zone 0")
/// and coverage per row, and every report's thumbnail at least 200 px wide with the detector's box
/// drawn on it: the visible crop (inline base64 JPEG) and beside it the thermal crop in false
/// colour (PNG) with its scale in °C.
std::string to_html(const MissionSummary& summary, const field::Field& field);

}  // namespace sunfleet::report_store
