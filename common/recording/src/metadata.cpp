#include <charconv>
#include <chrono>
#include <string_view>

#include <nlohmann/json.hpp>

#include "schema.hpp"

namespace sunfleet::recording {

Nanoseconds now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace detail {
namespace {

template <class Int>
bool parse_int(const std::string& text, Int& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

/// Moves rows[key] into `out` when it parses; a value that does not stays in the rows (and so in
/// Metadata::extra) rather than being lost.
template <class Int>
void take_int(std::map<std::string, std::string>& rows, const std::string& key, Int& out) {
  const auto it = rows.find(key);
  if (it != rows.end() && parse_int(it->second, out)) rows.erase(it);
}

void take_text(std::map<std::string, std::string>& rows, const std::string& key, std::string& out) {
  if (const auto it = rows.find(key); it != rows.end()) {
    out = std::move(it->second);
    rows.erase(it);
  }
}

}  // namespace

std::map<std::string, std::string> to_rows(const Metadata& m) {
  std::map<std::string, std::string> rows = m.extra;
  rows["mission_id"] = m.mission_id;
  rows["field_name"] = m.field_name;
  rows["field_json"] = m.field_json;
  rows["fleet"] = nlohmann::json(m.fleet).dump();
  rows["software_version"] = m.software_version;
  rows["idl"] = m.idl;
  rows["domain"] = std::to_string(m.domain);
  rows["start_ns"] = std::to_string(m.start_ns);
  if (m.end_ns) rows["end_ns"] = std::to_string(*m.end_ns);
  return rows;
}

Metadata from_rows(std::map<std::string, std::string> rows) {
  Metadata m;
  take_text(rows, "mission_id", m.mission_id);
  take_text(rows, "field_name", m.field_name);
  take_text(rows, "field_json", m.field_json);
  take_text(rows, "software_version", m.software_version);
  take_text(rows, "idl", m.idl);
  take_int(rows, "domain", m.domain);
  take_int(rows, "start_ns", m.start_ns);
  if (Nanoseconds end = 0; rows.contains("end_ns") && parse_int(rows["end_ns"], end)) {
    m.end_ns = end;
    rows.erase("end_ns");
  }
  if (const auto it = rows.find("fleet"); it != rows.end()) {
    const auto fleet = nlohmann::json::parse(it->second, nullptr, false);
    if (fleet.is_array() && std::all_of(fleet.begin(), fleet.end(), [](const auto& v) { return v.is_string(); })) {
      m.fleet = fleet.get<std::vector<std::string>>();
      rows.erase(it);
    }
  }
  m.extra = std::move(rows);
  return m;
}

}  // namespace detail
}  // namespace sunfleet::recording
