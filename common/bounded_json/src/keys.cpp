#include "sunfleet/bounded_json/keys.hpp"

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

}  // namespace

Keys::Keys(const json& j, std::string source, std::string prefix, std::string what,
           std::initializer_list<const char*> known)
    : Keys(j, std::move(source), std::move(prefix), std::move(what)) {
  for (const auto& [key, value] : j.items()) {
    bool found = false;
    std::string list;
    for (const char* k : known) {
      found = found || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!found) fail(key, "is not a known key (" + list + ")");
  }
}

Keys::Keys(const json& j, std::string source, std::string prefix, std::string what)
    : j_(j), source_(std::move(source)), prefix_(std::move(prefix)), what_(std::move(what)) {
  if (!j.is_object()) fail(prefix_.empty() ? "" : prefix_.substr(0, prefix_.size() - 1), "must be an object");
}

void Keys::fail(const std::string& key, const std::string& what) const {
  if (key.empty()) throw std::invalid_argument(source_ + ": " + what_ + " " + what);
  throw std::invalid_argument(source_ + ": key \"" + prefix_ + key + "\" " + what);
}

const json* Keys::find(const char* key) const {
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

double Keys::number(const char* key, double fallback, double lo, double hi) const {
  const json* v = find(key);
  if (!v) return fallback;
  if (!v->is_number()) fail(key, "must be a number, got " + v->dump());
  const double x = v->get<double>();
  if (!(std::isfinite(x) && x >= lo && x <= hi)) {
    fail(key, "must be in [" + str(lo) + ", " + str(hi) + "], got " + v->dump());
  }
  return x;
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

Keys Keys::object(const char* key, std::initializer_list<const char*> known) const {
  static const json empty = json::object();
  const json* v = find(key);
  return Keys(v ? *v : empty, source_, prefix_ + key + ".", what_, known);
}

}  // namespace sunfleet::bounded_json
