#include "sunfleet/bounded_json/message.hpp"

#include <cmath>
#include <sstream>

namespace sunfleet::bounded_json {

std::string num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::string shown(const nlohmann::json& v) {
  constexpr std::size_t kLongest = 60;
  std::string s = v.dump();
  if (s.size() > kLongest) s = s.substr(0, kLongest) + "...";
  return s;
}

bool Range::contains(double x) const {
  return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
}

std::string Range::text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return (lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + num(hi);
  return {};
}

std::string out_of(const Range& range, const std::string& got, std::string_view unit) {
  const std::string text = range.text();
  // Appended: GCC 12 at -O3 warns falsely (-Wrestrict) on a literal + a temporary string.
  std::string out = "must be ";
  out.append(text.empty() ? "finite" : text);
  if (!unit.empty()) out.append(" ").append(unit);
  return out.append(", got ").append(got);
}

std::string must_be(std::string_view what, const nlohmann::json& v) {
  return "must be " + std::string(what) + ", got " + shown(v);
}

std::string not_known(std::span<const std::string_view> known) {
  std::string list;
  for (const std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
  return "is not a known key (" + list + ")";
}

std::string key_problem(const std::string& key, const std::string& what) { return "key \"" + key + "\" " + what; }

std::string problem(const std::string& document, const std::string& key, const std::string& what) {
  return key.empty() ? document + " " + what : key_problem(key, what);
}

}  // namespace sunfleet::bounded_json
