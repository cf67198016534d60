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

std::string number_or_empty(const std::optional<double>& value) {
  return value ? fmt::format("{}", *value) : std::string();
}

}  // namespace

std::string_view to_string(Severity severity) {
  switch (severity) {
    case Severity::minor: return "minor";
    case Severity::moderate: return "moderate";
    case Severity::major: return "major";
  }
  throw std::invalid_argument(fmt::format("severity {} is none of minor, moderate, major", static_cast<int>(severity)));
}

Severity severity(double delta_t_c) {
  if (delta_t_c > kMajorDeltaTC) return Severity::major;
  if (delta_t_c >= kModerateDeltaTC) return Severity::moderate;
  return Severity::minor;
}

Severity severity(const Report& report) {
  switch (report.anomaly_class) {
    case AnomalyClass::crack: return Severity::major;
    case AnomalyClass::soiling: return Severity::minor;
    case AnomalyClass::hot_spot: return report.delta_t_c ? severity(*report.delta_t_c) : Severity::moderate;
    case AnomalyClass::bird:
    case AnomalyClass::other: return Severity::moderate;
  }
  throw std::invalid_argument(
      fmt::format("report '{}': unknown class {}", report.id, static_cast<int>(report.anomaly_class)));
}

std::string_view recommended_action(const Report& report) {
  switch (report.anomaly_class) {
    case AnomalyClass::crack:
      return "Isolate the string and replace the panel; do not touch the glass while it is live.";
    case AnomalyClass::hot_spot:
      if (!report.delta_t_c)
        return "Measure the hot spot's ΔT under load (IEC TS 62446-3) and check the bypass diodes; replace the panel "
               "if it persists.";
      switch (severity(*report.delta_t_c)) {
        case Severity::minor: return "Watch it: re-inspect at the next flight and act if ΔT grows.";
        case Severity::moderate:
          return "Check the cells and bypass diodes under load within weeks; replace the panel if the hot spot persists.";
        case Severity::major:
          return "Safety relevant: isolate the string and replace the panel; check the bypass diodes and connectors.";
      }
      break;
    case AnomalyClass::bird: return "Clean the panel; fit bird deterrents if droppings come back.";
    case AnomalyClass::soiling: return "Clean the panel at the next scheduled cleaning round.";
    case AnomalyClass::other: return "Inspect on site to classify the finding.";
  }
  throw std::invalid_argument(
      fmt::format("report '{}': unknown class {}", report.id, static_cast<int>(report.anomaly_class)));
}

double affected_share(AnomalyClass anomaly_class) {
  switch (anomaly_class) {
    case AnomalyClass::crack:
    case AnomalyClass::hot_spot:
    case AnomalyClass::bird: return 1.0 / 3.0;
    case AnomalyClass::soiling: return 0.05;
    case AnomalyClass::other: return 0.0;
  }
  throw std::invalid_argument(fmt::format("unknown anomaly class {}", static_cast<int>(anomaly_class)));
}

Eigen::Vector2d lat_lon(const Report& report, const field::Wgs84Origin& origin) {
  const GeographicLib::LocalCartesian enu(origin.lat, origin.lon, origin.alt);
  double lat = 0.0, lon = 0.0, height = 0.0;
  enu.Reverse(report.position.x(), report.position.y(), report.position.z(), lat, lon, height);
  return {lat, lon};
}

MissionSummary summarize(const ReportStore& store, std::string_view mission_id) {
  auto mission = store.mission(mission_id);
  if (!mission) throw std::invalid_argument(fmt::format("{}: no mission '{}'", store.path().string(), mission_id));
  return {std::move(*mission), store.reports(mission_id), store.panels_seen(mission_id)};
}

std::string to_csv(std::span<const Report> reports, const std::optional<field::Wgs84Origin>& origin) {
  std::string out =
      "report_id,mission_id,class,panel_id,x_m,y_m,z_m,u_m,v_m,confidence,observations,first_seen_s,last_seen_s,"
      "first_vehicle,thumbnail_confidence,latitude_deg,longitude_deg,severity,delta_t_c\r\n";
  for (const Report& r : reports) {
    const std::optional<Eigen::Vector2d> wgs84 =
        origin ? std::optional<Eigen::Vector2d>(lat_lon(r, *origin)) : std::nullopt;
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\r\n", csv_field(r.id),
                       csv_field(r.mission_id),
                       field::to_string(r.anomaly_class), field::to_string(r.panel), r.position.x(), r.position.y(),
                       r.position.z(), r.panel_uv.x(), r.panel_uv.y(), r.confidence, r.observations, r.first_seen_s,
                       r.last_seen_s, csv_field(r.first_vehicle),
                       r.thumbnail ? fmt::format("{}", r.thumbnail->confidence) : std::string(),
                       number_or_empty(wgs84 ? std::optional(wgs84->x()) : std::nullopt),
                       number_or_empty(wgs84 ? std::optional(wgs84->y()) : std::nullopt), to_string(severity(r)),
                       number_or_empty(r.delta_t_c));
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
        {"latitude_deg", lat},
        {"longitude_deg", lon},
        {"severity", to_string(severity(r))},
        {"delta_t_c", r.delta_t_c ? nlohmann::json(*r.delta_t_c) : nlohmann::json(nullptr)},
    };
    features.push_back({{"type", "Feature"},
                        {"id", r.id},
                        {"geometry", {{"type", "Point"}, {"coordinates", {lon, lat, height}}}},
                        {"properties", std::move(properties)}});
  }
  return {{"type", "FeatureCollection"}, {"name", field.name}, {"features", std::move(features)}};
}

}  // namespace sunfleet::report_store
