#pragma once
// Typed reads of one JSON object of a file that people edit, every error naming the file and the
// key's full path ("camera.json: key \"thermal.min_c\" must be in [-100, 500], got 900").

#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace sunfleet::bounded_json {

class Keys {
 public:
  /// The object `j` of `source` at `prefix` ("" at the top, "thermal." inside); `what` names the
  /// document in the error for a value that is not an object ("the camera file"). Throws unless
  /// every key of `j` is one of `known`.
  Keys(const nlohmann::json& j, std::string source, std::string prefix, std::string what,
       std::initializer_list<const char*> known);
  /// The same for an object whose keys another reader of the same document has checked.
  Keys(const nlohmann::json& j, std::string source, std::string prefix, std::string what);

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  const nlohmann::json* find(const char* key) const;

  /// A number in [lo, hi]; `fallback` when the key is absent.
  double number(const char* key, double fallback, double lo, double hi) const;
  /// A whole number in [lo, hi]; `fallback` when the key is absent.
  int integer(const char* key, int fallback, int lo, int hi) const;
  bool boolean(const char* key, bool fallback) const;
  /// One of `options`; `fallback` when the key is absent.
  std::string choice(const char* key, const std::string& fallback, std::initializer_list<const char*> options) const;
  /// The object at `key` (an empty one when it is absent), with its own known keys.
  Keys object(const char* key, std::initializer_list<const char*> known) const;

 private:
  const nlohmann::json& j_;
  std::string source_;
  std::string prefix_;
  std::string what_;
};

}  // namespace sunfleet::bounded_json
