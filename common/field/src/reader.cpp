#include "reader.hpp"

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

namespace {

using nlohmann::json;

std::string shown(const json& v) {
  std::string s = v.dump();
  // A whole array pasted into a message hides the message.
  constexpr std::size_t kLongest = 60;
  if (s.size() > kLongest) s = s.substr(0, kLongest) + "...";
  return s;
}

std::string where(const std::string& path) { return path.empty() ? "the top level" : path; }

}  // namespace

std::string Reader::join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string Reader::element(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

void Reader::invalid(const std::string& problem) {
  problems_.push_back(problem);
  incomplete_ = true;
}

void Reader::unknown_keys(const json& object, const std::string& path,
                          std::initializer_list<std::string_view> known) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (const std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    // An unknown key leaves the rest readable: the document stays complete.
    problems_.push_back("unknown key \"" + key + "\" in " + where(path) + " (known keys: " + list +
                        ")");
  }
}

const json* Reader::required(const json& object, const std::string& path, std::string_view key) {
  const auto it = object.find(key);
  if (it == object.end()) {
    invalid(where(path) + " is missing the key \"" + std::string(key) + "\"");
    return nullptr;
  }
  return &*it;
}

bool Reader::object(const json& v, const std::string& path) {
  if (v.is_object()) return true;
  invalid(where(path) + " must be an object {...}, got " + shown(v));
  return false;
}

bool Reader::array(const json& v, const std::string& path, std::string_view of) {
  if (v.is_array()) return true;
  invalid(path + " must be an array of " + std::string(of) + ", got " + shown(v));
  return false;
}

std::optional<double> Reader::number(const json& v, const std::string& path) {
  if (!v.is_number()) {
    invalid(path + " must be a number, got " + shown(v));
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
  invalid(path + " must be a whole number, got " + shown(v));
  return std::nullopt;
}

std::optional<std::string> Reader::string(const json& v, const std::string& path) {
  if (!v.is_string()) {
    invalid(path + " must be a string, got " + shown(v));
    return std::nullopt;
  }
  return v.get<std::string>();
}

std::optional<std::vector<double>> Reader::numbers(const json& v, const std::string& path,
                                                   bool allow_three) {
  const bool size_ok = v.is_array() && (v.size() == 2 || (allow_three && v.size() == 3));
  if (!size_ok || !std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); })) {
    invalid(path + " must be " + (allow_three ? "[x, y] or [x, y, z]" : "a pair [a, b]") +
            " of numbers, got " + shown(v));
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
