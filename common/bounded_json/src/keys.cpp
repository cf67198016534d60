#include "sunfleet/bounded_json/keys.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sunfleet::bounded_json {
namespace {

using nlohmann::json;

std::string str(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string must_be(const Range& range) {
  const std::string text = range.text();
  return "must be " + (text.empty() ? std::string("finite") : text);
}

}  // namespace

bool Range::contains(double x) const {
  return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
}

std::string Range::text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + str(lo) + ", " + str(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return (lo_open ? "> " : ">= ") + str(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + str(hi);
  return {};
}

void fail_key(const std::string& source, const std::string& key, const std::string& what) {
  throw std::invalid_argument(source + ": key \"" + key + "\" " + what);
}

double check(const std::string& source, const std::string& key, double x, const Range& range) {
  if (!range.contains(x)) fail_key(source, key, must_be(range) + ", got " + str(x));
  return x;
}

Keys::Keys(const json& j, std::string source, std::string prefix, std::string what,
           std::initializer_list<const char*> known)
    : Keys(j, std::move(source), std::move(prefix), std::move(what)) {
  only({known.begin(), known.end()});
}

Keys::Keys(const json& j, std::string source, std::string prefix, std::string what,
           const std::vector<std::string_view>& known)
    : Keys(j, std::move(source), std::move(prefix), std::move(what)) {
  only(known);
}

Keys::Keys(const json& j, std::string source, std::string prefix, std::string what)
    : j_(j), source_(std::move(source)), prefix_(std::move(prefix)), what_(std::move(what)) {
  if (j.is_object()) return;
  if (prefix_.empty()) fail("", "must be an object");
  fail_key(source_, prefix_.substr(0, prefix_.size() - 1), "must be an object, got " + j.dump());
}

void Keys::only(const std::vector<std::string_view>& known) const {
  for (const auto& item : j_.items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string list;
    for (const std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    fail(item.key(), "is not a known key (" + list + ")");
  }
}

void Keys::fail(const std::string& key, const std::string& what) const {
  if (key.empty()) throw std::invalid_argument(source_ + ": " + what_ + " " + what);
  fail_key(source_, prefix_ + key, what);
}

const json* Keys::find(const char* key) const {
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

void Keys::require(std::initializer_list<const char*> keys) const {
  for (const char* key : keys) {
    if (!find(key)) fail(key, "is missing");
  }
}

double Keys::number(const char* key, double fallback, double lo, double hi) const {
  return number(key, fallback, Range::between(lo, hi));
}

double Keys::number(const char* key, double fallback, const Range& range) const {
  const json* v = find(key);
  if (!v) return fallback;
  if (!v->is_number()) fail(key, "must be a number, got " + v->dump());
  const double x = v->get<double>();
  if (!range.contains(x)) fail(key, must_be(range) + ", got " + v->dump());
  return x;
}

std::vector<double> Keys::numbers(const char* key, std::vector<double> fallback, const Range& range) const {
  const json* v = find(key);
  if (!v) return fallback;
  const bool ok = v->is_array() && v->size() == fallback.size() && std::all_of(v->begin(), v->end(), [&](const json& e) {
                    return e.is_number() && range.contains(e.get<double>());
                  });
  if (!ok) {
    const std::string text = range.text();
    fail(key, "must be an array of " + std::to_string(fallback.size()) + " numbers" + (text.empty() ? "" : " " + text) +
                  ", got " + v->dump());
  }
  return v->get<std::vector<double>>();
}

int Keys::integer(const char* key, int fallback, int lo, int hi) const {
  const json* v = find(key);
  if (!v) return fallback;
  if (!v->is_number_integer()) fail(key, "must be a whole number, got " + v->dump());
  const auto x = v->get<long long>();
  if (x < lo || x > hi) fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v->dump());
  return static_cast<int>(x);
}

bool Keys::boolean(const char* key, bool fallback) const {
  const json* v = find(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, "must be true or false, got " + v->dump());
  return v->get<bool>();
}

std::string Keys::text(const char* key, const std::string& fallback) const {
  const json* v = find(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, "must be a string, got " + v->dump());
  return v->get<std::string>();
}

std::string Keys::choice(const char* key, const std::string& fallback, std::initializer_list<const char*> options) const {
  const json* v = find(key);
  if (!v) return fallback;
  std::string list;
  for (const char* o : options) {
    if (v->is_string() && v->get<std::string>() == o) return o;
    list += (list.empty() ? "\"" : ", \"") + std::string(o) + "\"";
  }
  fail(key, "must be one of " + list + ", got " + v->dump());
}

const json& Keys::array(const char* key) const {
  static const json empty = json::array();
  const json* v = find(key);
  if (!v) return empty;
  if (!v->is_array()) fail(key, "must be an array, got " + v->dump());
  return *v;
}

Keys Keys::object(const char* key, std::initializer_list<const char*> known) const {
  return object(key, std::vector<std::string_view>(known.begin(), known.end()));
}

Keys Keys::object(const char* key, const std::vector<std::string_view>& known) const {
  static const json empty = json::object();
  const json* v = find(key);
  return Keys(v ? *v : empty, source_, prefix_ + key + ".", what_, known);
}

Keys Keys::element(const char* key, std::size_t i, std::initializer_list<const char*> known) const {
  return Keys(array(key).at(i), source_, prefix_ + key + "[" + std::to_string(i) + "].", what_, known);
}

}  // namespace sunfleet::bounded_json
