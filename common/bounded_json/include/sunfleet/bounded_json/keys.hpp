#pragma once
// Typed reads of one JSON object of a file that people edit, every error naming the file and the
// key's full path ("camera.json: key \"thermal.min_c\" must be in [-100, 500], got 900").

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sunfleet/bounded_json/message.hpp"

namespace sunfleet::bounded_json {

/// The one message of a key that is wrong: "`source`: key \"`key`\" `what`".
[[noreturn]] void fail_key(const std::string& source, const std::string& key, const std::string& what);

/// `x` when it lies in `range`, else fail_key() with "must be <range>, got <x>", for values
/// checked outside a document (a configuration built in code) in the same words.
double check(const std::string& source, const std::string& key, double x, const Range& range);

class Keys {
 public:
  /// The object `j` of `source` at `prefix` ("" at the top, "thermal." inside); `what` names the
  /// document in the error for a value that is not an object ("the camera file"). Throws unless
  /// every key of `j` is one of `known`.
  Keys(const nlohmann::json& j, std::string source, std::string prefix, std::string what,
       std::initializer_list<const char*> known);
  Keys(const nlohmann::json& j, std::string source, std::string prefix, std::string what,
       const std::vector<std::string_view>& known);
  /// The same for an object whose keys another reader of the same document has checked.
  Keys(const nlohmann::json& j, std::string source, std::string prefix, std::string what);

  /// Throws naming `key` (the document itself when `key` is empty).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  const nlohmann::json* find(const char* key) const;
  /// Throws "is missing" for the first of `keys` that is absent.
  void require(std::initializer_list<const char*> keys) const;

  /// A number in [lo, hi]; `fallback` when the key is absent.
  double number(const char* key, double fallback, double lo, double hi) const;
  /// A number in `range`; `fallback` when the key is absent.
  double number(const char* key, double fallback, const Range& range) const;
  /// An array of fallback.size() numbers, each in `range`; `fallback` when the key is absent.
  std::vector<double> numbers(const char* key, std::vector<double> fallback, const Range& range) const;
  /// A whole number in [lo, hi]; `fallback` when the key is absent.
  int integer(const char* key, int fallback, int lo, int hi) const;
  bool boolean(const char* key, bool fallback) const;
  /// A string; `fallback` when the key is absent.
  std::string text(const char* key, const std::string& fallback) const;
  /// One of `options`; `fallback` when the key is absent.
  std::string choice(const char* key, const std::string& fallback, std::initializer_list<const char*> options) const;
  /// The array at `key` (an empty one when it is absent).
  const nlohmann::json& array(const char* key) const;
  /// The object at `key` (an empty one when it is absent), with its own known keys.
  Keys object(const char* key, std::initializer_list<const char*> known) const;
  Keys object(const char* key, const std::vector<std::string_view>& known) const;
  /// The object at element `i` of the array at `key` ("waypoints[2]."), with its own known keys.
  Keys element(const char* key, std::size_t i, std::initializer_list<const char*> known) const;

 private:
  void only(const std::vector<std::string_view>& known) const;

  const nlohmann::json& j_;
  std::string source_;
  std::string prefix_;
  std::string what_;
};

}  // namespace sunfleet::bounded_json
