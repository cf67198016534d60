#include "sunfleet/field/io.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "reader.hpp"

namespace sunfleet::field {

namespace {

using nlohmann::json;

Row read_row(const json& j, const std::string& path, Reader& r) {
  Row row;
  if (!r.object(j, path)) return row;
  r.unknown_keys(
      j, path,
      {"origin", "direction", "panels", "panel_width", "panel_length", "tilt", "gap", "height"});
  row.origin = r.member(j, path, "origin", &Reader::pair).value_or(row.origin);
  row.panels = r.member(j, path, "panels", &Reader::integer).value_or(row.panels);
  row.panel_width = r.member(j, path, "panel_width", &Reader::number).value_or(row.panel_width);
  row.panel_length = r.member(j, path, "panel_length", &Reader::number).value_or(row.panel_length);
  row.tilt = r.member(j, path, "tilt", &Reader::number).value_or(row.tilt);
  // On the ground, running east, without gaps unless the file says otherwise.
  for (const auto& [key, member] :
       {std::pair{"direction", &Row::direction}, std::pair{"gap", &Row::gap},
        std::pair{"height", &Row::height}}) {
    if (j.contains(key)) row.*member = r.number(j.at(key), Reader::join(path, key)).value_or(0.0);
  }
  return row;
}

Field read_field(const json& j, Reader& r) {
  Field f;
  if (!r.object(j, "")) return f;
  r.unknown_keys(
      j, "",
      {"name", "wgs84_origin", "home", "geofence", "no_fly_zones", "altitude_limits", "rows"});
  if (j.contains("name")) f.name = r.string(j.at("name"), "name").value_or("");

  if (j.contains("wgs84_origin") && r.object(j.at("wgs84_origin"), "wgs84_origin")) {
    const json& o = j.at("wgs84_origin");
    r.unknown_keys(o, "wgs84_origin", {"lat", "lon", "alt"});
    Wgs84Origin origin;
    origin.lat = r.member(o, "wgs84_origin", "lat", &Reader::number).value_or(0.0);
    origin.lon = r.member(o, "wgs84_origin", "lon", &Reader::number).value_or(0.0);
    origin.alt = r.member(o, "wgs84_origin", "alt", &Reader::number).value_or(0.0);
    f.wgs84_origin = origin;
  }

  f.home = r.member(j, "", "home", &Reader::point).value_or(f.home);
  f.geofence = r.member(j, "", "geofence", &Reader::polygon).value_or(Polygon{});
  if (j.contains("no_fly_zones")) {
    const json& zones = j.at("no_fly_zones");
    if (r.array(zones, "no_fly_zones", "polygons")) {
      for (std::size_t i = 0; i < zones.size(); ++i) {
        f.no_fly_zones.push_back(
            r.polygon(zones[i], Reader::element("no_fly_zones", i)).value_or(Polygon{}));
      }
    }
  }

  if (j.contains("altitude_limits") && r.object(j.at("altitude_limits"), "altitude_limits")) {
    const json& a = j.at("altitude_limits");
    r.unknown_keys(a, "altitude_limits", {"min", "max"});
    f.altitude_limits.min = r.member(a, "altitude_limits", "min", &Reader::number).value_or(0.0);
    f.altitude_limits.max = r.member(a, "altitude_limits", "max", &Reader::number).value_or(0.0);
  }

  if (const json* rows = r.required(j, "", "rows")) {
    if (r.array(*rows, "rows", "row objects")) {
      for (std::size_t i = 0; i < rows->size(); ++i) {
        f.rows.push_back(read_row((*rows)[i], Reader::element("rows", i), r));
      }
    }
  }
  return f;
}

json pair(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

json polygon(const Polygon& polygon) {
  json out = json::array();
  for (const auto& p : polygon) out.push_back(pair(p));
  return out;
}

/// The structural problems, and when there are none to stop it, those of validate().
std::vector<std::string> problems_of(const json& j, Field& field) {
  Reader r("the field file");
  field = read_field(j, r);
  std::vector<std::string> problems = r.problems();
  if (!r.incomplete()) {
    const auto more = validate(field);
    problems.insert(problems.end(), more.begin(), more.end());
  }
  return problems;
}

}  // namespace

Field field_from_json(const json& j, const std::string& source) {
  Field field;
  if (const auto problems = problems_of(j, field); !problems.empty()) {
    throw std::invalid_argument(joined(source, problems));
  }
  return field;
}

json to_json(const Field& field) {
  json j = json::object();
  j["name"] = field.name;
  if (field.wgs84_origin) {
    j["wgs84_origin"] = {{"lat", field.wgs84_origin->lat},
                         {"lon", field.wgs84_origin->lon},
                         {"alt", field.wgs84_origin->alt}};
  }
  // A pad on the ground is written [x, y], the form every reader of "home" accepts.
  j["home"] = field.home.z() == 0.0 ? pair(field.home.head<2>())
                                    : json::array({field.home.x(), field.home.y(), field.home.z()});
  j["geofence"] = polygon(field.geofence);
  j["no_fly_zones"] = json::array();
  for (const auto& zone : field.no_fly_zones) j["no_fly_zones"].push_back(polygon(zone));
  j["altitude_limits"] = {{"min", field.altitude_limits.min}, {"max", field.altitude_limits.max}};
  j["rows"] = json::array();
  for (const Row& row : field.rows) {
    j["rows"].push_back({{"origin", pair(row.origin)},
                         {"direction", row.direction},
                         {"panels", row.panels},
                         {"panel_width", row.panel_width},
                         {"panel_length", row.panel_length},
                         {"tilt", row.tilt},
                         {"gap", row.gap},
                         {"height", row.height}});
  }
  return j;
}

std::vector<std::string> check_field_file(const std::filesystem::path& file) {
  return check_file(file, [](const json& j) {
    Field field;
    return problems_of(j, field);
  });
}

Field load_field(const std::filesystem::path& file) {
  return field_from_json(read_json_file(file), file.string());
}

void save_field(const std::filesystem::path& file, const Field& field) {
  write_json_file(file, to_json(field));
}

}  // namespace sunfleet::field
