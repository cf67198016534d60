#include "reader.hpp"

#include <sunfleet/bounded_json/message.hpp>
#include <sunfleet/bounded_json/parse.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace sunfleet::field {

using nlohmann::json;
using bounded_json::must_be;

std::string Reader::join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string Reader::element(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

void Reader::invalid(const std::string& path, const std::string& what) {
  problems_.push_back(bounded_json::problem(document_, path, what));
  incomplete_ = true;
}

void Reader::unknown_keys(const json& object, const std::string& path,
                          std::initializer_list<std::string_view> known) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    // An unknown key leaves the rest readable: the document stays complete.
    problems_.push_back(bounded_json::key_problem(join(path, key), bounded_json::not_known({known.begin(), known.size()})));
  }
}

const json* Reader::required(const json& object, const std::string& path, std::string_view key) {
  const auto it = object.find(key);
  if (it == object.end()) {
    invalid(join(path, key), "is missing");
    return nullptr;
  }
  return &*it;
}

bool Reader::object(const json& v, const std::string& path) {
  if (v.is_object()) return true;
  invalid(path, must_be("an object", v));
  return false;
}

bool Reader::array(const json& v, const std::string& path, std::string_view of) {
  if (v.is_array()) return true;
  invalid(path, must_be("an array of " + std::string(of), v));
  return false;
}

std::optional<double> Reader::number(const json& v, const std::string& path) {
  if (!v.is_number()) {
    invalid(path, must_be("a number", v));
    return std::nullopt;
  }
  return v.get<double>();
}

std::optional<int> Reader::integer(const json& v, const std::string& path) {
  constexpr auto lo = std::numeric_limits<int>::min();
  constexpr auto hi = std::numeric_limits<int>::max();
  if (v.is_number_unsigned() && v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)) {
    return static_cast<int>(v.get<std::uint64_t>());
  }
  if (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() >= lo &&
      v.get<std::int64_t>() <= hi) {
    return static_cast<int>(v.get<std::int64_t>());
  }
  invalid(path, must_be("a whole number", v));
  return std::nullopt;
}

std::optional<std::string> Reader::string(const json& v, const std::string& path) {
  if (!v.is_string()) {
    invalid(path, must_be("a string", v));
    return std::nullopt;
  }
  return v.get<std::string>();
}

std::optional<std::vector<double>> Reader::numbers(const json& v, const std::string& path,
                                                   bool allow_three) {
  const bool size_ok = v.is_array() && (v.size() == 2 || (allow_three && v.size() == 3));
  if (!size_ok || !std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); })) {
    invalid(path, must_be(allow_three ? "[x, y] or [x, y, z] of numbers" : "a pair [a, b] of numbers", v));
    return std::nullopt;
  }
  return v.get<std::vector<double>>();
}

std::optional<Eigen::Vector2d> Reader::pair(const json& v, const std::string& path) {
  const auto n = numbers(v, path, false);
  if (!n) return std::nullopt;
  return Eigen::Vector2d((*n)[0], (*n)[1]);
}

std::optional<Eigen::Vector3d> Reader::point(const json& v, const std::string& path) {
  const auto n = numbers(v, path, true);
  if (!n) return std::nullopt;
  return Eigen::Vector3d((*n)[0], (*n)[1], n->size() == 3 ? (*n)[2] : 0.0);
}

std::optional<Polygon> Reader::polygon(const json& v, const std::string& path) {
  if (!array(v, path, "[x, y] vertices")) return std::nullopt;
  Polygon out;
  bool ok = true;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (const auto p = pair(v[i], element(path, i))) {
      out.push_back(*p);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

json read_json_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw std::runtime_error(file.string() + ": cannot open: " +
                             std::error_code(errno, std::generic_category()).message());
  }
  const std::string content{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw std::runtime_error(file.string() + ": cannot read");
  return bounded_json::parse(content, file.string());
}

void write_json_file(const std::filesystem::path& file, const json& j) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << j.dump(2) << '\n';
  out.close();
  if (!out) {
    throw std::runtime_error(file.string() + ": cannot write: " +
                             std::error_code(errno, std::generic_category()).message());
  }
}

std::string joined(const std::string& source, const std::vector<std::string>& problems) {
  std::string text;
  for (const std::string& p : problems) text += (text.empty() ? "" : "\n") + source + ": " + p;
  return text;
}

}  // namespace sunfleet::field
