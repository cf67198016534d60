#pragma once
// A mission's findings for people and GIS tools: CSV, GeoJSON in WGS84, and a one-page HTML
// summary that needs nothing but itself (no external URL: it opens offline, in the field).

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::report_store {

struct MissionSummary {
  Mission mission;
  std::vector<Report> reports;
  std::vector<PanelSeen> panels_seen;
};

/// The mission's record, reports and coverage; throws std::invalid_argument naming the
/// mission and the file when the store has no such mission.
MissionSummary summarize(const ReportStore& store, std::string_view mission_id);

/// RFC 4180: a header line, then one line per report, CRLF line ends, fields holding a comma,
/// a quote or a line break quoted with quotes doubled. Columns: report_id, mission_id, class,
/// panel_id, x_m, y_m, z_m (field frame), u_m, v_m (on the panel), confidence, observations,
/// first_seen_s, last_seen_s (sim time), first_vehicle, thumbnail_confidence (empty without a
/// thumbnail). Numbers in the shortest form that reads back to the same double.
std::string to_csv(std::span<const Report> reports);

/// A GeoJSON (RFC 7946) FeatureCollection with one Point per report at [lon, lat, height]
/// (deg, deg, ellipsoidal m), mapped from the field frame (local ENU at the field's WGS84
/// origin) by GeographicLib's LocalCartesian; the report's other columns are its properties.
/// Throws std::invalid_argument when the field has no WGS84 origin.
nlohmann::json to_geojson(std::span<const Report> reports, const field::Field& field);

/// One self-contained HTML page: the mission, counts per class, an inline SVG map of the
/// field (geofence, no-fly zones, every panel with the ones seen shaded, one marker per report
/// coloured by class) and every report's thumbnail as an inline base64 JPEG.
std::string to_html(const MissionSummary& summary, const field::Field& field);

}  // namespace sunfleet::report_store
