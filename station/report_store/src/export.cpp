#include "sunfleet/report_store/export.hpp"

#include <fmt/format.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <stdexcept>
#include <utility>

namespace sunfleet::report_store {
namespace {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

}  // namespace

MissionSummary summarize(const ReportStore& store, std::string_view mission_id) {
  auto mission = store.mission(mission_id);
  if (!mission) throw std::invalid_argument(fmt::format("{}: no mission '{}'", store.path().string(), mission_id));
  return {std::move(*mission), store.reports(mission_id), store.panels_seen(mission_id)};
}

std::string to_csv(std::span<const Report> reports) {
  std::string out =
      "report_id,mission_id,class,panel_id,x_m,y_m,z_m,u_m,v_m,confidence,observations,first_seen_s,last_seen_s,"
      "first_vehicle,thumbnail_confidence\r\n";
  for (const Report& r : reports) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\r\n", csv_field(r.id), csv_field(r.mission_id),
                       field::to_string(r.anomaly_class), field::to_string(r.panel), r.position.x(), r.position.y(),
                       r.position.z(), r.panel_uv.x(), r.panel_uv.y(), r.confidence, r.observations, r.first_seen_s,
                       r.last_seen_s, csv_field(r.first_vehicle),
                       r.thumbnail ? fmt::format("{}", r.thumbnail->confidence) : std::string());
  }
  return out;
}

nlohmann::json to_geojson(std::span<const Report> reports, const field::Field& field) {
  if (!field.wgs84_origin)
    throw std::invalid_argument(fmt::format("field '{}' has no WGS84 origin for GeoJSON", field.name));
  const auto& o = *field.wgs84_origin;
  const GeographicLib::LocalCartesian enu(o.lat, o.lon, o.alt);
  auto features = nlohmann::json::array();
  for (const Report& r : reports) {
    double lat = 0.0, lon = 0.0, height = 0.0;
    enu.Reverse(r.position.x(), r.position.y(), r.position.z(), lat, lon, height);
    nlohmann::json properties = {
        {"report_id", r.id},
        {"mission_id", r.mission_id},
        {"class", field::to_string(r.anomaly_class)},
        {"panel_id", field::to_string(r.panel)},
        {"position_m", {r.position.x(), r.position.y(), r.position.z()}},
        {"panel_uv_m", {r.panel_uv.x(), r.panel_uv.y()}},
        {"confidence", r.confidence},
        {"observations", r.observations},
        {"first_seen_s", r.first_seen_s},
        {"last_seen_s", r.last_seen_s},
        {"first_vehicle", r.first_vehicle},
    };
    features.push_back({{"type", "Feature"},
                        {"id", r.id},
                        {"geometry", {{"type", "Point"}, {"coordinates", {lon, lat, height}}}},
                        {"properties", std::move(properties)}});
  }
  return {{"type", "FeatureCollection"}, {"name", field.name}, {"features", std::move(features)}};
}

}  // namespace sunfleet::report_store
