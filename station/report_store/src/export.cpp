#include "sunfleet/report_store/export.hpp"

#include <fmt/format.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <stdexcept>
#include <utility>

namespace sunfleet::report_store {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

nlohmann::json unreachable_to_json(std::span<const UnreachablePanel> unreachable) {
  nlohmann::json out = nlohmann::json::array();
  for (const UnreachablePanel& u : unreachable) out.push_back({{"panel", field::to_string(u.panel)}, {"reason", u.reason}});
  return out;
}

std::vector<UnreachablePanel> unreachable_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_array()) throw std::invalid_argument(source + " must be a list of unreachable panels");
  std::vector<UnreachablePanel> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& e = j[i];
    const auto panel = e.is_object() && e.contains("panel") && e["panel"].is_string()
                           ? field::parse_panel_id(e["panel"].get<std::string>())
                           : std::nullopt;
    if (!panel || !e.contains("reason") || !e["reason"].is_string()) {
      throw std::invalid_argument(fmt::format("{}: entry {} must be {{\"panel\": panel id, \"reason\": text}}, got {}",
                                              source, i, e.dump()));
    }
    out.push_back({.panel = *panel, .reason = e["reason"].get<std::string>()});
  }
  return out;
}

namespace {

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

namespace {

/// [low, high] of a footprint centred at `centre` of size `size`, clipped to [0, side].
std::pair<double, double> span_on(double centre, double size, double side) {
  return {std::clamp(centre - size / 2.0, 0.0, side), std::clamp(centre + size / 2.0, 0.0, side)};
}

/// How many of `parts` equal parts of [0, side] the interval reaches more than `slack` into.
int parts_reached(std::pair<double, double> interval, double side, int parts, double slack) {
  int n = 0;
  for (int k = 0; k < parts; ++k) {
    const double low = side * k / parts;
    const double high = side * (k + 1) / parts;
    if (std::min(high, interval.second) - std::max(low, interval.first) > slack) ++n;
  }
  return n;
}

}  // namespace

double affected_share(const Report& report, const field::Field& field) {
  if (!field::has_panel(field, report.panel)) {
    throw std::invalid_argument(fmt::format("report '{}': panel {} is not in field '{}'", report.id,
                                            field::to_string(report.panel), field.name));
  }
  const field::Row& row = field.rows[static_cast<std::size_t>(report.panel.row - 1)];
  // Cell columns, and so substrings, run along the panel's long side, whichever of u and v it is.
  const bool long_along_v = row.panel_length >= row.panel_width;
  const double across = long_along_v ? row.panel_width : row.panel_length;
  const double along = long_along_v ? row.panel_length : row.panel_width;
  const double cell_across = across / kCellsAcross;
  const double cell_along = along / kCellsAlong;
  double aspect = 1.0;
  if (report.thumbnail && report.thumbnail->box && report.thumbnail->box->width > 0 &&
      report.thumbnail->box->height > 0) {
    const auto [small, large] = std::minmax(report.thumbnail->box->width, report.thumbnail->box->height);
    aspect = static_cast<double>(small) / large;
  }
  const double length = report.extent_m > 0.0 ? report.extent_m : std::max(cell_across, cell_along);
  const double width = report.extent_m > 0.0 ? length * aspect : std::min(cell_across, cell_along);
  const double centre_across = long_along_v ? report.panel_uv.x() : report.panel_uv.y();
  const double centre_along = long_along_v ? report.panel_uv.y() : report.panel_uv.x();
  const auto on_across = span_on(centre_across, std::min(width, across), across);
  const auto on_along = span_on(centre_along, std::min(length, along), along);
  switch (report.anomaly_class) {
    case AnomalyClass::hot_spot:
      return std::max(1, parts_reached(on_across, across, kSubstrings, cell_across / 4.0)) /
             static_cast<double>(kSubstrings);
    case AnomalyClass::crack:
      return std::max(1, parts_reached(on_across, across, kCellsAcross, cell_across / 4.0) *
                             parts_reached(on_along, along, kCellsAlong, cell_along / 4.0)) /
             static_cast<double>(kCellsAcross * kCellsAlong);
    case AnomalyClass::bird:
    case AnomalyClass::soiling:
      return (on_across.second - on_across.first) * (on_along.second - on_along.first) / (across * along);
    case AnomalyClass::other: return 0.0;
  }
  throw std::invalid_argument(
      fmt::format("report '{}': unknown class {}", report.id, static_cast<int>(report.anomaly_class)));
}

std::map<PanelId, double> affected_shares(std::span<const Report> reports, const field::Field& field) {
  std::map<PanelId, double> share;
  for (const Report& r : reports) {
    if (field::has_panel(field, r.panel)) share[r.panel] = std::min(1.0, share[r.panel] + affected_share(r, field));
  }
  return share;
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
