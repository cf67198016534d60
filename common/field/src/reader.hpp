#pragma once
// Reading a JSON document while collecting every problem instead of stopping at the first, each
// in the words of bounded_json::Keys, which stops at the first (bounded_json/message.hpp).

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sunfleet/field/polygon.hpp"

namespace sunfleet::field {

/// Paths in messages name values as they sit in the file: "rows[2].tilt", "geofence[0]"; the
/// empty path is the document itself.
class Reader {
 public:
  /// `document` names the document in a problem of its own ("the field file must be an object").
  explicit Reader(std::string document) : document_(std::move(document)) {}

  /// Records every key of `object` (at `path`, "" for the top level) not in `known`.
  void unknown_keys(const nlohmann::json& object, const std::string& path,
                    std::initializer_list<std::string_view> known);
  /// The member `key` of `object`; records a problem when it is missing.
  const nlohmann::json* required(const nlohmann::json& object, const std::string& path,
                                 std::string_view key);
  /// Whether v is an object; records a problem when it is not.
  bool object(const nlohmann::json& v, const std::string& path);
  /// Whether v is an array; records a problem naming what it should hold when it is not.
  bool array(const nlohmann::json& v, const std::string& path, std::string_view of);

  std::optional<double> number(const nlohmann::json& v, const std::string& path);
  std::optional<int> integer(const nlohmann::json& v, const std::string& path);
  std::optional<std::string> string(const nlohmann::json& v, const std::string& path);
  std::optional<Eigen::Vector2d> pair(const nlohmann::json& v, const std::string& path);
  /// [x, y] or [x, y, z], m; z is 0 when left out.
  std::optional<Eigen::Vector3d> point(const nlohmann::json& v, const std::string& path);
  /// An array of [x, y] vertices; the shape itself is validate()'s concern.
  std::optional<Polygon> polygon(const nlohmann::json& v, const std::string& path);
  /// The member `key` of `object` read by `read` (one of the readers above), or nullopt (and a
  /// problem) when it is missing or unreadable.
  template <typename T>
  std::optional<T> member(const nlohmann::json& object, const std::string& path,
                          std::string_view key,
                          std::optional<T> (Reader::*read)(const nlohmann::json&,
                                                           const std::string&)) {
    const nlohmann::json* v = required(object, path, key);
    if (v == nullptr) return std::nullopt;
    return (this->*read)(*v, join(path, key));
  }

  static std::string join(const std::string& path, std::string_view key);
  static std::string element(const std::string& path, std::size_t i);

  /// Every problem, in the order found.
  const std::vector<std::string>& problems() const { return problems_; }
  /// Whether a required value could not be read: the document is not a whole field and
  /// checking its meaning would only add noise.
  bool incomplete() const { return incomplete_; }

  /// Records that the value at `path` is present but unusable (`what`: "must be a number, got
  /// \"x\""); the document becomes incomplete.
  void invalid(const std::string& path, const std::string& what);

 private:
  /// An array of 2 numbers or, when `allow_three`, of 2 or 3.
  std::optional<std::vector<double>> numbers(const nlohmann::json& v, const std::string& path,
                                             bool allow_three);

  std::string document_;
  std::vector<std::string> problems_;
  bool incomplete_ = false;
};

/// The parsed content of a file. Throws std::runtime_error naming the file when it cannot be
/// read, std::invalid_argument naming it when it is not JSON (saying so when it is truncated).
nlohmann::json read_json_file(const std::filesystem::path& file);

/// Writes `j` indented, then a newline; throws std::runtime_error naming the file on failure.
void write_json_file(const std::filesystem::path& file, const nlohmann::json& j);

/// Every problem prefixed with `source`, one a line.
std::string joined(const std::string& source, const std::vector<std::string>& problems);

/// The problems of a file: why it cannot be read or parsed, else `problems_of(json)`; each
/// starting with the file's path.
template <typename ProblemsOf>
std::vector<std::string> check_file(const std::filesystem::path& file, ProblemsOf&& problems_of) {
  nlohmann::json j;
  try {
    j = read_json_file(file);
  } catch (const std::exception& e) {
    return {e.what()};
  }
  std::vector<std::string> problems = problems_of(j);
  for (std::string& p : problems) p = file.string() + ": " + p;
  return problems;
}

}  // namespace sunfleet::field
