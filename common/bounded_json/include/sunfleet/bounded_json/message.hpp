#pragma once
// The words of every message about a value that is wrong, for the readers that stop at the first
// mistake (Keys) and for those that list them all (common/field) alike: after "<file>: ",
// "key \"rows[1].tilt\" must be in [0, 1.2] rad, got 3".

#include <limits>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sunfleet::bounded_json {

/// A number as short as its value allows, as a stream writes it: 3, 0.25, 1e+12, nan.
std::string num(double x);

/// A JSON value as a message quotes it: as written, cut after 60 characters so that a pasted
/// array does not hide the message.
std::string shown(const nlohmann::json& v);

/// Where a finite number must lie, and how a message says so: "> 0", ">= 0", "in [5, 150]",
/// "in (0, 1.5708)"; an unbounded range only asks for a finite number.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range any() { return {}; }
  static Range positive() { return {.lo = 0.0, .lo_open = true}; }
  static Range non_negative() { return {.lo = 0.0}; }
  static Range between(double lo, double hi) { return {.lo = lo, .hi = hi}; }

  bool contains(double x) const;
  /// "> 0", "in [0, 1e+06]", ... ; empty for any().
  std::string text() const;
};

/// "must be in [0, 1.2] rad, got 3": `got` is the value as the message shows it (num() or shown()),
/// `unit` follows the bound when given; Range::any() says "must be finite".
std::string out_of(const Range& range, const std::string& got, std::string_view unit = {});

/// "must be <what>, got <shown(v)>": a value of the wrong kind.
std::string must_be(std::string_view what, const nlohmann::json& v);

/// "is not a known key (a, b, c)".
std::string not_known(std::span<const std::string_view> known);

/// "key \"<key>\" <what>": what is wrong with one key, given by its full path ("rows[1].tilt").
std::string key_problem(const std::string& key, const std::string& what);

/// key_problem(), or for the document itself (an empty `key`) "<document> <what>" ("the field
/// file must be an object, got [1,2]").
std::string problem(const std::string& document, const std::string& key, const std::string& what);

}  // namespace sunfleet::bounded_json
