#include "sunfleet/bounded_json/keys.hpp"

#include <algorithm>
#include <stdexcept>

namespace sunfleet::bounded_json {

using nlohmann::json;

void fail_key(const std::string& source, const std::string& key, const std::string& what) {
  throw std::invalid_argument(source + ": " + key_problem(key, what));
}

double check(const std::string& source, const std::string& key, double x, const Range& range) {
  if (!range.contains(x)) fail_key(source, key, out_of(range, num(x)));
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
  fail_key(source_, prefix_.substr(0, prefix_.size() - 1), must_be("an object", j));
}

void Keys::only(const std::vector<std::string_view>& known) const {
  for (const auto& item : j_.items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    fail(item.key(), not_known(known));
  }
}

void Keys::fail(const std::string& key, const std::string& what) const {
  throw std::invalid_argument(source_ + ": " + problem(what_, key.empty() ? key : prefix_ + key, what));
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
  if (!v->is_number()) fail(key, must_be("a number", *v));
  const double x = v->get<double>();
  if (!range.contains(x)) fail(key, out_of(range, shown(*v)));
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
    fail(key, must_be("an array of " + std::to_string(fallback.size()) + " numbers" + (text.empty() ? "" : " " + text), *v));
  }
  return v->get<std::vector<double>>();
}

int Keys::integer(const char* key, int fallback, int lo, int hi) const {
  const json* v = find(key);
  if (!v) return fallback;
  if (!v->is_number_integer()) fail(key, must_be("a whole number", *v));
  const auto x = v->get<long long>();
  if (x < lo || x > hi) fail(key, must_be("in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", *v));
  return static_cast<int>(x);
}

bool Keys::boolean(const char* key, bool fallback) const {
  const json* v = find(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, must_be("true or false", *v));
  return v->get<bool>();
}

std::string Keys::text(const char* key, const std::string& fallback) const {
  const json* v = find(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, must_be("a string", *v));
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
  fail(key, must_be("one of " + list, *v));
}

const json& Keys::array(const char* key) const {
  static const json empty = json::array();
  const json* v = find(key);
  if (!v) return empty;
  if (!v->is_array()) fail(key, must_be("an array", *v));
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
